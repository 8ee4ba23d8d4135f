// The bake pipeline: import -> rig -> mesh cleanup -> classification -> Morton order ->
// visibility (Embree) -> light-space layouts -> package. See docs/bake.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "caustics/bake/classify.h"
#include "caustics/bake/layout.h"
#include "caustics/bake/mesh_cleanup.h"
#include "caustics/bake/scene.h"
#include "caustics/bake/visibility.h"
#include "caustics/formats/package.h"

namespace caustics::bake {

inline constexpr const char* kBakerVersion = "caustics-bake 0.1.0";

struct BakeOptions {
  std::filesystem::path input;  // .gltf or .glb
  std::filesystem::path rig;    // optional
  CleanupOptions cleanup;
  ClassifyThresholds classify;
  VisibilityOptions visibility;
  LayoutOptions layout;
  // Called at the start of each stage (index from 0, of stageCount) with its name.
  std::function<void(int stage, int stageCount, std::string_view name)> progress;
};

struct BakeResult {
  formats::Package package;
  nlohmann::json report;  // keys: scene, materials, lights, layouts, meshes, timings_ms, warnings
  std::vector<std::string> warnings;
};

// Runs the whole pipeline in memory. Throws BakeError (bad input) or formats::PackageError.
BakeResult bakeScene(const BakeOptions& options);

// Converts a fully processed scene (cleaned, classified, Morton-ordered) plus its visibility and
// layouts into the package records. Pure; exposed for tests.
formats::Package buildPackage(const Scene& scene, const VisibilityResult& visibility,
                              const LayoutResult& layouts);

// Source identity of the scene's files, relative to the glTF's folder.
formats::SourceIdentity sourceIdentity(const Scene& scene, const std::string& bakerVersion);
// `file` relative to the glTF's folder, '/' separated (may start with ".."): how the package names
// source files and the environment image.
std::string relativeToGltf(const Scene& scene, const std::filesystem::path& file);

// Make-style dependency file: "OUT: DEP DEP ..." with spaces and '#'/'$' escaped as make needs.
std::string depfileText(const std::filesystem::path& output,
                        const std::vector<std::filesystem::path>& dependencies);

// A short human summary of a report (what `caustics-bake` prints unless --quiet).
std::string reportSummary(const nlohmann::json& report);

}  // namespace caustics::bake
