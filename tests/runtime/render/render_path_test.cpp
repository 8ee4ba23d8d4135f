// caustics-render along camera paths (--orbit N, --camera-path FILE: numbered images), its
// errors on malformed paths (exit 1 naming the file and the key, nothing written) and --denoise
// (the denoised caustic layers beside the raw ones). Validation on: any message fails a run.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "render_test_scenes.h"
#include "vk_test_env.h"
#ifdef CAUSTICS_HAVE_METRICS
#include "caustics/metrics/flicker.h"
#endif

namespace fs = std::filesystem;

namespace caustics::test {
namespace {

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

class RenderPathTest : public VulkanTest {
 protected:
  static void SetUpTestSuite() {
    s_dir = freshTempDir("render_path");
    s_gltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
    s_pkg = s_dir / "glass_sphere.cbk";
    bakePackage(s_gltf, s_pkg);
  }
  static void TearDownTestSuite() {
    if (!std::getenv("CAUSTICS_KEEP_TEST_DIR")) fs::remove_all(s_dir);
  }
  void SetUp() override {
    VulkanTest::SetUp();
    if (!IsSkipped()) setenv("CAUSTICS_SPIRV_DIR", CAUSTICS_SPIRV_DIR, 1);
  }
  // The scene and package, a small image, validation on.
  static std::string base() {
    return s_gltf.string() + " --package " + s_pkg.string() +
           " --width 48 --height 48 --map-res 64 --validation";
  }
  static fs::path fresh(const std::string& name) {
    const fs::path d = s_dir / name;
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }
  static inline fs::path s_dir, s_gltf, s_pkg;
};

TEST_F(RenderPathTest, OrbitWritesOneNumberedImagePerPoseOnACircle) {
  const fs::path dir = fresh("orbit"), t = s_dir / "orbit_timings.json";
  std::string out;
  ASSERT_EQ(runRender(base() + " --orbit 3 --out " + (dir / "o.png").string() + " --timings " +
                          t.string(),
                      &out),
            0)
      << out;
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"o_0000.png", "o_0001.png", "o_0002.png"}));
  // The three views differ pairwise (the camera turned by 120 degrees each time).
  std::vector<std::vector<uint8_t>> px;
  for (const char* n : {"o_0000.png", "o_0001.png", "o_0002.png"}) {
    uint32_t w = 0, h = 0;
    int c = 0;
    px.push_back(image::readPng(dir / n, w, h, c));
    EXPECT_EQ(w, 48u);
    EXPECT_EQ(h, 48u);
  }
  for (size_t a = 0; a < 3; ++a) {
    for (size_t b = a + 1; b < 3; ++b) {
      size_t differ = 0;
      for (size_t i = 0; i < px[a].size(); ++i)
        differ += px[a][i] != px[b][i];
      EXPECT_GT(differ, px[a].size() / 20) << "images " << a << " and " << b;
    }
  }
  // Same height, same distance from the circle's axis (their centroid for 3 poses 120 degrees
  // apart), 120 degrees apart; per-frame pass timings for each of the 3 frames.
  const nlohmann::json j = nlohmann::json::parse(readBytes(t));
  ASSERT_EQ(j.at("poses"), 3);
  const nlohmann::json& eyes = j.at("pose_positions");
  double cx = 0, cz = 0;
  for (const auto& e : eyes) {
    cx += e[0].get<double>() / 3.0;
    cz += e[2].get<double>() / 3.0;
  }
  const double r0 = std::hypot(eyes[0][0].get<double>() - cx, eyes[0][2].get<double>() - cz);
  EXPECT_GT(r0, 0.1);
  for (const auto& e : eyes) {
    EXPECT_NEAR(e[1].get<double>(), eyes[0][1].get<double>(), 1e-4);
    EXPECT_NEAR(std::hypot(e[0].get<double>() - cx, e[2].get<double>() - cz), r0, 1e-3 * r0);
  }
  const double chord = std::hypot(eyes[1][0].get<double>() - eyes[0][0].get<double>(),
                                  eyes[1][2].get<double>() - eyes[0][2].get<double>());
  EXPECT_NEAR(chord, std::sqrt(3.0) * r0, 1e-3 * r0);
  EXPECT_EQ(j.at("passes_per_frame").at("gbuffer").size(), 3u);
  EXPECT_EQ(j.at("outputs").size(), 3u);
}

TEST_F(RenderPathTest, CameraPathInterpolatesItsKeysLinearly) {
  const fs::path dir = fresh("path"), t = s_dir / "path_timings.json";
  const fs::path path = s_dir / "path.json";
  std::ofstream(path) << R"({"version": 1, "frames": 3, "keys": [
      {"time": 0, "position": [0, 1, 4], "target": [0, 0.5, 0], "yfov_degrees": 40},
      {"time": 2, "position": [2, 1, 4], "target": [0, 0.5, 0]}]})";
  std::string out;
  ASSERT_EQ(runRender(base() + " --camera-path " + path.string() + " --out " +
                          (dir / "p.exr").string() + " --timings " + t.string(),
                      &out),
            0)
      << out;
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"p_0000.exr", "p_0001.exr", "p_0002.exr"}));
  const nlohmann::json j = nlohmann::json::parse(readBytes(t));
  const nlohmann::json& eyes = j.at("pose_positions");
  ASSERT_EQ(eyes.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const double a = k == 0 ? 0.0 : k == 1 ? 1.0 : 4.0, b = k == 0 ? 2.0 : a;
    EXPECT_NEAR(eyes[0][k].get<double>(), a, 1e-5);
    EXPECT_NEAR(eyes[1][k].get<double>(), 0.5 * (a + b), 1e-5) << "time 1 is halfway";
    EXPECT_NEAR(eyes[2][k].get<double>(), b, 1e-5);
  }
  // The field of view too: 40 degrees at key 0, the package camera's at key 1 (no yfov_degrees).
  const nlohmann::json& fov = j.at("pose_yfov_degrees");
  EXPECT_NEAR(fov[0].get<double>(), 40.0, 1e-4);
  EXPECT_NEAR(fov[1].get<double>(), 0.5 * (fov[0].get<double>() + fov[2].get<double>()), 1e-4);
  // Every EXR holds all layers, finite; the views differ (depth layer).
  const image::Image a = image::readExr(dir / "p_0000.exr"), c = image::readExr(dir / "p_0002.exr");
  for (const image::Layer& l : a.layers)
    for (float v : l.pixels)
      ASSERT_TRUE(std::isfinite(v)) << l.name;
  double diff = 0;
  const image::Layer &da = a.layer("depth"), &dc = c.layer("depth");
  for (size_t i = 0; i < da.pixels.size(); ++i)
    diff += double(std::abs(da.pixels[i] - dc.pixels[i]));
  EXPECT_GT(diff / double(da.pixels.size()), 1e-3);
}

TEST_F(RenderPathTest, MalformedCameraPathsFailNamingTheFileAndKeyAndWriteNothing) {
  struct Case {
    std::string name, text, expect;
  };
  const std::string key0 = R"({"time": 0, "position": [0, 1, 4], "target": [0, 0, 0]})";
  const std::vector<Case> cases = {
      {"bad_json", R"({"version": 1, "frames": 3, "keys": [)", "not valid JSON"},
      {"missing_target",
       R"({"version": 1, "frames": 3, "keys": [)" + key0 +
           R"(, {"time": 1, "position": [1, 1, 4]}]})",
       "keys[1]: missing 'target'"},
      {"time_not_increasing",
       R"({"version": 1, "frames": 3, "keys": [)" + key0 + ", " + key0 + "]}",
       "keys[1]: time 0.000000 is not greater than keys[0]'s"},
      {"unknown_key",
       R"({"version": 1, "frames": 3, "keys": [{"time": 0, "position": [0, 1, 4], )"
       R"("target": [0, 0, 0], "fov": 40}]})",
       "keys[0]: unknown key 'fov'"},
      {"bad_vector",
       R"({"version": 1, "frames": 3, "keys": [{"time": 0, "position": [0, 1], )"
       R"("target": [0, 0, 0]}]})",
       "keys[0].position must be [x, y, z]"},
      {"no_frames", R"({"version": 1, "keys": [)" + key0 + "]}", "missing 'frames'"},
      {"bad_version", R"({"version": 2, "frames": 3, "keys": [)" + key0 + "]}", "version 2"},
  };
  for (const Case& c : cases) {
    const fs::path dir = fresh("bad_" + c.name);
    const fs::path path = s_dir / (c.name + ".json");
    std::ofstream(path) << c.text;
    std::string out;
    EXPECT_EQ(runRender(base() + " --camera-path " + path.string() + " --out " +
                            (dir / "p.png").string() + " --timings " + (dir / "t.json").string(),
                        &out),
              1)
        << c.name << ": " << out;
    EXPECT_NE(out.find("camera path " + path.string()), std::string::npos) << c.name << ": " << out;
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.name << ": " << out;
    EXPECT_TRUE(filesIn(dir).empty()) << c.name;
  }
  // A run that fails after writing its images (here: the --timings folder does not exist)
  // removes them all.
  {
    const fs::path dir = fresh("late_failure");
    std::string out;
    EXPECT_EQ(runRender(base() + " --orbit 2 --out " + (dir / "p.png").string() + " --timings " +
                            (s_dir / "no_such_folder" / "t.json").string(),
                        &out),
              1)
        << out;
    EXPECT_TRUE(filesIn(dir).empty()) << out;
  }
  // Bad command lines: exit 2, nothing written.
  const fs::path dir = fresh("bad_cli");
  const fs::path good = s_dir / "good.json";
  std::ofstream(good) << R"({"version": 1, "frames": 2, "keys": [)" + key0 + "]}";
  for (const std::string& args :
       {std::string(" --orbit 0"), " --orbit 3 --camera-path " + good.string(),
        " --camera-path " + good.string() + " --look-at 0,1,4,0,0,0,40",
        std::string(" --denoise --denoise-iterations 9"),
        std::string(" --denoise --denoise-history 0"),
        std::string(" --denoise --denoise-clamp -1")}) {
    std::string out;
    EXPECT_EQ(runRender(base() + args + " --out " + (dir / "p.png").string(), &out), 2)
        << args << ": " << out;
    EXPECT_TRUE(filesIn(dir).empty()) << args;
  }
}

TEST_F(RenderPathTest, DenoiseWritesTheDenoisedAndTheRawCausticLayers) {
  const fs::path dir = fresh("denoise");
  std::string out;
  ASSERT_EQ(
      runRender(base() + " --denoise --frames 3 --seed 5 --out " + (dir / "d.exr").string(), &out),
      0)
      << out;
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"d.exr"}));
  const image::Image img = image::readExr(dir / "d.exr");
  double sums[4] = {0, 0, 0, 0}, diff = 0;
  const char* names[4] = {"caustics_illumination", "caustics_illumination_raw", "caustics_mixed",
                          "caustics_mixed_raw"};
  for (int k = 0; k < 4; ++k) {
    const image::Layer* l = img.find(names[k]);
    ASSERT_NE(l, nullptr) << names[k];
    for (float v : l->pixels) {
      ASSERT_TRUE(std::isfinite(v)) << names[k];
      sums[k] += double(v);
    }
  }
  const image::Layer &den = img.layer(names[0]), &raw = img.layer(names[1]);
  for (size_t i = 0; i < den.pixels.size(); ++i)
    diff += std::abs(double(den.pixels[i]) - double(raw.pixels[i]));
  EXPECT_GT(sums[1], 0.0) << "the raw caustic layer must hold the caustic";
  // The caustic survives the filter and no energy appears from nowhere. (Not energy-exact: the
  // history clamp drops isolated speckles of scattered light; 48x48, 3 frames: ~1/3 of the raw sum
  // remains, mostly the focused spot.)
  std::printf("denoised / raw caustic sums: illumination %.4g / %.4g, mixed %.4g / %.4g\n", sums[0],
              sums[1], sums[2], sums[3]);
  EXPECT_GT(sums[0], 0.15 * sums[1]);
  EXPECT_LT(sums[0], 1.5 * sums[1]);
  EXPECT_GT(diff, 1e-3 * sums[1]) << "the denoised layer equals the raw one";
  // The composite sums the denoised layers: hdr = direct + observation + denoised caustics (EXR
  // colour is half float: 1e-2 relative).
  const image::Layer &hdr = img.layer(""), &direct = img.layer("direct"),
                     &obs = img.layer("observation"), &mixed = img.layer(names[2]);
  size_t bad = 0;
  for (size_t i = 0; i < hdr.pixels.size(); ++i) {
    const double sum = double(direct.pixels[i]) + double(obs.pixels[i]) + double(den.pixels[i]) +
                       double(mixed.pixels[i]);
    bad += std::abs(double(hdr.pixels[i]) - sum) > 1e-2 * std::abs(sum) + 2e-3;
  }
  EXPECT_EQ(bad, 0u);
}

#ifdef CAUSTICS_HAVE_METRICS
// metrics::temporalFlicker against the renderer's own G-buffer: the direct light of a static scene
// (diffuse floor, fixed light) does not change when the camera turns by 2 degrees, so reprojected
// through the previous camera it hardly differs; compared pixel to pixel (no reprojection) or
// with the y axis the wrong way round it does. This pins the metric's conventions (row 0 at the
// top, Vulkan clip) to the rasterizer's.
TEST_F(RenderPathTest, FlickerReprojectsTheRenderersGbuffer) {
  constexpr uint32_t kSize = 96;
  scene::GpuScene s(device(), scene::loadPackage(s_gltf, s_pkg), s_gltf);
  passes::FrameSettings settings;
  settings.width = settings.height = kSize;
  settings.caustics = false;
  passes::Renderer r(device(), s, settings);
  const glm::vec3 centre = 0.5f * (s.boundsMin() + s.boundsMax());
  const float radius = 0.5f * glm::length(s.boundsMax() - s.boundsMin());
  struct Frame {
    shader::GpuCamera cam;
    image::Layer direct, position;
  };
  std::vector<Frame> frames;
  for (float degrees : {0.0f, 2.0f}) {
    const float a = glm::radians(degrees);
    const glm::vec3 eye =
        centre + 2.2f * radius * glm::vec3(std::sin(a) * 0.94f, 0.35f, std::cos(a) * 0.94f);
    Frame f;
    f.cam = passes::makeCamera(passes::lookAtCameraToWorld(eye, centre), 0.8f, kSize, kSize, 0.01f,
                               100.0f);
    r.renderFrame(f.cam, uint32_t(frames.size()));
    f.direct = image::makeLayer("direct", {"R", "G", "B", "A"}, kSize, kSize);
    f.direct.pixels = r.readImage(passes::res::kDirect);
    f.position = image::makeLayer("position", {"X", "Y", "Z", "W"}, kSize, kSize);
    f.position.pixels = r.readImage(passes::res::kPosition);
    frames.push_back(std::move(f));
  }
  const Frame &a = frames[0], &b = frames[1];
  const metrics::FlickerResult ok = metrics::temporalFlicker(
      a.direct, b.direct, b.position, a.position, a.cam.viewProj, kSize, kSize);
  const metrics::FlickerResult same = metrics::temporalFlicker(
      a.direct, b.direct, b.position, a.position, b.cam.viewProj, kSize, kSize, {1e3});
  glm::mat4 flipY(1.0f);
  flipY[1][1] = -1.0f;
  const metrics::FlickerResult flipped = metrics::temporalFlicker(
      a.direct, b.direct, b.position, a.position, flipY * a.cam.viewProj, kSize, kSize, {1e3});
  std::printf(
      "direct light, 2 degree turn: flicker %.4g (valid %zu, mean Y %.4g); without "
      "reprojection %.4g; y flipped %.4g\n",
      ok.meanAbsLuminance, ok.valid, ok.meanLuminance, same.meanAbsLuminance,
      flipped.meanAbsLuminance);
  EXPECT_GT(ok.valid, size_t(kSize) * kSize / 5);
  EXPECT_GT(ok.offscreen, 0u) << "a 2 degree turn moves some pixels out of the previous view";
  EXPECT_LT(ok.meanAbsLuminance, 0.01 * ok.meanLuminance);
  EXPECT_GT(flipped.meanAbsLuminance, 10.0 * ok.meanAbsLuminance);
  // The world position itself as the colour: reprojected, the previous frame's positions around
  // the point are (bilinearly) the point itself, up to the perspective curvature of a plane's
  // interpolation; pixel to pixel they are ~4 pixel footprints away (the floor is smooth in light,
  // not in position, so this is the sharper check).
  const metrics::FlickerResult pos = metrics::temporalFlicker(
      a.position, b.position, b.position, a.position, a.cam.viewProj, kSize, kSize);
  const metrics::FlickerResult posSame = metrics::temporalFlicker(
      a.position, b.position, b.position, a.position, b.cam.viewProj, kSize, kSize, {1e3});
  const double footprint = 2.2 * double(radius) * 2.0 * std::tan(0.4) / kSize;
  std::printf("world position: reprojected %.4g, pixel to pixel %.4g (pixel footprint ~%.4g)\n",
              pos.meanAbsRgb, posSame.meanAbsRgb, footprint);
  EXPECT_LT(pos.meanAbsRgb, 0.05 * footprint);
  EXPECT_GT(posSame.meanAbsRgb, 0.2 * footprint);  // (|dx| + |dy| + |dz|) / 3, dy ~ 0
  EXPECT_GT(posSame.meanAbsRgb, 10.0 * pos.meanAbsRgb);
  EXPECT_GT(same.meanAbsLuminance, ok.meanAbsLuminance);
}
#endif

}  // namespace
}  // namespace caustics::test
