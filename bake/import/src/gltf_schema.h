// Structural validation of the glTF JSON before tinygltf sees it. tinygltf 2.7 silently skips
// properties of the wrong type (a "primitives" object instead of an array yields a mesh without
// primitives, a string "scale" is ignored), so every property the importer or tinygltf reads is
// type-checked here, and every index into a top-level array is range-checked: later code may
// trust them. Internal to caustics_bake_import.
#pragma once

#include <filesystem>

#include <nlohmann/json.hpp>

namespace caustics::bake::detail {

// Throws BakeError listing the problems found (JSON path + what is wrong), at most a handful.
void validateGltfSchema(const nlohmann::json& root, const std::filesystem::path& file);

// glTF extensions the importer reads; a file may require (extensionsRequired) only these.
bool isSupportedExtension(const std::string& name);

}  // namespace caustics::bake::detail
