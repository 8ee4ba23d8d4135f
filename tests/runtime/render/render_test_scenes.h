// Analytic test scenes for the render tests, written as glTF + .bin and baked in the test.
#pragma once

#include <filesystem>
#include <string>

#include <glm/glm.hpp>

#include "caustics/image/image.h"

namespace caustics::test {

// The "analytic" scene (all sizes in metres):
// - floor: the quad y = 0, |x|, |z| <= kFloorHalf, diffuse, base colour kFloorAlbedo (material 0);
// - occluder: the quad y = 1, x in [1, 1.6], z in [-0.3, 0.3], diffuse (material 1): its shadow
//   from the light is x in [2, 3.2], z in [-0.6, 0.6] on the floor;
// - mirror: the quad z = -2, x in [-2, 2], y in [0, 2], facing +z, metallic 1, roughness 0,
//   base colour 1 (material 2, Specular);
// - a point light of intensity kLightIntensity (W/sr) at kLightPos.
inline constexpr float kFloorHalf = 4.0f;
inline constexpr float kFloorAlbedo = 0.5f;
inline constexpr float kLightIntensity = 10.0f;
inline const glm::vec3 kLightPos{0.0f, 2.0f, 0.0f};
inline constexpr float kMirrorZ = -2.0f;

// Writes analytic.gltf + analytic.bin into `dir`; returns the glTF path.
std::filesystem::path writeAnalyticScene(const std::filesystem::path& dir);
// Bakes `gltf` into `package` (caustics::bake::bakeScene + formats::writePackage).
void bakePackage(const std::filesystem::path& gltf, const std::filesystem::path& package);
// A fresh empty folder under the system temp dir.
std::filesystem::path freshTempDir(const std::string& name);
// caustics-render's EXR outputs `a` and `b` hold every layer (hdr, direct, caustics_illumination,
// caustics_mixed, observation, depth, normal), bit-identical between the two and finite (gtest
// failures name the layer). Returns `a`.
image::Image expectBitIdenticalExrLayers(const std::filesystem::path& a,
                                         const std::filesystem::path& b);
// Runs caustics-render (CAUSTICS_RENDER_EXE, defined by each test target) with `args`; stdout and
// stderr go to *output when given. Returns the exit status (-1 if it did not exit normally).
int runRender(const std::string& args, std::string* output);
// A file's bytes ("" when it cannot be read).
std::string readBytes(const std::filesystem::path& p);

}  // namespace caustics::test
