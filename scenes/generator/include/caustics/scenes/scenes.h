// The scene catalogue of caustics-scenegen: each scene is a pure function of the options, written
// as <out>/<name>/<name>.gltf plus <name>.bin. scenes/README.md describes every scene, its lights
// and the caustic to expect.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include <tiny_gltf.h>

#include "caustics/scenes/gltf_builder.h"

namespace caustics::scenes {

// Bad options or an output that cannot be written; the message names the option or the file.
class SceneError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr uint64_t kDefaultAtriumTriangles = 120'000;
inline constexpr uint64_t kMaxAtriumTriangles = 20'000'000;
inline constexpr int kAtriumBaseLights = 4;  // sun, two specular-facing lights, one culled light
inline constexpr int kMaxAtriumLights = 256;

struct GeneratorOptions {
  uint64_t atriumTriangles = kDefaultAtriumTriangles;  // a lower bound the tessellation meets
  int atriumLights = kAtriumBaseLights;                // total lights, >= kAtriumBaseLights
  // Extra point lights in the closed side room, beside side_room_light: they see no specular
  // surface, so the baker culls them (caustics-bench's culled-light savings).
  int atriumCulledLights = 0;
  // > 0: glass_sphere's point light becomes an emissive disc of this radius (m) facing the
  // sphere, with the point light's on-axis intensity (a variant for caustics-bench and
  // scripts/bench_gpu.sh: the cost of an area light; not a checked-in scene).
  double glassSphereAreaLight = 0.0;
};

struct GeneratedScene {
  std::string name;
  tinygltf::Model model;
  SceneStats stats;
};

// Throws SceneError naming the option if it is out of range.
void validateOptions(const GeneratorOptions& options);

// glass_sphere, metal_ring, cornell_box, atrium, pool (the order of --scene all).
std::span<const std::string_view> sceneNames();

// Throws SceneError for an unknown name or invalid options.
GeneratedScene generateScene(std::string_view name, const GeneratorOptions& options);

// Writes <outDir>/<name>/<name>.gltf and <name>.bin: both files are written into a staging folder
// first and renamed into place, so a failure leaves no half-written file. Returns the .gltf path.
std::filesystem::path writeScene(const GeneratedScene& scene, const std::filesystem::path& outDir);

}  // namespace caustics::scenes
