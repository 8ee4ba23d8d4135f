// The raw glTF document: the file's bytes, the container (JSON text or GLB), the parsed JSON, and
// URI helpers. Internal to caustics_bake_import.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace caustics::bake::detail {

struct GltfDocument {
  std::vector<unsigned char> bytes;  // the whole file
  bool binary = false;               // GLB container (detected by its magic, not the extension)
  nlohmann::json json;               // the glTF JSON (the GLB's JSON chunk)
};

// Reads and parses `path`; throws BakeError for unreadable files, malformed GLB containers and
// JSON syntax errors (with the parser's position).
GltfDocument readGltfDocument(const std::filesystem::path& path);

// "data:" URIs carry their bytes inline (RFC 2397).
bool isDataUri(std::string_view uri);

// Resolves a non-data URI (RFC 3986 relative reference, percent-encoded) against the glTF's folder.
// Throws BakeError naming `object` for URIs with another scheme or malformed percent escapes.
std::filesystem::path resolveFileUri(const std::filesystem::path& gltfPath, std::string_view uri,
                                     const std::string& object);

// Decodes %XX escapes; returns false on a malformed escape.
bool percentDecode(std::string_view in, std::string& out);

// "object", "array", "string", ... for messages.
const char* jsonTypeName(const nlohmann::json& j);

}  // namespace caustics::bake::detail
