#include "gltf_document.h"

#include <cctype>
#include <cstdio>
#include <fstream>
#include <limits>

#include "caustics/bake/error.h"

namespace caustics::bake::detail {
namespace {

// GLB container constants (glTF 2.0 spec, "Binary glTF Layout").
constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kGlbHeaderSize = 12;
constexpr uint32_t kGlbChunkHeaderSize = 8;

uint32_t readU32(const unsigned char* p) {
  // GLB is little-endian; assemble explicitly so the reader is endian- and alignment-independent.
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

std::vector<unsigned char> readWholeFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw BakeError(path, "", ec ? "cannot stat file: " + ec.message() : "not a regular file");
  }
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw BakeError(path, "", "cannot open file for reading");
  const std::streamoff size = in.tellg();
  if (size < 0) throw BakeError(path, "", "cannot determine the file size");
  // tinygltf takes lengths as unsigned int.
  if (uint64_t(size) > std::numeric_limits<unsigned int>::max()) {
    throw BakeError(path, "",
                    "file is " + std::to_string(size) + " bytes; at most 4 GiB - 1 supported");
  }
  std::vector<unsigned char> bytes(static_cast<size_t>(size));
  in.seekg(0);
  if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size)) {
    throw BakeError(path, "", "read error");
  }
  return bytes;
}

nlohmann::json parseJson(const std::filesystem::path& path, const unsigned char* begin,
                         const unsigned char* end, const char* where) {
  try {
    nlohmann::json j = nlohmann::json::parse(begin, end);
    if (!j.is_object()) {
      throw BakeError(path, where,
                      std::string("the glTF root must be a JSON object, got ") + jsonTypeName(j));
    }
    return j;
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw BakeError(path, where, std::string("JSON parse error: ") + e.what());
  }
}

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

GltfDocument readGltfDocument(const std::filesystem::path& path) {
  GltfDocument doc;
  doc.bytes = readWholeFile(path);
  const std::vector<unsigned char>& b = doc.bytes;
  if (b.size() >= 4 && readU32(b.data()) == kGlbMagic) {
    doc.binary = true;
    if (b.size() < kGlbHeaderSize + kGlbChunkHeaderSize) {
      throw BakeError(path, "GLB header",
                      "file is " + std::to_string(b.size()) +
                          " bytes, shorter than a GLB header and chunk header");
    }
    const uint32_t version = readU32(b.data() + 4);
    const uint32_t length = readU32(b.data() + 8);
    if (version != 2) {
      throw BakeError(path, "GLB header",
                      "container version " + std::to_string(version) + " (only 2 is supported)");
    }
    if (length > b.size()) {
      throw BakeError(path, "GLB header",
                      "declared length " + std::to_string(length) + " exceeds the file size " +
                          std::to_string(b.size()) + " (truncated file)");
    }
    const uint32_t jsonLength = readU32(b.data() + kGlbHeaderSize);
    const uint32_t jsonType = readU32(b.data() + kGlbHeaderSize + 4);
    if (jsonType != kGlbChunkJson) {
      throw BakeError(
          path, "GLB chunk 0", "first chunk must be JSON (type 0x4E4F534A), got 0x" + [&] {
            char s[9];
            std::snprintf(s, sizeof s, "%08X", jsonType);
            return std::string(s);
          }());
    }
    const uint64_t jsonEnd = uint64_t(kGlbHeaderSize) + kGlbChunkHeaderSize + jsonLength;
    if (jsonLength == 0 || jsonEnd > length) {
      throw BakeError(path, "GLB chunk 0",
                      "JSON chunk length " + std::to_string(jsonLength) +
                          " does not fit the container length " + std::to_string(length));
    }
    doc.bytes.resize(length);  // bytes past the declared length are not part of the asset
    const unsigned char* json = doc.bytes.data() + kGlbHeaderSize + kGlbChunkHeaderSize;
    doc.json = parseJson(path, json, json + jsonLength, "GLB JSON chunk");
  } else {
    const char* where = "";
    const std::string ext = path.extension().string();
    if (ext == ".glb" || ext == ".GLB") where = "file has a .glb extension but no GLB magic";
    doc.json = parseJson(path, b.data(), b.data() + b.size(), where);
  }
  return doc;
}

bool isDataUri(std::string_view uri) {
  return uri.size() >= 5 && (uri.substr(0, 5) == "data:" || uri.substr(0, 5) == "DATA:");
}

bool percentDecode(std::string_view in, std::string& out) {
  out.clear();
  out.reserve(in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    if (in[i] != '%') {
      out.push_back(in[i]);
      continue;
    }
    if (i + 2 >= in.size()) return false;
    const int hi = hexValue(in[i + 1]);
    const int lo = hexValue(in[i + 2]);
    if (hi < 0 || lo < 0) return false;
    out.push_back(char(hi * 16 + lo));
    i += 2;
  }
  return true;
}

std::filesystem::path resolveFileUri(const std::filesystem::path& gltfPath, std::string_view uri,
                                     const std::string& object) {
  if (uri.empty()) throw BakeError(gltfPath, object, "empty uri");
  // RFC 3986 scheme: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":" before any '/'.
  const size_t colon = uri.find(':');
  const size_t slash = uri.find('/');
  if (colon != std::string_view::npos && (slash == std::string_view::npos || colon < slash)) {
    bool scheme = colon > 0 && std::isalpha(static_cast<unsigned char>(uri[0]));
    for (size_t i = 1; scheme && i < colon; ++i) {
      const char c = uri[i];
      scheme = std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
    }
    if (scheme) {
      throw BakeError(gltfPath, object,
                      "uri '" + std::string(uri) + "' has scheme '" +
                          std::string(uri.substr(0, colon)) +
                          "'; only relative file references and data: URIs are supported");
    }
  }
  std::string decoded;
  if (!percentDecode(uri, decoded)) {
    throw BakeError(gltfPath, object, "uri '" + std::string(uri) + "' has a malformed %-escape");
  }
  if (decoded.find('\0') != std::string::npos) {
    throw BakeError(gltfPath, object, "uri '" + std::string(uri) + "' decodes to a NUL byte");
  }
  return (gltfPath.parent_path() / std::filesystem::path(decoded)).lexically_normal();
}

const char* jsonTypeName(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "object";
    case nlohmann::json::value_t::array:
      return "array";
    case nlohmann::json::value_t::string:
      return "string";
    case nlohmann::json::value_t::boolean:
      return "boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
      return "integer";
    case nlohmann::json::value_t::number_float:
      return "number";
    case nlohmann::json::value_t::binary:
      return "binary";
    case nlohmann::json::value_t::discarded:
      return "discarded";
  }
  return "unknown";
}

}  // namespace caustics::bake::detail
