// Reading and writing baked packages. See docs/package-format.md for the byte layout.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "caustics/formats/package.h"

namespace caustics::formats {

// Fixed parts of the container (docs/package-format.md): the header, one table entry per section,
// and the alignment of every section's start.
inline constexpr uint64_t kHeaderBytes = 32;
inline constexpr uint64_t kSectionEntryBytes = 32;
inline constexpr uint64_t kSectionAlignment = 8;
// Longest string a package holds (names, paths, versions); longer ones are refused both ways.
inline constexpr uint32_t kMaxStringBytes = 64 * 1024;

// Every section type, in the order the writer lays them out (and the reader requires).
inline constexpr std::array<SectionType, 13> kSectionTypes = {
    SectionType::SourceIdentity, SectionType::Materials,   SectionType::Lights,
    SectionType::TextureArrays,  SectionType::LightViews,  SectionType::SpecularInstances,
    SectionType::Instances,      SectionType::AsInstances, SectionType::Meshes,
    SectionType::Vertices,       SectionType::Indices,     SectionType::Cameras,
    SectionType::Environment,
};

// Every reader failure: names the file, the section (or "header"/"section table") and the byte
// offset where validation failed, e.g.
//   "scene.cbk: section 'lights' at offset 0x1a4: light 3: intensity is NaN".
class PackageError : public std::runtime_error {
 public:
  PackageError(std::string file, std::string section, uint64_t offset, const std::string& what);
  const std::string& file() const { return m_file; }
  const std::string& section() const { return m_section; }
  uint64_t offset() const { return m_offset; }

 private:
  std::string m_file;
  std::string m_section;
  uint64_t m_offset;
};

// Serializes to bytes. Deterministic: the same Package gives the same bytes. Only checks what the
// encoding cannot represent (a string over kMaxStringBytes, a vector over 2^32-1 elements) and
// throws std::length_error for it; semantic validity is decodePackage's job (writePackage runs it).
std::vector<uint8_t> encodePackage(const Package& pkg);

// Strict decoding: validates the magic, version, every offset, size, count, enum and float (no
// NaN/Inf), all cross-references between sections, and each section's checksum. Never reads out
// of bounds. `name` is used in error messages. Throws PackageError.
Package decodePackage(std::span<const uint8_t> bytes, const std::string& name = "<memory>");

// Writes `path` atomically: a temporary file beside it, then rename. The encoded bytes are decoded
// again first, so a package the reader would refuse is never written. On failure nothing is left
// behind and std::runtime_error names the path.
void writePackage(const Package& pkg, const std::filesystem::path& path);

// Reads and decodes; throws PackageError (or std::runtime_error when the file cannot be read).
Package readPackage(const std::filesystem::path& path);

// XXH3-64 of a byte range; used for section checksums and source identity.
uint64_t hashBytes(std::span<const uint8_t> bytes, uint64_t seed = 0);
// Hashes a file's contents; throws std::runtime_error naming the file when it cannot be read.
uint64_t hashFile(const std::filesystem::path& path, uint64_t* sizeOut = nullptr);
// SourceIdentity::combinedHash: XXH3-64 over each file's (u32 path length, path bytes, u64 size,
// u64 hash), little-endian, in order. The length prefix keeps ("ab", ...) and ("a", "b"...) apart.
// The baker and the reader both use this one definition.
uint64_t combinedSourceHash(const std::vector<SourceFile>& files);

// Hashes `baseDir / relativePath` into a SourceFile whose path is `relativePath` (for the baker).
// Throws std::runtime_error naming the file when it cannot be read.
SourceFile describeSourceFile(const std::filesystem::path& baseDir,
                              const std::string& relativePath);

// Recomputes the source identity for the files listed in `id` relative to `baseDir` and reports
// the first mismatch ("" when the package is current). The runtime refuses stale packages.
std::string checkSourceCurrent(const SourceIdentity& id, const std::filesystem::path& baseDir);

// Writes bytes to `path` via temp file + rename (shared by every writer in the project).
void writeFileAtomic(const std::filesystem::path& path, std::span<const uint8_t> bytes);
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

}  // namespace caustics::formats
