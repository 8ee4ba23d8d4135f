// decodePackage: strict validation of untrusted bytes (docs/package-format.md).
//
// Order: header -> section table -> layout -> checksums -> sections in dependency order, so every
// cross reference is checked against a section that is already decoded. Every read goes through
// Cursor, which is bounded by its section; every count is checked against the bytes left before
// anything is reserved, so memory stays proportional to the input and std::bad_alloc cannot be
// provoked by a forged count. The only exception that leaves this file is PackageError.
#include <algorithm>
#include <bit>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <string>
#include <tuple>
#include <utility>

#include "byte_order.h"
#include "caustics/formats/package_io.h"

namespace caustics::formats {

namespace {

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%" PRIx64, v);
  return buf;
}

std::string hex16(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016" PRIx64, v);
  return buf;
}

// Nine significant digits print every float exactly (round-trips).
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string num(float v) {
  return num(static_cast<double>(v));
}

std::string formatMessage(const std::string& file, const std::string& section, uint64_t offset,
                          const std::string& what) {
  const bool container = section == "header" || section == "section table";
  return file + ": " + (container ? section : "section '" + section + "'") + " at offset " +
         hex(offset) + ": " + what;
}

}  // namespace

PackageError::PackageError(std::string file, std::string section, uint64_t offset,
                           const std::string& what)
    : std::runtime_error(formatMessage(file, section, offset, what)),
      m_file(std::move(file)),
      m_section(std::move(section)),
      m_offset(offset) {}

namespace {

constexpr uint32_t kMaxSections = 64;  // bounds the table read; a valid file has exactly 13
constexpr uint32_t kMaxResolution = 16384;
constexpr uint32_t kKnownReasons = kAllMaterialReasons;
constexpr uint8_t kKnownMaskBits = kMaskDiffuse | kMaskSpecular;
// VkGeometryInstanceFlagBitsKHR bits 0..3, equal to D3D12_RAYTRACING_INSTANCE_FLAGS: cull
// disable, flip facing, force opaque, force no-opaque.
constexpr uint8_t kKnownInstanceFlags = 0x0F;
constexpr float kHalfPi = 1.57079637f;  // float(pi / 2), glTF's bound on outerConeAngle
constexpr float kPi = 3.14159274f;
// Tolerance on |direction| = 1: the baker normalizes in float, error ~1e-7.
constexpr float kUnitTolerance = 1e-3f;

[[noreturn]] void fail(const std::string& file, const std::string& section, uint64_t offset,
                       const std::string& what) {
  throw PackageError(file, section, offset, what);
}

// What is being read, for messages: "mesh 2 'hull': geometry 0: ". Names are borrowed from the
// record under construction and only read while formatting an error.
struct Context {
  const char* kind = nullptr;
  uint64_t index = 0;
  const std::string* name = nullptr;
};

// A bounded reader over one section (or the header/table) of the file.
class Cursor {
 public:
  Cursor(std::span<const uint8_t> file, const std::string& fileName, std::string section,
         uint64_t begin, uint64_t end)
      : m_file(file),
        m_fileName(fileName),
        m_section(std::move(section)),
        m_pos(begin),
        m_end(end) {}

  uint64_t pos() const { return m_pos; }
  uint64_t remaining() const { return m_end - m_pos; }
  const std::string& section() const { return m_section; }

  void record(const char* kind, uint64_t index, const std::string* name = nullptr) {
    m_ctx[0] = {kind, index, name};
    m_ctx[1] = {};
  }
  void subRecord(const char* kind, uint64_t index) { m_ctx[1] = {kind, index, nullptr}; }
  void endRecord() { m_ctx[0] = m_ctx[1] = {}; }

  [[noreturn]] void failAt(uint64_t offset, const std::string& what) const {
    fail(m_fileName, m_section, offset, prefix() + what);
  }

  uint8_t u8(const char* field) {
    need(1, field);
    return m_file[m_pos++];
  }
  uint32_t u32(const char* field) {
    need(4, field);
    const uint32_t v = detail::loadU32(m_file.data() + m_pos);
    m_pos += 4;
    return v;
  }
  uint64_t u64(const char* field) {
    need(8, field);
    const uint64_t v = detail::loadU64(m_file.data() + m_pos);
    m_pos += 8;
    return v;
  }
  int32_t i32(const char* field) { return static_cast<int32_t>(u32(field)); }

  // The next `n` bytes, for bulk arrays that are then read without per-field bounds checks.
  const uint8_t* take(uint64_t n, const char* field) {
    need(n, field);
    const uint8_t* p = m_file.data() + m_pos;
    m_pos += n;
    return p;
  }

  float f32(const char* field) {
    const uint64_t at = m_pos;
    const float v = std::bit_cast<float>(u32(field));
    if (std::isnan(v)) failAt(at, std::string(field) + " is NaN");
    if (std::isinf(v)) failAt(at, std::string(field) + " is " + (v > 0 ? "+Inf" : "-Inf"));
    return v;
  }
  float f32AtLeast(const char* field, float lo) {
    const uint64_t at = m_pos;
    const float v = f32(field);
    if (!(v >= lo)) failAt(at, std::string(field) + " " + num(v) + " is below " + num(lo));
    return v;
  }
  float f32InRange(const char* field, float lo, float hi) {
    const uint64_t at = m_pos;
    const float v = f32(field);
    if (!(v >= lo && v <= hi))
      failAt(at,
             std::string(field) + " " + num(v) + " is outside [" + num(lo) + ", " + num(hi) + "]");
    return v;
  }
  template <size_t N>
  void floats(std::array<float, N>& out, const char* field) {
    for (float& f : out)
      f = f32(field);
  }
  template <size_t N>
  void floatsInRange(std::array<float, N>& out, const char* field, float lo, float hi) {
    for (float& f : out)
      f = f32InRange(field, lo, hi);
  }
  template <size_t N>
  void floatsAtLeast(std::array<float, N>& out, const char* field, float lo) {
    for (float& f : out)
      f = f32AtLeast(field, lo);
  }

  bool boolean(const char* field) {
    const uint64_t at = m_pos;
    const uint8_t v = u8(field);
    if (v > 1)
      failAt(at, std::string(field) + " is " + std::to_string(v) + ", not a bool (0 or 1)");
    return v == 1;
  }

  // A u8 enum whose valid values are 0..last; `names` lists them for the message.
  template <class E>
  E enumeration(const char* field, E last, const char* names) {
    const uint64_t at = m_pos;
    const uint8_t v = u8(field);
    if (v > static_cast<uint8_t>(last))
      failAt(at, std::string(field) + " " + std::to_string(v) + " is not one of " + names);
    return static_cast<E>(v);
  }

  std::string str(const char* field) {
    const uint64_t at = m_pos;
    const uint32_t n = u32(field);
    if (n > kMaxStringBytes)
      failAt(at, std::string(field) + " length " + std::to_string(n) + " exceeds the " +
                     std::to_string(kMaxStringBytes) + "-byte limit");
    need(n, field);
    std::string s(reinterpret_cast<const char*>(m_file.data() + m_pos), n);
    m_pos += n;
    return s;
  }

  // A vector's element count, checked against what the section can still hold so a forged count
  // cannot make the caller reserve more than the input's size.
  uint32_t count(const char* what, uint64_t minElementBytes) {
    const uint64_t at = m_pos;
    const uint32_t n = u32(what);
    const uint64_t needed = uint64_t(n) * minElementBytes;  // <= 2^32 * 2^8: no overflow
    if (needed > remaining())
      failAt(at, std::string(what) + " count " + std::to_string(n) + " needs at least " +
                     std::to_string(needed) + " bytes, " + std::to_string(remaining()) +
                     " remain in the section");
    return n;
  }

  void finish() {
    endRecord();
    if (m_pos != m_end)
      failAt(m_pos, std::to_string(remaining()) + " trailing bytes after the last record");
  }

 private:
  void need(uint64_t n, const char* field) const {
    if (n > remaining())
      failAt(m_pos, std::string("section ends inside ") + field + " (needs " + std::to_string(n) +
                        " bytes, " + std::to_string(remaining()) + " remain)");
  }

  std::string prefix() const {
    std::string p;
    for (const Context& c : m_ctx) {
      if (!c.kind) continue;
      p += std::string(c.kind) + " " + std::to_string(c.index);
      if (c.name) p += " '" + *c.name + "'";
      p += ": ";
    }
    return p;
  }

  std::span<const uint8_t> m_file;
  const std::string& m_fileName;
  std::string m_section;
  uint64_t m_pos;
  uint64_t m_end;
  std::array<Context, 2> m_ctx{};
};

struct SectionEntry {
  SectionType type{};
  uint64_t offset = 0;
  uint64_t size = 0;
  uint64_t checksum = 0;
  uint64_t entryOffset = 0;  // where the entry sits in the table, for messages
};

bool isPowerOfTwo(uint32_t v) {
  return v != 0 && (v & (v - 1)) == 0;
}

// 4x4 column-major with an affine last row (0, 0, 0, 1): what glTF nodes produce, exactly, even
// after multiplying transforms in float.
void checkAffine(Cursor& c, uint64_t at, const Mat4& m, const char* field) {
  if (m[3] != 0.0f || m[7] != 0.0f || m[11] != 0.0f || m[15] != 1.0f)
    c.failAt(at, std::string(field) + "'s last row is (" + num(m[3]) + ", " + num(m[7]) + ", " +
                     num(m[11]) + ", " + num(m[15]) + "), not (0, 0, 0, 1)");
}

void checkBounds(Cursor& c, uint64_t at, const Vec3& lo, const Vec3& hi) {
  for (size_t k = 0; k < 3; ++k)
    if (!(lo[k] <= hi[k]))
      c.failAt(at, "boundsMin[" + std::to_string(k) + "] " + num(lo[k]) + " > boundsMax[" +
                       std::to_string(k) + "] " + num(hi[k]));
}

class PackageDecoder {
 public:
  PackageDecoder(std::span<const uint8_t> bytes, const std::string& name)
      : m_bytes(bytes), m_name(name) {}

  Package decode() {
    readContainer();
    decodeSource();
    decodeMaterials();
    decodeTextureArrays();
    decodeVertices();
    decodeIndices();
    decodeMeshes();
    decodeInstances();
    decodeLights();  // after instances and meshes: an area light names its emitting geometry
    decodeAsInstances();
    decodeSpecularInstances();
    decodeLightViews();
    decodeCameras();
    decodeEnvironment();
    return std::move(m_pkg);
  }

 private:
  // --- header, section table, layout, checksums ------------------------------------------------

  void readContainer() {
    const uint64_t fileSize = m_bytes.size();
    Cursor h(m_bytes, m_name, "header", 0, std::min<uint64_t>(fileSize, kHeaderBytes));
    if (fileSize < kMagic.size())
      h.failAt(0, "file is " + std::to_string(fileSize) + " bytes, too short for the magic");
    for (size_t i = 0; i < kMagic.size(); ++i)
      if (m_bytes[i] != static_cast<uint8_t>(kMagic[i]))
        h.failAt(i, "bad magic: not a caustics package (expected \"CAUSTBK\\0\")");
    if (fileSize < kHeaderBytes)
      h.failAt(kMagic.size(), "file is " + std::to_string(fileSize) + " bytes, shorter than the " +
                                  std::to_string(kHeaderBytes) + "-byte header");
    for (size_t i = 0; i < kMagic.size(); ++i)
      h.u8("magic");
    const uint32_t version = h.u32("format version");
    if (version != kFormatVersion)
      h.failAt(8, "format version " + std::to_string(version) + ", but this reader reads version " +
                      std::to_string(kFormatVersion) + ": re-bake the package");
    const uint32_t sectionCount = h.u32("section count");
    const uint64_t declaredSize = h.u64("file size");
    const uint64_t tableChecksum = h.u64("section table checksum");
    if (declaredSize != fileSize)
      h.failAt(16, "header says the file is " + std::to_string(declaredSize) +
                       " bytes, but it is " + std::to_string(fileSize) + " (truncated or padded)");
    if (sectionCount == 0 || sectionCount > kMaxSections)
      h.failAt(12, "section count " + std::to_string(sectionCount) + " is outside [1, " +
                       std::to_string(kMaxSections) + "]");
    const uint64_t tableEnd = kHeaderBytes + uint64_t(sectionCount) * kSectionEntryBytes;
    if (tableEnd > fileSize)
      h.failAt(12, "a table of " + std::to_string(sectionCount) + " sections ends at " +
                       hex(tableEnd) + ", past the end of the file (" + hex(fileSize) + ")");

    Cursor t(m_bytes, m_name, "section table", kHeaderBytes, tableEnd);
    const uint64_t actual = hashBytes(m_bytes.subspan(kHeaderBytes, tableEnd - kHeaderBytes));
    if (actual != tableChecksum)
      t.failAt(kHeaderBytes, "checksum " + hex16(actual) + " does not match " +
                                 hex16(tableChecksum) + " in the header");

    std::array<int64_t, kSectionTypes.size() + 1> seenAt;  // by type value, -1: not yet
    seenAt.fill(-1);
    std::vector<SectionEntry> entries;
    entries.reserve(sectionCount);
    for (uint32_t i = 0; i < sectionCount; ++i) {
      SectionEntry e;
      e.entryOffset = t.pos();
      t.record("entry", i);
      const uint32_t type = t.u32("section type");
      if (type == 0 || type > kSectionTypes.size())
        t.failAt(e.entryOffset, "unknown section type " + std::to_string(type));
      e.type = static_cast<SectionType>(type);
      const std::string typeName = toString(e.type);
      if (seenAt[type] >= 0)
        t.failAt(e.entryOffset, "duplicate '" + typeName + "' section (also entry " +
                                    std::to_string(seenAt[type]) + ")");
      seenAt[type] = i;
      const uint32_t reserved = t.u32("reserved");
      if (reserved != 0)
        t.failAt(e.entryOffset + 4,
                 "'" + typeName + "': reserved field is " + hex(reserved) + ", not 0");
      e.offset = t.u64("section offset");
      e.size = t.u64("section size");
      e.checksum = t.u64("section checksum");
      if (e.offset % kSectionAlignment != 0)
        t.failAt(e.entryOffset + 8, "'" + typeName + "' offset " + hex(e.offset) + " is not " +
                                        std::to_string(kSectionAlignment) + "-byte aligned");
      if (e.offset < tableEnd)
        t.failAt(e.entryOffset + 8, "'" + typeName + "' offset " + hex(e.offset) +
                                        " is inside the header or section table (ends at " +
                                        hex(tableEnd) + ")");
      if (e.offset > fileSize || e.size > fileSize - e.offset)
        t.failAt(e.entryOffset + 16, "'" + typeName + "' [" + hex(e.offset) + ", +" +
                                         std::to_string(e.size) +
                                         ") runs past the end of the file (" + hex(fileSize) + ")");
      entries.push_back(e);
    }
    t.endRecord();
    for (SectionType type : kSectionTypes)
      if (seenAt[static_cast<uint32_t>(type)] < 0)
        t.failAt(kHeaderBytes, std::string("no '") + toString(type) + "' section");

    // Canonical layout: sections in type order, each at the next aligned offset after the
    // previous one, zero padding, nothing after the last. Every byte of the file is then either
    // checked exactly (header, padding) or covered by a checksum.
    uint64_t expected = tableEnd;
    for (size_t i = 0; i < entries.size(); ++i) {
      const SectionEntry& e = entries[i];
      const std::string typeName = toString(e.type);
      if (e.type != kSectionTypes[i])
        t.failAt(e.entryOffset, "entry " + std::to_string(i) + " is '" + typeName +
                                    "', expected '" + toString(kSectionTypes[i]) +
                                    "' (sections are stored in type order)");
      if (i > 0 && e.offset < expected)
        t.failAt(e.entryOffset + 8, "'" + typeName + "' [" + hex(e.offset) + ", " +
                                        hex(e.offset + e.size) + ") overlaps '" +
                                        toString(entries[i - 1].type) + "' [" +
                                        hex(entries[i - 1].offset) + ", " + hex(expected) + ")");
      const uint64_t aligned = detail::alignUp(expected, kSectionAlignment);
      if (e.offset != aligned)
        t.failAt(e.entryOffset + 8, "'" + typeName + "' starts at " + hex(e.offset) +
                                        ", expected " + hex(aligned) + " (sections are packed, " +
                                        std::to_string(kSectionAlignment) + "-byte aligned)");
      for (uint64_t p = expected; p < aligned; ++p)
        if (m_bytes[p] != 0)
          fail(m_name, typeName, p,
               "padding byte before the section is " + hex(m_bytes[p]) + ", not 0");
      expected = e.offset + e.size;
    }
    if (expected != fileSize)
      fail(m_name, toString(entries.back().type), expected,
           std::to_string(fileSize - expected) + " bytes after the last section");

    for (const SectionEntry& e : entries) {
      const uint64_t sum = hashBytes(m_bytes.subspan(e.offset, e.size));
      if (sum != e.checksum)
        fail(m_name, toString(e.type), e.offset,
             "checksum " + hex16(sum) + " does not match " + hex16(e.checksum) +
                 " in the section table");
      m_sections[static_cast<uint32_t>(e.type)] = e;
    }
  }

  Cursor section(SectionType type) const {
    const SectionEntry& e = m_sections[static_cast<uint32_t>(type)];
    return Cursor(m_bytes, m_name, toString(type), e.offset, e.offset + e.size);
  }

  // --- sections, in dependency order -----------------------------------------------------------

  void decodeSource() {
    Cursor c = section(SectionType::SourceIdentity);
    SourceIdentity& s = m_pkg.source;
    s.gltfPath = c.str("glTF path");
    const uint32_t n = c.count("source file", 4 + 8 + 8);
    s.files.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      SourceFile f;
      c.record("source file", i);
      const uint64_t at = c.pos();
      f.path = c.str("path");
      if (f.path.empty()) c.failAt(at, "path is empty");
      if (f.path.find('\0') != std::string::npos) c.failAt(at, "path contains a NUL byte");
      f.size = c.u64("size");
      f.hash = c.u64("hash");
      s.files.push_back(std::move(f));
    }
    c.endRecord();
    const uint64_t at = c.pos();
    s.combinedHash = c.u64("combined hash");
    const uint64_t expected = combinedSourceHash(s.files);
    if (s.combinedHash != expected)
      c.failAt(at, "combined hash " + hex16(s.combinedHash) + " does not match " + hex16(expected) +
                       " computed from the file list");
    s.bakerVersion = c.str("baker version");
    c.finish();
  }

  void decodeMaterials() {
    Cursor c = section(SectionType::Materials);
    // name length, class, reasons, 21 floats, doubleSided, 5 image indices; alphaMode,
    // alphaCutoff, clearcoat, clearcoatRoughness, 3 clearcoat image indices, clearcoatNormalScale,
    // dispersion, then 5 floats per texture slot
    constexpr uint64_t kMinBytes =
        4 + 1 + 4 + 21 * 4 + 1 + 5 * 4 + 1 + 3 * 4 + 3 * 4 + 2 * 4 + kTextureSlotCount * 5 * 4;
    const uint32_t n = c.count("material", kMinBytes);
    m_pkg.materials.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      MaterialRecord m;
      MaterialParams& p = m.params;
      c.record("material", i, &m.name);
      m.name = c.str("name");
      m.cls = c.enumeration("class", MaterialClass::Mixed, "0 diffuse, 1 specular, 2 mixed");
      const uint64_t reasonsAt = c.pos();
      m.reasons = c.u32("reasons");
      if (m.reasons & ~kKnownReasons)
        c.failAt(reasonsAt, "reasons " + hex(m.reasons) + " has unknown bits " +
                                hex(m.reasons & ~kKnownReasons));
      c.floatsInRange(p.baseColor, "baseColor", 0.0f, 1.0f);
      p.metallic = c.f32InRange("metallic", 0.0f, 1.0f);
      p.roughness = c.f32InRange("roughness", 0.0f, 1.0f);
      p.transmission = c.f32InRange("transmission", 0.0f, 1.0f);
      p.ior = c.f32AtLeast("ior", 1.0f);
      p.specularFactor = c.f32InRange("specularFactor", 0.0f, 1.0f);
      c.floatsAtLeast(p.specularColor, "specularColor", 0.0f);
      p.thickness = c.f32AtLeast("thickness", 0.0f);
      p.attenuationDistance = c.f32AtLeast("attenuationDistance", 0.0f);
      c.floatsInRange(p.attenuationColor, "attenuationColor", 0.0f, 1.0f);
      c.floatsAtLeast(p.emissive, "emissive", 0.0f);
      p.emissiveStrength = c.f32AtLeast("emissiveStrength", 0.0f);
      p.doubleSided = c.boolean("doubleSided");
      p.baseColorImage = imageIndex(c, "baseColorImage");
      p.metallicRoughnessImage = imageIndex(c, "metallicRoughnessImage");
      p.normalImage = imageIndex(c, "normalImage");
      p.transmissionImage = imageIndex(c, "transmissionImage");
      p.emissiveImage = imageIndex(c, "emissiveImage");
      p.alphaMode = c.enumeration("alphaMode", AlphaMode::Blend, "0 opaque, 1 mask, 2 blend");
      p.alphaCutoff = c.f32InRange("alphaCutoff", 0.0f, 1.0f);
      p.clearcoat = c.f32InRange("clearcoat", 0.0f, 1.0f);
      p.clearcoatRoughness = c.f32InRange("clearcoatRoughness", 0.0f, 1.0f);
      p.clearcoatImage = imageIndex(c, "clearcoatImage");
      p.clearcoatRoughnessImage = imageIndex(c, "clearcoatRoughnessImage");
      p.clearcoatNormalImage = imageIndex(c, "clearcoatNormalImage");
      p.clearcoatNormalScale = c.f32("clearcoatNormalScale");
      p.dispersion = c.f32AtLeast("dispersion", 0.0f);
      // Any finite transform is valid (KHR_texture_transform's values are unbounded).
      for (uint32_t slot = 0; slot < kTextureSlotCount; ++slot) {
        TextureTransform& t = p.textureTransforms[slot];
        const std::string field =
            std::string("textureTransforms[") + toString(static_cast<TextureSlot>(slot)) + "]";
        c.floats(t.offset, (field + ".offset").c_str());
        t.rotation = c.f32((field + ".rotation").c_str());
        c.floats(t.scale, (field + ".scale").c_str());
      }
      m_pkg.materials.push_back(std::move(m));
      c.endRecord();
    }
    c.finish();
  }

  static int32_t imageIndex(Cursor& c, const char* field) {
    const uint64_t at = c.pos();
    const int32_t v = c.i32(field);
    if (v < -1) c.failAt(at, std::string(field) + " " + std::to_string(v) + " is below -1 (none)");
    return v;
  }

  void decodeLights() {
    Cursor c = section(SectionType::Lights);
    // name length, type, color, intensity, range, 2 cone angles, position, direction,
    // angularDiameter, emitterInstance, emitterGeometry, area, radius, twoSided, culled,
    // cullReason, specularFluxShare, visibleSpecularInstances
    constexpr uint64_t kMinBytes = 4 + 1 + 12 + 16 + 12 + 12 + 4 + 16 + 1 + 1 + 1 + 4 + 4;
    const uint32_t n = c.count("light", kMinBytes);
    m_pkg.lights.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      LightRecord l;
      c.record("light", i, &l.name);
      l.name = c.str("name");
      l.type = c.enumeration("type", LightType::Area, "0 point, 1 spot, 2 directional, 3 area");
      c.floatsAtLeast(l.color, "color", 0.0f);
      l.intensity = c.f32AtLeast("intensity", 0.0f);
      l.range = c.f32AtLeast("range", 0.0f);
      const uint64_t coneAt = c.pos();
      l.innerConeAngle = c.f32("innerConeAngle");
      l.outerConeAngle = c.f32("outerConeAngle");
      c.floats(l.position, "position");
      const uint64_t directionAt = c.pos();
      c.floats(l.direction, "direction");
      const uint64_t angularAt = c.pos();
      l.angularDiameter = c.f32("angularDiameter");
      const uint64_t emitterAt = c.pos();
      l.emitterInstance = c.u32("emitterInstance");
      const uint64_t geometryAt = c.pos();
      l.emitterGeometry = c.u32("emitterGeometry");
      const uint64_t areaAt = c.pos();
      l.area = c.f32AtLeast("area", 0.0f);
      l.radius = c.f32AtLeast("radius", 0.0f);
      const uint64_t twoSidedAt = c.pos();
      l.twoSided = c.boolean("twoSided");
      const uint64_t culledAt = c.pos();
      l.culled = c.boolean("culled");
      l.cullReason = c.enumeration("cullReason", CullReason::ZeroIntensity,
                                   "0 none, 1 no_specular_in_scene, 2 no_specular_visible, "
                                   "3 zero_intensity");
      l.specularFluxShare = c.f32InRange("specularFluxShare", 0.0f, 1.0f);
      l.visibleSpecularInstances = c.u32("visibleSpecularInstances");

      if (l.culled != (l.cullReason != CullReason::None))
        c.failAt(culledAt, std::string("culled is ") + (l.culled ? "true" : "false") +
                               " but cullReason is " + toString(l.cullReason));
      // glTF KHR_lights_punctual: 0 <= inner < outer <= pi/2 (the spot falloff divides by
      // cos(inner) - cos(outer)).
      if (l.type == LightType::Spot &&
          !(l.innerConeAngle >= 0.0f && l.innerConeAngle < l.outerConeAngle &&
            l.outerConeAngle <= kHalfPi))
        c.failAt(coneAt, "spot cone angles inner " + num(l.innerConeAngle) + ", outer " +
                             num(l.outerConeAngle) + " break 0 <= inner < outer <= pi/2");
      if (l.type != LightType::Point) {
        double sq = 0.0;
        for (float d : l.direction)
          sq += double(d) * double(d);
        const double len = std::sqrt(sq);
        if (!(std::abs(len - 1.0) <= double(kUnitTolerance)))
          c.failAt(directionAt, "direction has length " + num(len) + ", not 1");
      }
      // The full angle of the source's disc (package.h): a half angle below pi/4 keeps the
      // cone's directions and the baker's enlarged orthographic box well defined.
      if (l.type == LightType::Directional) {
        if (!(l.angularDiameter >= 0.0f && l.angularDiameter < kHalfPi))
          c.failAt(angularAt,
                   "angularDiameter " + num(l.angularDiameter) + " is outside [0, pi/2)");
      } else if (l.angularDiameter != 0.0f) {
        c.failAt(angularAt, "angularDiameter " + num(l.angularDiameter) + " on a " +
                                toString(l.type) + " light (only directional lights have one)");
      }
      if (l.type == LightType::Area) {
        checkEmitter(c, l, emitterAt, geometryAt);
        if (!(l.area > 0.0f))
          c.failAt(areaAt, "area " + num(l.area) + " of an area light is not positive");
      } else if (l.emitterInstance != 0 || l.emitterGeometry != 0 || l.area != 0.0f ||
                 l.radius != 0.0f || l.twoSided) {
        // Canonical: the area fields of another type are all zero, never stale values.
        c.failAt(l.emitterInstance != 0   ? emitterAt
                 : l.emitterGeometry != 0 ? geometryAt
                 : l.twoSided             ? twoSidedAt
                                          : areaAt,
                 std::string("a ") + toString(l.type) +
                     " light has area-light fields (emitterInstance, emitterGeometry, area, "
                     "radius, twoSided must be 0)");
      }
      m_pkg.lights.push_back(std::move(l));
      c.endRecord();
    }
    c.finish();
  }

  // An area light's emitting triangles: geometry `emitterGeometry` of instance
  // `emitterInstance`'s mesh (both sections are decoded before the lights).
  void checkEmitter(Cursor& c, const LightRecord& l, uint64_t instanceAt, uint64_t geometryAt) {
    if (l.emitterInstance >= m_pkg.instances.size())
      c.failAt(instanceAt, "emitterInstance " + std::to_string(l.emitterInstance) +
                               " >= instance count " + std::to_string(m_pkg.instances.size()));
    const InstanceRecord& inst = m_pkg.instances[l.emitterInstance];
    const MeshRecord& mesh = m_pkg.meshes[inst.mesh];
    if (l.emitterGeometry >= mesh.geometries.size())
      c.failAt(geometryAt, "emitterGeometry " + std::to_string(l.emitterGeometry) +
                               " >= geometry count " + std::to_string(mesh.geometries.size()) +
                               " of instance " + std::to_string(l.emitterInstance) + " '" +
                               inst.name + "' (mesh " + std::to_string(inst.mesh) + " '" +
                               mesh.name + "')");
  }

  void decodeTextureArrays() {
    Cursor c = section(SectionType::TextureArrays);
    const uint32_t n = c.count("texture array", 8);
    m_pkg.textureArrays.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      TextureArrayRecord a;
      c.record("texture array", i);
      const uint64_t at = c.pos();
      a.resolution = c.u32("resolution");
      if (!isPowerOfTwo(a.resolution) || a.resolution > kMaxResolution)
        c.failAt(at, "resolution " + std::to_string(a.resolution) +
                         " is not a power of two in [1, " + std::to_string(kMaxResolution) + "]");
      const uint64_t layersAt = c.pos();
      a.layers = c.u32("layers");
      if (a.layers == 0) c.failAt(layersAt, "layers is 0");
      m_pkg.textureArrays.push_back(a);
    }
    c.finish();
  }

  // The two bulk sections (most of a package's bytes) are read as whole arrays: the count check
  // already proved the bytes are there.
  void decodeVertices() {
    Cursor c = section(SectionType::Vertices);
    const uint32_t n = c.count("vertex", 32);
    const uint64_t begin = c.pos();
    const uint8_t* p = c.take(uint64_t(n) * 32, "vertices");
    m_pkg.vertices.resize(n);
    static constexpr const char* kFields[8] = {"position", "position", "position", "normal",
                                               "normal",   "normal",   "uv",       "uv"};
    for (uint32_t i = 0; i < n; ++i) {
      Vertex& v = m_pkg.vertices[i];
      float* out[8] = {&v.position[0], &v.position[1], &v.position[2], &v.normal[0],
                       &v.normal[1],   &v.normal[2],   &v.uv[0],       &v.uv[1]};
      for (int k = 0; k < 8; ++k, p += 4) {
        const uint32_t bits = detail::loadU32(p);
        if ((bits & 0x7F800000u) == 0x7F800000u) {  // exponent all ones: NaN or Inf
          c.record("vertex", i);
          const uint64_t at = begin + uint64_t(i) * 32 + uint64_t(k) * 4;
          const float f = std::bit_cast<float>(bits);
          c.failAt(at, std::string(kFields[k]) + " is " +
                           (std::isnan(f) ? "NaN"
                            : f > 0       ? "+Inf"
                                          : "-Inf"));
        }
        *out[k] = std::bit_cast<float>(bits);
      }
    }
    c.finish();
  }

  void decodeIndices() {
    Cursor c = section(SectionType::Indices);
    const uint32_t n = c.count("index", 4);
    m_indicesAt = c.pos();
    const uint8_t* p = c.take(uint64_t(n) * 4, "indices");
    m_pkg.indices.resize(n);
    for (uint32_t i = 0; i < n; ++i)
      m_pkg.indices[i] = detail::loadU32(p + 4 * uint64_t(i));
    c.finish();
  }

  void decodeMeshes() {
    Cursor c = section(SectionType::Meshes);
    constexpr uint64_t kGeometryBytes = 5 * 4 + 6 * 4 + 1;
    const uint32_t n = c.count("mesh", 4 + 4);
    m_pkg.meshes.reserve(n);
    struct IndexRange {
      uint32_t first, count, mesh, geometry;
      uint64_t at;  // the geometry's firstIndex field
    };
    std::vector<IndexRange> ranges;
    for (uint32_t i = 0; i < n; ++i) {
      MeshRecord m;
      c.record("mesh", i, &m.name);
      m.name = c.str("name");
      const uint32_t geometries = c.count("geometry", kGeometryBytes);
      m.geometries.reserve(geometries);
      for (uint32_t j = 0; j < geometries; ++j) {
        GeometryRecord g;
        c.subRecord("geometry", j);
        const uint64_t materialAt = c.pos();
        g.material = c.u32("material");
        if (g.material >= m_pkg.materials.size())
          c.failAt(materialAt, "material " + std::to_string(g.material) + " >= material count " +
                                   std::to_string(m_pkg.materials.size()));
        const uint64_t vertexAt = c.pos();
        g.firstVertex = c.u32("firstVertex");
        g.vertexCount = c.u32("vertexCount");
        if (uint64_t(g.firstVertex) + g.vertexCount > m_pkg.vertices.size())
          c.failAt(vertexAt, "vertices [" + std::to_string(g.firstVertex) + ", +" +
                                 std::to_string(g.vertexCount) + ") run past the vertex count " +
                                 std::to_string(m_pkg.vertices.size()));
        const uint64_t indexAt = c.pos();
        g.firstIndex = c.u32("firstIndex");
        g.indexCount = c.u32("indexCount");
        if (uint64_t(g.firstIndex) + g.indexCount > m_pkg.indices.size())
          c.failAt(indexAt, "indices [" + std::to_string(g.firstIndex) + ", +" +
                                std::to_string(g.indexCount) + ") run past the index count " +
                                std::to_string(m_pkg.indices.size()));
        if (g.indexCount % 3 != 0)
          c.failAt(indexAt + 4,
                   "indexCount " + std::to_string(g.indexCount) + " is not a multiple of 3");
        const uint64_t boundsAt = c.pos();
        c.floats(g.boundsMin, "boundsMin");
        c.floats(g.boundsMax, "boundsMax");
        checkBounds(c, boundsAt, g.boundsMin, g.boundsMax);
        g.closed = c.boolean("closed");
        if (g.indexCount > 0) ranges.push_back({g.firstIndex, g.indexCount, i, j, indexAt});
        m.geometries.push_back(g);
      }
      m_pkg.meshes.push_back(std::move(m));
      c.endRecord();
    }
    c.finish();

    // Geometries own disjoint index ranges (the baker appends each one). Checking that first
    // keeps the per-index pass below linear in the index count, whatever the input.
    std::sort(ranges.begin(), ranges.end(), [](const IndexRange& a, const IndexRange& b) {
      return std::tie(a.first, a.mesh, a.geometry) < std::tie(b.first, b.mesh, b.geometry);
    });
    for (size_t k = 1; k < ranges.size(); ++k) {
      const IndexRange& a = ranges[k - 1];
      const IndexRange& b = ranges[k];
      if (uint64_t(a.first) + a.count > b.first)
        fail(m_name, c.section(), b.at,
             "mesh " + std::to_string(b.mesh) + ": geometry " + std::to_string(b.geometry) +
                 ": indices [" + std::to_string(b.first) + ", +" + std::to_string(b.count) +
                 ") overlap those of mesh " + std::to_string(a.mesh) + " geometry " +
                 std::to_string(a.geometry) + " [" + std::to_string(a.first) + ", +" +
                 std::to_string(a.count) + ")");
    }
    for (const IndexRange& r : ranges) {
      const GeometryRecord& g = m_pkg.meshes[r.mesh].geometries[r.geometry];
      for (uint32_t k = g.firstIndex; k < g.firstIndex + g.indexCount; ++k)
        if (m_pkg.indices[k] >= g.vertexCount)
          fail(m_name, toString(SectionType::Indices), m_indicesAt + 4 * uint64_t(k),
               "index " + std::to_string(k) + " (mesh " + std::to_string(r.mesh) + " geometry " +
                   std::to_string(r.geometry) + ") is " + std::to_string(m_pkg.indices[k]) +
                   ", not below the geometry's vertexCount " + std::to_string(g.vertexCount));
    }
  }

  void decodeInstances() {
    Cursor c = section(SectionType::Instances);
    const uint32_t n = c.count("instance", 4 + 4 + 64);
    m_pkg.instances.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      InstanceRecord r;
      c.record("instance", i, &r.name);
      r.name = c.str("name");
      const uint64_t meshAt = c.pos();
      r.mesh = c.u32("mesh");
      if (r.mesh >= m_pkg.meshes.size())
        c.failAt(meshAt, "mesh " + std::to_string(r.mesh) + " >= mesh count " +
                             std::to_string(m_pkg.meshes.size()));
      const uint64_t transformAt = c.pos();
      c.floats(r.transform, "transform");
      checkAffine(c, transformAt, r.transform, "transform");
      m_pkg.instances.push_back(std::move(r));
      c.endRecord();
    }
    c.finish();
  }

  void decodeAsInstances() {
    Cursor c = section(SectionType::AsInstances);
    const uint64_t countAt = c.pos();
    const uint32_t n = c.count("AS instance", 64);
    if (n != m_pkg.instances.size())
      c.failAt(countAt, std::to_string(n) + " AS instances for " +
                            std::to_string(m_pkg.instances.size()) +
                            " instances (one per instance, same order)");
    m_pkg.asInstances.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      AsInstanceRecord a{};
      const InstanceRecord& inst = m_pkg.instances[i];
      c.record("AS instance", i);
      // Row-major 3x4: transform[r][c] is the instance's column-major element c * 4 + r.
      for (size_t r = 0; r < 3; ++r)
        for (size_t col = 0; col < 4; ++col) {
          const uint64_t at = c.pos();
          a.transform[r][col] = c.f32("transform");
          const float expected = inst.transform[col * 4 + r];
          if (a.transform[r][col] != expected)
            c.failAt(at, "transform[" + std::to_string(r) + "][" + std::to_string(col) + "] " +
                             num(a.transform[r][col]) + " != instance " + std::to_string(i) +
                             "'s element (row " + std::to_string(r) + ", column " +
                             std::to_string(col) + ") " + num(expected));
        }
      const uint64_t maskAt = c.pos();
      const uint32_t w0 = c.u32("instanceCustomIndex/mask");
      a.instanceCustomIndex = w0 & detail::kLow24;
      a.mask = w0 >> 24;
      if (a.mask & ~kKnownMaskBits)
        c.failAt(maskAt, "mask " + hex(a.mask) +
                             " has bits other than diffuse (0x1) and "
                             "specular (0x2)");
      const uint64_t flagsAt = c.pos();
      const uint32_t w1 = c.u32("instanceShaderBindingTableRecordOffset/flags");
      a.instanceShaderBindingTableRecordOffset = w1 & detail::kLow24;
      a.flags = w1 >> 24;
      if (a.flags & ~kKnownInstanceFlags)
        c.failAt(flagsAt, "flags " + hex(a.flags) + " has unknown bits " +
                              hex(a.flags & ~kKnownInstanceFlags));
      const uint64_t refAt = c.pos();
      a.accelerationStructureReference = c.u64("accelerationStructureReference");
      if (a.accelerationStructureReference != inst.mesh)
        c.failAt(refAt, "accelerationStructureReference " +
                            std::to_string(a.accelerationStructureReference) + " != instance " +
                            std::to_string(i) + "'s mesh " + std::to_string(inst.mesh) +
                            " (on disk it holds the mesh index)");
      m_pkg.asInstances.push_back(a);
    }
    c.finish();
  }

  void decodeSpecularInstances() {
    Cursor c = section(SectionType::SpecularInstances);
    const uint32_t n = c.count("specular instance", 4 + 24 + 1);
    m_pkg.specularInstances.reserve(n);
    std::vector<int64_t> owner(m_pkg.instances.size(), -1);  // sized by the (bounded) input
    for (uint32_t i = 0; i < n; ++i) {
      SpecularInstanceRecord s;
      c.record("specular instance", i);
      const uint64_t at = c.pos();
      s.instance = c.u32("instance");
      if (s.instance >= m_pkg.instances.size())
        c.failAt(at, "instance " + std::to_string(s.instance) + " >= instance count " +
                         std::to_string(m_pkg.instances.size()));
      if (owner[s.instance] >= 0)
        c.failAt(at, "instance " + std::to_string(s.instance) + " is already specular instance " +
                         std::to_string(owner[s.instance]));
      owner[s.instance] = i;
      const uint64_t boundsAt = c.pos();
      c.floats(s.boundsMin, "boundsMin");
      c.floats(s.boundsMax, "boundsMax");
      checkBounds(c, boundsAt, s.boundsMin, s.boundsMax);
      const uint64_t clsAt = c.pos();
      s.cls = c.enumeration("class", MaterialClass::Mixed, "0 diffuse, 1 specular, 2 mixed");
      if (s.cls == MaterialClass::Diffuse)
        c.failAt(clsAt, "class is diffuse (a specular instance is specular or mixed)");
      m_pkg.specularInstances.push_back(s);
    }
    c.finish();
  }

  void decodeLightViews() {
    Cursor c = section(SectionType::LightViews);
    const uint32_t n = c.count("light view", 4 + 1 + 64 + 64 + 4 * 4 + 4);
    m_pkg.lightViews.reserve(n);
    struct Slot {
      uint32_t array, layer, view;
      uint64_t at;
    };
    std::vector<Slot> slots;
    slots.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      LightViewRecord v;
      c.record("light view", i);
      const uint64_t lightAt = c.pos();
      v.light = c.u32("light");
      if (v.light >= m_pkg.lights.size())
        c.failAt(lightAt, "light " + std::to_string(v.light) + " >= light count " +
                              std::to_string(m_pkg.lights.size()));
      const LightRecord& light = m_pkg.lights[v.light];
      if (light.culled)
        c.failAt(lightAt, "light " + std::to_string(v.light) + " '" + light.name + "' is culled (" +
                              toString(light.cullReason) + ") and has no views");
      v.projection =
          c.enumeration("projection", Projection::Orthographic, "0 perspective, 1 orthographic");
      c.floats(v.view, "view");
      c.floats(v.proj, "proj");
      const uint64_t resolutionAt = c.pos();
      v.resolution = c.u32("resolution");
      const uint64_t arrayAt = c.pos();
      v.textureArray = c.u32("textureArray");
      if (v.textureArray >= m_pkg.textureArrays.size())
        c.failAt(arrayAt, "textureArray " + std::to_string(v.textureArray) +
                              " >= texture array count " +
                              std::to_string(m_pkg.textureArrays.size()));
      const TextureArrayRecord& array = m_pkg.textureArrays[v.textureArray];
      if (v.resolution != array.resolution)
        c.failAt(resolutionAt, "resolution " + std::to_string(v.resolution) + " != texture array " +
                                   std::to_string(v.textureArray) + "'s resolution " +
                                   std::to_string(array.resolution));
      const uint64_t layerAt = c.pos();
      v.layer = c.u32("layer");
      if (v.layer >= array.layers)
        c.failAt(layerAt, "layer " + std::to_string(v.layer) + " >= texture array " +
                              std::to_string(v.textureArray) + "'s layer count " +
                              std::to_string(array.layers));
      slots.push_back({v.textureArray, v.layer, i, arrayAt});
      v.rayBudget = c.u32("rayBudget");
      const uint32_t k = c.count("specular instance index", 4);
      v.instances.reserve(k);
      for (uint32_t j = 0; j < k; ++j) {
        const uint64_t at = c.pos();
        const uint32_t s = c.u32("specular instance index");
        if (s >= m_pkg.specularInstances.size())
          c.failAt(at, "specular instance " + std::to_string(s) + " >= specular instance count " +
                           std::to_string(m_pkg.specularInstances.size()));
        v.instances.push_back(s);
      }
      m_pkg.lightViews.push_back(std::move(v));
    }
    c.finish();

    // Each layer holds one view's map: two views in one layer would overwrite each other.
    std::sort(slots.begin(), slots.end(), [](const Slot& a, const Slot& b) {
      return std::tie(a.array, a.layer, a.view) < std::tie(b.array, b.layer, b.view);
    });
    for (size_t k = 1; k < slots.size(); ++k)
      if (slots[k].array == slots[k - 1].array && slots[k].layer == slots[k - 1].layer)
        fail(m_name, c.section(), slots[k].at,
             "light view " + std::to_string(slots[k].view) + ": texture array " +
                 std::to_string(slots[k].array) + " layer " + std::to_string(slots[k].layer) +
                 " is already used by light view " + std::to_string(slots[k - 1].view));
  }

  void decodeCameras() {
    Cursor c = section(SectionType::Cameras);
    const uint32_t n = c.count("camera", 4 + 64 + 16);
    m_pkg.cameras.reserve(n);
    for (uint32_t i = 0; i < n; ++i) {
      CameraRecord r;
      c.record("camera", i, &r.name);
      r.name = c.str("name");
      const uint64_t transformAt = c.pos();
      c.floats(r.transform, "transform");
      checkAffine(c, transformAt, r.transform, "transform");
      const uint64_t yfovAt = c.pos();
      r.yfov = c.f32("yfov");
      if (!(r.yfov > 0.0f && r.yfov < kPi))
        c.failAt(yfovAt, "yfov " + num(r.yfov) + " is outside (0, pi)");
      r.aspect = c.f32AtLeast("aspect", 0.0f);
      const uint64_t znearAt = c.pos();
      r.znear = c.f32("znear");
      if (!(r.znear > 0.0f)) c.failAt(znearAt, "znear " + num(r.znear) + " is not positive");
      const uint64_t zfarAt = c.pos();
      r.zfar = c.f32("zfar");
      if (!(r.zfar == 0.0f || r.zfar > r.znear))
        c.failAt(zfarAt, "zfar " + num(r.zfar) + " is neither 0 (infinite) nor beyond znear " +
                             num(r.znear));
      m_pkg.cameras.push_back(std::move(r));
      c.endRecord();
    }
    c.finish();
  }

  void decodeEnvironment() {
    Cursor c = section(SectionType::Environment);
    EnvironmentRecord& e = m_pkg.environment;
    c.floatsAtLeast(e.color, "color", 0.0f);
    e.intensity = c.f32AtLeast("intensity", 0.0f);
    const uint64_t imageAt = c.pos();
    e.image = c.str("image");
    // Relative to the glTF's folder like every source file; the runtime joins it to that folder.
    if (e.image.find('\0') != std::string::npos)
      c.failAt(imageAt, "image path contains a NUL byte");
    if (isAbsolutePath(e.image))
      c.failAt(imageAt, "image path '" + e.image +
                            "' is absolute (it is relative to the glTF's "
                            "folder)");
    e.ambient = c.f32AtLeast("ambient", 0.0f);
    c.finish();
  }

  // POSIX "/x", and what Windows would also read as absolute ("\\x", "C:..."), so a package
  // never names a file outside its scene's tree by an absolute path on any host.
  static bool isAbsolutePath(const std::string& p) {
    if (!p.empty() && (p[0] == '/' || p[0] == '\\')) return true;
    return p.size() >= 2 && p[1] == ':' &&
           ((p[0] >= 'A' && p[0] <= 'Z') || (p[0] >= 'a' && p[0] <= 'z'));
  }

  std::span<const uint8_t> m_bytes;
  const std::string& m_name;
  std::array<SectionEntry, kSectionTypes.size() + 1> m_sections{};  // by type value
  uint64_t m_indicesAt = 0;
  Package m_pkg;
};

}  // namespace

Package decodePackage(std::span<const uint8_t> bytes, const std::string& name) {
  return PackageDecoder(bytes, name).decode();
}

}  // namespace caustics::formats
