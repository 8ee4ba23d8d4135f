// caustics-render SCENE.gltf --package PKG.cbk --out IMG.png|IMG.exr [options]
// Renders frames through the frame graph (docs/runtime.md) and writes the image. Exit codes:
// 0 ok, 1 bad input (missing, stale or corrupt package or glTF; a Vulkan failure), 2 bad command
// line. A failed run leaves no output behind.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "caustics/formats/package_io.h"
#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/instance.h"

namespace fs = std::filesystem;
using namespace caustics;

namespace {

struct Options {
  fs::path scene, package, rig, out, timings;
  uint32_t width = 512, height = 512;
  int camera = -1;
  std::string lookAt;
  uint32_t frames = 1;
  float raysPerTexel = 1.0f;
  uint32_t maxDepth = 3;
  uint32_t mapRes = 0;
  bool noCaustics = false;
  uint32_t seed = 0;
  int device = -1;
  float exposure = 1.0f;
  bool validation = false;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ex,ey,ez,tx,ty,tz,fov(degrees)
std::vector<float> parseLookAt(const std::string& s) {
  std::vector<float> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stof(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw UsageError("--look-at: '" + item + "' is not a number");
    }
  }
  if (v.size() != 7) {
    throw UsageError("--look-at wants 7 numbers ex,ey,ez,tx,ty,tz,fov_degrees, got " +
                     std::to_string(v.size()));
  }
  if (!(v[6] > 0.0f && v[6] < 180.0f)) {
    throw UsageError("--look-at: fov " + std::to_string(v[6]) + " is not in (0, 180) degrees");
  }
  return v;
}

shader::GpuCamera chooseCamera(const Options& o, const scene::GpuScene& s) {
  const glm::vec3 lo = s.boundsMin(), hi = s.boundsMax();
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  glm::mat4 toWorld;
  float yfov = 0.8f;
  float znear = 0.0f;
  if (!o.lookAt.empty()) {
    const std::vector<float> v = parseLookAt(o.lookAt);
    toWorld = passes::lookAtCameraToWorld({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
    yfov = glm::radians(v[6]);
  } else if (!s.package().cameras.empty() || o.camera >= 0) {
    const int index = std::max(o.camera, 0);
    if (static_cast<size_t>(index) >= s.package().cameras.size()) {
      throw UsageError("--camera " + std::to_string(index) + ": the package has " +
                       std::to_string(s.package().cameras.size()) + " cameras");
    }
    const formats::CameraRecord& c = s.package().cameras[static_cast<size_t>(index)];
    toWorld = glm::make_mat4(c.transform.data());
    yfov = c.yfov;
    znear = c.znear;
  } else {
    // Default framing: look at the bounds' centre from the +z, +y side, the bounding sphere
    // filling the vertical field of view.
    const float dist = radius / std::sin(0.5f * yfov);
    const glm::vec3 eye = centre + dist * glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
    toWorld = passes::lookAtCameraToWorld(eye, centre);
  }
  const glm::vec3 eye = glm::vec3(toWorld[3]);
  const float farthest = glm::length(eye - centre) + radius;
  if (znear <= 0.0f) znear = std::max(1e-3f * farthest, 1e-4f);
  const float zfar = std::max(2.0f * farthest, 10.0f * znear);
  return passes::makeCamera(toWorld, yfov, o.width, o.height, znear, zfar);
}

void accumulate(std::vector<float>& sum, const std::vector<float>& v) {
  if (sum.empty()) sum.assign(v.size(), 0.0f);
  for (size_t i = 0; i < v.size(); ++i)
    sum[i] += v[i];
}

// RGBA (or RGB) frames -> an image layer with `channels` of the first channels, averaged.
image::Layer toLayer(const std::string& name, std::vector<std::string> channels,
                     const std::vector<float>& sum, size_t stride, uint32_t frames, uint32_t w,
                     uint32_t h, size_t firstChannel = 0) {
  image::Layer l = image::makeLayer(name, std::move(channels), w, h);
  const size_t c = l.channels();
  for (size_t p = 0; p < size_t(w) * h; ++p) {
    for (size_t k = 0; k < c; ++k) {
      l.pixels[p * c + k] = sum[p * stride + firstChannel + k] / float(frames);
    }
  }
  return l;
}

int run(const Options& o) {
  std::string ext = o.out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext != ".png" && ext != ".exr") {
    throw UsageError("--out " + o.out.string() + ": the extension must be .png or .exr");
  }
  if (o.width == 0 || o.height == 0 || o.width > 16384 || o.height > 16384) {
    throw UsageError("--width/--height must be in [1, 16384]");
  }
  if (o.maxDepth == 0 || o.maxDepth > 16) throw UsageError("--max-depth must be in [1, 16]");
  if (o.frames == 0 || o.frames > 4096) throw UsageError("--frames must be in [1, 4096]");
  if (!(o.raysPerTexel > 0.0f) || o.raysPerTexel > 64.0f) {
    throw UsageError("--rays-per-texel must be in (0, 64]");
  }
  if (!o.lookAt.empty()) parseLookAt(o.lookAt);
  if (!o.rig.empty()) {
    if (!fs::exists(o.rig)) throw std::runtime_error(o.rig.string() + ": rig file not found");
    std::fprintf(stderr,
                 "caustics-render: note: --rig %s ignored: the package already holds the rig's "
                 "lights and camera (baked in)\n",
                 o.rig.string().c_str());
  }

  formats::Package package = scene::loadPackage(o.scene, o.package);

  vk::InstanceDesc id;
  id.appName = "caustics-render";
  id.validation = o.validation;
  vk::Instance instance(id);
  vk::DeviceDesc dd;
  dd.deviceIndex = o.device;
  vk::Device device(instance, dd);
  scene::GpuScene gpuScene(device, std::move(package), o.scene);

  passes::FrameSettings settings;
  settings.width = o.width;
  settings.height = o.height;
  settings.raysPerTexel = o.raysPerTexel;
  settings.maxDepth = o.maxDepth;
  settings.mapResolution = o.mapRes;
  settings.caustics = !o.noCaustics;
  settings.seed = o.seed;
  passes::Renderer renderer(device, gpuScene, settings);
  const shader::GpuCamera camera = chooseCamera(o, gpuScene);

  std::vector<float> hdr, direct, observation, illum, mixed, position, normal;
  std::map<std::string, double> passMs;
  std::map<std::string, double> stats;
  for (uint32_t f = 0; f < o.frames; ++f) {
    shader::GpuCamera c = camera;
    c.frame = f;
    for (const auto& t : renderer.renderFrame(c, f))
      passMs[t.name] += t.ms / o.frames;
    accumulate(hdr, renderer.readImage(passes::res::kHdr));
    accumulate(direct, renderer.readImage(passes::res::kDirect));
    accumulate(observation, renderer.readImage(passes::res::kObservation));
    accumulate(illum, renderer.readCaustics(passes::res::kCausticsIllumination));
    accumulate(mixed, renderer.readCaustics(passes::res::kCausticsMixed));
    for (const auto& [k, v] : renderer.stats())
      stats[k] += v;
  }
  // Geometry layers do not change between frames.
  position = renderer.readImage(passes::res::kPosition);
  normal = renderer.readImage(passes::res::kNormal);

  const uint32_t w = o.width, h = o.height;
  image::Image img;
  img.width = w;
  img.height = h;
  img.layers.push_back(toLayer("", {"R", "G", "B"}, hdr, 4, o.frames, w, h));
  img.layers.push_back(toLayer("direct", {"R", "G", "B"}, direct, 4, o.frames, w, h));
  img.layers.push_back(toLayer("caustics_illumination", {"R", "G", "B"}, illum, 3, o.frames, w, h));
  img.layers.push_back(toLayer("caustics_mixed", {"R", "G", "B"}, mixed, 3, o.frames, w, h));
  img.layers.push_back(toLayer("observation", {"R", "G", "B"}, observation, 4, o.frames, w, h));
  // Depth: linear view depth (0 = background), from the G-buffer position's w.
  img.layers.push_back(toLayer("depth", {"Z"}, position, 4, 1, w, h, 3));
  img.layers.push_back(toLayer("normal", {"X", "Y", "Z"}, normal, 4, 1, w, h));

  std::vector<fs::path> written;
  try {
    if (ext == ".exr") {
      image::writeExr(o.out, img);
    } else {
      image::ToneMap tm;
      tm.exposure = o.exposure;
      image::writePng(o.out, w, h, img.layers[0], tm);
    }
    written.push_back(o.out);
    if (!o.timings.empty()) {
      nlohmann::json j;
      j["passes"] = passMs;
      j["rays_traced"] = stats.count("rays_traced") ? stats["rays_traced"] : 0.0;
      j["lights_traced"] = stats.count("lights_traced") ? stats["lights_traced"] / o.frames : 0.0;
      j["lights_skipped"] =
          stats.count("lights_skipped") ? stats["lights_skipped"] / o.frames : 0.0;
      j["stats"] = stats;  // every pass counter, summed over the frames
      j["frames"] = o.frames;
      j["width"] = w;
      j["height"] = h;
      j["passes_run"] = renderer.lastPasses();
      j["device"] = device.caps().name;
      j["driver"] = device.caps().driverName + " " + device.caps().driverInfo;
      formats::writeFileAtomic(o.timings, j.dump(2) + "\n");
      written.push_back(o.timings);
    }
  } catch (...) {
    for (const auto& p : written) {
      std::error_code ec;
      fs::remove(p, ec);
    }
    throw;
  }
  std::fprintf(stderr, "caustics-render: wrote %s (%ux%u, %u frame%s)\n", o.out.string().c_str(), w,
               h, o.frames, o.frames == 1 ? "" : "s");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Renders a glTF scene with its baked caustics package (docs/runtime.md)"};
  Options o;
  app.add_option("scene", o.scene, "the glTF (.gltf / .glb)")->required();
  app.add_option("--package", o.package, "the baked package (.cbk)")->required();
  app.add_option("--rig", o.rig, "rig file (already baked into the package: ignored)");
  app.add_option("--out", o.out, "output image: .png (tone-mapped) or .exr (all layers)")
      ->required();
  app.add_option("--width", o.width, "image width");
  app.add_option("--height", o.height, "image height");
  auto* cam = app.add_option("--camera", o.camera, "package camera index (default 0)");
  app.add_option("--look-at", o.lookAt, "ex,ey,ez,tx,ty,tz,fov_degrees")->excludes(cam);
  app.add_option("--frames", o.frames, "frames averaged");
  app.add_option("--rays-per-texel", o.raysPerTexel, "caustic rays per light-map texel");
  app.add_option("--max-depth", o.maxDepth, "specular events per path");
  app.add_option("--map-res", o.mapRes, "light-map resolution (0: the package's)");
  app.add_flag("--no-caustics", o.noCaustics, "skip the caustic passes");
  app.add_option("--seed", o.seed, "random seed (same seed: identical image)");
  app.add_option("--timings", o.timings, "write pass timings and counters (JSON)");
  app.add_option("--device", o.device, "Vulkan physical device index");
  app.add_option("--exposure", o.exposure, "PNG exposure (linear scale before tone mapping)");
  app.add_flag("--validation", o.validation, "enable the Vulkan validation layer");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    return run(o);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "caustics-render: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caustics-render: %s\n", e.what());
    return 1;
  }
}
