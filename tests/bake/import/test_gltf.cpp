#include "test_gltf.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

namespace caustics::bake::test {

namespace fs = std::filesystem;

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  const fs::path base = fs::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    fs::path p = base / ("caustics_import_test_" + std::to_string(::getpid()) + "_" +
                         std::to_string(counter++));
    if (fs::create_directory(p)) {
      m_path = p;
      return;
    }
  }
  throw std::runtime_error("cannot create a temp directory under " + base.string());
}

TempDir::~TempDir() {
  std::error_code ec;
  fs::remove_all(m_path, ec);
}

void writeFile(const fs::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

void writeFile(const fs::path& path, const std::vector<uint8_t>& bytes) {
  writeFile(path, std::string(bytes.begin(), bytes.end()));
}

const std::vector<uint8_t>& tinyPng() {
  static const std::vector<uint8_t> png = {
      0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x48,
      0x44, 0x52, 0x00, 0x00, 0x00, 0x01, 0x00, 0x00, 0x00, 0x01, 0x08, 0x06, 0x00, 0x00,
      0x00, 0x1f, 0x15, 0xc4, 0x89, 0x00, 0x00, 0x00, 0x0d, 0x49, 0x44, 0x41, 0x54, 0x78,
      0x9c, 0x63, 0xf8, 0xcf, 0xc0, 0xf0, 0x1f, 0x00, 0x05, 0x00, 0x01, 0xff, 0x89, 0x99,
      0x3d, 0x1d, 0x00, 0x00, 0x00, 0x00, 0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82};
  return png;
}

namespace {

// CRC-32 (ISO 3309, as PNG uses), bitwise: test images are tiny.
uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0) {
  crc = ~crc;
  for (size_t i = 0; i < n; ++i) {
    crc ^= data[i];
    for (int k = 0; k < 8; ++k)
      crc = (crc >> 1) ^ (0xEDB88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void putU32be(std::vector<uint8_t>& out, uint32_t v) {
  for (int i = 3; i >= 0; --i)
    out.push_back(uint8_t(v >> (8 * i)));
}

void pngChunk(std::vector<uint8_t>& out, const char type[4], const std::vector<uint8_t>& data) {
  putU32be(out, uint32_t(data.size()));
  const size_t start = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), data.begin(), data.end());
  putU32be(out, crc32(out.data() + start, out.size() - start));
}

}  // namespace

std::vector<uint8_t> encodePng(uint32_t width, uint32_t height, int channels, int bitDepth,
                               const std::vector<uint16_t>& samples) {
  if (samples.size() != size_t(width) * height * size_t(channels)) {
    throw std::invalid_argument("encodePng: " + std::to_string(samples.size()) + " samples for " +
                                std::to_string(width) + "x" + std::to_string(height) + "x" +
                                std::to_string(channels));
  }
  static constexpr uint8_t kColorType[5] = {0, 0, 4, 2, 6};  // PNG colour type by channel count
  std::vector<uint8_t> ihdr;
  putU32be(ihdr, width);
  putU32be(ihdr, height);
  ihdr.insert(ihdr.end(), {uint8_t(bitDepth), kColorType[channels], 0, 0, 0});
  // Scanlines: filter type 0 (none), then the samples, 16-bit ones big-endian.
  std::vector<uint8_t> raw;
  const size_t rowSamples = size_t(width) * size_t(channels);
  for (uint32_t y = 0; y < height; ++y) {
    raw.push_back(0);
    for (size_t i = 0; i < rowSamples; ++i) {
      const uint16_t v = samples[y * rowSamples + i];
      if (bitDepth == 16) raw.push_back(uint8_t(v >> 8));
      raw.push_back(uint8_t(v));
    }
  }
  // zlib (RFC 1950) around deflate stored blocks (RFC 1951, BTYPE 00) of at most 65535 bytes.
  std::vector<uint8_t> z = {0x78, 0x01};
  size_t off = 0;
  do {
    const size_t n = std::min<size_t>(65535, raw.size() - off);
    z.push_back(off + n == raw.size() ? 1 : 0);  // BFINAL on the last block
    const uint16_t len = uint16_t(n), nlen = uint16_t(~len);
    z.insert(z.end(), {uint8_t(len), uint8_t(len >> 8), uint8_t(nlen), uint8_t(nlen >> 8)});
    z.insert(z.end(), raw.begin() + long(off), raw.begin() + long(off + n));
    off += n;
  } while (off < raw.size());
  uint32_t a = 1, b = 0;  // Adler-32
  for (uint8_t v : raw) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  putU32be(z, (b << 16) | a);
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  pngChunk(png, "IHDR", ihdr);
  pngChunk(png, "IDAT", z);
  pngChunk(png, "IEND", {});
  return png;
}

std::string base64(const std::vector<uint8_t>& data) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (size_t i = 0; i < data.size(); i += 3) {
    uint32_t v = uint32_t(data[i]) << 16;
    if (i + 1 < data.size()) v |= uint32_t(data[i + 1]) << 8;
    if (i + 2 < data.size()) v |= uint32_t(data[i + 2]);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += i + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=';
    out += i + 2 < data.size() ? kAlphabet[v & 63] : '=';
  }
  return out;
}

GltfBuilder::GltfBuilder() {
  m_json = {{"asset", {{"version", "2.0"}}}};
}

nlohmann::json& GltfBuilder::array(const char* key) {
  if (!m_json.contains(key)) m_json[key] = nlohmann::json::array();
  return m_json[key];
}

int GltfBuilder::addView(const void* data, size_t bytes, size_t byteStride) {
  while (m_bin.size() % 4)
    m_bin.push_back(0);
  const size_t offset = m_bin.size();
  m_bin.resize(offset + bytes);
  std::memcpy(m_bin.data() + offset, data, bytes);
  nlohmann::json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}};
  if (byteStride) view["byteStride"] = byteStride;
  array("bufferViews").push_back(view);
  return int(m_json["bufferViews"].size() - 1);
}

int GltfBuilder::addAccessor(int view, int componentType, size_t count, const char* type,
                             size_t byteOffset, bool normalized) {
  nlohmann::json a = {{"componentType", componentType}, {"count", count}, {"type", type}};
  if (view >= 0) a["bufferView"] = view;
  if (byteOffset) a["byteOffset"] = byteOffset;
  if (normalized) a["normalized"] = true;
  array("accessors").push_back(a);
  return int(m_json["accessors"].size() - 1);
}

int GltfBuilder::addVec3(const std::vector<glm::vec3>& v) {
  return addAccessor(addView(v.data(), v.size() * sizeof(glm::vec3)), kFloat, v.size(), "VEC3");
}
int GltfBuilder::addVec2(const std::vector<glm::vec2>& v) {
  return addAccessor(addView(v.data(), v.size() * sizeof(glm::vec2)), kFloat, v.size(), "VEC2");
}
int GltfBuilder::addIndices16(const std::vector<uint16_t>& i) {
  return addAccessor(addView(i.data(), i.size() * 2), kUShort, i.size(), "SCALAR");
}
int GltfBuilder::addIndices32(const std::vector<uint32_t>& i) {
  return addAccessor(addView(i.data(), i.size() * 4), kUInt, i.size(), "SCALAR");
}

nlohmann::json GltfBuilder::primitive(int position, int indices, int mode, int material) {
  nlohmann::json p = {{"attributes", {{"POSITION", position}}}, {"mode", mode}};
  if (indices >= 0) p["indices"] = indices;
  if (material >= 0) p["material"] = material;
  return p;
}

int GltfBuilder::addMesh(const std::string& name, const std::vector<nlohmann::json>& primitives) {
  nlohmann::json m = {{"primitives", primitives}};
  if (!name.empty()) m["name"] = name;
  array("meshes").push_back(m);
  return int(m_json["meshes"].size() - 1);
}

int GltfBuilder::addNode(const nlohmann::json& node) {
  array("nodes").push_back(node);
  return int(m_json["nodes"].size() - 1);
}

int GltfBuilder::addMaterial(const nlohmann::json& material) {
  array("materials").push_back(material);
  return int(m_json["materials"].size() - 1);
}

void GltfBuilder::setScene(const std::vector<int>& roots) {
  m_json["scenes"] = nlohmann::json::array({{{"nodes", roots}}});
  m_json["scene"] = 0;
}

int GltfBuilder::addTriangleMesh(const std::string& name, int material) {
  const int pos = addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  return addMesh(name, {primitive(pos, -1, kTriangles, material)});
}

fs::path GltfBuilder::writeGltf(const fs::path& dir, const std::string& name) {
  nlohmann::json j = m_json;
  if (!m_bin.empty()) {
    j["buffers"] = nlohmann::json::array({{{"uri", name + ".bin"}, {"byteLength", m_bin.size()}}});
    writeFile(dir / (name + ".bin"), m_bin);
  }
  const fs::path path = dir / (name + ".gltf");
  writeFile(path, j.dump(2));
  return path;
}

fs::path GltfBuilder::writeGlb(const fs::path& dir, const std::string& fileName) {
  nlohmann::json j = m_json;
  std::vector<uint8_t> bin = m_bin;
  while (bin.size() % 4)
    bin.push_back(0);
  if (!m_bin.empty()) j["buffers"] = nlohmann::json::array({{{"byteLength", m_bin.size()}}});
  std::string text = j.dump();
  while (text.size() % 4)
    text.push_back(' ');
  std::vector<uint8_t> out;
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i)
      out.push_back(uint8_t(v >> (8 * i)));
  };
  const uint32_t total = uint32_t(12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size()));
  u32(0x46546C67);
  u32(2);
  u32(total);
  u32(uint32_t(text.size()));
  u32(0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  if (!bin.empty()) {
    u32(uint32_t(bin.size()));
    u32(0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
  }
  const fs::path path = dir / fileName;
  writeFile(path, out);
  return path;
}

glm::vec3 triangleNormal(const Geometry& g, size_t t) {
  const glm::vec3 a = g.positions.at(g.indices.at(3 * t));
  const glm::vec3 b = g.positions.at(g.indices.at(3 * t + 1));
  const glm::vec3 c = g.positions.at(g.indices.at(3 * t + 2));
  return glm::cross(b - a, c - a);
}

bool containsAll(const std::string& text, const std::vector<std::string>& parts) {
  for (const std::string& p : parts) {
    if (text.find(p) == std::string::npos) return false;
  }
  return true;
}

std::string joinWarnings(const Scene& scene) {
  std::string s;
  for (const std::string& w : scene.warnings)
    s += w + "\n";
  return s;
}

}  // namespace caustics::bake::test
