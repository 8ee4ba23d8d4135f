// caustics-viewer end to end: under Xvfb on lavapipe with the validation layer on (any message
// fails the run), --screenshot after 3 frames at 320x240. Checks the PNG is not blank, holds the
// panel, shows a caustic (brighter than the same view without the caustic passes), and that the
// on-the-fly bake (no --package) and the stale-package warning (a modified copy of the glTF) work.
// Skipped without xvfb-run unless CAUSTICS_REQUIRE_VULKAN=1 (CI installs it: scripts/setup.sh).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "caustics/bake/baker.h"
#include "caustics/formats/package_io.h"
#include "caustics/image/image.h"

namespace fs = std::filesystem;

namespace {

const fs::path kScene = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";

struct RunResult {
  int code = -1;
  std::string output;  // stdout + stderr
};

RunResult run(const std::string& args) {
  const std::string cmd = "timeout 180 xvfb-run -a -s \"-screen 0 1280x720x24\" " +
                          std::string(CAUSTICS_VIEWER_EXE) + " " + args + " 2>&1";
  RunResult r;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0)
    r.output.append(buf.data(), n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

struct Png {
  uint32_t width = 0, height = 0;
  std::vector<float> luma;  // Rec. 709 weights on the 8-bit values, 0..255
};

Png readPng(const fs::path& path) {
  Png p;
  int channels = 0;
  const std::vector<uint8_t> bytes = caustics::image::readPng(path, p.width, p.height, channels);
  const size_t n = size_t(p.width) * p.height;
  p.luma.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* c = &bytes[i * size_t(channels)];
    p.luma[i] = channels >= 3 ? 0.2126f * c[0] + 0.7152f * c[1] + 0.0722f * c[2] : float(c[0]);
  }
  return p;
}

void meanVariance(const Png& p, double& mean, double& variance) {
  double s = 0, s2 = 0;
  for (float v : p.luma) {
    s += double(v);
    s2 += double(v) * double(v);
  }
  mean = s / double(p.luma.size());
  variance = s2 / double(p.luma.size()) - mean * mean;
}

class ViewerWindowTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    s_dir = fs::temp_directory_path() / ("viewer_window_test_" + std::to_string(::getpid()));
    fs::create_directories(s_dir);
    caustics::bake::BakeOptions o;
    o.input = kScene;
    caustics::formats::writePackage(caustics::bake::bakeScene(o).package,
                                    s_dir / "glass_sphere.cbk");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(s_dir, ec);
  }
  void SetUp() override {
    if (std::system("command -v xvfb-run >/dev/null 2>&1") != 0) {
      const char* req = std::getenv("CAUSTICS_REQUIRE_VULKAN");
      if (req && std::string(req) == "1") {
        FAIL() << "xvfb-run not found and CAUSTICS_REQUIRE_VULKAN=1 (apt-get install xvfb xauth)";
      }
      GTEST_SKIP() << "xvfb-run not found (Debian package xvfb)";
    }
  }
  static std::string common() { return "--frames 3 --width 320 --height 240 --validation"; }
  static inline fs::path s_dir;
};

void expectNotBlank(const Png& p, const std::string& what) {
  double mean = 0, var = 0;
  meanVariance(p, mean, var);
  EXPECT_GT(var, 50.0) << what << ": luminance variance " << var << " (a flat image?)";
  EXPECT_GT(mean, 8.0) << what << ": mean luminance " << mean << " (black?)";
  EXPECT_LT(mean, 245.0) << what << ": mean luminance " << mean << " (white?)";
}

void expectNoValidationMessages(const RunResult& r) {
  EXPECT_EQ(r.output.find("VUID"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("validation message"), std::string::npos) << r.output;
}

TEST_F(ViewerWindowTest, ScreenshotPanelCausticBakeAndLightDrag) {
  const fs::path withUi = s_dir / "ui.png", onTheFly = s_dir / "baked.png";
  const fs::path noCaustics = s_dir / "no_caustics.png";
  // 1. The baked package, panel shown.
  const RunResult a = run(kScene.string() + " --package " + (s_dir / "glass_sphere.cbk").string() +
                          " --screenshot " + withUi.string() + " " + common());
  ASSERT_EQ(a.code, 0) << a.output;
  expectNoValidationMessages(a);
  EXPECT_EQ(a.output.find("stale"), std::string::npos) << "a current package reported stale:\n"
                                                       << a.output;
  // 2. No package: baked in memory; panel hidden.
  const RunResult b =
      run(kScene.string() + " --hide-ui --screenshot " + onTheFly.string() + " " + common());
  ASSERT_EQ(b.code, 0) << b.output;
  expectNoValidationMessages(b);
  EXPECT_NE(b.output.find("baking"), std::string::npos) << b.output;
  // 3. The same view without the caustic passes.
  const RunResult c =
      run(kScene.string() + " --package " + (s_dir / "glass_sphere.cbk").string() +
          " --hide-ui --no-caustics --screenshot " + noCaustics.string() + " " + common());
  ASSERT_EQ(c.code, 0) << c.output;

  const Png ui = readPng(withUi), on = readPng(onTheFly), off = readPng(noCaustics);
  ASSERT_EQ(ui.width, 320u);
  ASSERT_EQ(ui.height, 240u);
  ASSERT_EQ(on.width, 320u);
  ASSERT_EQ(off.width, 320u);
  expectNotBlank(ui, "with panel");
  expectNotBlank(on, "on-the-fly bake");

#ifdef CAUSTICS_RENDER_EXE
  // The display path: the viewer's mean of frames 0..2, tone-mapped on the GPU, equals
  // caustics-render's PNG of the same 3 frames (same package bake, camera, seed and curve) to
  // within one 8-bit level.
  {
    const fs::path ref = s_dir / "render.png";
    const std::string cmd = std::string(CAUSTICS_RENDER_EXE) + " " + kScene.string() +
                            " --package " + (s_dir / "glass_sphere.cbk").string() + " --out " +
                            ref.string() + " --width 320 --height 240 --frames 3 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Png r = readPng(ref);
    ASSERT_EQ(r.luma.size(), on.luma.size());
    float maxDiff = 0.0f;
    for (size_t i = 0; i < r.luma.size(); ++i)
      maxDiff = std::max(maxDiff, std::abs(r.luma[i] - on.luma[i]));
    // One level in each of R, G, B is a luma difference of 1 up to float rounding (the weights
    // sum to 1.00003 in float).
    EXPECT_LE(maxDiff, 1.001f) << "viewer screenshot vs caustics-render: max luminance difference";
  }
#endif

  // The panel: the screenshot reads back the swapchain, so the top-left region (the ImGui window
  // at 8, 8) differs from the same frame without it.
  double panelDiff = 0;
  size_t panelPixels = 0;
  for (uint32_t y = 10; y < 60; ++y) {
    for (uint32_t x = 10; x < 150; ++x) {
      panelDiff += double(std::abs(ui.luma[y * 320 + x] - on.luma[y * 320 + x]));
      ++panelPixels;
    }
  }
  EXPECT_GT(panelDiff / double(panelPixels), 10.0) << "no panel in the screenshot?";

  // The caustic: a small set of pixels (the focus under the sphere) much brighter with the
  // caustic passes than without; nothing gets much darker.
  size_t brighter = 0, darker = 0;
  float maxGain = 0.0f;
  for (size_t i = 0; i < on.luma.size(); ++i) {
    const float d = on.luma[i] - off.luma[i];
    maxGain = std::max(maxGain, d);
    if (d > 20.0f) ++brighter;
    if (d < -20.0f) ++darker;
  }
  const size_t n = on.luma.size();
  EXPECT_GT(maxGain, 40.0f) << "no caustic: the brightest gain is " << maxGain << " levels";
  EXPECT_GT(brighter, n / 2000) << brighter << " pixels brighter by > 20 levels";
  EXPECT_LT(brighter, n / 4) << brighter << " pixels brighter: not a focused caustic";
  EXPECT_LT(darker, n / 200) << darker << " pixels darker with caustics on";

  // 4. The light dragged (scripted) to -x: re-baked, and the caustic's saturated core on the
  // floor moves to screen right (the camera looks from +x+z, so world +x is screen right, and
  // the focus lies on the line light -> sphere centre: x from -0.08 to +0.25).
  const fs::path moved = s_dir / "moved.png";
  const RunResult d =
      run(kScene.string() + " --package " + (s_dir / "glass_sphere.cbk").string() +
          " --hide-ui --move-light key=-0.75,2,0 --screenshot " + moved.string() + " " + common());
  ASSERT_EQ(d.code, 0) << d.output;
  expectNoValidationMessages(d);
  EXPECT_NE(d.output.find("re-baked the light views for 1 moved light"), std::string::npos)
      << d.output;
  const Png mv = readPng(moved);
  ASSERT_EQ(mv.width, 320u);
  const auto core = [](const Png& p, double& cx, double& cy) {
    size_t count = 0;
    cx = cy = 0.0;
    for (uint32_t y = p.height / 2; y < p.height; ++y) {
      for (uint32_t x = 0; x < p.width; ++x) {
        if (p.luma[y * p.width + x] < 250.0f) continue;
        cx += x;
        cy += y;
        ++count;
      }
    }
    if (count) {
      cx /= double(count);
      cy /= double(count);
    }
    return count;
  };
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  ASSERT_GT(core(on, x0, y0), 10u) << "no saturated caustic core on the floor";
  ASSERT_GT(core(mv, x1, y1), 10u) << "no saturated caustic core after the move";
  EXPECT_GT(x1 - x0, 15.0) << "caustic core at x " << x0 << " before, " << x1 << " after";
  std::printf("caustic gain max %.0f, %zu brighter pixels; core x %.1f -> %.1f\n", double(maxGain),
              brighter, x0, x1);
}

TEST_F(ViewerWindowTest, StalePackageWarnsAndRebakes) {
  // A modified copy of the glTF (one more space at the end: same scene, other hash).
  const fs::path copy = s_dir / "stale";
  fs::create_directories(copy);
  fs::copy_file(kScene, copy / "glass_sphere.gltf", fs::copy_options::overwrite_existing);
  fs::copy_file(kScene.parent_path() / "glass_sphere.bin", copy / "glass_sphere.bin",
                fs::copy_options::overwrite_existing);
  std::ofstream(copy / "glass_sphere.gltf", std::ios::app) << " ";
  const fs::path shot = s_dir / "stale.png";
  const RunResult r = run((copy / "glass_sphere.gltf").string() + " --package " +
                          (s_dir / "glass_sphere.cbk").string() + " --screenshot " + shot.string() +
                          " " + common());
  ASSERT_EQ(r.code, 0) << r.output;
  expectNoValidationMessages(r);
  EXPECT_NE(r.output.find("is stale"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("glass_sphere.gltf"), std::string::npos) << r.output;
  expectNotBlank(readPng(shot), "stale package re-baked");
}

TEST_F(ViewerWindowTest, LayerToggleShowsOnlyIlluminationCaustics) {
  // --layers illumination (the panel's layer boxes): no direct light, so the background and the
  // lit floor go black and only the caustic stays bright.
  const fs::path shot = s_dir / "illumination.png";
  const RunResult r =
      run(kScene.string() + " --package " + (s_dir / "glass_sphere.cbk").string() +
          " --hide-ui --layers illumination --screenshot " + shot.string() + " " + common());
  ASSERT_EQ(r.code, 0) << r.output;
  expectNoValidationMessages(r);
  const Png p = readPng(shot);
  ASSERT_EQ(p.width, 320u);
  double mean = 0, var = 0;
  meanVariance(p, mean, var);
  EXPECT_LT(mean, 40.0) << "mean luminance " << mean << ": direct light still composited?";
  double top = 0;
  for (uint32_t y = 0; y < 70; ++y)
    for (uint32_t x = 0; x < 320; ++x)
      top += double(p.luma[y * 320 + x]);
  top /= 70.0 * 320.0;
  EXPECT_LT(top, 3.0) << "the background (top rows) has luminance " << top;
  const float peak = *std::max_element(p.luma.begin() + 120 * 320, p.luma.end());
  EXPECT_GT(peak, 200.0f) << "no caustic in the illumination layer";
}

TEST_F(ViewerWindowTest, BadInputFailsCleanly) {
  const fs::path shot = s_dir / "never.png";
  const RunResult r =
      run((s_dir / "missing.gltf").string() + " --screenshot " + shot.string() + " --frames 1");
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("missing.gltf"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(shot));
}

}  // namespace
