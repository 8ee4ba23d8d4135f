// caustics-render SCENE.gltf --package PKG.cbk --out IMG.png|IMG.exr [options]
// Renders frames through the frame graph (docs/runtime.md) and writes the image; with
// --camera-path FILE or --orbit N, one image per pose (IMG_0000.png ...). Exit codes: 0 ok, 1 bad
// input (missing, stale or corrupt package, glTF or camera path; a Vulkan failure), 2 bad command
// line. A failed run leaves no output behind.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "caustics/apps/light_options.h"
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
  uint32_t observationDepth = 8;
  uint32_t observationBudget = shader::kObservationRayBudget;  // segments a pixel may split into
  bool reference = false;        // reference mode (docs/runtime.md, "Reference")
  uint32_t referenceDepth = 16;  // its max specular depth
  uint32_t mapRes = 0;
  bool noCaustics = false;
  bool noMixed = false;                     // mixed caustics (photon spheres) off
  float photonRadiusScale = 1.0f;           // k of the sphere-radius rule (docs/runtime.md)
  std::string photonTest = "second-trace";  // the faster variant on lavapipe (docs/runtime.md)
  std::string photonSort = "auto";          // auto | on | off (FrameSettings::photonSort)
  std::string gbuffer = "raster";           // raster | ray (FrameSettings::gbuffer)
  std::string lightMaps = "raster";         // raster | off (FrameSettings::lightMaps)
  uint32_t seed = 0;
  bool deterministic = false;
  int device = -1;
  float exposure = 1.0f;
  bool validation = false;
  fs::path cameraPath;  // --camera-path FILE (JSON, docs/runtime.md)
  uint32_t orbit = 0;   // --orbit N: N poses on a full circle (0: off)
  bool denoise = false;
  passes::DenoiseSettings denoiser;
  // Benchmarks: read back and write only the last frame of each pose (not the mean of --frames),
  // so the GPU is not left idle while the host copies every frame's layers (docs/bench/README.md:
  // an idle GPU drops its clock and the timings with it).
  bool lastFrameOnly = false;
  // --denoise with --frames N: the output is the last frame (what a player sees after N - 1
  // frames of history); --denoise-average averages the N denoised frames instead (flagged).
  bool denoiseAverage = false;
  scene::LightOverrides light;  // --environment, --environment-intensity, --ambient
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

// A camera pose: camera -> world and vertical field of view (radians); znear 0: derived.
struct Pose {
  glm::mat4 toWorld{1.0f};
  float yfov = 0.8f;
  float znear = 0.0f;
};

// The camera of --look-at, --camera I or the default framing; `pivot` is what --orbit circles
// (the --look-at target, else the bounds' centre).
Pose chooseCamera(const Options& o, const scene::GpuScene& s, glm::vec3& pivot) {
  Pose pose;
  pivot = 0.5f * (s.boundsMin() + s.boundsMax());
  if (!o.lookAt.empty()) {
    const std::vector<float> v = parseLookAt(o.lookAt);
    pose.toWorld = passes::lookAtCameraToWorld({v[0], v[1], v[2]}, {v[3], v[4], v[5]});
    pose.yfov = glm::radians(v[6]);
    pivot = {v[3], v[4], v[5]};
  } else if (!s.package().cameras.empty() || o.camera >= 0) {
    const int index = std::max(o.camera, 0);
    if (static_cast<size_t>(index) >= s.package().cameras.size()) {
      throw UsageError("--camera " + std::to_string(index) + ": the package has " +
                       std::to_string(s.package().cameras.size()) + " cameras");
    }
    const formats::CameraRecord& c = s.package().cameras[static_cast<size_t>(index)];
    pose.toWorld = glm::make_mat4(c.transform.data());
    pose.yfov = c.yfov;
    pose.znear = c.znear;
  } else {
    pose.toWorld = passes::framingCameraToWorld(s.boundsMin(), s.boundsMax(), pose.yfov);
  }
  return pose;
}

shader::GpuCamera gpuCamera(const Pose& pose, const Options& o, const scene::GpuScene& s) {
  return passes::makeSceneCamera(pose.toWorld, pose.yfov, pose.znear, s.boundsMin(), s.boundsMax(),
                                 o.width, o.height);
}

// --orbit N: the chosen camera turned about the vertical (+y) axis through `pivot` by 2 pi i / N
// (same height and distance; pose 0 is the chosen camera; the circle is closed, pose N would be
// pose 0 again).
std::vector<Pose> orbitPoses(const Pose& base, glm::vec3 pivot, uint32_t n) {
  std::vector<Pose> poses;
  for (uint32_t i = 0; i < n; ++i) {
    const float a = 2.0f * std::numbers::pi_v<float> * float(i) / float(n);
    Pose p = base;
    p.toWorld = passes::orbitCameraToWorld(base.toWorld, pivot, a);
    poses.push_back(p);
  }
  return poses;
}

// --camera-path FILE (docs/runtime.md, "caustics-render"):
//   {"version": 1, "frames": N, "keys": [{"time": t, "position": [x,y,z], "target": [x,y,z],
//    "yfov_degrees": f, "up": [x,y,z]}, ...]}
// yfov_degrees (default: the chosen camera's) and up (default +y) are optional. Pose i samples
// time t0 + (t_last - t0) i / (N - 1), each quantity interpolated linearly between the keys.
// Errors (std::runtime_error: exit 1) name the file and the key.
struct PathKey {
  double time = 0.0;
  glm::vec3 position{0.0f}, target{0.0f}, up{0.0f, 1.0f, 0.0f};
  float yfov = -1.0f;  // radians; < 0: the chosen camera's
};
struct CameraPath {
  fs::path file;
  uint32_t frames = 0;
  std::vector<PathKey> keys;
};

CameraPath loadCameraPath(const fs::path& file) {
  const std::string where = "camera path " + file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(where + ": cannot be read");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(where + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error(where + ": the top level must be an object");
  for (const auto& [k, v] : j.items()) {
    if (k != "version" && k != "frames" && k != "keys") {
      throw std::runtime_error(where + ": unknown key '" + k + "'");
    }
  }
  const auto need = [&](const nlohmann::json& obj, const char* key, const std::string& at) {
    if (!obj.contains(key)) throw std::runtime_error(where + ": " + at + "missing '" + key + "'");
    return obj.at(key);
  };
  const auto number = [&](const nlohmann::json& v, const std::string& what) {
    if (!v.is_number() || !std::isfinite(v.get<double>())) {
      throw std::runtime_error(where + ": " + what + " must be a finite number, got " + v.dump());
    }
    return v.get<double>();
  };
  const auto vec3 = [&](const nlohmann::json& v, const std::string& what) {
    if (!v.is_array() || v.size() != 3) {
      throw std::runtime_error(where + ": " + what + " must be [x, y, z], got " + v.dump());
    }
    glm::vec3 r;
    for (int k = 0; k < 3; ++k)
      r[k] = float(number(v[size_t(k)], what + "[" + std::to_string(k) + "]"));
    return r;
  };
  const nlohmann::json version = need(j, "version", "");
  if (version != 1) {
    throw std::runtime_error(where + ": version " + version.dump() + " is not supported (1)");
  }
  const nlohmann::json framesJ = need(j, "frames", "");
  if (!framesJ.is_number_integer() || framesJ.get<int64_t>() < 1 || framesJ.get<int64_t>() > 4096) {
    throw std::runtime_error(where + ": frames must be an integer in [1, 4096], got " +
                             framesJ.dump());
  }
  const uint32_t frames = framesJ.get<uint32_t>();
  const nlohmann::json keysJ = need(j, "keys", "");
  if (!keysJ.is_array() || keysJ.empty()) {
    throw std::runtime_error(where + ": keys must be a non-empty array");
  }
  std::vector<PathKey> keys;
  for (size_t i = 0; i < keysJ.size(); ++i) {
    const nlohmann::json& k = keysJ[i];
    const std::string at = "keys[" + std::to_string(i) + "]";
    if (!k.is_object()) throw std::runtime_error(where + ": " + at + " must be an object");
    for (const auto& [name, v] : k.items()) {
      if (name != "time" && name != "position" && name != "target" && name != "yfov_degrees" &&
          name != "up") {
        throw std::runtime_error(where + ": " + at + ": unknown key '" + name + "'");
      }
    }
    PathKey key;
    key.time = number(need(k, "time", at + ": "), at + ".time");
    key.position = vec3(need(k, "position", at + ": "), at + ".position");
    key.target = vec3(need(k, "target", at + ": "), at + ".target");
    key.up = k.contains("up") ? vec3(k.at("up"), at + ".up") : glm::vec3(0, 1, 0);
    if (k.contains("yfov_degrees")) {
      const double f = number(k.at("yfov_degrees"), at + ".yfov_degrees");
      if (!(f > 0.0 && f < 180.0)) {
        throw std::runtime_error(where + ": " + at + ".yfov_degrees " + std::to_string(f) +
                                 " is not in (0, 180)");
      }
      key.yfov = glm::radians(float(f));
    }
    if (!(glm::length(key.target - key.position) > 1e-6f)) {
      throw std::runtime_error(where + ": " + at + ": position and target coincide");
    }
    // An explicit up must span a view plane (the default +y falls back in lookAtCameraToWorld).
    if (k.contains("up") &&
        !(glm::length(glm::cross(glm::normalize(key.target - key.position), key.up)) > 1e-4f)) {
      throw std::runtime_error(where + ": " + at +
                               ": up is zero or parallel to the view direction");
    }
    if (!keys.empty() && !(key.time > keys.back().time)) {
      throw std::runtime_error(where + ": " + at + ": time " + std::to_string(key.time) +
                               " is not greater than keys[" + std::to_string(i - 1) + "]'s " +
                               std::to_string(keys.back().time) + " (times must increase)");
    }
    keys.push_back(key);
  }
  return {file, frames, keys};
}

// The path's poses (keys without yfov_degrees take `defaultYfov`).
std::vector<Pose> samplePath(const CameraPath& path, float defaultYfov) {
  const std::string where = "camera path " + path.file.string();
  std::vector<PathKey> keys = path.keys;
  for (PathKey& k : keys)
    if (k.yfov < 0.0f) k.yfov = defaultYfov;
  const uint32_t frames = path.frames;
  std::vector<Pose> poses;
  for (uint32_t i = 0; i < frames; ++i) {
    const double t = frames == 1 ? keys.front().time
                                 : keys.front().time + (keys.back().time - keys.front().time) *
                                                           double(i) / double(frames - 1);
    size_t k = 0;
    while (k + 2 < keys.size() && t > keys[k + 1].time)
      ++k;
    const PathKey& a = keys[k];
    const PathKey& b = keys[std::min(k + 1, keys.size() - 1)];
    const float w =
        b.time > a.time ? float(std::clamp((t - a.time) / (b.time - a.time), 0.0, 1.0)) : 0.0f;
    const glm::vec3 eye = glm::mix(a.position, b.position, w);
    const glm::vec3 target = glm::mix(a.target, b.target, w);
    const glm::vec3 up = glm::mix(a.up, b.up, w);
    if (!(glm::length(target - eye) > 1e-6f)) {
      throw std::runtime_error(where + ": between keys[" + std::to_string(k) + "] and keys[" +
                               std::to_string(k + 1) + "] position and target meet (pose " +
                               std::to_string(i) + ")");
    }
    Pose p;
    p.toWorld = passes::lookAtCameraToWorld(eye, target, up);
    p.yfov = glm::mix(a.yfov, b.yfov, w);
    poses.push_back(p);
  }
  return poses;
}

// IMG.png -> IMG_0003.png (pose 3 of a path); a single image keeps its name.
fs::path numbered(const fs::path& out, uint32_t pose, bool path) {
  if (!path) return out;
  char digits[16];
  std::snprintf(digits, sizeof digits, "_%04u", pose);
  return out.parent_path() / (out.stem().string() + digits + out.extension().string());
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

int run(Options o) {  // a copy: --denoise may imply --last-frame-only
  std::string ext = o.out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  if (ext != ".png" && ext != ".exr") {
    throw UsageError("--out " + o.out.string() + ": the extension must be .png or .exr");
  }
  if (o.width == 0 || o.height == 0 || o.width > 16384 || o.height > 16384) {
    throw UsageError("--width/--height must be in [1, 16384]");
  }
  if (o.maxDepth == 0 || o.maxDepth > 16) throw UsageError("--max-depth must be in [1, 16]");
  if (o.observationDepth == 0 || o.observationDepth > 32) {
    throw UsageError("--observation-depth must be in [1, 32]");
  }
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
  if (o.orbit > 4096) throw UsageError("--orbit must be in [1, 4096]");
  if (!o.cameraPath.empty() && o.orbit > 0) {
    throw UsageError("--camera-path and --orbit exclude each other");
  }
  if (o.denoiser.atrousIterations > 8) throw UsageError("--denoise-iterations must be in [0, 8]");
  if (o.denoiser.atrousWideIterations > 8) {
    throw UsageError("--denoise-wide-iterations must be in [0, 8]");
  }
  if (o.denoiser.maxHistory == 0 || o.denoiser.maxHistory > 1024) {
    throw UsageError("--denoise-history must be in [1, 1024]");
  }
  if (!(o.denoiser.clampSigma >= 0.0f) || o.denoiser.clampSigma > 64.0f) {
    throw UsageError("--denoise-clamp must be in [0, 64]");
  }
  if (o.denoise && o.noCaustics) throw UsageError("--denoise needs the caustic passes");
  if (o.denoiseAverage && !o.denoise) throw UsageError("--denoise-average needs --denoise");
  if (!o.lookAt.empty()) parseLookAt(o.lookAt);
  if (!o.rig.empty()) {
    if (!fs::exists(o.rig)) throw std::runtime_error(o.rig.string() + ": rig file not found");
    std::fprintf(stderr,
                 "caustics-render: note: --rig %s ignored: the package already holds the rig's "
                 "lights and camera (baked in)\n",
                 o.rig.string().c_str());
  }
  // The path is checked before anything is loaded or rendered.
  CameraPath path;
  if (!o.cameraPath.empty()) path = loadCameraPath(o.cameraPath);
  const bool sequence = !o.cameraPath.empty() || o.orbit > 0;

  formats::Package package = scene::loadPackage(o.scene, o.package);
  try {
    scene::applyLightOverrides(package.environment, o.light);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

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
  settings.observationDepth = o.observationDepth;
  settings.observationRayBudget = o.observationBudget;
  settings.reference = o.reference;
  settings.referenceMaxDepth = o.referenceDepth;
  settings.mapResolution = o.mapRes;
  settings.caustics = !o.noCaustics;
  settings.mixedCaustics = !o.noMixed;
  settings.photonRadiusScale = o.photonRadiusScale;
  settings.photonTest = o.photonTest == "same-traversal" ? passes::PhotonTest::SameTraversal
                                                         : passes::PhotonTest::SecondTrace;
  settings.photonSort = o.photonSort == "on"    ? passes::PhotonSort::On
                        : o.photonSort == "off" ? passes::PhotonSort::Off
                                                : passes::PhotonSort::Auto;
  settings.gbuffer =
      o.gbuffer == "ray" ? passes::GbufferMode::RayTraced : passes::GbufferMode::Raster;
  settings.lightMaps =
      o.lightMaps == "off" ? passes::LightMapMode::Off : passes::LightMapMode::Raster;
  settings.seed = o.seed;
  settings.deterministic = o.deterministic;
  settings.traceOnlyBaseline = o.traceOnlyBaseline;
  settings.denoise = o.denoise;
  settings.denoiser = o.denoiser;
  passes::Renderer renderer(device, gpuScene, settings);
  if (o.denoise) {
    for (const char* name :
         {passes::res::kCausticsIlluminationDenoised, passes::res::kCausticsMixedDenoised,
          passes::res::kDirectSampledDenoised}) {
      if (!renderer.resources().has(name)) {
        throw std::runtime_error("--denoise: the renderer registered no image '" +
                                 std::string(name) + "' (no denoise pass in this build?)");
      }
    }
    // What the image holds: a denoised frame is one frame of a sequence; averaging N of them
    // keeps the first frames' (history-less) filtering in every result.
    if (o.frames > 1 && !o.denoiseAverage) {
      o.lastFrameOnly = true;
      std::fprintf(stderr,
                   "caustics-render: --denoise: writing frame %u of %u (the denoiser's output "
                   "after %u frames of history; --denoise-average averages them)\n",
                   o.frames, o.frames, o.frames - 1);
    } else if (o.frames > 1) {
      std::fprintf(stderr,
                   "caustics-render: --denoise-average: the image is the AVERAGE of %u denoised "
                   "frames, not a frame a player sees\n",
                   o.frames);
    }
  }

  glm::vec3 pivot;
  const Pose base = chooseCamera(o, gpuScene, pivot);
  std::vector<Pose> poses;
  if (o.orbit > 0) {
    poses = orbitPoses(base, pivot, o.orbit);
  } else if (!o.cameraPath.empty()) {
    poses = samplePath(path, base.yfov);
  } else {
    poses = {base};
  }

  // Warm-up frames (pipeline caches, clocks): rendered at the first pose as frame 0, neither
  // timed nor averaged, so the measured frames are the same work with or without them.
  for (uint32_t f = 0; f < o.warmup; ++f) {
    shader::GpuCamera c = gpuCamera(poses[0], o, gpuScene);
    c.frame = 0;
    renderer.renderFrame(c, 0);
  }

  const uint32_t w = o.width, h = o.height;
  std::map<std::string, double> passMs;
  std::map<std::string, std::vector<double>> passMsPerFrame;
  std::map<std::string, double> stats;
  std::map<std::string, std::vector<double>> statsPerFrame;
  const uint32_t totalFrames = uint32_t(poses.size()) * o.frames;
  double illumSum = 0.0;
  std::vector<fs::path> written;
  try {
    for (uint32_t i = 0; i < poses.size(); ++i) {
      // One pose: --frames frames averaged. Along a path the frame index runs on (pose i, frame f:
      // i * frames + f), so the noise changes from pose to pose as in a game.
      std::vector<float> hdr, direct, sampled, observation, illum, mixed, illumDenoised,
          mixedDenoised, sampledDenoised;
      const shader::GpuCamera camera = gpuCamera(poses[i], o, gpuScene);
      for (uint32_t f = 0; f < o.frames; ++f) {
        shader::GpuCamera c = camera;
        c.frame = i * o.frames + f;
        for (const auto& t : renderer.renderFrame(c, c.frame)) {
          passMs[t.name] += t.ms / totalFrames;
          passMsPerFrame[t.name].push_back(t.ms);
        }
        if (o.lastFrameOnly && f + 1 < o.frames) {
          for (const auto& [k, v] : renderer.stats()) {
            stats[k] += v;
            statsPerFrame[k].push_back(v);
          }
          continue;
        }
        accumulate(hdr, renderer.readImage(passes::res::kHdr));
        accumulate(direct, renderer.readImage(passes::res::kDirect));
        accumulate(sampled, renderer.readImage(passes::res::kDirectSampled));
        accumulate(observation, renderer.readImage(passes::res::kObservation));
        accumulate(illum, renderer.readCaustics(passes::res::kCausticsIllumination));
        accumulate(mixed, renderer.readCaustics(passes::res::kCausticsMixed));
        if (o.denoise) {
          accumulate(illumDenoised, renderer.readImage(passes::res::kCausticsIlluminationDenoised));
          accumulate(mixedDenoised, renderer.readImage(passes::res::kCausticsMixedDenoised));
          // Without a Monte Carlo light direct_sampled is 0 and not denoised: the raw image.
          accumulate(sampledDenoised, renderer.readImage(renderer.sampledDenoiseRan()
                                                             ? passes::res::kDirectSampledDenoised
                                                             : passes::res::kDirectSampled));
        }
        for (const auto& [k, v] : renderer.stats()) {
          stats[k] += v;
          statsPerFrame[k].push_back(v);
        }
      }
      for (float v : illum)
        illumSum += double(v);
      // How many frames the layers hold: all of them, or the last one (--last-frame-only).
      const uint32_t held = o.lastFrameOnly ? 1u : o.frames;
      // Geometry layers do not change between the frames of a pose.
      const std::vector<float> position = renderer.readImage(passes::res::kPosition);
      const std::vector<float> normal = renderer.readImage(passes::res::kNormal);

      image::Image img;
      img.width = w;
      img.height = h;
      img.layers.push_back(toLayer("", {"R", "G", "B"}, hdr, 4, held, w, h));
      img.layers.push_back(toLayer("direct", {"R", "G", "B"}, direct, 4, held, w, h));
      // Shading's Monte Carlo part (area lights, environment light, angular sources): the
      // composite adds it to direct (with --denoise the denoiser's image, the raw one beside it).
      img.layers.push_back(toLayer("direct_sampled", {"R", "G", "B"},
                                   o.denoise ? sampledDenoised : sampled, 4, held, w, h));
      if (o.denoise) {
        img.layers.push_back(
            toLayer("direct_sampled_raw", {"R", "G", "B"}, sampled, 4, held, w, h));
      }
      // With --denoise the caustic layers are the denoiser's (what the composite summed) and the
      // raw accumulation buffers are kept beside them.
      if (o.denoise) {
        img.layers.push_back(
            toLayer("caustics_illumination", {"R", "G", "B"}, illumDenoised, 4, held, w, h));
        img.layers.push_back(
            toLayer("caustics_mixed", {"R", "G", "B"}, mixedDenoised, 4, held, w, h));
        img.layers.push_back(
            toLayer("caustics_illumination_raw", {"R", "G", "B"}, illum, 3, held, w, h));
        img.layers.push_back(toLayer("caustics_mixed_raw", {"R", "G", "B"}, mixed, 3, held, w, h));
      } else {
        img.layers.push_back(
            toLayer("caustics_illumination", {"R", "G", "B"}, illum, 3, held, w, h));
        img.layers.push_back(toLayer("caustics_mixed", {"R", "G", "B"}, mixed, 3, held, w, h));
      }
      img.layers.push_back(toLayer("observation", {"R", "G", "B"}, observation, 4, held, w, h));
      // Depth: linear view depth (0 = background), from the G-buffer position's w.
      img.layers.push_back(toLayer("depth", {"Z"}, position, 4, 1, w, h, 3));
      img.layers.push_back(toLayer("normal", {"X", "Y", "Z"}, normal, 4, 1, w, h));

      const fs::path out = numbered(o.out, i, sequence);
      if (ext == ".exr") {
        image::writeExr(out, img);
      } else {
        image::ToneMap tm;
        tm.exposure = o.exposure;
        image::writePng(out, w, h, img.layers[0], tm);
      }
      written.push_back(out);
    }
    if (!o.timings.empty()) {
      nlohmann::json j;
      // Pass GPU ms: the mean per measured frame (warm-up frames excluded); every frame's value in
      // passes_per_frame, in frame order (pose by pose along a path).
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
        rps[pass] = stats[counter] / totalFrames / (passMs[pass] * 1e-3);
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
      // The raw caustic layer's mean radiance (all pixels, RGB, all frames of all poses): ~0
      // where the camera sees none of the caustics.
      j["caustics_illumination_mean"] =
          illumSum / (double(w) * h * 3.0) /
          (o.lastFrameOnly ? double(poses.size()) : double(totalFrames));
      j["last_frame_only"] = o.lastFrameOnly;
      j["output_is"] = o.lastFrameOnly || o.frames == 1
                           ? "the last frame"
                           : "the average of " + std::to_string(o.frames) + " frames";
      // Mixed caustics: inverse-photon-map records per frame (mean over the measured frames).
      j["photon_records"] =
          stats.count("photon_records") ? stats["photon_records"] / totalFrames : 0.0;
      // The sphere-test variant and its list overflows (same traversal; summed over frames).
      j["photon_test"] = o.noMixed ? "none" : o.photonTest;
      j["photon_candidate_overflows"] =
          stats.count("photon_candidate_overflows") ? stats["photon_candidate_overflows"] : 0.0;
      j["warmup_frames"] = o.warmup;
      j["settings"] = {{"map_res", o.mapRes},
                       {"rays_per_texel", o.raysPerTexel},
                       {"max_depth", o.maxDepth},
                       {"observation_depth", o.observationDepth},
                       {"observation_budget", o.observationBudget},
                       {"reference", o.reference},
                       {"reference_depth", o.referenceDepth},
                       {"caustics", !o.noCaustics},
                       {"mixed_caustics", !o.noMixed},
                       {"photon_radius_scale", o.photonRadiusScale},
                       {"photon_test", o.photonTest},
                       {"photon_sort", o.photonSort},
                       {"gbuffer", o.gbuffer},
                       {"light_maps", o.lightMaps},
                       {"trace_only_baseline", o.traceOnlyBaseline},
                       {"seed", o.seed},
                       {"deterministic", o.deterministic},
                       {"camera", o.camera},
                       {"look_at", o.lookAt},
                       {"camera_path", o.cameraPath.string()},
                       {"orbit", o.orbit},
                       {"denoise", o.denoise},
                       {"denoise_iterations", o.denoiser.atrousIterations},
                       {"denoise_wide_iterations", o.denoiser.atrousWideIterations},
                       {"denoise_history", o.denoiser.maxHistory},
                       {"denoise_clamp", o.denoiser.clampSigma}};
      // The light the image had (package values after the command line's overrides).
      const formats::EnvironmentRecord& env = gpuScene.package().environment;
      j["environment"] = {{"color", env.color},
                          {"intensity", env.intensity},
                          {"image", env.image},
                          {"ambient", env.ambient}};
      j["area_lights"] = std::count_if(
          gpuScene.package().lights.begin(), gpuScene.package().lights.end(),
          [](const formats::LightRecord& l) { return l.type == formats::LightType::Area; });
      j["command"] = o.command;
      j["lights_traced"] =
          stats.count("lights_traced") ? stats["lights_traced"] / totalFrames : 0.0;
      j["lights_skipped"] =
          stats.count("lights_skipped") ? stats["lights_skipped"] / totalFrames : 0.0;
      j["stats"] = stats;      // every pass counter, summed over the frames
      j["frames"] = o.frames;  // per pose
      j["poses"] = poses.size();
      j["frames_total"] = totalFrames;
      nlohmann::json eyes = nlohmann::json::array();
      for (const Pose& p : poses)
        eyes.push_back({p.toWorld[3].x, p.toWorld[3].y, p.toWorld[3].z});
      j["pose_positions"] = eyes;
      nlohmann::json fovs = nlohmann::json::array();
      for (const Pose& p : poses)
        fovs.push_back(glm::degrees(p.yfov));
      j["pose_yfov_degrees"] = fovs;
      nlohmann::json outs = nlohmann::json::array();
      for (const fs::path& p : written)
        outs.push_back(p.string());
      j["outputs"] = outs;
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
  if (sequence) {
    std::fprintf(stderr, "caustics-render: wrote %zu images %s ... %s (%ux%u, %u frame%s each)\n",
                 poses.size(), numbered(o.out, 0, true).string().c_str(),
                 numbered(o.out, uint32_t(poses.size() - 1), true).string().c_str(), w, h, o.frames,
                 o.frames == 1 ? "" : "s");
  } else {
    std::fprintf(stderr, "caustics-render: wrote %s (%ux%u, %u frame%s)\n", o.out.string().c_str(),
                 w, h, o.frames, o.frames == 1 ? "" : "s");
  }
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
  auto* lookAt =
      app.add_option("--look-at", o.lookAt, "ex,ey,ez,tx,ty,tz,fov_degrees")->excludes(cam);
  auto* path = app.add_option("--camera-path", o.cameraPath,
                              "JSON camera path: one image per pose, IMG_0000.png ... "
                              "(docs/runtime.md)");
  path->excludes(cam)->excludes(lookAt);
  app.add_option("--orbit", o.orbit,
                 "N poses on a full circle about the vertical axis through the --look-at target "
                 "or the scene's centre, starting at the chosen camera: IMG_0000.png ...")
      ->excludes(path)
      ->check(CLI::Range(1u, 4096u));
  app.add_option("--frames", o.frames, "frames averaged (and timed) per image");
  app.add_option("--warmup", o.warmup, "frames rendered first, neither timed nor averaged");
  app.add_flag("--trace-only-baseline", o.traceOnlyBaseline,
               "also run caustic_trace_only (caustic_trace's first-segment rays, trace only)");
  app.add_option("--rays-per-texel", o.raysPerTexel, "caustic rays per light-map texel");
  app.add_option("--max-depth", o.maxDepth, "specular events of a caustic (light/photon) path");
  app.add_option("--observation-depth", o.observationDepth,
                 "specular events of an observation (camera) path, default 8");
  app.add_option("--observation-budget", o.observationBudget,
                 "segments a pixel's observation splits may spend (default " +
                     std::to_string(shader::kObservationRayBudget) +
                     "); past it branches continue as single paths: cheaper, noisier")
      ->check(CLI::Range(1u, 256u));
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
  app.add_option("--photon-sort", o.photonSort,
                 "Morton-sort the photon spheres before their BLAS builds: auto (default: on CPU "
                 "devices, whose BVH builder keeps the input order), on, or off (scatter order)")
      ->check(CLI::IsMember({"auto", "on", "off"}));
  app.add_option("--gbuffer", o.gbuffer,
                 "how the G-buffer finds the camera's surfaces: raster (default) or ray (one "
                 "primary ray per pixel: the same texels; faster on GPUs with little raster "
                 "hardware, docs/bench/README.md)")
      ->check(CLI::IsMember({"raster", "ray"}));
  app.add_option("--light-maps", o.lightMaps,
                 "which light-view texels get caustic rays: raster (default: the rasterized "
                 "visibility map's specular texels) or off (every texel of a view with rays, no "
                 "map pass: faster on GPUs with little raster hardware, docs/bench/README.md)")
      ->check(CLI::IsMember({"raster", "off"}));
  app.add_option("--seed", o.seed, "random seed (same seed: identical image with --deterministic)");
  app.add_flag("--deterministic", o.deterministic,
               "fixed-point caustic accumulation: bit-identical output for a seed");
  app.add_flag("--denoise", o.denoise,
               "denoise the caustic layers (temporal accumulation + a-trous; docs/runtime.md)");
  app.add_option("--denoise-iterations", o.denoiser.atrousIterations,
                 "a-trous iterations (steps 1, 2, 4 ... px), 0..8");
  app.add_option("--denoise-wide-iterations", o.denoiser.atrousWideIterations,
                 "a-trous iterations that filter 5x5 (the rest 3x3: a third of the taps), 0..8");
  app.add_option("--denoise-history", o.denoiser.maxHistory, "frames of history, 1..1024");
  app.add_option("--denoise-clamp", o.denoiser.clampSigma,
                 "history clamp: this frame's value +- this many shot-noise std, [0, 64]");
  bool noTileSkip = false;
  app.add_flag("--denoise-no-tile-skip", noTileSkip,
               "filter every tile, even those with nothing within reach (same image; measures "
               "what the skip saves)");
  app.add_flag("--denoise-average", o.denoiseAverage,
               "with --denoise and --frames N: average the N denoised frames (default: write the "
               "last frame, the denoiser's output after N - 1 frames of history)");
  app.add_flag("--last-frame-only", o.lastFrameOnly,
               "write the last of --frames (no per-frame readback: benchmarks keep the GPU busy)");
  apps::addLightOptions(app, o.light);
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
  o.denoiser.skipInactiveTiles = !noTileSkip;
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
