// caustics-bake: the asset-pipeline step that turns a glTF scene into a baked package (.cbk).
//
// Exit codes: 0 success, 1 bad input or failure (nothing written), 2 bad command line.

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <thread>

#include <CLI/CLI.hpp>

#include "caustics/bake/baker.h"
#include "caustics/bake/error.h"
#include "caustics/formats/package_io.h"

namespace {

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

bool isPowerOfTwo(uint32_t v) {
  return v != 0 && (v & (v - 1)) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace caustics;
  CLI::App app{
      "caustics-bake: classify materials, cull lights and lay out light-space maps for "
      "the caustics runtime"};
  app.set_version_flag("--version", bake::kBakerVersion);

  bake::BakeOptions options;
  std::filesystem::path output, reportPath, depfilePath;
  bool quiet = false;
  float maxHalfAngleDeg = options.layout.maxHalfAngle * 180.0f / 3.14159265f;
  app.add_option("scene", options.input, "input .gltf or .glb")->required();
  app.add_option("-o,--output", output, "output package (.cbk)")->required();
  app.add_option("--rig", options.rig,
                 "rig JSON adding lights, camera, ground (docs/rig-format.md)");
  app.add_option("--report", reportPath, "write a JSON report");
  app.add_option("--depfile", depfilePath, "write a Make-style dependency file");
  app.add_flag("-q,--quiet", quiet, "print errors only");
  app.add_option("--samples", options.visibility.samples,
                 "visibility samples on specular surfaces (per scene)");
  app.add_option("--seed", options.visibility.seed, "visibility sampling seed");
  app.add_option("--texel-budget", options.layout.texelBudget, "light-map texels per kept light");
  app.add_option("--min-res", options.layout.minResolution, "smallest light-map resolution");
  app.add_option("--max-res", options.layout.maxResolution, "largest light-map resolution");
  app.add_option("--max-half-angle", maxHalfAngleDeg,
                 "split a perspective light view wider than this half-angle (degrees)");
  app.add_option("--ray-budget", options.layout.rayBudget,
                 "caustic rays per frame over all views (0: one per texel)");
  app.add_option("--specular-roughness", options.classify.specularRoughness,
                 "roughness at or below which a lobe is specular");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsage;
  }

  // Absurd parameters are usage errors, caught before any work.
  auto usage = [](const std::string& msg) {
    std::cerr << "caustics-bake: " << msg << "\n";
    return kExitUsage;
  };
  if (options.visibility.samples < 1 || options.visibility.samples > (1u << 26))
    return usage("--samples must be in [1, 67108864]");
  if (!isPowerOfTwo(options.layout.minResolution) || !isPowerOfTwo(options.layout.maxResolution) ||
      options.layout.minResolution > options.layout.maxResolution ||
      options.layout.maxResolution > 16384)
    return usage("--min-res/--max-res must be powers of two with min <= max <= 16384");
  if (options.layout.texelBudget < options.layout.minResolution * options.layout.minResolution)
    return usage("--texel-budget must hold at least one --min-res map");
  if (!(maxHalfAngleDeg >= 10.0f && maxHalfAngleDeg <= 80.0f))
    return usage("--max-half-angle must be in [10, 80] degrees");
  if (!(options.classify.specularRoughness >= 0.0f && options.classify.specularRoughness <= 1.0f))
    return usage("--specular-roughness must be in [0, 1]");
  options.layout.maxHalfAngle = maxHalfAngleDeg * 3.14159265f / 180.0f;

  const bool progress = !quiet && isatty(STDERR_FILENO);
  if (progress) {
    options.progress = [](int i, int n, std::string_view name) {
      std::fprintf(stderr, "\r[%d/%d] %-12.*s", i + 1, n, static_cast<int>(name.size()),
                   name.data());
      std::fflush(stderr);
    };
  }

  try {
    bake::BakeResult result = bake::bakeScene(options);
    if (progress) std::fprintf(stderr, "\r%-40s\r", "");
    // Everything is computed before anything is written; each write is atomic (temp + rename).
    // If a later write fails, the earlier outputs of this run are removed: all or nothing.
    std::vector<std::filesystem::path> written;
    try {
      formats::writePackage(result.package, output);
      written.push_back(output);
      if (!reportPath.empty()) {
        formats::writeFileAtomic(reportPath, result.report.dump(2) + "\n");
        written.push_back(reportPath);
      }
      if (!depfilePath.empty()) {
        std::vector<std::filesystem::path> deps;
        for (const formats::SourceFile& f : result.package.source.files)
          deps.push_back((options.input.parent_path() / f.path).lexically_normal());
        formats::writeFileAtomic(depfilePath, bake::depfileText(output, deps));
      }
    } catch (...) {
      std::error_code ec;
      for (const auto& p : written)
        std::filesystem::remove(p, ec);
      throw;
    }
    if (!quiet) {
      for (const std::string& w : result.warnings)
        std::cerr << "warning: " << w << "\n";
      std::cout << "caustics-bake: " << options.input.string() << " -> " << output.string() << "\n"
                << bake::reportSummary(result.report);
    }
    return 0;
  } catch (const std::exception& e) {
    if (progress) std::fprintf(stderr, "\n");
    std::cerr << "caustics-bake: error: " << e.what() << "\n";
    return kExitFailure;
  }
}
