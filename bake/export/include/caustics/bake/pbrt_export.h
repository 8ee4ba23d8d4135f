// pbrt-v4 scene export: writes the importer's scene IR (after the rig) as a pbrt-v4 scene file, so
// an independent renderer (pbrt-v4's SPPM or BDPT) can check our reference. Units, camera and
// material mapping: docs/pbrt-export.md.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "caustics/bake/scene.h"

namespace caustics::bake {

enum class PbrtIntegrator : uint8_t { Sppm = 0, Bdpt = 1 };

struct PbrtExportOptions {
  uint32_t camera = 0;  // index into Scene::cameras
  // caustics-render's defaults; the aspect comes from the image, as in caustics-render.
  uint32_t width = 512;
  uint32_t height = 512;
  PbrtIntegrator integrator = PbrtIntegrator::Sppm;
  uint32_t spp = 64;         // samples per pixel (SPPM: iterations)
  uint32_t maxDepth = 8;     // pbrt "maxdepth": scattering events per path
  float sppmRadius = 0.0f;   // SPPM initial photon radius, world units; 0: 0.002 x bounds diagonal
  std::string filmFilename;  // Film "filename"; empty: "<output stem>.exr"
};

// Limits the options must respect (checked by exportPbrt; the CLI reports them as usage errors).
constexpr uint32_t kPbrtMaxResolution = 16384;
constexpr uint32_t kPbrtMaxSpp = 1u << 20;
constexpr uint32_t kPbrtMaxDepth = 1000;

// Absolute path of each glTF image that is an external file (index = glTF image index); empty
// for data: URIs and bufferView images (which pbrt cannot read). Reads the .gltf JSON or the GLB's
// JSON chunk; throws BakeError naming the file on a malformed container.
std::vector<std::optional<std::filesystem::path>> gltfImageFiles(const std::filesystem::path& gltf);

struct PbrtExport {
  std::string text;                   // the whole scene file
  std::vector<std::string> warnings;  // approximations made, each naming its object
};

// Builds the scene text. `outputPath` is where it will be written: image paths are made relative
// to its folder and the default film name derives from it. `imageFiles` as from gltfImageFiles
// (may be empty: textures then fall back to their factors, with a warning).
// Throws BakeError (naming scene.gltfPath and the object) on options out of range, a camera
// index without a camera, or non-finite scene values.
PbrtExport exportPbrt(const Scene& scene, const PbrtExportOptions& options,
                      const std::filesystem::path& outputPath,
                      const std::vector<std::optional<std::filesystem::path>>& imageFiles);

// Writes `text` to `path` atomically: a temporary file beside it, flushed and renamed into place.
// On any failure the temporary is removed, `path` is untouched, and BakeError names the file.
void writeFileAtomic(const std::filesystem::path& path, const std::string& text);

}  // namespace caustics::bake
