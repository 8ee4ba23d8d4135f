// caustics-render SCENE.gltf --package PKG.cbk --out IMG.png|IMG.exr [options]
// Renders frames through the frame graph (docs/runtime.md) and writes the image. Exit codes:
// 0 ok, 1 bad input (missing, stale or corrupt package or glTF; a Vulkan failure), 2 bad command
// line. A failed run leaves no output behind.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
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
  uint32_t warmup = 0;
  bool traceOnlyBaseline = false;
  std::string command;  // the command line, for --timings
  float raysPerTexel = 1.0f;
  uint32_t maxDepth = 3;
  bool reference = false;        // reference mode (docs/runtime.md, "Reference")
  uint32_t referenceDepth = 16;  // its max specular depth
  uint32_t mapRes = 0;
  bool noCaustics = false;
  bool noMixed = false;                     // mixed caustics (photon spheres) off
  float photonRadiusScale = 1.0f;           // k of the sphere-radius rule (docs/runtime.md)
  std::string photonTest = "second-trace";  // the faster variant on lavapipe (docs/runtime.md)
  bool noPhotonSort = false;
  uint32_t seed = 0;
  bool deterministic = false;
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

std::map<std::string, double> medians(const std::map<std::string, std::vector<double>>& perFrame) {
  std::map<std::string, double> out;
  for (const auto& [name, values] : perFrame) {
    std::vector<double> v = values;
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    out[name] = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
  return out;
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
  if (o.referenceDepth == 0 || o.referenceDepth > 64) {
    throw UsageError("--reference-depth must be in [1, 64]");
  }
  if (!(o.photonRadiusScale > 0.0f) || o.photonRadiusScale > 100.0f) {
    throw UsageError("--photon-radius-scale must be in (0, 100]");
  }
  if (o.frames == 0 || o.frames > 4096) throw UsageError("--frames must be in [1, 4096]");
  if (o.warmup > 64) throw UsageError("--warmup must be in [0, 64]");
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
  settings.reference = o.reference;
  settings.referenceMaxDepth = o.referenceDepth;
  settings.mapResolution = o.mapRes;
  settings.caustics = !o.noCaustics;
  settings.mixedCaustics = !o.noMixed;
  settings.photonRadiusScale = o.photonRadiusScale;
  settings.photonTest = o.photonTest == "same-traversal" ? passes::PhotonTest::SameTraversal
                                                         : passes::PhotonTest::SecondTrace;
  settings.photonSort = !o.noPhotonSort;
  settings.seed = o.seed;
  settings.deterministic = o.deterministic;
  settings.traceOnlyBaseline = o.traceOnlyBaseline;
  passes::Renderer renderer(device, gpuScene, settings);
  const shader::GpuCamera camera = chooseCamera(o, gpuScene);

  // Warm-up frames (pipeline caches, clocks): rendered as frame 0, neither timed nor averaged, so
  // the measured frames are the same work with or without them.
  for (uint32_t f = 0; f < o.warmup; ++f) {
    shader::GpuCamera c = camera;
    c.frame = 0;
    renderer.renderFrame(c, 0);
  }

  std::vector<float> hdr, direct, observation, illum, mixed, position, normal;
  std::map<std::string, double> passMs;
  std::map<std::string, std::vector<double>> passMsPerFrame;
  std::map<std::string, double> stats;
  std::map<std::string, std::vector<double>> statsPerFrame;
  for (uint32_t f = 0; f < o.frames; ++f) {
    shader::GpuCamera c = camera;
    c.frame = f;
    for (const auto& t : renderer.renderFrame(c, f)) {
      passMs[t.name] += t.ms / o.frames;
      passMsPerFrame[t.name].push_back(t.ms);
    }
    accumulate(hdr, renderer.readImage(passes::res::kHdr));
    accumulate(direct, renderer.readImage(passes::res::kDirect));
    accumulate(observation, renderer.readImage(passes::res::kObservation));
    accumulate(illum, renderer.readCaustics(passes::res::kCausticsIllumination));
    accumulate(mixed, renderer.readCaustics(passes::res::kCausticsMixed));
    for (const auto& [k, v] : renderer.stats()) {
      stats[k] += v;
      statsPerFrame[k].push_back(v);
    }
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
      // Pass GPU ms: the mean per measured frame (warm-up frames excluded); every frame's value in
      // passes_per_frame, in frame order.
      j["passes"] = passMs;
      j["passes_ms_is"] = "mean GPU ms per measured frame (warm-up frames excluded)";
      j["passes_per_frame"] = passMsPerFrame;
      j["passes_median"] = medians(passMsPerFrame);
      j["rays_traced"] = stats.count("rays_traced") ? stats["rays_traced"] : 0.0;  // all frames
      j["rays_traced_per_frame"] = statsPerFrame["rays_traced"];
      // Rays per second of a pass: its rays per frame over its mean ms per frame.
      nlohmann::json rps = nlohmann::json::object();
      const auto raysPerSecond = [&](const char* pass, const char* counter) {
        if (!passMs.count(pass) || !stats.count(counter) || !(passMs[pass] > 0.0)) return;
        rps[pass] = stats[counter] / o.frames / (passMs[pass] * 1e-3);
      };
      raysPerSecond("caustic_trace", "rays_traced");
      raysPerSecond("caustic_trace_only", "trace_only_rays");
      j["rays_per_second"] = rps;
      if (o.traceOnlyBaseline) {
        j["trace_only_rays"] = stats.count("trace_only_rays") ? stats["trace_only_rays"] : 0.0;
        j["trace_only_rays_per_frame"] = statsPerFrame["trace_only_rays"];
        // caustic_trace's first segments, which the baseline's rays must equal.
        j["first_segment_rays"] =
            stats.count("first_segment_rays") ? stats["first_segment_rays"] : 0.0;
      }
      // The caustic layer's mean radiance (all pixels, RGB, averaged frames): ~0 where the camera
      // sees none of the caustics.
      double illumSum = 0.0;
      for (float v : illum)
        illumSum += double(v);
      j["caustics_illumination_mean"] =
          illum.empty() ? 0.0 : illumSum / double(illum.size()) / o.frames;
      // Mixed caustics: inverse-photon-map records per frame (mean over the measured frames).
      j["photon_records"] =
          stats.count("photon_records") ? stats["photon_records"] / o.frames : 0.0;
      // The sphere-test variant and its list overflows (same traversal; summed over frames).
      j["photon_test"] = o.noMixed ? "none" : o.photonTest;
      j["photon_candidate_overflows"] =
          stats.count("photon_candidate_overflows") ? stats["photon_candidate_overflows"] : 0.0;
      j["warmup_frames"] = o.warmup;
      j["settings"] = {{"map_res", o.mapRes},
                       {"rays_per_texel", o.raysPerTexel},
                       {"max_depth", o.maxDepth},
                       {"reference", o.reference},
                       {"reference_depth", o.referenceDepth},
                       {"caustics", !o.noCaustics},
                       {"mixed_caustics", !o.noMixed},
                       {"photon_radius_scale", o.photonRadiusScale},
                       {"photon_test", o.photonTest},
                       {"photon_sort", !o.noPhotonSort},
                       {"trace_only_baseline", o.traceOnlyBaseline},
                       {"seed", o.seed},
                       {"deterministic", o.deterministic},
                       {"camera", o.camera},
                       {"look_at", o.lookAt}};
      j["command"] = o.command;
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
    // --validation: a validation warning or error fails the run (and removes its outputs).
    if (instance.validationEnabled() && instance.problemCount() > 0) {
      throw std::runtime_error(std::to_string(instance.problemCount()) +
                               " Vulkan validation message(s) (printed above)");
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
  app.add_option("--frames", o.frames, "frames averaged (and timed)");
  app.add_option("--warmup", o.warmup, "frames rendered first, neither timed nor averaged");
  app.add_flag("--trace-only-baseline", o.traceOnlyBaseline,
               "also run caustic_trace_only (caustic_trace's first-segment rays, trace only)");
  app.add_option("--rays-per-texel", o.raysPerTexel, "caustic rays per light-map texel");
  app.add_option("--max-depth", o.maxDepth, "specular events per path");
  app.add_flag("--reference", o.reference,
               "reference caustics: light tracing with exact camera visibility, progressive "
               "photon mapping (converges as --frames grows)");
  app.add_option("--reference-depth", o.referenceDepth,
                 "specular events per path in --reference mode (default 16)");
  app.add_option("--map-res", o.mapRes, "light-map resolution (0: the package's)");
  app.add_flag("--no-caustics", o.noCaustics, "skip the caustic passes");
  app.add_flag("--no-mixed", o.noMixed, "skip mixed caustics (photon_map, photon spheres)");
  app.add_option("--photon-radius-scale", o.photonRadiusScale,
                 "photon-sphere radius scale k (r = k * pixel cone width / sqrt(pi))");
  app.add_option("--photon-test", o.photonTest,
                 "sphere test: second-trace (a trace of the sphere TLAS per light hit) or "
                 "same-traversal (the spheres in the scene trace)")
      ->check(CLI::IsMember({"second-trace", "same-traversal"}));
  app.add_flag("--no-photon-sort", o.noPhotonSort,
               "build the sphere BLASes in scatter order (no Morton sort)");
  app.add_option("--seed", o.seed, "random seed (same seed: identical image with --deterministic)");
  app.add_flag("--deterministic", o.deterministic,
               "fixed-point caustic accumulation: bit-identical output for a seed");
  app.add_option("--timings", o.timings, "write pass timings and counters (JSON)");
  app.add_option("--device", o.device, "Vulkan physical device index");
  app.add_option("--exposure", o.exposure, "PNG exposure (linear scale before tone mapping)");
  app.add_flag("--validation", o.validation, "enable the Vulkan validation layer");
  for (int i = 0; i < argc; ++i)
    o.command += (i ? " " : "") + std::string(argv[i]);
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
