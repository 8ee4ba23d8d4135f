// caustics-export-pbrt: writes a glTF scene (plus an optional rig) as a pbrt-v4 scene file, to
// check our reference against an independent renderer (docs/pbrt-export.md).
//
// Exit codes: 0 success, 1 bad input or failure (nothing written), 2 bad command line.
#include <cmath>
#include <exception>
#include <iostream>
#include <map>
#include <string>

#include <CLI/CLI.hpp>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "caustics/bake/pbrt_export.h"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  using namespace caustics;
  CLI::App app{"caustics-export-pbrt: write a glTF scene as a pbrt-v4 scene (SPPM or BDPT)"};
  std::filesystem::path input, rig, output;
  bake::PbrtExportOptions options;
  bool quiet = false;
  const std::map<std::string, bake::PbrtIntegrator> integrators{
      {"sppm", bake::PbrtIntegrator::Sppm}, {"bdpt", bake::PbrtIntegrator::Bdpt}};
  app.add_option("scene", input, "input .gltf or .glb")->required();
  app.add_option("--rig", rig, "rig JSON adding lights, camera, ground (docs/rig-format.md)");
  app.add_option("-o,--output", output, "output .pbrt file")->required();
  app.add_option("--camera", options.camera, "camera index (after the rig: the rig's is 0)");
  app.add_option("--width", options.width, "image width");
  app.add_option("--height", options.height, "image height");
  app.add_option("--integrator", options.integrator, "sppm or bdpt")
      ->transform(CLI::CheckedTransformer(integrators, CLI::ignore_case));
  app.add_option("--spp", options.spp, "samples per pixel (SPPM: iterations)");
  app.add_option("--max-depth", options.maxDepth, "pbrt maxdepth");
  app.add_option("--sppm-radius", options.sppmRadius,
                 "SPPM initial radius in world units (0: 0.002 x scene diagonal)");
  app.add_option("--film", options.filmFilename, "pbrt output image (default: OUT stem + .exr)");
  app.add_flag("-q,--quiet", quiet, "print errors only");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }
  auto usage = [](const std::string& msg) {
    std::cerr << "caustics-export-pbrt: " << msg << "\n";
    return kExitUsage;
  };
  if (options.width < 1 || options.width > bake::kPbrtMaxResolution || options.height < 1 ||
      options.height > bake::kPbrtMaxResolution)
    return usage("--width/--height must be in [1, " + std::to_string(bake::kPbrtMaxResolution) +
                 "]");
  if (options.spp < 1 || options.spp > bake::kPbrtMaxSpp)
    return usage("--spp must be in [1, " + std::to_string(bake::kPbrtMaxSpp) + "]");
  if (options.maxDepth < 1 || options.maxDepth > bake::kPbrtMaxDepth)
    return usage("--max-depth must be in [1, " + std::to_string(bake::kPbrtMaxDepth) + "]");
  if (!(options.sppmRadius >= 0.0f) || !std::isfinite(options.sppmRadius))
    return usage("--sppm-radius must be finite and >= 0");

  try {
    bake::Scene scene = bake::importGltf(input);
    if (!rig.empty()) bake::applyRig(scene, rig);
    const auto images = bake::gltfImageFiles(input);
    const bake::PbrtExport result = bake::exportPbrt(scene, options, output, images);
    bake::writeFileAtomic(output, result.text);
    if (!quiet) {
      for (const std::string& w : scene.warnings)
        std::cerr << "warning: " << w << "\n";
      for (const std::string& w : result.warnings)
        std::cerr << "warning: " << w << "\n";
      std::cout << "wrote " << output.string() << " (" << scene.lights.size() << " lights, "
                << scene.materials.size() << " materials, " << scene.instances.size()
                << " instances)\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "caustics-export-pbrt: " << e.what() << "\n";
    return kExitFailure;
  }
}
