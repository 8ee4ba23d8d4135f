// caustics-bench --out DIR [--quick] [--scenes DIR] [options]
// Issue 5 §3: parameter sweeps of the caustic passes (rays per texel, max specular depth, light
// count visible / out of view, map resolution, culled lights), each setting's GPU ms and its error
// against a reference image, and time-to-error Pareto plots with the reference's own curve.
// Issue 6 §3-4: the denoise sweep (rays per texel x {raw, denoised}, error at equal GPU time) and
// the flicker of raw, denoised and reference frames along a short orbit. Writes CSV + SVG into
// --out (docs/bench/README.md). Renders in-process with passes::Renderer.
//
// Scenes: DIR/<variant>/<stem>.gltf + .cbk (what scripts/device_bundle.sh stages); a variant that
// is missing there is generated and baked into OUT/scenes with caustics-scenegen and caustics-bake
// from --tools (default: this executable's folder). Exit codes: 0 ok, 1 failure, 2 bad command
// line.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "caustics/apps/light_options.h"
#include "caustics/image/image.h"
#include "caustics/metrics/flicker.h"
#include "caustics/metrics/metrics.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/instance.h"
#include "plot.h"
#include "shared/optics.h"

namespace fs = std::filesystem;
using namespace caustics;
using bench::num;

namespace {

// The least wall time of warm-up frames before a timed run when warm-up is on (the full sweep;
// --quick has none): the GPU clock ramps back from idle within about a second.
constexpr double kWarmupSeconds = 0.75;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The sweep: what --quick shrinks (lavapipe, 2 cores, < 2 minutes) vs the full H100 run.
struct Sweep {
  uint32_t width, height;
  uint32_t frames;     // frames accumulated per setting (its error is that of their mean)
  uint32_t refFrames;  // reference frames
  uint32_t warmup;
  uint32_t baseMap;                      // light-map resolution of every sweep but the map sweep
  float refRaysPerTexel;                 // the accumulation fallback's rays per texel
  std::vector<std::string> errorScenes;  // scenes with rpt/depth/map sweeps and a Pareto plot
  std::vector<float> rpt;
  std::vector<uint32_t> depth;
  std::vector<uint32_t> maps;
  std::vector<int> lights;    // atrium total light counts
  int culled = 0;             // extra culled lights
  uint32_t timingFrames = 0;  // frames per light/culled setting (timings only)
  uint64_t atriumTriangles = 0;
  // The denoise sweep (issue 6 §3): rays per texel x {raw, denoised} after denoiseFrames frames
  // of a static camera (the error is that of the last frame's image).
  std::vector<float> denoiseRpt;
  uint32_t denoiseFrames = 0;
  // Flicker (issue 6 §4): flickerPoses consecutive poses of an orbit of flickerOrbit poses (a
  // short arc), after flickerSettle frames at the first pose; the reference per pose is
  // flickerRefFrames frames of the reference settings.
  float flickerRpt = 0.5f;
  uint32_t flickerOrbit = 0, flickerPoses = 0, flickerSettle = 0, flickerRefFrames = 0;
};

Sweep quickSweep() {
  Sweep s;
  s.width = s.height = 96;
  s.frames = 4;
  s.refFrames = 32;
  s.warmup = 0;
  s.baseMap = 64;
  s.refRaysPerTexel = 8.0f;
  s.errorScenes = {"glass_sphere"};  // the atrium: lights and culled lights only
  s.rpt = {0.25f, 1.0f, 4.0f, 16.0f};
  s.depth = {1, 2, 3, 8};
  s.maps = {32, 64, 128};
  s.lights = {4, 8};
  s.culled = 8;
  s.timingFrames = 2;
  s.atriumTriangles = 20000;
  s.denoiseRpt = {0.25f, 0.5f, 1.0f, 2.0f, 4.0f};
  s.denoiseFrames = 8;
  s.flickerOrbit = 90;
  s.flickerPoses = 5;
  s.flickerSettle = 8;
  s.flickerRefFrames = 8;
  return s;
}

Sweep fullSweep() {
  Sweep s;
  s.width = 1920;
  s.height = 1080;
  s.frames = 16;
  s.refFrames = 256;
  s.warmup = 3;
  s.baseMap = 512;
  s.refRaysPerTexel = 16.0f;
  s.errorScenes = {"glass_sphere", "atrium", "pool"};
  s.rpt = {0.25f, 0.5f, 1.0f, 2.0f, 4.0f, 8.0f, 16.0f};
  s.depth = {1, 2, 3, 4, 8, 16};
  s.maps = {128, 256, 512, 1024, 2048};
  s.lights = {4, 8, 12, 16};
  s.culled = 12;
  s.timingFrames = 16;
  s.atriumTriangles = 120000;
  s.denoiseRpt = {0.25f, 0.5f, 1.0f, 2.0f, 4.0f};
  s.denoiseFrames = 32;  // NRD's history length
  s.flickerOrbit = 180;
  s.flickerPoses = 12;
  s.flickerSettle = 32;
  s.flickerRefFrames = 32;
  return s;
}

struct Options {
  fs::path out, scenes, tools;
  bool quick = false;
  std::string referenceMode = "auto";  // auto | reference | accumulation
  std::string only = ".*";
  int device = -1;
  bool validation = false;
  // Overrides (0: the sweep's).
  uint32_t width = 0, height = 0, frames = 0, refFrames = 0;
  double deadline = 0.0;        // seconds; 0: none. Settings not started by then are skipped.
  scene::LightOverrides light;  // --environment, --environment-intensity, --ambient
};

// The atrium's out-of-view camera of scripts/bench_gpu.sh: west end of the court, looking up
// through the open roof (the G-buffer is empty; every caustic deposit fails).
constexpr float kOutOfView[7] = {-5.0f, 1.7f, 0.0f, -5.0f, 50.0f, 0.0f, 20.0f};

struct SceneFiles {
  fs::path gltf, package;
};

// An equirectangular sky for the light-cost rows (docs/runtime.md, "Environment"): a horizon-to-
// zenith blue gradient, a dim ground, and a small bright sun (about 1 % of the texels, most of
// the power): what importance sampling is for.
void writeProceduralSky(const fs::path& path, uint32_t w, uint32_t h) {
  image::Image img;
  img.width = w;
  img.height = h;
  image::Layer l = image::makeLayer("", {"R", "G", "B"}, w, h);
  for (uint32_t y = 0; y < h; ++y) {
    for (uint32_t x = 0; x < w; ++x) {
      const glm::vec3 d = shader::equirectDirection({(x + 0.5f) / w, (y + 0.5f) / h});
      glm::vec3 c = d.y > 0.0f
                        ? glm::mix(glm::vec3(0.9f, 0.95f, 1.0f), glm::vec3(0.3f, 0.5f, 1.0f), d.y)
                        : glm::vec3(0.25f, 0.22f, 0.2f);
      if (glm::dot(d, glm::normalize(glm::vec3(0.4f, 0.8f, 0.3f))) > 0.995f) c = glm::vec3(400.0f);
      for (int k = 0; k < 3; ++k)
        l.pixels[(size_t(y) * w + x) * 3 + size_t(k)] = c[k];
    }
  }
  img.layers.push_back(std::move(l));
  image::writeExr(path, img);
}

// A scene's package with the command line's environment and ambient overrides applied.
formats::Package loadWithLight(const SceneFiles& files, const scene::LightOverrides& light) {
  formats::Package p = scene::loadPackage(files.gltf, files.package);
  scene::applyLightOverrides(p.environment, light);
  return p;
}

class SceneStore {
 public:
  SceneStore(const Options& o, const Sweep& s) : m_o(o), m_s(s) {}
  // variant: the folder name (glass_sphere, atrium, atrium_k8, atrium_c12, ...); stem: the
  // scene name; genArgs: caustics-scenegen options for a generated variant.
  SceneFiles get(const std::string& variant, const std::string& stem,
                 const std::vector<std::string>& genArgs) {
    if (!m_o.scenes.empty() && !m_o.quick) {
      const fs::path g = m_o.scenes / variant / (stem + ".gltf");
      const fs::path p = m_o.scenes / variant / (stem + ".cbk");
      if (fs::exists(g) && fs::exists(p)) return {g, p};
    }
    const fs::path dir = m_o.out / "scenes" / variant;
    const fs::path g = dir / (stem + ".gltf"), p = dir / (stem + ".cbk");
    if (fs::exists(g) && fs::exists(p)) return {g, p};
    const fs::path gen = m_o.tools / "caustics-scenegen", bake = m_o.tools / "caustics-bake";
    for (const fs::path& t : {gen, bake})
      if (!fs::exists(t)) {
        throw std::runtime_error("scene " + variant + ": not in --scenes '" + m_o.scenes.string() +
                                 "' and " + t.string() + " (to generate it) does not exist");
      }
    const fs::path tmp = m_o.out / "scenes" / (variant + ".tmp");
    fs::remove_all(tmp);
    std::string cmd = quote(gen) + " --out " + quote(tmp) + " --scene " + stem;
    if (stem == "atrium") cmd += " --atrium-triangles " + std::to_string(m_s.atriumTriangles);
    for (const std::string& a : genArgs)
      cmd += " " + a;
    shell(cmd + " >/dev/null");
    shell(quote(bake) + " " + quote(tmp / stem / (stem + ".gltf")) + " -o " +
          quote(tmp / stem / (stem + ".cbk")) + " --quiet --report " +
          quote(tmp / stem / "bake_report.json"));
    fs::remove_all(dir);
    fs::create_directories(dir.parent_path());
    fs::rename(tmp / stem, dir);
    fs::remove_all(tmp);
    return {g, p};
  }

 private:
  static std::string quote(const fs::path& p) { return "'" + p.string() + "'"; }
  static void shell(const std::string& cmd) {
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("failed: " + cmd);
  }
  const Options& m_o;
  const Sweep& m_s;
};

// A camera pose: camera -> world, vertical field of view (radians), znear (0: derived).
struct Pose {
  glm::mat4 toWorld{1.0f};
  float yfov = 0.8f, znear = 0.0f;
};

// caustics-render's choice: --look-at, else package camera 0, else the default framing.
Pose packagePose(const scene::GpuScene& s, const float* lookAt) {
  Pose p;
  if (lookAt) {
    p.toWorld = passes::lookAtCameraToWorld({lookAt[0], lookAt[1], lookAt[2]},
                                            {lookAt[3], lookAt[4], lookAt[5]});
    p.yfov = glm::radians(lookAt[6]);
  } else if (!s.package().cameras.empty()) {
    const formats::CameraRecord& c = s.package().cameras[0];
    p.toWorld = glm::make_mat4(c.transform.data());
    p.yfov = c.yfov;
    p.znear = c.znear;
  } else {
    p.toWorld = passes::framingCameraToWorld(s.boundsMin(), s.boundsMax(), p.yfov);
  }
  return p;
}

shader::GpuCamera poseCamera(const scene::GpuScene& s, uint32_t w, uint32_t h, const Pose& p) {
  return passes::makeSceneCamera(p.toWorld, p.yfov, p.znear, s.boundsMin(), s.boundsMax(), w, h);
}

shader::GpuCamera packageCamera(const scene::GpuScene& s, uint32_t w, uint32_t h,
                                const float* lookAt) {
  return poseCamera(s, w, h, packagePose(s, lookAt));
}

// caustics-render --orbit's pose i of n: `p` turned by 2 pi i / n about the vertical axis through
// the bounds' centre.
Pose orbitPose(const scene::GpuScene& s, const Pose& p, uint32_t i, uint32_t n) {
  const float a = 2.0f * std::numbers::pi_v<float> * float(i) / float(n);
  Pose q = p;
  q.toWorld = passes::orbitCameraToWorld(p.toWorld, 0.5f * (s.boundsMin() + s.boundsMax()), a);
  return q;
}

// The denoiser's passes (runtime/passes denoise): their ms count as caustic ms.
bool isDenoisePass(const std::string& n) {
  return n.find("denoise") != std::string::npos;
}

bool isCausticPass(const std::string& n) {
  return n == "light_maps" || n == "caustic_trace" || n == "photon_map" || n == "photon_spheres" ||
         n.find("reference") != std::string::npos || n.find("caustic") != std::string::npos ||
         n.find("photon") != std::string::npos || isDenoisePass(n);
}

// One setting's run: mean GPU ms per frame, counters per frame, the mean image (main RGB + the two
// caustic layers) and the caustic layer's running mean at frames 1, 2, 4, ... (for time-to-error).
struct RunResult {
  double causticMs = 0.0, totalMs = 0.0;
  std::map<std::string, double> passMs;  // mean GPU ms per frame of each pass
  std::map<std::string, double> stats;   // per frame
  std::vector<std::string> passes;
  image::Image image;
  std::vector<std::pair<uint32_t, image::Layer>> prefix;  // (frames, caustic layer mean)
  // The illumination layer's running mean at the same frames: the mixed layer's per-frame
  // estimate is heavy-tailed (camera-side variance at sharp foci seen through glass,
  // docs/results.md), so time-to-error is also given for the illumination layer alone.
  std::vector<std::pair<uint32_t, image::Layer>> prefixIllumination;
  image::Layer position;  // the last frame's G-buffer position
};

// A denoise run (FrameSettings::denoise, static camera): the raw and the denoised caustic layers
// of the last frame, and the mean GPU ms per frame of the caustic passes without / of the
// denoiser.
struct DenoiseRun {
  double rawMs = 0.0, denoiseMs = 0.0, totalMs = 0.0;
  image::Image raw, denoised;  // layers caustics_illumination, caustics_mixed
  // Frames 1, 2, 4, 8, ... (the frame a player sees, issue 14 §2): that frame's raw and denoised
  // caustics and the mean caustic radiance of the raw frames so far (the history's own).
  struct Snapshot {
    uint32_t frame;
    image::Image raw, denoised;
    // The mean of the raw frames 1..frame, per kFrameLayers entry.
    std::vector<double> rawRunningMean;
  };
  std::vector<Snapshot> snapshots;
};

// RGB of the first 3 of `stride` floats per pixel, not averaged.
image::Layer rgbOf(const std::string& name, const std::vector<float>& v, size_t stride, uint32_t w,
                   uint32_t h) {
  image::Layer l = image::makeLayer(name, {"R", "G", "B"}, w, h);
  for (size_t p = 0; p < size_t(w) * h; ++p)
    for (size_t k = 0; k < 3; ++k)
      l.pixels[p * 3 + k] = v[p * stride + k];
  return l;
}

// The layers frames.csv reports (issue 14 §2: per scene, layer and frame): both caustic layers
// summed (metrics::causticLayer), then each alone.
const char* const kFrameLayers[] = {"caustics", "caustics_illumination", "caustics_mixed"};

// Layer `name` of a causticImage, or the two summed for "caustics".
image::Layer frameLayer(const image::Image& img, const std::string& name) {
  return name == "caustics" ? metrics::causticLayer(img) : img.layer(name);
}

image::Image causticImage(image::Layer illum, image::Layer mixed, uint32_t w, uint32_t h) {
  illum.name = "caustics_illumination";
  mixed.name = "caustics_mixed";
  image::Image img{w, h, {}};
  img.layers.push_back(std::move(illum));
  img.layers.push_back(std::move(mixed));
  return img;
}

// The summed caustic layers of the renderer's last frame: raw (the accumulation buffers) or the
// denoiser's images.
image::Layer lastCaustics(passes::Renderer& r, bool denoised, uint32_t w, uint32_t h) {
  image::Layer a =
      denoised ? rgbOf("caustics", r.readImage(passes::res::kCausticsIlluminationDenoised), 4, w, h)
               : rgbOf("caustics", r.readCaustics(passes::res::kCausticsIllumination), 3, w, h);
  const image::Layer b = denoised
                             ? rgbOf("", r.readImage(passes::res::kCausticsMixedDenoised), 4, w, h)
                             : rgbOf("", r.readCaustics(passes::res::kCausticsMixed), 3, w, h);
  for (size_t i = 0; i < a.pixels.size(); ++i)
    a.pixels[i] += b.pixels[i];
  return a;
}

image::Layer positionLayer(passes::Renderer& r, uint32_t w, uint32_t h) {
  image::Layer l = image::makeLayer("position", {"X", "Y", "Z", "W"}, w, h);
  l.pixels = r.readImage(passes::res::kPosition);
  return l;
}

// Raw error at GPU time t: log-log interpolation of the raw (ms, rmse) curve (sorted by ms),
// extrapolated along its end segments outside it. 0 without a usable curve.
double errorAtTime(std::vector<std::pair<double, double>> curve, double t, bool& extrapolated) {
  std::sort(curve.begin(), curve.end());
  std::vector<std::pair<double, double>> c;
  for (const auto& [x, e] : curve)
    if (x > 0 && e > 0) c.emplace_back(std::log(x), std::log(e));
  extrapolated = true;
  if (c.size() < 2 || !(t > 0)) return 0.0;
  const double lt = std::log(t);
  size_t i = 0;
  while (i + 2 < c.size() && lt > c[i + 1].first)
    ++i;
  extrapolated = lt < c.front().first || lt > c.back().first;
  const double dx = c[i + 1].first - c[i].first;
  if (!(dx > 0)) return std::exp(c[i].second);
  return std::exp(c[i].second + (lt - c[i].first) / dx * (c[i + 1].second - c[i].second));
}

double stat(const RunResult& r, const std::string& key) {
  const auto it = r.stats.find(key);
  return it == r.stats.end() ? 0.0 : it->second;
}

image::Layer rgbLayer(const std::string& name, const std::vector<float>& sum, size_t stride,
                      uint32_t frames, uint32_t w, uint32_t h) {
  image::Layer l = image::makeLayer(name, {"R", "G", "B"}, w, h);
  for (size_t p = 0; p < size_t(w) * h; ++p)
    for (size_t k = 0; k < 3; ++k)
      l.pixels[p * 3 + k] = sum[p * stride + k] / float(frames);
  return l;
}

struct Bench {
  Options o;
  Sweep s;
  vk::Device* device = nullptr;
  std::string refModeUsed;

  // `frames` frames of a static camera, read back and averaged (the image, the running means
  // when keepPrefix), after `warmup` frames; without `images` no frame is read back. The GPU ms
  // are from s.timingFrames frames rendered back to back before the read-back ones: reading a
  // 1080p frame back between frames idles the GPU long enough for its clock to fall (docs/bench/
  // README.md), so timings taken between read-backs mix clock states.
  // Warm-up: `warmup` frames at frame index 0, and when warmup > 0 at least kWarmupSeconds of
  // back-to-back frames: after the seconds of host work of the previous setting (read-backs,
  // metrics) the clock has fallen and a few frames do not bring it back
  // (docs/bench/h100-2026-12-22-c/NOTES.md). resetHistory: the denoiser starts from no history.
  static void warmUp(passes::Renderer& renderer, const shader::GpuCamera& camera, uint32_t warmup,
                     bool resetHistory) {
    const auto start = std::chrono::steady_clock::now();
    for (uint32_t f = 0;; ++f) {
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (f >= warmup && (warmup == 0 || seconds >= kWarmupSeconds)) break;
      shader::GpuCamera c = camera;
      c.frame = 0;
      renderer.renderFrame(c, 0);
      if (resetHistory) renderer.resetHistory();
    }
  }

  RunResult run(scene::GpuScene& scene, const passes::FrameSettings& fs_,
                const shader::GpuCamera& camera, uint32_t frames, uint32_t warmup,
                bool keepPrefix = false, bool images = true) {
    passes::Renderer renderer(*device, scene, fs_);
    warmUp(renderer, camera, warmup, false);
    RunResult r;
    const uint32_t timed = std::max(1u, images ? s.timingFrames : frames);
    for (uint32_t f = 0; f < timed; ++f) {
      shader::GpuCamera c = camera;
      c.frame = f;
      for (const vk::ScopeTime& t : renderer.renderFrame(c, f)) {
        r.totalMs += t.ms / timed;
        r.passMs[t.name] += t.ms / timed;
        if (isCausticPass(t.name)) r.causticMs += t.ms / timed;
      }
      for (const auto& [k, v] : renderer.stats())
        r.stats[k] += v / timed;
    }
    r.passes = renderer.lastPasses();
    if (!images) return r;
    r.stats.clear();
    std::vector<float> hdr, illum, mixed;
    const auto acc = [](std::vector<float>& sum, const std::vector<float>& v) {
      if (sum.empty()) sum.assign(v.size(), 0.0f);
      for (size_t i = 0; i < v.size(); ++i)
        sum[i] += v[i];
    };
    const uint32_t w = fs_.width, h = fs_.height;
    for (uint32_t f = 0; f < frames; ++f) {
      shader::GpuCamera c = camera;
      c.frame = f;
      renderer.renderFrame(c, f);
      for (const auto& [k, v] : renderer.stats())
        r.stats[k] += v / frames;
      acc(hdr, renderer.readImage(passes::res::kHdr));
      acc(illum, renderer.readCaustics(passes::res::kCausticsIllumination));
      acc(mixed, renderer.readCaustics(passes::res::kCausticsMixed));
      const uint32_t n = f + 1;
      if (keepPrefix && (n & (n - 1)) == 0 && n < frames) {
        image::Layer l = rgbLayer("caustics", illum, 3, n, w, h);
        r.prefixIllumination.emplace_back(n, l);
        const image::Layer m = rgbLayer("", mixed, 3, n, w, h);
        for (size_t i = 0; i < l.pixels.size(); ++i)
          l.pixels[i] += m.pixels[i];
        r.prefix.emplace_back(n, std::move(l));
      }
    }
    r.passes = renderer.lastPasses();
    r.position = positionLayer(renderer, w, h);
    r.image.width = w;
    r.image.height = h;
    r.image.layers.push_back(rgbLayer("", hdr, 4, frames, w, h));
    r.image.layers.push_back(rgbLayer("caustics_illumination", illum, 3, frames, w, h));
    r.image.layers.push_back(rgbLayer("caustics_mixed", mixed, 3, frames, w, h));
    return r;
  }

  // `frames` frames of a static camera with the denoiser on; the last frame's raw and denoised
  // caustics. Throws naming the image when the renderer has no denoise pass.
  // snapshots: also keep frames 1, 2, 4, ... (DenoiseRun::snapshots; read back between frames).
  DenoiseRun runDenoise(scene::GpuScene& scene, passes::FrameSettings f,
                        const shader::GpuCamera& camera, uint32_t frames, uint32_t warmup,
                        bool snapshots = false) {
    f.denoise = true;
    passes::Renderer renderer(*device, scene, f);
    requireDenoiser(renderer);
    warmUp(renderer, camera, warmup, true);
    DenoiseRun d;
    const uint32_t w = f.width, h = f.height;
    auto rawNow = [&] {
      return causticImage(
          rgbOf("", renderer.readCaustics(passes::res::kCausticsIllumination), 3, w, h),
          rgbOf("", renderer.readCaustics(passes::res::kCausticsMixed), 3, w, h), w, h);
    };
    auto denoisedNow = [&] {
      return causticImage(
          rgbOf("", renderer.readImage(passes::res::kCausticsIlluminationDenoised), 4, w, h),
          rgbOf("", renderer.readImage(passes::res::kCausticsMixedDenoised), 4, w, h), w, h);
    };
    std::vector<double> rawMeanSum(std::size(kFrameLayers), 0.0);
    auto addMeans = [&](const image::Image& raw) {
      for (size_t l = 0; l < rawMeanSum.size(); ++l)
        rawMeanSum[l] += metrics::meanValue(frameLayer(raw, kFrameLayers[l]).pixels);
    };
    auto meansOver = [&](uint32_t n) {
      std::vector<double> m = rawMeanSum;
      for (double& v : m)
        v /= n;
      return m;
    };
    for (uint32_t k = 0; k < frames; ++k) {
      shader::GpuCamera c = camera;
      c.frame = k;
      for (const vk::ScopeTime& t : renderer.renderFrame(c, k)) {
        d.totalMs += t.ms / frames;
        if (isDenoisePass(t.name)) {
          d.denoiseMs += t.ms / frames;
        } else if (isCausticPass(t.name)) {
          d.rawMs += t.ms / frames;
        }
      }
      // The snapshots read back between frames (not timed: the passes' GPU ms are per frame).
      // The last frame is read once, below.
      const uint32_t n = k + 1;
      if (!snapshots || n == frames) continue;
      image::Image raw = rawNow();
      addMeans(raw);
      if ((n & (n - 1)) == 0)
        d.snapshots.push_back({n, std::move(raw), denoisedNow(), meansOver(n)});
    }
    d.raw = rawNow();
    d.denoised = denoisedNow();
    if (snapshots) {
      addMeans(d.raw);
      d.snapshots.push_back({frames, d.raw, d.denoised, meansOver(frames)});
    }
    return d;
  }

  static void requireDenoiser(passes::Renderer& r) {
    for (const char* name :
         {passes::res::kCausticsIlluminationDenoised, passes::res::kCausticsMixedDenoised}) {
      if (!r.resources().has(name)) {
        throw std::runtime_error("denoise: the renderer registered no image '" + std::string(name) +
                                 "' (no denoise pass in this build?)");
      }
    }
  }

  // The settings the reference of `mode` (reference() chose it) renders with.
  passes::FrameSettings referenceSettings(const std::string& mode) const {
    passes::FrameSettings f = base();
    f.maxDepth = 16;
    if (mode == "reference") {
      f.reference = true;
      f.referenceMaxDepth = 16;
    } else {
      f.raysPerTexel = s.refRaysPerTexel;
    }
    return f;
  }

  passes::FrameSettings base() const {
    passes::FrameSettings f;
    f.width = s.width;
    f.height = s.height;
    f.raysPerTexel = 1.0f;
    f.maxDepth = 3;
    f.mapResolution = s.baseMap;
    return f;
  }

  // The reference: FrameSettings::reference when the renderer has it (its probe frame traced
  // visibility rays to the camera); else (mode auto before reference mode existed, or mode
  // accumulation) a long real-time accumulation at refRaysPerTexel, depth 16, the base map
  // resolution.
  RunResult reference(scene::GpuScene& scene, const shader::GpuCamera& cam, std::string& mode) {
    if (o.referenceMode != "accumulation") {
      passes::FrameSettings f = base();
      f.reference = true;
      f.referenceMaxDepth = 16;
      f.maxDepth = 16;
      // One probe frame first: a renderer without reference mode runs its real-time passes.
      const RunResult probe = run(scene, f, cam, 1, 0);
      // Reference mode connects light paths to the camera (caustic_trace's visibility_rays); a
      // pass named "reference" would count too.
      const bool ran =
          stat(probe, "visibility_rays") > 0.0 ||
          std::any_of(probe.passes.begin(), probe.passes.end(), [](const std::string& n) {
            return n.find("reference") != std::string::npos;
          });
      if (ran) {
        mode = "reference";
        return run(scene, f, cam, s.refFrames, 0, true);
      }
      if (o.referenceMode == "reference") {
        throw std::runtime_error("--reference-mode reference: the renderer ran no reference pass");
      }
    }
    passes::FrameSettings f = base();
    f.raysPerTexel = s.refRaysPerTexel;
    f.maxDepth = 16;
    mode = "accumulation(rpt=" + num(s.refRaysPerTexel) + ";depth=16;map=" + num(s.baseMap) + ")";
    return run(scene, f, cam, s.refFrames, 0, true);
  }
};

// Reference time at a given error: log-log interpolation of the reference's (time, rmse) curve,
// extrapolated with its fitted power law outside it. Returns 0 without a usable curve.
double refTimeAtError(const std::vector<std::pair<double, double>>& curve, double err,
                      bool& extrapolated) {
  std::vector<std::pair<double, double>> c;
  for (const auto& [t, e] : curve)
    if (t > 0 && e > 0) c.emplace_back(std::log(t), std::log(e));
  extrapolated = true;
  if (c.size() < 2 || !(err > 0)) return 0.0;
  const double le = std::log(err);
  for (size_t i = 0; i + 1 < c.size(); ++i) {
    const double e0 = c[i].second, e1 = c[i + 1].second;
    if ((le <= e0 && le >= e1) || (le >= e0 && le <= e1)) {
      if (e0 == e1) return std::exp(c[i].first);
      extrapolated = false;
      const double a = (le - e0) / (e1 - e0);
      return std::exp(c[i].first + a * (c[i + 1].first - c[i].first));
    }
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;  // least squares log e = a + b log t
  for (const auto& [x, y] : c) {
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
  }
  const double n = double(c.size());
  const double b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double a = (sy - b * sx) / n;
  if (!(b < 0)) return 0.0;
  return std::exp((le - a) / b);
}

// One time-to-error comparison against the reference (the caustic layers' sum, or the
// illumination layer alone): the reference's own curve, each setting's running error, the CSV
// rows (`csv`: scene, series, frames, time_ms, error, reference time at equal error, speed-up,
// extrapolated, reference mode) and the Pareto plot's series.
struct ParetoLayer {
  bench::Csv& csv;
  std::string scene, mode;
  std::vector<std::pair<double, double>> refCurve;  // (time ms, RMSE)
  std::map<std::string, bench::Series> sweeps;      // one scatter series per sweep

  // The reference's own time-to-error: the mean of its first n frames against all R frames
  // (n <= R/8, so the shared frames bias the error low by at most sqrt(1 - 1/8), ~6%).
  void addReference(const std::vector<std::pair<uint32_t, image::Layer>>& prefix,
                    const image::Layer& all, uint32_t refFrames, double frameMs) {
    for (const auto& [n, layer] : prefix) {
      if (n > refFrames / 8) continue;
      const double t = double(n) * frameMs, e = metrics::compare(layer, all).rmse;
      refCurve.emplace_back(t, e);
      csv.add({scene, "reference", num(n), num(t), num(e), num(t), "1", "0", mode});
    }
  }
  // A CSV row at (t, e), with the reference's time at error e.
  void addPoint(const std::string& label, uint32_t frames, double t, double e) {
    bool extra = true;
    const double rt = refTimeAtError(refCurve, e, extra);
    csv.add({scene, label, num(frames), num(t), num(e), rt > 0 ? num(rt) : "",
             rt > 0 ? num(rt / t) : "", extra ? "1" : "0", mode});
  }
  // A setting's running mean after n frames (`prefix`, against `all` of the reference) and its
  // error after all `frames` frames; the last point goes on the sweep's series.
  void addSetting(const std::string& sweep, const std::string& label,
                  const std::vector<std::pair<uint32_t, image::Layer>>& prefix,
                  const image::Layer& all, uint32_t frames, double finalError, double frameMs) {
    std::vector<std::pair<uint32_t, double>> curve;
    for (const auto& [n, layer] : prefix)
      curve.emplace_back(n, metrics::compare(layer, all).rmse);
    curve.emplace_back(frames, finalError);
    bench::Series& ser = sweeps[sweep];
    ser.name = sweep + " (" + num(frames) + " frames)";
    ser.line = false;
    for (const auto& [n, e] : curve) {
      addPoint(label, n, double(n) * frameMs, e);
      if (n == frames) {
        ser.x.push_back(double(n) * frameMs);
        ser.y.push_back(e);
      }
    }
  }
  // The Pareto plot: the reference's curve (dashed), then the sweeps, then `extra` series.
  bench::Plot plot(const std::string& title, const std::string& yLabel,
                   const std::vector<bench::Series>& extra = {}) const {
    bench::Plot p{scene + ": " + title, "GPU time ms", yLabel, true, true, {}};
    bench::Series ref{"reference " + mode.substr(0, mode.find('(')), {}, {}, true, true, true};
    for (const auto& [t, e] : refCurve) {
      ref.x.push_back(t);
      ref.y.push_back(e);
    }
    p.series.push_back(ref);
    for (const auto& [k, ser] : sweeps)
      p.series.push_back(ser);
    for (const bench::Series& ser : extra)
      if (!ser.x.empty()) p.series.push_back(ser);
    return p;
  }
};

int runBench(Options& o) {
  if (o.referenceMode != "auto" && o.referenceMode != "reference" &&
      o.referenceMode != "accumulation") {
    throw UsageError("--reference-mode must be auto, reference or accumulation");
  }
  Bench b;
  b.o = o;
  b.s = o.quick ? quickSweep() : fullSweep();
  if (o.width) b.s.width = o.width;
  if (o.height) b.s.height = o.height;
  if (o.frames) b.s.frames = o.frames;
  if (o.refFrames) b.s.refFrames = o.refFrames;
  if (b.s.width > 8192 || b.s.height > 8192) throw UsageError("--width/--height must be <= 8192");
  if (b.s.frames == 0 || b.s.frames > 4096) throw UsageError("--frames must be in [1, 4096]");
  if (b.s.refFrames > 65536) throw UsageError("--ref-frames must be <= 65536");
  if (b.s.width == 0 || b.s.height == 0) throw UsageError("--width/--height must be >= 1");
  if (o.deadline < 0.0) throw UsageError("--deadline must be >= 0");
  if (b.s.refFrames < 8) throw UsageError("--ref-frames must be >= 8 (its own curve needs 1..R/8)");
  const std::regex only(o.only);
  const auto want = [&](const std::string& n) { return std::regex_search(n, only); };
  fs::create_directories(o.out);
  SceneStore store(o, b.s);
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> skipped;  // what the deadline cut (named in summary.json)
  const auto pastDeadline = [&] {
    return o.deadline > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
               o.deadline;
  };

  vk::InstanceDesc id;
  id.appName = "caustics-bench";
  id.validation = o.validation;
  vk::Instance instance(id);
  vk::DeviceDesc dd;
  dd.deviceIndex = o.device;
  vk::Device device(instance, dd);
  b.device = &device;
  const std::string deviceName = device.caps().name;

  const std::vector<std::string> hdr = {"scene",
                                        "sweep",
                                        "rays_per_texel",
                                        "max_depth",
                                        "map_res",
                                        "frames",
                                        "caustic_ms",
                                        "total_ms",
                                        "rays_per_frame",
                                        "lights_traced",
                                        "caustic_rmse",
                                        "caustic_rel_mse",
                                        "caustic_psnr",
                                        "caustic_mean_rel_error",
                                        "illumination_rmse",
                                        "mixed_rmse",
                                        "image_rmse",
                                        "image_rel_mse",
                                        "image_psnr",
                                        "reference_mode",
                                        "device"};
  bench::Csv settingsCsv(hdr);
  bench::Csv paretoCsv({"scene", "series", "frames", "time_ms", "caustic_rmse",
                        "reference_time_ms_at_equal_error", "speedup_at_equal_error",
                        "extrapolated", "reference_mode"});
  // The same for the illumination layer alone (RunResult::prefixIllumination).
  bench::Csv paretoIllumCsv({"scene", "series", "frames", "time_ms", "illumination_rmse",
                             "reference_time_ms_at_equal_error", "speedup_at_equal_error",
                             "extrapolated", "reference_mode"});
  struct Point {
    std::string scene, sweep;
    double x, ms, err;
  };
  // The denoise sweep and the flicker rows (docs/bench/README.md).
  bench::Csv denoiseCsv({"scene", "rays_per_texel", "variant", "frames", "gpu_ms", "denoise_ms",
                         "total_ms", "caustic_rmse", "caustic_rel_mse", "caustic_psnr",
                         "illumination_rmse", "mixed_rmse", "raw_rmse_at_equal_gpu_ms",
                         "rmse_over_raw_at_equal_gpu_ms", "extrapolated", "reference_mode",
                         "device"});
  bench::Csv denoiseSummaryCsv({"scene", "comparison", "denoised_gpu_ms", "raw_rmse",
                                "denoised_rmse", "denoised_over_raw", "extrapolated", "device"});
  // The frame a player sees (issue 14 §2): frames 1, 2, 4, ... of the denoise run at 0.5 rays
  // per texel against the reference, per layer (kFrameLayers: both caustic layers summed, then
  // each); rules_hold: denoised RMSE and relMSE <= raw, flux within
  // 2 % of the raw frames' mean, p99 within 10 % of the reference's.
  bench::Csv framesCsv({"scene", "rays_per_texel", "frame", "layer", "raw_rmse", "denoised_rmse",
                        "raw_rel_mse", "denoised_rel_mse", "flux_ratio", "peak_ratio", "rules_hold",
                        "reference_mode", "device"});
  bench::Csv flickerCsv({"scene", "series", "poses", "degrees_per_pose", "frames_per_pose",
                         "rays_per_texel", "flicker_luminance", "flicker_rgb", "mean_luminance",
                         "relative_flicker", "valid_share", "over_reference", "ms_per_frame",
                         "reference_mode", "device"});
  std::vector<Point> points;
  nlohmann::json summary;
  summary["device"] = deviceName;
  summary["quick"] = o.quick;
  summary["width"] = b.s.width;
  summary["height"] = b.s.height;
  summary["frames"] = b.s.frames;
  summary["reference_frames"] = b.s.refFrames;
  summary["light_overrides"] = {
      {"environment", o.light.environment.value_or("")},
      {"environment_intensity", o.light.environmentIntensity.value_or(-1.0f)},
      {"ambient", o.light.ambient.value_or(-1.0f)}};

  for (const std::string& sceneName : b.s.errorScenes) {
    if (!want(sceneName)) continue;
    if (pastDeadline()) {
      skipped.push_back(sceneName);
      continue;
    }
    const SceneFiles files = store.get(sceneName, sceneName, {});
    scene::GpuScene scene(device, loadWithLight(files, o.light), files.gltf);
    const shader::GpuCamera cam = packageCamera(scene, b.s.width, b.s.height, nullptr);
    std::string mode;
    const RunResult ref = b.reference(scene, cam, mode);
    b.refModeUsed = mode;
    summary["reference_mode"][sceneName] = mode;
    image::writeExr(o.out / (sceneName + "_reference.exr"), ref.image);
    image::writePng(o.out / (sceneName + "_reference.png"), b.s.width, b.s.height,
                    ref.image.layers[0]);
    image::writePng(o.out / (sceneName + "_reference_caustics.png"), b.s.width, b.s.height,
                    metrics::causticLayer(ref.image));
    const image::Layer refCaustic = metrics::causticLayer(ref.image);
    const image::Layer* refIllum = ref.image.find("caustics_illumination");
    ParetoLayer pareto{paretoCsv, sceneName, mode, {}, {}};
    ParetoLayer paretoIllum{paretoIllumCsv, sceneName, mode, {}, {}};
    pareto.addReference(ref.prefix, refCaustic, b.s.refFrames, ref.totalMs);
    if (refIllum) {
      paretoIllum.addReference(ref.prefixIllumination, *refIllum, b.s.refFrames, ref.totalMs);
    }

    struct Setting {
      std::string sweep;
      float rpt;
      uint32_t depth, map;
    };
    std::vector<Setting> settings;
    for (float r : b.s.rpt)
      settings.push_back({"rays_per_texel", r, 3, b.s.baseMap});
    for (uint32_t d : b.s.depth)
      settings.push_back({"max_depth", 1.0f, d, b.s.baseMap});
    for (uint32_t m : b.s.maps)
      settings.push_back({"map_res", 1.0f, 3, m});
    for (const Setting& st : settings) {
      if (pastDeadline()) {
        skipped.push_back(sceneName + " " + st.sweep);
        continue;
      }
      passes::FrameSettings f = b.base();
      f.raysPerTexel = st.rpt;
      f.maxDepth = st.depth;
      f.mapResolution = st.map;
      // Seeds differ from the reference's so their noise is independent.
      f.seed = 1000u + uint32_t(&st - settings.data());
      RunResult r = b.run(scene, f, cam, b.s.frames, b.s.warmup, true);
      const metrics::Metrics mc = metrics::compareCaustics(r.image, ref.image);
      const metrics::Metrics mi = metrics::compareLayer(r.image, ref.image, "");
      // Per layer: the mixed layer's per-frame sum is heavy-tailed (photon-sphere fireflies), so
      // its RMSE converges erratically; the illumination layer's shows the 1/sqrt(N) law.
      const metrics::Metrics mIllum =
          metrics::compareLayer(r.image, ref.image, "caustics_illumination");
      const metrics::Metrics mMixed = metrics::compareLayer(r.image, ref.image, "caustics_mixed");
      settingsCsv.add({sceneName,
                       st.sweep,
                       num(st.rpt),
                       num(st.depth),
                       num(st.map),
                       num(b.s.frames),
                       num(r.causticMs),
                       num(r.totalMs),
                       num(stat(r, "rays_traced")),
                       num(stat(r, "lights_traced")),
                       num(mc.rmse),
                       num(mc.relMse),
                       num(mc.psnr),
                       num(mc.meanRelError),
                       num(mIllum.rmse),
                       num(mMixed.rmse),
                       num(mi.rmse),
                       num(mi.relMse),
                       num(mi.psnr),
                       mode,
                       deviceName});
      const double x = st.sweep == "rays_per_texel" ? st.rpt
                       : st.sweep == "max_depth"    ? st.depth
                                                    : st.map;
      points.push_back({sceneName, st.sweep, x, r.causticMs, mc.rmse});
      // Time to error of this setting: its running mean after n frames (the last = all frames).
      const std::string label = st.sweep == "rays_per_texel" ? "rpt=" + num(st.rpt)
                                : st.sweep == "max_depth"    ? "depth=" + num(st.depth)
                                                             : "map=" + num(st.map);
      pareto.addSetting(st.sweep, label, r.prefix, refCaustic, b.s.frames, mc.rmse, r.totalMs);
      if (refIllum) {
        paretoIllum.addSetting(st.sweep, label, r.prefixIllumination, *refIllum, b.s.frames,
                               mIllum.rmse, r.totalMs);
      }
      std::fprintf(stderr,
                   "caustics-bench: %s %s: caustic %.3f ms, total %.3f ms, rays %.0f, "
                   "caustic RMSE %.4g (%.0f s)\n",
                   sceneName.c_str(), label.c_str(), r.causticMs, r.totalMs, stat(r, "rays_traced"),
                   mc.rmse,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    // The denoise sweep (issue 6 §3): one run per rays-per-texel setting with the denoiser on
    // gives both the raw and the denoised last frame (the same samples); raw GPU ms = the caustic
    // passes, denoised = + the denoiser's passes.
    bench::Series denoisedPareto{
        "denoised (last of " + num(b.s.denoiseFrames) + " frames)", {}, {}, true, true, false};
    if (want("denoise") && !b.s.denoiseRpt.empty()) {
      struct Row {
        float rpt;
        bool denoised;
        double ms, denoiseMs, totalMs;
        metrics::Metrics mc, mIllum, mMixed;
      };
      std::vector<Row> rows;
      for (float rpt : b.s.denoiseRpt) {
        if (pastDeadline()) {
          skipped.push_back(sceneName + " denoise rpt=" + num(rpt));
          continue;
        }
        passes::FrameSettings f = b.base();
        f.raysPerTexel = rpt;
        f.seed = 3000u + uint32_t(rows.size());
        // At 0.5 rays per texel (the paper's filtered setting) also frames 1, 2, 4, ...: the frame
        // a player sees (issue 14 §2), in frames.csv.
        const bool frameRows = rpt == 0.5f;
        const DenoiseRun d = b.runDenoise(scene, f, cam, b.s.denoiseFrames, b.s.warmup, frameRows);
        if (frameRows) {
          bench::Plot pf{sceneName + ": caustic RMSE by frame (0.5 rays per texel, still camera)",
                         "frame",
                         "caustic RMSE",
                         true,
                         true,
                         {}};
          bench::Series sr{"raw frame", {}, {}, true, true, true}, sd{"denoised", {}, {}};
          for (size_t l = 0; l < std::size(kFrameLayers); ++l) {
            const std::string layer = kFrameLayers[l];
            const image::Layer refLayer = frameLayer(ref.image, layer);
            const double refP99 =
                metrics::litLuminanceQuantile(refLayer.pixels, refLayer.pixels, 0.99);
            for (const DenoiseRun::Snapshot& snap : d.snapshots) {
              const image::Layer raw = frameLayer(snap.raw, layer);
              const image::Layer den = frameLayer(snap.denoised, layer);
              const metrics::Metrics mr = metrics::compare(raw, refLayer);
              const metrics::Metrics md = metrics::compare(den, refLayer);
              const double rawMean = snap.rawRunningMean.at(l);
              const double denMean = metrics::meanValue(den.pixels);
              // A layer with no light in the raw frames keeps none: flux 1 (0 over 0).
              const double flux = rawMean > 0 ? denMean / rawMean : (denMean == 0 ? 1.0 : 1e9);
              const double peak =
                  refP99 > 0
                      ? metrics::litLuminanceQuantile(den.pixels, refLayer.pixels, 0.99) / refP99
                      : 1.0;
              framesCsv.add({sceneName, num(rpt), num(snap.frame), layer, num(mr.rmse),
                             num(md.rmse), num(mr.relMse), num(md.relMse), num(flux), num(peak),
                             md.rmse <= mr.rmse && md.relMse <= mr.relMse &&
                                     std::abs(flux - 1) <= 0.02 && std::abs(peak - 1) <= 0.1
                                 ? "1"
                                 : "0",
                             mode, deviceName});
              if (l != 0) continue;  // the plot: both layers summed
              sr.x.push_back(snap.frame);
              sr.y.push_back(mr.rmse);
              sd.x.push_back(snap.frame);
              sd.y.push_back(md.rmse);
            }
          }
          pf.series = {sr, sd};
          bench::writeText(o.out / ("frames_" + sceneName + ".svg"), bench::svgText(pf));
          bench::writeText(o.out / "frames.csv", framesCsv.text());
        }
        for (bool den : {false, true}) {
          const image::Image& img = den ? d.denoised : d.raw;
          rows.push_back({rpt, den, den ? d.rawMs + d.denoiseMs : d.rawMs, d.denoiseMs, d.totalMs,
                          metrics::compareCaustics(img, ref.image),
                          metrics::compareLayer(img, ref.image, "caustics_illumination"),
                          metrics::compareLayer(img, ref.image, "caustics_mixed")});
        }
        std::fprintf(stderr,
                     "caustics-bench: %s denoise rpt=%s: raw %.3f ms RMSE %.4g, denoised +%.3f ms "
                     "RMSE %.4g (%.0f s)\n",
                     sceneName.c_str(), num(rpt).c_str(), d.rawMs, rows[rows.size() - 2].mc.rmse,
                     d.denoiseMs, rows.back().mc.rmse,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        // The 0.5 rays-per-texel images, to look at beside the reference.
        if (rpt == 0.5f) {
          image::writePng(o.out / (sceneName + "_raw_rpt0.5.png"), b.s.width, b.s.height,
                          metrics::causticLayer(d.raw));
          image::writePng(o.out / (sceneName + "_denoised_rpt0.5.png"), b.s.width, b.s.height,
                          metrics::causticLayer(d.denoised));
          image::Image both = d.denoised;
          for (image::Layer l : d.raw.layers) {
            l.name += "_raw";
            both.layers.push_back(std::move(l));
          }
          image::writeExr(o.out / (sceneName + "_denoise_rpt0.5.exr"), both);
        }
      }
      // Equal GPU time: the raw curve's error at each row's ms (log-log interpolated).
      std::vector<std::pair<double, double>> rawCurve;
      for (const Row& r : rows)
        if (!r.denoised) rawCurve.emplace_back(r.ms, r.mc.rmse);
      bench::Plot pe{
          sceneName + ": caustic error of the last frame (" + num(b.s.denoiseFrames) + " frames)",
          "rays per texel",
          "caustic RMSE",
          true,
          true,
          {}};
      bench::Plot pt{sceneName + ": error at equal GPU time",
                     "GPU ms per frame",
                     "caustic RMSE",
                     true,
                     true,
                     {}};
      for (bool den : {false, true}) {
        bench::Series se{den ? "denoised" : "raw", {}, {}, true, true, !den}, st = se;
        for (const Row& r : rows) {
          if (r.denoised != den) continue;
          bool extra = true;
          const double rawAtMs = errorAtTime(rawCurve, r.ms, extra);
          denoiseCsv.add(
              {sceneName, num(r.rpt), den ? "denoised" : "raw", num(b.s.denoiseFrames), num(r.ms),
               num(r.denoiseMs), num(r.totalMs), num(r.mc.rmse), num(r.mc.relMse), num(r.mc.psnr),
               num(r.mIllum.rmse), num(r.mMixed.rmse), rawAtMs > 0 ? num(rawAtMs) : "",
               rawAtMs > 0 ? num(r.mc.rmse / rawAtMs) : "", extra ? "1" : "0", mode, deviceName});
          se.x.push_back(r.rpt);
          se.y.push_back(r.mc.rmse);
          st.x.push_back(r.ms);
          st.y.push_back(r.mc.rmse);
          if (den) {
            // Time to error: the denoised frame used the GPU time of all its history frames.
            denoisedPareto.x.push_back(double(b.s.denoiseFrames) * r.totalMs);
            denoisedPareto.y.push_back(r.mc.rmse);
            pareto.addPoint("denoised rpt=" + num(r.rpt), b.s.denoiseFrames,
                            double(b.s.denoiseFrames) * r.totalMs, r.mc.rmse);
          }
        }
        pe.series.push_back(se);
        pt.series.push_back(st);
      }
      // The headline figures: at 0.5 rays per texel, and the denoised 0.5 rpt against raw at
      // its GPU time.
      for (size_t i = 0; i + 1 < rows.size(); i += 2) {
        if (rows[i].rpt != 0.5f) continue;
        const Row &raw = rows[i], &den = rows[i + 1];
        bool extra = true;
        const double rawAtMs = errorAtTime(rawCurve, den.ms, extra);
        nlohmann::json& js = summary["denoise"][sceneName];
        js["rays_per_texel"] = 0.5;
        js["frames"] = b.s.denoiseFrames;
        js["raw_rmse"] = raw.mc.rmse;
        js["denoised_rmse"] = den.mc.rmse;
        js["denoised_over_raw"] = den.mc.rmse / raw.mc.rmse;
        js["raw_ms"] = raw.ms;
        js["denoised_ms"] = den.ms;
        js["raw_rmse_at_denoised_ms"] = rawAtMs;
        js["raw_rmse_at_denoised_ms_extrapolated"] = extra;
        denoiseSummaryCsv.add({sceneName, "at_0.5_rpt", num(den.ms), num(raw.mc.rmse),
                               num(den.mc.rmse), num(den.mc.rmse / raw.mc.rmse), "0", deviceName});
        if (rawAtMs > 0) {
          denoiseSummaryCsv.add({sceneName, "equal_gpu_time", num(den.ms), num(rawAtMs),
                                 num(den.mc.rmse), num(den.mc.rmse / rawAtMs), extra ? "1" : "0",
                                 deviceName});
        }
      }
      bench::writeText(o.out / ("denoise_error_" + sceneName + ".svg"), bench::svgText(pe));
      bench::writeText(o.out / ("denoise_time_" + sceneName + ".svg"), bench::svgText(pt));
      bench::writeText(o.out / "denoise.csv", denoiseCsv.text());
      bench::writeText(o.out / "denoise_summary.csv", denoiseSummaryCsv.text());
    }

    // Flicker (issue 6 §4) along a short arc of an orbit: raw and denoised from one run (after
    // flickerSettle frames at the first pose, one frame per pose), the reference per pose (its
    // own seed: noise independent between poses).
    if (want("flicker") && b.s.flickerPoses >= 2 && !pastDeadline()) {
      const Pose p0 = packagePose(scene, nullptr);
      std::vector<shader::GpuCamera> cams;
      for (uint32_t i = 0; i < b.s.flickerPoses; ++i)
        cams.push_back(
            poseCamera(scene, b.s.width, b.s.height, orbitPose(scene, p0, i, b.s.flickerOrbit)));
      passes::FrameSettings f = b.base();
      f.raysPerTexel = b.s.flickerRpt;
      f.denoise = true;
      f.seed = 4000u;
      std::vector<metrics::FlickerFrame> raw, den, refFrames;
      double ms = 0.0, refMs = 0.0;  // GPU ms per frame: the raw/denoised run, the reference
      {
        passes::Renderer renderer(device, scene, f);
        Bench::requireDenoiser(renderer);
        uint32_t frame = 0;
        for (uint32_t k = 0; k < b.s.flickerSettle; ++k, ++frame) {
          shader::GpuCamera c = cams[0];
          c.frame = frame;
          renderer.renderFrame(c, frame);
        }
        for (const shader::GpuCamera& cam0 : cams) {
          shader::GpuCamera c = cam0;
          c.frame = frame;
          for (const vk::ScopeTime& t : renderer.renderFrame(c, frame))
            ms += t.ms / double(cams.size());
          ++frame;
          const image::Layer pos = positionLayer(renderer, b.s.width, b.s.height);
          raw.push_back({lastCaustics(renderer, false, b.s.width, b.s.height), pos, c.viewProj});
          den.push_back({lastCaustics(renderer, true, b.s.width, b.s.height), pos, c.viewProj});
        }
      }
      for (size_t i = 0; i < cams.size(); ++i) {
        passes::FrameSettings rf = b.referenceSettings(mode);
        rf.seed = 5000u + uint32_t(i);
        const RunResult r = b.run(scene, rf, cams[i], b.s.flickerRefFrames, 0);
        refMs += r.totalMs / double(cams.size());
        refFrames.push_back({metrics::causticLayer(r.image), r.position, cams[i].viewProj});
      }
      const metrics::FlickerResult fr = metrics::sequenceFlicker(raw, b.s.width, b.s.height),
                                   fd = metrics::sequenceFlicker(den, b.s.width, b.s.height),
                                   ff = metrics::sequenceFlicker(refFrames, b.s.width, b.s.height);
      const double degrees = 360.0 / double(b.s.flickerOrbit);
      for (const auto& [series, r] :
           {std::pair<std::string, const metrics::FlickerResult&>{"raw", fr},
            {"denoised", fd},
            {"reference", ff}}) {
        const double pixels = double(b.s.width) * b.s.height * double(r.pairs);
        flickerCsv.add(
            {sceneName, series, num(double(cams.size())), num(degrees),
             series == "reference" ? num(b.s.flickerRefFrames) : "1", num(b.s.flickerRpt),
             num(r.meanAbsLuminance), num(r.meanAbsRgb), num(r.meanLuminance),
             num(r.meanLuminance > 0 ? r.meanAbsLuminance / r.meanLuminance : 0.0),
             num(double(r.valid) / pixels), num(r.meanAbsLuminance / ff.meanAbsLuminance),
             num(series == "reference" ? refMs : ms), mode, deviceName});
        summary["flicker"][sceneName][series] = r.meanAbsLuminance;
      }
      summary["flicker"][sceneName]["raw_over_reference"] =
          fr.meanAbsLuminance / ff.meanAbsLuminance;
      summary["flicker"][sceneName]["denoised_over_reference"] =
          fd.meanAbsLuminance / ff.meanAbsLuminance;
      std::fprintf(stderr,
                   "caustics-bench: %s flicker (%zu poses, %.1f deg apart): raw %.4g, denoised "
                   "%.4g, reference %.4g (mean |dY| of the caustic layers; %.0f s)\n",
                   sceneName.c_str(), cams.size(), degrees, fr.meanAbsLuminance,
                   fd.meanAbsLuminance, ff.meanAbsLuminance,
                   std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      bench::writeText(o.out / "flicker.csv", flickerCsv.text());
    }

    bench::writeText(o.out / ("pareto_" + sceneName + ".svg"),
                     bench::svgText(pareto.plot("time to error (caustic layers)", "caustic RMSE",
                                                {denoisedPareto})));
    if (refIllum) {
      bench::writeText(o.out / ("pareto_" + sceneName + "_illumination.svg"),
                       bench::svgText(paretoIllum.plot("time to error (illumination caustics)",
                                                       "illumination RMSE")));
    }
    // After each scene, so a run stopped later keeps what it measured.
    bench::writeText(o.out / "settings.csv", settingsCsv.text());
    bench::writeText(o.out / "pareto.csv", paretoCsv.text());
    bench::writeText(o.out / "pareto_illumination.csv", paretoIllumCsv.text());
  }

  // Per-sweep plots: error and caustic ms against the swept value, one series per scene.
  const auto sweepPlots = [&](const std::string& sweep, const std::string& xLabel, bool logX) {
    bench::Plot pe{sweep + ": error vs the reference", xLabel, "caustic RMSE", logX, true, {}};
    bench::Plot pm{sweep + ": caustic GPU ms per frame", xLabel, "caustic ms", logX, false, {}};
    for (const std::string& sc : b.s.errorScenes) {
      bench::Series se{sc, {}, {}, true, true, false}, sm = se;
      for (const Point& p : points) {
        if (p.scene != sc || p.sweep != sweep) continue;
        se.x.push_back(p.x);
        se.y.push_back(p.err);
        sm.x.push_back(p.x);
        sm.y.push_back(p.ms);
      }
      if (se.x.empty()) continue;
      pe.series.push_back(se);
      pm.series.push_back(sm);
    }
    bench::writeText(o.out / (sweep + "_error.svg"), bench::svgText(pe));
    bench::writeText(o.out / (sweep + "_ms.svg"), bench::svgText(pm));
  };
  sweepPlots("rays_per_texel", "rays per texel", true);
  sweepPlots("max_depth", "max specular depth", true);
  sweepPlots("map_res", "light-map resolution", true);

  // Light count, visible and out of view (atrium, K lights: 4 fixed incl. one culled + K - 4).
  bench::Csv lightsCsv({"scene", "lights", "lights_traced", "view", "caustic_ms", "total_ms",
                        "rays_per_frame", "first_segment_rays_per_frame", "device"});
  bench::Plot lp{
      "atrium: caustic ms vs lights traced", "lights traced", "caustic ms", false, false, {}};
  bench::Series vis{"visible", {}, {}, true, true, false},
      oov{"out of view", {}, {}, true, true, true};
  const auto timeScene = [&](const SceneFiles& files, const float* lookAt) {
    scene::GpuScene scene(device, loadWithLight(files, o.light), files.gltf);
    passes::FrameSettings f = b.base();
    f.maxDepth = 1;  // the 1.3 / 1.05 ms anchor's setting (scripts/bench_gpu.sh vis_k / oov_k)
    const shader::GpuCamera cam = packageCamera(scene, b.s.width, b.s.height, lookAt);
    RunResult r = b.run(scene, f, cam, b.s.timingFrames, b.s.warmup, false, false);
    size_t culled = 0;
    for (const formats::LightRecord& l : scene.package().lights)
      culled += l.culled ? 1 : 0;
    return std::make_pair(r, std::make_pair(scene.package().lights.size(), culled));
  };
  if (want("lights")) {
    for (int k : b.s.lights) {
      if (pastDeadline()) {
        skipped.push_back("lights " + std::to_string(k));
        continue;
      }
      const std::string variant = k == 4 ? "atrium" : "atrium_k" + std::to_string(k);
      const SceneFiles files =
          store.get(variant, "atrium", {"--atrium-lights " + std::to_string(k)});
      for (bool inView : {true, false}) {
        const auto [r, counts] = timeScene(files, inView ? nullptr : kOutOfView);
        lightsCsv.add({variant, num(k), num(stat(r, "lights_traced")),
                       inView ? "visible" : "out_of_view", num(r.causticMs), num(r.totalMs),
                       num(stat(r, "rays_traced")), num(stat(r, "first_segment_rays")),
                       deviceName});
        (inView ? vis : oov).x.push_back(stat(r, "lights_traced"));
        (inView ? vis : oov).y.push_back(r.causticMs);
      }
    }
    lp.series = {vis, oov};
    bench::writeText(o.out / "lights.csv", lightsCsv.text());
    bench::writeText(o.out / "lights_ms.svg", bench::svgText(lp));
  }

  // Culled-light savings: the atrium with C extra lights in the closed side room vs without.
  if (want("culled")) {
    bench::Csv culledCsv({"scene", "extra_culled_lights", "lights", "lights_culled_by_bake",
                          "lights_traced", "caustic_ms", "total_ms", "rays_per_frame",
                          "first_segment_rays_per_frame", "device"});
    bench::Plot cp{"atrium: culled lights", "extra culled lights", "caustic ms", false, false, {}};
    bench::Series cs{"caustic ms", {}, {}, true, true, false};
    for (int c : {0, b.s.culled}) {
      if (pastDeadline()) {
        skipped.push_back("culled " + std::to_string(c));
        continue;
      }
      const std::string variant = c == 0 ? "atrium" : "atrium_c" + std::to_string(c);
      const SceneFiles files =
          store.get(variant, "atrium", {"--atrium-culled-lights " + std::to_string(c)});
      const auto [r, counts] = timeScene(files, nullptr);
      culledCsv.add({variant, num(c), num(double(counts.first)), num(double(counts.second)),
                     num(stat(r, "lights_traced")), num(r.causticMs), num(r.totalMs),
                     num(stat(r, "rays_traced")), num(stat(r, "first_segment_rays")), deviceName});
      cs.x.push_back(c);
      cs.y.push_back(r.causticMs);
    }
    cp.series = {cs};
    bench::writeText(o.out / "culled.csv", culledCsv.text());
    bench::writeText(o.out / "culled_ms.svg", bench::svgText(cp));
  }
  // What light costs (issue 12 §4): glass_sphere with its point light alone, plus a constant
  // environment, plus an environment map (a procedural sky written here), and the variant whose
  // point light is an emissive disc (caustics-scenegen --glass-sphere-area-light). Ratios to the
  // first row, all in this run.
  if (want("light")) {
    bench::Csv lightCostCsv({"scene", "light", "shading_ms", "observation_ms", "caustic_ms",
                             "total_ms", "total_over_point_light", "shading_over_point_light",
                             "rays_per_frame", "device"});
    const fs::path sky = o.out / "bench_sky.exr";
    writeProceduralSky(sky, 256, 128);
    struct LightCase {
      std::string name, variant;
      std::vector<std::string> genArgs;
      scene::LightOverrides light;
    };
    scene::LightOverrides constant, map;
    constant.environment = "0.3";
    map.environment = sky.string();
    const std::vector<LightCase> cases = {
        {"point_light", "glass_sphere", {}, {}},
        {"point_light+constant_environment", "glass_sphere", {}, constant},
        {"point_light+environment_map", "glass_sphere", {}, map},
        {"area_light_r0.05", "glass_sphere_area", {"--glass-sphere-area-light 0.05"}, {}}};
    double baseTotal = 0.0, baseShading = 0.0;
    for (const LightCase& c : cases) {
      if (pastDeadline()) {
        skipped.push_back("light " + c.name);
        continue;
      }
      const SceneFiles files = store.get(c.variant, "glass_sphere", c.genArgs);
      formats::Package pkg = loadWithLight(files, o.light);
      scene::applyLightOverrides(pkg.environment, c.light);
      scene::GpuScene scene(device, std::move(pkg), files.gltf);
      const shader::GpuCamera cam = packageCamera(scene, b.s.width, b.s.height, nullptr);
      const RunResult r = b.run(scene, b.base(), cam, b.s.timingFrames, b.s.warmup, false, false);
      const auto ms = [&](const char* pass) {
        const auto it = r.passMs.find(pass);
        return it == r.passMs.end() ? 0.0 : it->second;
      };
      if (baseTotal == 0.0) {
        baseTotal = r.totalMs;
        baseShading = ms("shading");
      }
      lightCostCsv.add({c.variant, c.name, num(ms("shading")), num(ms("observation")),
                        num(r.causticMs), num(r.totalMs), num(r.totalMs / baseTotal),
                        num(ms("shading") / baseShading), num(stat(r, "rays_traced")), deviceName});
    }
    bench::writeText(o.out / "light_cost.csv", lightCostCsv.text());
  }

  summary["skipped_past_deadline"] = skipped;
  summary["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  bench::writeText(o.out / "summary.json", summary.dump(2) + "\n");
  std::fprintf(stderr, "caustics-bench: wrote %s in %.0f s (reference: %s)\n",
               o.out.string().c_str(), summary["seconds"].get<double>(), b.refModeUsed.c_str());
  // With --validation a validation warning or error is a failure (tests run the bench this way).
  if (instance.validationEnabled() && instance.problemCount() > 0) {
    std::fprintf(stderr, "caustics-bench: %u validation message(s)\n", instance.problemCount());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Caustic parameter sweeps: GPU ms and error vs a reference (CSV + SVG)"};
  Options o;
  app.add_option("--out", o.out, "output folder (CSV, SVG, reference EXR/PNG)")->required();
  app.add_flag("--quick", o.quick, "a small sweep (lavapipe, under 2 minutes)");
  app.add_option("--scenes", o.scenes, "pre-baked scenes: DIR/<variant>/<stem>.gltf + .cbk");
  app.add_option("--tools", o.tools, "folder of caustics-scenegen and caustics-bake");
  app.add_option("--reference-mode", o.referenceMode,
                 "auto (reference mode when the renderer has it), reference, accumulation");
  app.add_option("--only", o.only,
                 "regex: error scenes / 'lights' / 'culled' / 'denoise' / 'flicker' to run");
  app.add_option("--width", o.width, "override the sweep's width")->check(CLI::Range(1u, 8192u));
  app.add_option("--height", o.height, "override the sweep's height")->check(CLI::Range(1u, 8192u));
  app.add_option("--frames", o.frames, "override frames per setting")->check(CLI::Range(1u, 4096u));
  app.add_option("--ref-frames", o.refFrames, "override reference frames")
      ->check(CLI::Range(8u, 65536u));
  app.add_option("--deadline", o.deadline,
                 "seconds; settings not started by then are skipped (listed in summary.json)");
  app.add_option("--device", o.device, "Vulkan physical device index");
  app.add_flag("--validation", o.validation, "enable the Vulkan validation layer");
  apps::addLightOptions(app, o.light);  // for every scene of the sweep
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  if (o.tools.empty()) {
    std::error_code ec;
    const fs::path self = fs::canonical("/proc/self/exe", ec);
    o.tools = ec ? fs::path(".") : self.parent_path();
  }
  try {
    return runBench(o);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "caustics-bench: %s\n", e.what());
    return 2;
  } catch (const std::regex_error& e) {
    std::fprintf(stderr, "caustics-bench: --only: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "caustics-bench: %s\n", e.what());
    return 1;
  }
}
