// caustics-viewer SCENE.gltf [--package PKG.cbk] [--rig RIG.json] [--screenshot FILE --frames N]
// (docs/viewer.md). Exit codes: 0 ok, 1 error, 2 bad command line.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "caustics/apps/light_options.h"
#include "caustics/passes/pass.h"
#include "viewer.h"

int main(int argc, char** argv) {
  caustics::viewer::ViewerOptions o;
  CLI::App app{"caustics-viewer: interactive caustics viewer (GLFW + Vulkan + Dear ImGui)"};
  app.add_option("scene", o.scene, "the glTF (.gltf/.glb)")->required();
  app.add_option("--package", o.package,
                 "baked package (.cbk); without it the glTF is baked "
                 "in memory; a stale one is reported and re-baked");
  app.add_option("--rig", o.rig, "rig (JSON) for baking; default: the one the package recorded");
  app.add_option("--width", o.width, "window width")->check(CLI::Range(16u, 8192u));
  app.add_option("--height", o.height, "window height")->check(CLI::Range(16u, 8192u));
  app.add_option("--screenshot", o.screenshot, "render --frames frames, save this PNG and quit");
  app.add_option("--frames", o.frames, "frames accumulated before --screenshot (after any re-bake)")
      ->check(CLI::Range(1u, 100000u));
  app.add_flag("--hide-ui", o.hideUi, "start with the panel hidden (also in screenshots)");
  app.add_flag("--no-caustics", o.noCaustics, "start with the caustic passes off");
  app.add_flag("--denoise", o.denoise, "start with the caustic denoiser on");
  app.add_option("--camera", o.camera, "package camera index (default: the first)");
  app.add_option("--exposure", o.exposure, "display exposure")->check(CLI::Range(0.001f, 1000.0f));
  app.add_option("--rays-per-texel", o.raysPerTexel, "caustic rays per light-map texel")
      ->check(CLI::Range(0.01f, 64.0f));
  app.add_option("--max-depth", o.maxDepth, "specular events")->check(CLI::Range(1u, 16u));
  app.add_option("--map-res", o.mapRes, "light-map resolution (power of two; 0: the package's)");
  std::string layers;
  app.add_option("--layers", layers,
                 "composite layers, comma-separated: direct,observation,illumination,mixed "
                 "(default all)");
  std::vector<std::string> moves;
  app.add_option("--move-light", moves,
                 "NAME=X,Y,Z: move a point/spot light at start (re-baked like a drag)");
  app.add_flag("--validation", o.validation,
               "Vulkan validation layer on; any warning or error fails the run");
  app.add_option("--device", o.device, "Vulkan physical device index");
  caustics::apps::addLightOptions(app, o.light);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (!o.screenshot.empty() && o.frames == 0) o.frames = 1;
  const char* usage = nullptr;
  if (o.screenshot.empty() && o.frames != 0) usage = "--frames needs --screenshot";
  if (!o.screenshot.empty() && o.screenshot.extension() != ".png") {
    usage = "--screenshot: the file name must end in .png";
  }
  std::string lightError;
  try {  // a malformed --environment / --ambient is a command-line error (exit 2)
    caustics::formats::EnvironmentRecord probe;
    caustics::scene::applyLightOverrides(probe, o.light);
  } catch (const std::invalid_argument& e) {
    lightError = e.what();
    usage = lightError.c_str();
  } catch (const std::exception&) {
    // a missing map is bad input: reported (exit 1) when the scene is built
  }
  std::string layerError;
  if (!layers.empty()) {
    o.layers = 0;
    size_t start = 0;
    while (start <= layers.size()) {
      const size_t end = std::min(layers.find(',', start), layers.size());
      const std::string name = layers.substr(start, end - start);
      if (name == "direct")
        o.layers |= caustics::passes::kCompositeDirect;
      else if (name == "observation")
        o.layers |= caustics::passes::kCompositeObservation;
      else if (name == "illumination")
        o.layers |= caustics::passes::kCompositeIllumination;
      else if (name == "mixed")
        o.layers |= caustics::passes::kCompositeMixed;
      else {
        layerError =
            "--layers: '" + name + "' is not one of direct, observation, illumination, mixed";
        usage = layerError.c_str();
        break;
      }
      start = end + 1;
    }
  }
  std::string moveError;
  for (const std::string& m : moves) {
    const size_t eq = m.find('=');
    float x = 0, y = 0, z = 0;
    char tail = 0;
    if (eq == std::string::npos || eq == 0 ||
        std::sscanf(m.c_str() + eq + 1, "%f,%f,%f%c", &x, &y, &z, &tail) != 3) {
      moveError = "--move-light '" + m + "': want NAME=X,Y,Z";
      usage = moveError.c_str();
      break;
    }
    o.moveLights[m.substr(0, eq)] = glm::vec3(x, y, z);
  }
  if (usage) {
    std::fprintf(stderr, "caustics-viewer: %s\n", usage);
    return 2;
  }
  try {
    return caustics::viewer::runViewer(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caustics-viewer: error: %s\n", e.what());
    return 1;
  }
}
