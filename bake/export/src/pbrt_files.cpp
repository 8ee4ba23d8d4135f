// File helpers of the pbrt exporter: the glTF's external image files, and the atomic write.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "caustics/bake/error.h"
#include "caustics/bake/pbrt_export.h"

namespace caustics::bake {
namespace {

namespace fs = std::filesystem;

uint32_t readU32(const std::string& bytes, size_t at) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i)
    v = (v << 8) | static_cast<uint8_t>(bytes[at + static_cast<size_t>(i)]);
  return v;
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// RFC 3986 percent-decoding, as the importer resolves URIs (docs/gltf-import.md, "External files").
std::optional<std::string> percentDecode(std::string_view in) {
  std::string out;
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out += in[i];
      continue;
    }
    if (i + 2 >= in.size()) return std::nullopt;
    const int hi = hexValue(in[i + 1]), lo = hexValue(in[i + 2]);
    if (hi < 0 || lo < 0) return std::nullopt;
    out += static_cast<char>(hi * 16 + lo);
    i += 2;
  }
  return out;
}

}  // namespace

std::vector<std::optional<fs::path>> gltfImageFiles(const fs::path& gltf) {
  std::ifstream in(gltf, std::ios::binary | std::ios::ate);
  if (!in) throw BakeError(gltf, "", "cannot open");
  const std::streamoff size = in.tellg();
  if (size < 0) throw BakeError(gltf, "", "cannot read");
  std::string bytes(static_cast<size_t>(size), '\0');
  in.seekg(0);
  in.read(bytes.data(), size);
  if (!in) throw BakeError(gltf, "", "cannot read");
  std::string jsonText = bytes;
  if (bytes.size() >= 4 && bytes.compare(0, 4, "glTF") == 0) {
    // GLB: 12-byte header, then the JSON chunk (length, type 'JSON', data).
    if (bytes.size() < 20 || readU32(bytes, 16) != 0x4E4F534Au)
      throw BakeError(gltf, "GLB", "no JSON chunk after the header");
    const uint32_t length = readU32(bytes, 12);
    if (length > bytes.size() - 20) throw BakeError(gltf, "GLB", "JSON chunk past the end of file");
    jsonText = bytes.substr(20, length);
  }
  nlohmann::json doc = nlohmann::json::parse(jsonText, nullptr, false);
  if (doc.is_discarded() || !doc.is_object()) throw BakeError(gltf, "", "not valid glTF JSON");
  std::vector<std::optional<fs::path>> files;
  const auto images = doc.find("images");
  if (images == doc.end() || !images->is_array()) return files;
  for (const nlohmann::json& image : *images) {
    std::optional<fs::path> file;
    const auto uri = image.is_object() ? image.find("uri") : image.end();
    if (image.is_object() && uri != image.end() && uri->is_string()) {
      const std::string s = uri->get<std::string>();
      if (s.rfind("data:", 0) != 0 && s.find(':') == std::string::npos) {
        if (const auto decoded = percentDecode(s))
          file = fs::absolute((gltf.parent_path() / *decoded).lexically_normal());
      }
    }
    files.push_back(file);
  }
  return files;
}

void writeFileAtomic(const fs::path& path, const std::string& text) {
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw BakeError(path, "", "folder " + dir.string() + " does not exist");
  if (fs::is_directory(path, ec)) throw BakeError(path, "", "is a folder");
  const fs::path tmp = dir / ("." + path.filename().string() + ".tmp." + std::to_string(getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw BakeError(path, "", "cannot create " + tmp.string() + ": " + std::strerror(errno));
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) {
      out.close();
      fs::remove(tmp, ec);
      throw BakeError(path, "", "write failed (disk full?)");
    }
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw BakeError(path, "", "cannot rename the temporary file into place: " + ec.message());
  }
}

}  // namespace caustics::bake
