// Where the viewer's package comes from: a given package (refused when stale: warned, re-baked),
// or an in-memory bake of the glTF (+ rig) when none is given, and the re-bakes a moved light
// needs. Uses caustics_bake_core (the viewer is a composition root; Embree stays in bake/).
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "caustics/formats/package.h"

namespace caustics::viewer {

struct SceneSource {
  std::filesystem::path gltf;
  std::filesystem::path package;  // empty: bake in memory
  std::filesystem::path rig;      // empty: none (or the one recorded in the package)
};

struct LoadedPackage {
  formats::Package package;
  bool baked = false;         // baked here (no package, or a stale one)
  std::string staleReason;    // non-empty: the given package was stale (and was re-baked)
  std::filesystem::path rig;  // the rig the package was (re)baked with, empty if none
  double bakeSeconds = 0.0;
};

// Why `package` does not match the glTF (and rig) as they are on disk now; empty when current.
// The same check as scene::loadPackage: the glTF's file name, then every source file's size and
// XXH3 hash (formats::checkSourceCurrent).
std::string packageStaleness(const formats::Package& package, const std::filesystem::path& gltf);

// The rig file recorded in a package's source identity (its last file when that is a .json),
// resolved against the glTF's folder; empty when the package was baked without one.
std::filesystem::path recordedRig(const formats::Package& package,
                                  const std::filesystem::path& gltf);

// Bakes the glTF (+ rig) in memory (bake::bakeScene). Throws BakeError naming the file/object.
formats::Package bakePackage(const std::filesystem::path& gltf, const std::filesystem::path& rig);

// Reads source.package (a malformed package throws PackageError naming it); a stale one is
// reported through `warn` and re-baked; no package: a bake.
LoadedPackage loadOrBake(const SceneSource& source,
                         const std::function<void(const std::string&)>& warn);

// The rig's "bounds" frame (docs/rig-format.md): p_world = center + p * radius, the bounds of
// every instance's vertices of the glTF (before any ground plane).
struct BoundsFrame {
  glm::dvec3 center{0.0};
  double radius = 1.0;
};
BoundsFrame gltfBoundsFrame(const std::filesystem::path& gltf);

// A rig (JSON) that is `base` (or {"version": 1} when null) with every light in `positions`
// (by name) placed at its world position: an override entry {"name", "position"} is added, or the
// existing entry's position replaced. Positions are converted into the rig's units ("bounds":
// (p - center) / radius with `frame`). Throws std::invalid_argument for an empty light name
// (a nameless light cannot be overridden).
nlohmann::json rigWithMovedLights(const nlohmann::json& base,
                                  const std::map<std::string, glm::vec3>& positions,
                                  const BoundsFrame& frame);

}  // namespace caustics::viewer
