// glTF 2.0 import (tinygltf) into the baker's scene IR, and the rig file that adds lights, a
// camera and a ground plane to assets that ship without them.
#pragma once

#include <filesystem>

#include "caustics/bake/scene.h"

namespace caustics::bake {

// Loads a .gltf or .glb (told apart by the GLB magic, not the extension): the default scene's
// node hierarchy flattened into world-space instances; one Mesh per glTF mesh and one Geometry per
// triangle primitive (strips and fans triangulated; points and lines skipped with a warning naming
// the mesh and primitive); pbrMetallicRoughness with KHR_materials_transmission, _ior, _volume,
// _specular and _emissive_strength; KHR_lights_punctual; perspective cameras. Validates the JSON
// against the glTF schema (types, required properties, index ranges) and every accessor it reads
// (component types, bounds, sparse data, index range, NaN/Inf), and throws BakeError naming the
// file and the object. Repairs that keep the scene usable (invalid normals, which mesh cleanup
// recomputes; out-of-range material factors, clamped) are recorded in Scene::warnings instead.
// scene.sourceFiles lists the glTF, then every external buffer and image file
// (docs/gltf-import.md).
Scene importGltf(const std::filesystem::path& path);

// Applies a rig (JSON, docs/rig-format.md): adds or overrides lights (by name), the camera, and an
// optional diffuse ground plane under the model's bounds. Appends the rig to scene.sourceFiles.
void applyRig(Scene& scene, const std::filesystem::path& rigPath);

}  // namespace caustics::bake
