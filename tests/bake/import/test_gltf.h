// Test helpers: a scratch directory and a small glTF writer (JSON + one binary buffer), so each
// test states its asset in a few lines and knows the exact answer.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "caustics/bake/scene.h"

namespace caustics::bake::test {

// A fresh directory under the system temp folder, removed with its contents on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return m_path; }
  std::filesystem::path operator/(const std::string& name) const { return m_path / name; }

 private:
  std::filesystem::path m_path;
};

void writeFile(const std::filesystem::path& path, const std::string& bytes);
void writeFile(const std::filesystem::path& path, const std::vector<uint8_t>& bytes);

// A valid 1x1 RGBA PNG (its header is all stb_image's info check reads).
const std::vector<uint8_t>& tinyPng();

// A PNG (ISO/IEC 15948) of width x height texels with `channels` 1 (grey), 2 (grey + alpha),
// 3 (RGB) or 4 (RGBA) at `bitDepth` 8 or 16; `samples` row-major and interleaved, each below
// 2^bitDepth. Uncompressed (zlib stored blocks), so a test states its texels exactly.
std::vector<uint8_t> encodePng(uint32_t width, uint32_t height, int channels, int bitDepth,
                               const std::vector<uint16_t>& samples);
// RFC 4648 base64, for data: URIs.
std::string base64(const std::vector<uint8_t>& bytes);

// glTF component types and primitive modes (glTF 2.0 spec, "Accessors" and "Meshes").
inline constexpr int kUByte = 5121, kUShort = 5123, kUInt = 5125, kFloat = 5126;
inline constexpr int kPoints = 0, kLines = 1, kLineLoop = 2, kLineStrip = 3, kTriangles = 4,
                     kStrip = 5, kFan = 6;

class GltfBuilder {
 public:
  GltfBuilder();

  nlohmann::json& json() { return m_json; }
  std::vector<uint8_t>& bin() { return m_bin; }

  // Appends raw bytes (4-byte aligned) as a new bufferView; returns its index.
  int addView(const void* data, size_t bytes, size_t byteStride = 0);
  // An accessor over a view; returns its index.
  int addAccessor(int view, int componentType, size_t count, const char* type,
                  size_t byteOffset = 0, bool normalized = false);
  // Convenience: tightly packed data -> view + accessor.
  int addVec3(const std::vector<glm::vec3>& v);
  int addVec2(const std::vector<glm::vec2>& v);
  int addIndices16(const std::vector<uint16_t>& i);
  int addIndices32(const std::vector<uint32_t>& i);

  // A primitive JSON object; indices < 0 means non-indexed, material < 0 means none.
  static nlohmann::json primitive(int position, int indices = -1, int mode = kTriangles,
                                  int material = -1);
  int addMesh(const std::string& name, const std::vector<nlohmann::json>& primitives);
  int addNode(const nlohmann::json& node);
  int addMaterial(const nlohmann::json& material);
  void setScene(const std::vector<int>& roots);

  // Writes <name>.gltf and <name>.bin into dir; returns the .gltf path.
  std::filesystem::path writeGltf(const std::filesystem::path& dir, const std::string& name);
  // Writes <fileName> as a GLB with the buffer in its BIN chunk.
  std::filesystem::path writeGlb(const std::filesystem::path& dir, const std::string& fileName);

  // A unit right triangle in the XY plane (counter-clockwise seen from +Z) as a mesh; returns
  // the mesh index.
  int addTriangleMesh(const std::string& name, int material = -1);

 private:
  nlohmann::json& array(const char* key);
  nlohmann::json m_json;
  std::vector<uint8_t> m_bin;
};

// Triangle t's geometric normal (unnormalized) from its winding.
glm::vec3 triangleNormal(const Geometry& g, size_t t);

// True when `text` contains every one of `parts`.
bool containsAll(const std::string& text, const std::vector<std::string>& parts);
// The joined warnings, one per line, for assertion messages.
std::string joinWarnings(const Scene& scene);

}  // namespace caustics::bake::test
