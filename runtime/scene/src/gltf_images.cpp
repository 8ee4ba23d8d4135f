#include "gltf_images.h"

#include <stb_image.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

namespace caustics::scene {
namespace {

std::vector<uint8_t> readFileBytes(const std::filesystem::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open (" + what + ")");
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), {});
}

// Percent-decoding of relative URIs ("my%20image.png"), as glTF requires.
std::string decodeUri(const std::string& uri) {
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '%' && i + 2 < uri.size()) {
      out += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

struct GltfFile {
  nlohmann::json json;
  std::vector<uint8_t> glbBin;  // the GLB's BIN chunk (empty for .gltf)
};

uint32_t readU32(const std::vector<uint8_t>& b, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

GltfFile readGltf(const std::filesystem::path& path) {
  const std::vector<uint8_t> bytes = readFileBytes(path, "glTF");
  GltfFile f;
  if (bytes.size() >= 12 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
    // GLB: 12-byte header, then chunks (u32 length, u32 type, data).
    size_t at = 12;
    while (at + 8 <= bytes.size()) {
      const uint32_t length = readU32(bytes, at);
      const uint32_t type = readU32(bytes, at + 4);
      if (at + 8 + length > bytes.size()) {
        throw std::runtime_error(path.string() + ": GLB chunk at byte " + std::to_string(at) +
                                 " runs past the end of the file");
      }
      const auto* data = bytes.data() + at + 8;
      if (type == 0x4E4F534Au) {  // JSON
        f.json = nlohmann::json::parse(data, data + length);
      } else if (type == 0x004E4942u) {  // BIN
        f.glbBin.assign(data, data + length);
      }
      at += 8 + length;
    }
  } else {
    f.json = nlohmann::json::parse(bytes.begin(), bytes.end());
  }
  return f;
}

std::vector<uint8_t> dataUri(const std::string& uri, const std::string& what) {
  const size_t comma = uri.find(',');
  if (comma == std::string::npos || uri.substr(0, comma).find(";base64") == std::string::npos) {
    throw std::runtime_error(what + ": only base64 data URIs are supported");
  }
  return decodeBase64(std::string_view(uri).substr(comma + 1));
}

}  // namespace

std::vector<uint8_t> decodeBase64(std::string_view text) {
  std::vector<uint8_t> out;
  uint32_t acc = 0;
  int bits = 0;
  for (const char c : text) {
    int v = -1;
    if (c >= 'A' && c <= 'Z')
      v = c - 'A';
    else if (c >= 'a' && c <= 'z')
      v = c - 'a' + 26;
    else if (c >= '0' && c <= '9')
      v = c - '0' + 52;
    else if (c == '+')
      v = 62;
    else if (c == '/')
      v = 63;
    else if (c == '=')
      break;
    else
      throw std::runtime_error(std::string("invalid base64 character '") + c + "'");
    acc = (acc << 6) | static_cast<uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<uint8_t>((acc >> bits) & 0xFFu));
    }
  }
  return out;
}

struct GltfImageSource::Impl {
  GltfFile file;
};

GltfImageSource::GltfImageSource(const std::filesystem::path& gltfPath)
    : m_path(gltfPath), m_impl(std::make_unique<Impl>()) {
  try {
    m_impl->file = readGltf(gltfPath);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(gltfPath.string() + ": invalid glTF JSON: " + e.what());
  }
}

GltfImageSource::~GltfImageSource() = default;

DecodedImage GltfImageSource::decode(int index) const {
  try {
    return decodeImpl(index);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(m_path.string() + ": image " + std::to_string(index) +
                             ": malformed glTF (" + e.what() + ")");
  }
}

float GltfImageSource::normalScale(size_t index, const std::string& name) const {
  const auto& materials = m_impl->file.json.value("materials", nlohmann::json::array());
  if (!materials.is_array()) return 1.0f;
  auto nameOf = [&](size_t i) {
    const auto& m = materials[i];
    return m.is_object() && m.contains("name") && m["name"].is_string()
               ? m["name"].get<std::string>()
               : "material " + std::to_string(i);
  };
  auto scaleOf = [&](size_t i) {
    const auto& m = materials[i];
    if (!m.is_object() || !m.contains("normalTexture") || !m["normalTexture"].is_object()) {
      return 1.0f;
    }
    const auto& t = m["normalTexture"];
    return t.contains("scale") && t["scale"].is_number() ? t["scale"].get<float>() : 1.0f;
  };
  if (index < materials.size() && nameOf(index) == name) return scaleOf(index);
  for (size_t i = 0; i < materials.size(); ++i) {
    if (nameOf(i) == name) return scaleOf(i);
  }
  return 1.0f;
}

DecodedImage GltfImageSource::decodeImpl(int index) const {
  const std::filesystem::path& gltfPath = m_path;
  const std::string what = gltfPath.string() + ": image " + std::to_string(index);
  const GltfFile& file = m_impl->file;
  const auto& images = file.json.value("images", nlohmann::json::array());
  if (index < 0 || static_cast<size_t>(index) >= images.size()) {
    throw std::runtime_error(what + " does not exist (the glTF has " +
                             std::to_string(images.size()) + " images)");
  }
  const auto& image = images[static_cast<size_t>(index)];
  std::vector<uint8_t> encoded;
  if (image.contains("uri")) {
    const std::string uri = image["uri"].get<std::string>();
    if (uri.rfind("data:", 0) == 0) {
      encoded = dataUri(uri, what);
    } else {
      encoded = readFileBytes(gltfPath.parent_path() / decodeUri(uri), what);
    }
  } else if (image.contains("bufferView")) {
    const auto& view = file.json.at("bufferViews").at(image["bufferView"].get<size_t>());
    const size_t bufferIndex = view.at("buffer").get<size_t>();
    const auto& buffer = file.json.at("buffers").at(bufferIndex);
    std::vector<uint8_t> data;
    if (buffer.contains("uri")) {
      const std::string uri = buffer["uri"].get<std::string>();
      data = uri.rfind("data:", 0) == 0
                 ? dataUri(uri, what)
                 : readFileBytes(gltfPath.parent_path() / decodeUri(uri), what);
    } else {
      data = file.glbBin;
    }
    const size_t offset = view.value("byteOffset", size_t(0));
    const size_t length = view.at("byteLength").get<size_t>();
    if (offset + length > data.size()) {
      throw std::runtime_error(what + ": buffer view [" + std::to_string(offset) + ", " +
                               std::to_string(offset + length) + ") exceeds buffer " +
                               std::to_string(bufferIndex) + " of " + std::to_string(data.size()) +
                               " bytes");
    }
    encoded.assign(data.begin() + static_cast<std::ptrdiff_t>(offset),
                   data.begin() + static_cast<std::ptrdiff_t>(offset + length));
  } else {
    throw std::runtime_error(what + " has neither a uri nor a bufferView");
  }
  int w = 0, h = 0, n = 0;
  stbi_uc* pixels =
      stbi_load_from_memory(encoded.data(), static_cast<int>(encoded.size()), &w, &h, &n, 4);
  if (!pixels) {
    throw std::runtime_error(what + ": cannot decode (" + stbi_failure_reason() + ")");
  }
  DecodedImage out;
  out.width = static_cast<uint32_t>(w);
  out.height = static_cast<uint32_t>(h);
  out.rgba.assign(pixels, pixels + size_t(w) * size_t(h) * 4);
  stbi_image_free(pixels);
  return out;
}

}  // namespace caustics::scene
