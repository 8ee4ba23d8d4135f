// The caustic denoiser (denoise_temporal + denoise_atrous, docs/runtime.md "Denoising") and the
// G-buffer motion vectors, through the full Renderer on a validated device, on the shipped
// scenes/glass_sphere (ball-lens focus on the floor):
// (a) 8 frames at 0.5 rays per texel, denoised, are much closer to a converged reference than the
//     raw frame and than the raw 8-frame mean, and the focus stays bright; a one-pixel focus at 4
//     rays per texel keeps its level (no clamp bias); the mixed layer too (glass_sphere_mirror);
// (b) bounded: every output <= the max over the filter footprint of the noisy frame and the
//     previous history, and >= 0;
// (c) a camera move resets the history exactly where the previous surface is not seen (and at
//     the image edge), keeps it where it is; resetHistory() resets every pixel;
// (d) every output finite, zero caustics stay exactly zero, composite sums the denoised layers;
// (e) motion vectors: a camera translated sideways by d moves a point at depth z by -d f / z px.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "caustics/bake/baker.h"
#include "caustics/image/image.h"
#include "caustics/passes/denoise_pass.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "upscaled_png.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

namespace fs = std::filesystem;
using passes::res::kCausticsIllumination;
using passes::res::kCausticsIlluminationDenoised;
using passes::res::kCausticsIlluminationHistory;
using passes::res::kCausticsMixed;

constexpr uint32_t kW = 64;
constexpr uint32_t kH = 64;
constexpr float kYfov = 0.6f;
const glm::vec3 kFocus(-1.0f / 12.0f, 0.0f, 0.0f);  // scenes/README.md
const glm::vec3 kEye = kFocus + glm::vec3(-0.8f, 0.6f, 0.8f);

const fs::path kGltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
// scenes/glass_sphere_mirror, seen toward the focus's mirror image (-1/12, 0, -1.6), past the
// sphere, hitting the mirror at (0.14, 0.10, -0.8): a mixed caustic (L S D S E).
const fs::path kMirrorGltf =
    fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere_mirror/glass_sphere_mirror.gltf";
const glm::vec3 kMirrorEye(0.6f, 0.3f, 0.9f);
const glm::vec3 kMirrorTarget(-1.0f / 12.0f, 0.0f, -1.6f);

shader::GpuCamera camera(glm::vec3 eye, glm::vec3 target, uint32_t w = kW, uint32_t h = kH) {
  return passes::makeCamera(passes::lookAtCameraToWorld(eye, target), kYfov, w, h, 0.05f, 50.0f);
}

passes::FrameSettings settings(float raysPerTexel, bool denoise, uint32_t w = kW, uint32_t h = kH) {
  passes::FrameSettings s;
  s.width = w;
  s.height = h;
  s.mapResolution = 64;
  s.raysPerTexel = raysPerTexel;
  s.seed = 5;
  s.denoise = denoise;
  return s;
}

// The converged reference of a caustic layer: the raw layer (no denoiser) accumulated over 32
// frames at 8 rays per texel (256 rays per texel), frames 1000.. (noise independent of the tests'
// frames 0..).
std::vector<float> referenceLayer(vk::Device& device, scene::GpuScene& scene,
                                  const shader::GpuCamera& cam, const char* layer, uint32_t w = kW,
                                  uint32_t h = kH) {
  std::vector<float> reference(size_t(w) * h * 3, 0.0f);
  passes::Renderer r(device, scene, settings(8.0f, false, w, h));
  constexpr uint32_t kRefFrames = 32;
  for (uint32_t f = 0; f < kRefFrames; ++f) {
    r.renderFrame(cam, 1000 + f);
    const std::vector<float> c = r.readCaustics(layer);
    for (size_t i = 0; i < c.size(); ++i)
      reference[i] += c[i] / float(kRefFrames);
  }
  return reference;
}

bool allFinite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

double rmse(const std::vector<float>& a, const std::vector<float>& b) {
  double e = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
    e += (double(a[i]) - double(b[i])) * (double(a[i]) - double(b[i]));
  return std::sqrt(e / double(a.size()));
}

// RGB (3 floats per pixel) -> a tone-mapped PNG under the build's test folder (looked at by hand;
// docs/images/denoise_* are copies).
void writePng(const std::string& name, const std::vector<float>& rgb, float exposure) {
  writeUpscaledPng(fs::path(CAUSTICS_BINARY_DIR) / "tests" / "denoise" / name, rgb, kW, kH,
                   exposure);
}

class DenoiseTest : public VulkanTest {
 protected:
  static void SetUpTestSuite() {
    bake::BakeOptions o;
    o.input = kGltf;
    s_package = new formats::Package(bake::bakeScene(o).package);
  }
  static void TearDownTestSuite() {
    delete s_package;
    s_package = nullptr;
  }
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped()) return;
    setenv("CAUSTICS_SPIRV_DIR", CAUSTICS_SPIRV_DIR, 1);
    m_scene = std::make_unique<scene::GpuScene>(device(), *s_package, kGltf);
  }
  void TearDown() override {
    m_scene.reset();
    VulkanTest::TearDown();
  }
  scene::GpuScene& scene() { return *m_scene; }
  // glass_sphere_mirror, baked and uploaded (kMirrorGltf).
  std::unique_ptr<scene::GpuScene> mirrorScene() {
    bake::BakeOptions o;
    o.input = kMirrorGltf;
    return std::make_unique<scene::GpuScene>(device(), bake::bakeScene(o).package, kMirrorGltf);
  }

  static formats::Package* s_package;
  std::unique_ptr<scene::GpuScene> m_scene;
};
formats::Package* DenoiseTest::s_package = nullptr;

// (a) The filter lowers the error against a converged reference (the raw layer accumulated over
// 32 frames x 8 rays per texel = 256 rays per texel).
TEST_F(DenoiseTest, LowersErrorAgainstReference) {
  const shader::GpuCamera cam = camera(kEye, kFocus);
  const std::vector<float> reference =
      referenceLayer(device(), scene(), cam, kCausticsIllumination);
  passes::Renderer r(device(), scene(), settings(0.5f, true));
  ASSERT_TRUE(r.causticPasses());
  constexpr uint32_t kFrames = 8;
  std::vector<float> raw, mean(reference.size(), 0.0f), denoised, temporal(reference.size());
  std::vector<vk::ScopeTime> times;
  for (uint32_t f = 0; f < kFrames; ++f) {
    times = r.renderFrame(cam, f);
    ASSERT_TRUE(r.denoiseRan()) << "frame " << f;
    raw = r.readCaustics(kCausticsIllumination);
    denoised = r.readCausticLayer(kCausticsIllumination);
    for (size_t i = 0; i < raw.size(); ++i)
      mean[i] += raw[i] / float(kFrames);
    ASSERT_TRUE(allFinite(denoised)) << "frame " << f;
  }
  const std::vector<float> history = r.readImage(kCausticsIlluminationHistory);
  for (size_t i = 0; i < temporal.size(); ++i)
    temporal[i] = history[i / 3 * 4 + i % 3];
  const auto& passes = r.lastPasses();
  EXPECT_NE(std::find(passes.begin(), passes.end(), "denoise_temporal"), passes.end());
  EXPECT_NE(std::find(passes.begin(), passes.end(), "denoise_atrous"), passes.end());
  const double eRaw = rmse(raw, reference), eMean = rmse(mean, reference),
               eDen = rmse(denoised, reference);
  std::cout << "RMSE vs reference: raw frame " << eRaw << ", raw " << kFrames << "-frame mean "
            << eMean << ", temporal only " << rmse(temporal, reference) << ", denoised " << eDen
            << "\n";
  // Measured (lavapipe, 64x64): raw 0.18, raw mean 0.062, denoised 0.049 (the shot-noise
  // variance and the energy-conserving scatter; the 3x3-variance gather had 0.034 here and lost
  // the focus on a first frame: frame_rules_test.cpp).
  EXPECT_LT(eDen, 0.3 * eRaw) << "denoised " << eDen << " vs raw " << eRaw;
  EXPECT_LT(eDen, 0.9 * eMean) << "denoised " << eDen << " vs the raw mean " << eMean;
  // The focus survives: the reference's brightest value keeps its level (+-15 %) after the filter.
  const size_t focus =
      size_t(std::max_element(reference.begin(), reference.end()) - reference.begin());
  std::cout << "focus pixel: reference " << reference[focus] << ", denoised " << denoised[focus]
            << ", raw mean " << mean[focus] << "\n";
  EXPECT_NEAR(denoised[focus], reference[focus], 0.15f * reference[focus]);
  for (const auto& t : times) {
    if (t.name.rfind("denoise", 0) == 0) std::cout << t.name << ": " << t.ms << " ms\n";
  }
  const float exposure = 40.0f / reference[focus];  // the halo, the focus saturates
  writePng("glass_sphere_reference.png", reference, exposure);
  writePng("glass_sphere_noisy.png", raw, exposure);
  writePng("glass_sphere_mean.png", mean, exposure);
  writePng("glass_sphere_denoised.png", denoised, exposure);
  writePng("glass_sphere_temporal.png", temporal, exposure);
}

// (a'') No bias on sharp features: at 4 rays per texel from farther away (the focus is about one
// pixel wide) the denoised frame must still beat the raw frame, and the focus pixel must keep its
// level. A history clamp centred on the 3x3 mean alone fails this (it caps a one-pixel peak at
// mean + 2 std = 0.74 x the peak every frame: a bias no ray count removes).
// Energy: the a-trous kernel is symmetric and doubly stochastic (denoise_atrous), so every
// iteration conserves the temporal result's flux, and the first frame (no history) keeps the raw
// frame's: issue 14's rule is 2 %; the steady state's is the temporal blend's.
TEST_F(DenoiseTest, KeepsTheCausticFlux) {
  const shader::GpuCamera cam = camera(kEye, kFocus);
  passes::Renderer r(device(), scene(), settings(0.5f, true));
  const auto sum = [](const std::vector<float>& v) {
    double s = 0.0;
    for (float x : v)
      s += double(x);
    return s;
  };
  double raw = 0.0, den = 0.0, first = 0.0;
  constexpr uint32_t kFrames = 32;
  for (uint32_t f = 0; f < kFrames; ++f) {
    r.renderFrame(cam, f);
    const double a = sum(r.readCaustics(kCausticsIllumination));
    const double b = sum(r.readCausticLayer(kCausticsIllumination));
    ASSERT_GT(a, 0.0) << "frame " << f;
    if (f == 0) first = b / a;
    if (f >= kFrames - 8) {  // steady state: the last 8 frames
      raw += a;
      den += b;
    }
  }
  std::cout << "denoised / raw flux: first frame " << first << ", frames 24-31 " << den / raw
            << "\n";
  EXPECT_NEAR(first, 1.0, 0.02) << "the first frame's filter lost or made flux";
  EXPECT_GT(den / raw, 0.93) << "steady state lost flux";
  EXPECT_LT(den / raw, 1.03) << "steady state gained flux";
}

// Both kernels (DenoiseSettings::atrousWideIterations: 3x3 only, the default 5x5 then 3x3, 5x5
// only) conserve the first frame's flux to float rounding, and each changes the image.
TEST_F(DenoiseTest, EveryKernelKeepsTheFirstFramesFlux) {
  const shader::GpuCamera cam = camera(kEye, kFocus);
  for (uint32_t wide : {0u, 1u, 4u}) {
    passes::FrameSettings s = settings(0.5f, true);
    s.denoiser.atrousWideIterations = wide;
    passes::Renderer r(device(), scene(), s);
    r.renderFrame(cam, 0);
    const std::vector<float> raw = r.readCaustics(kCausticsIllumination);
    const std::vector<float> den = r.readCausticLayer(kCausticsIllumination);
    ASSERT_EQ(raw.size(), den.size());
    double a = 0.0, b = 0.0;
    size_t changed = 0;
    for (size_t i = 0; i < raw.size(); ++i) {
      a += double(raw[i]);
      b += double(den[i]);
      changed += std::abs(den[i] - raw[i]) > 1e-3f * std::max(raw[i], 1e-3f);
    }
    ASSERT_GT(a, 0.0);
    EXPECT_NEAR(b / a, 1.0, 1e-4) << "wide iterations " << wide;
    EXPECT_GT(changed, raw.size() / 100) << "wide iterations " << wide << ": nothing filtered";
  }
}

TEST_F(DenoiseTest, OnePixelFocusKeepsItsLevel) {
  constexpr uint32_t kWide = 192, kTall = 108;
  const shader::GpuCamera cam = camera({1.5f, 1.1f, 1.5f}, {0.0f, 0.25f, 0.0f}, kWide, kTall);
  const std::vector<float> reference =
      referenceLayer(device(), scene(), cam, kCausticsIllumination, kWide, kTall);
  passes::Renderer r(device(), scene(), settings(4.0f, true, kWide, kTall));
  std::vector<float> raw, denoised;
  for (uint32_t f = 0; f < 8; ++f) {
    r.renderFrame(cam, f);
    raw = r.readCaustics(kCausticsIllumination);
    denoised = r.readCausticLayer(kCausticsIllumination);
  }
  const double eRaw = rmse(raw, reference), eDen = rmse(denoised, reference);
  const size_t focus =
      size_t(std::max_element(reference.begin(), reference.end()) - reference.begin());
  std::cout << "4 rays per texel: RMSE raw frame " << eRaw << ", denoised " << eDen
            << "; focus pixel reference " << reference[focus] << ", denoised " << denoised[focus]
            << ", raw " << raw[focus] << "\n";
  EXPECT_LT(eDen, 0.7 * eRaw) << "denoised " << eDen << " vs raw " << eRaw;
  EXPECT_NEAR(denoised[focus], reference[focus], 0.1f * reference[focus]);
}

// (a') The mixed layer, filtered on its own: scenes/glass_sphere_mirror's focus seen in the
// mirror (z = -0.8) is a mixed caustic (L S D S E); the camera sees the mirror, not the floor
// focus. Same protocol as (a) on caustics_mixed.
TEST_F(DenoiseTest, MixedLayerLowersError) {
  const std::unique_ptr<scene::GpuScene> mirror = mirrorScene();
  const shader::GpuCamera cam = camera(kMirrorEye, kMirrorTarget);
  const std::vector<float> reference = referenceLayer(device(), *mirror, cam, kCausticsMixed);
  ASSERT_GT(*std::max_element(reference.begin(), reference.end()), 1.0f)
      << "the camera should see the mirrored focus";
  passes::Renderer r(device(), *mirror, settings(0.5f, true));
  constexpr uint32_t kFrames = 8;
  std::vector<float> raw, mean(reference.size(), 0.0f), denoised;
  for (uint32_t f = 0; f < kFrames; ++f) {
    r.renderFrame(cam, f);
    raw = r.readCaustics(kCausticsMixed);
    denoised = r.readCausticLayer(kCausticsMixed);
    for (size_t i = 0; i < raw.size(); ++i)
      mean[i] += raw[i] / float(kFrames);
    ASSERT_TRUE(allFinite(denoised)) << "frame " << f;
  }
  const double eRaw = rmse(raw, reference), eMean = rmse(mean, reference),
               eDen = rmse(denoised, reference);
  std::cout << "mixed RMSE vs reference: raw frame " << eRaw << ", raw " << kFrames
            << "-frame mean " << eMean << ", denoised " << eDen << "\n";
  EXPECT_LT(eDen, 0.5 * eRaw) << "denoised " << eDen << " vs raw " << eRaw;
  EXPECT_LT(eDen, eMean) << "denoised " << eDen << " vs the raw mean " << eMean;
  const float exposure = 8.0f / *std::max_element(reference.begin(), reference.end());
  writePng("mirror_mixed_reference.png", reference, exposure);
  writePng("mirror_mixed_noisy.png", raw, exposure);
  writePng("mirror_mixed_denoised.png", denoised, exposure);
}

// (a'') The mixed layer is seen through a specular event at the first surface, so where the view
// moved the first surface's motion does not carry it: after a camera step its history length is
// 1 at every pixel that has a value (no history), while the illumination layer keeps the
// reprojected history of the same pixels; a still camera keeps the mixed layer's history.
TEST_F(DenoiseTest, TheMixedLayerKeepsHistoryOnlyWhereTheViewIsStill) {
  const std::unique_ptr<scene::GpuScene> mirror = mirrorScene();
  // History lengths (alpha of the history image) over the pixels where the layer has a value.
  auto lengths = [](const std::vector<float>& h) {
    double sum = 0.0;
    size_t n = 0;
    for (size_t i = 0; i + 3 < h.size(); i += 4) {
      if (h[i] + h[i + 1] + h[i + 2] <= 0.0f) continue;
      sum += double(h[i + 3]);
      ++n;
    }
    return std::pair<double, size_t>(n ? sum / double(n) : 0.0, n);
  };
  for (bool moving : {false, true}) {
    passes::Renderer r(device(), *mirror, settings(0.5f, true));
    for (uint32_t f = 0; f < 3; ++f) {
      const glm::vec3 step = moving ? float(f) * glm::vec3(0.004f, 0.0f, 0.0f) : glm::vec3(0.0f);
      r.renderFrame(camera(kMirrorEye + step, kMirrorTarget + step), f);
    }
    const auto [mixed, nMixed] = lengths(r.readImage(passes::res::kCausticsMixedHistory));
    const auto [illum, nIllum] = lengths(r.readImage(kCausticsIlluminationHistory));
    ASSERT_GT(nMixed, 20u) << "the camera should see the mirrored focus";
    ASSERT_GT(nIllum, 20u);
    if (moving) {
      EXPECT_EQ(mixed, 1.0) << "the mixed layer kept history where the view moved";
      EXPECT_GT(illum, 2.0) << "the illumination layer lost its reprojected history";
    } else {
      EXPECT_GT(mixed, 2.9) << "a still view lost the mixed layer's history";
    }
  }
}

// (b) Bounded (static camera): the temporal result mixes this frame's value with the history
// clamped to a box around the 3x3 mean (clamp(h, lo, hi) <= max(h, mean), mean <= the 3x3 max),
// and an a-trous chain of n steps is a convex combination over |q - p| <= R = 2 (2^n - 1). So
// every output is >= 0 and <= max(max of the raw frame over R + 1 px, max of the previous
// history over R px); on the first frame (no history) the raw frame alone bounds it.
TEST_F(DenoiseTest, NeverBrighterThanItsNeighbourhood) {
  const shader::GpuCamera cam = camera(kEye, kFocus);
  passes::FrameSettings s = settings(0.5f, true);
  s.denoiser.atrousIterations = 2;
  const int radius = 2 * ((1 << 2) - 1);
  passes::Renderer r(device(), scene(), s);
  std::vector<float> history(size_t(kW) * kH * 4, 0.0f);  // the previous frame's, rgb + length
  auto windowMax = [](const std::vector<float>& v, size_t stride, int x, int y, int ch, int rad) {
    float m = 0.0f;
    for (int qy = std::max(0, y - rad); qy <= std::min(int(kH) - 1, y + rad); ++qy) {
      for (int qx = std::max(0, x - rad); qx <= std::min(int(kW) - 1, x + rad); ++qx)
        m = std::max(m, v[stride * (size_t(qy) * kW + size_t(qx)) + size_t(ch)]);
    }
    return m;
  };
  for (uint32_t f = 0; f < 4; ++f) {
    r.renderFrame(cam, f);
    const std::vector<float> c = r.readCaustics(kCausticsIllumination);
    const std::vector<float> out = r.readImage(kCausticsIlluminationDenoised);
    size_t violations = 0, checked = 0, lit = 0;
    double worst = 0.0;
    for (int y = 0; y < int(kH); ++y) {
      for (int x = 0; x < int(kW); ++x) {
        for (int ch = 0; ch < 3; ++ch) {
          const float bound = std::max(windowMax(c, 3, x, y, ch, radius + 1),
                                       windowMax(history, 4, x, y, ch, radius));
          const float v = out[4 * (size_t(y) * kW + size_t(x)) + size_t(ch)];
          ++checked;
          if (v > 0.0f) ++lit;
          if (!(v >= 0.0f) || v > bound * (1.0f + 1e-5f) + 1e-7f) {
            ++violations;
            worst = std::max(worst, double(v) - double(bound));
          }
        }
      }
    }
    EXPECT_EQ(violations, 0u) << "frame " << f << ": " << violations << " of " << checked
                              << " values above their bound (worst by " << worst << ") or < 0";
    EXPECT_GT(lit, checked / 10) << "frame " << f << ": the caustic should light the output";
    history = r.readImage(kCausticsIlluminationHistory);
  }
}

// (c) Disocclusion resets the history: after 6 frames at camera A, one frame at B (translated
// 0.25 m sideways) keeps the history where all four reprojected taps see the same plane (length
// 7, shorter only where the shot-noise clamp moved the history: never longer) and resets it
// (length 1, colour = this frame's raw value) where none does; resetHistory() resets every pixel.
TEST_F(DenoiseTest, DisocclusionResetsHistory) {
  const glm::vec3 shift(0.08f, 0.0f, 0.08f);  // perpendicular to the view's horizontal direction
  const shader::GpuCamera a = camera(kEye, kFocus);
  const shader::GpuCamera b = camera(kEye + shift, kFocus + shift);
  passes::Renderer r(device(), scene(), settings(0.5f, true));
  constexpr uint32_t kFramesA = 6;
  for (uint32_t f = 0; f < kFramesA; ++f)
    r.renderFrame(a, f);
  const std::vector<float> posA = r.readImage(passes::res::kPosition);
  const std::vector<float> nrmA = r.readImage(passes::res::kNormal);
  {
    const std::vector<float> h = r.readImage(kCausticsIlluminationHistory);
    for (size_t i = 0; i < size_t(kW) * kH; ++i) {
      if (posA[4 * i + 3] > 0.0f) {
        ASSERT_NEAR(h[4 * i + 3], float(kFramesA), 1e-3f) << i;
      }
    }
  }
  r.renderFrame(b, kFramesA);
  const std::vector<float> pos = r.readImage(passes::res::kPosition);
  const std::vector<float> nrm = r.readImage(passes::res::kNormal);
  const std::vector<float> motion = r.readImage(passes::res::kMotion);
  const std::vector<float> h = r.readImage(kCausticsIlluminationHistory);
  const std::vector<float> c = r.readCaustics(kCausticsIllumination);
  size_t revealed = 0, kept = 0, keptFull = 0;
  for (int y = 0; y < int(kH); ++y) {
    for (int x = 0; x < int(kW); ++x) {
      const size_t i = size_t(y) * kW + size_t(x);
      if (pos[4 * i + 3] <= 0.0f) continue;
      const glm::vec3 p(pos[4 * i], pos[4 * i + 1], pos[4 * i + 2]);
      const glm::vec3 n(nrm[4 * i], nrm[4 * i + 1], nrm[4 * i + 2]);
      const float depth = pos[4 * i + 3];
      // The four bilinear taps in frame A (denoise_temporal.comp.glsl), classified with margins
      // around the shader's tolerances (plane 1 % of depth, normal cosine 0.9).
      const float fx = float(x) + 0.5f - motion[4 * i] - 0.5f;
      const float fy = float(y) + 0.5f - motion[4 * i + 1] - 0.5f;
      int same = 0, other = 0;
      for (int j = 0; j <= 1; ++j) {
        for (int k = 0; k <= 1; ++k) {
          const int qx = int(std::floor(fx)) + k, qy = int(std::floor(fy)) + j;
          if (qx < 0 || qy < 0 || qx >= int(kW) || qy >= int(kH)) {
            ++other;
            continue;
          }
          const size_t q = size_t(qy) * kW + size_t(qx);
          const glm::vec3 pq(posA[4 * q], posA[4 * q + 1], posA[4 * q + 2]);
          const glm::vec3 nq(nrmA[4 * q], nrmA[4 * q + 1], nrmA[4 * q + 2]);
          const float plane = std::abs(glm::dot(n, pq - p));
          if (posA[4 * q + 3] <= 0.0f || plane > 0.03f * depth || glm::dot(n, nq) < 0.8f) {
            ++other;
          } else if (plane < 0.003f * depth && glm::dot(n, nq) > 0.97f) {
            ++same;
          }
        }
      }
      if (other == 4) {
        ++revealed;
        EXPECT_EQ(h[4 * i + 3], 1.0f) << "revealed pixel (" << x << ", " << y << ")";
        for (int ch = 0; ch < 3; ++ch) {
          EXPECT_NEAR(h[4 * i + size_t(ch)], c[3 * i + size_t(ch)],
                      1e-6f + 1e-5f * c[3 * i + size_t(ch)])
              << "revealed pixel (" << x << ", " << y << ") keeps history colour";
        }
      } else if (same == 4) {
        ++kept;
        EXPECT_LE(h[4 * i + 3], float(kFramesA + 1) + 1e-3f) << "pixel (" << x << ", " << y << ")";
        EXPECT_GT(h[4 * i + 3], 1.0f) << "kept pixel (" << x << ", " << y << ") lost its history";
        if (std::abs(h[4 * i + 3] - float(kFramesA + 1)) < 1e-3f) ++keptFull;
      }
    }
  }
  std::cout << "camera move: " << revealed << " revealed pixels, " << kept << " kept, " << keptFull
            << " of them at full length\n";
  EXPECT_GT(keptFull, kept * 9 / 10) << "the clamp shortened most of the kept history";
  EXPECT_GT(revealed, 30u);  // the image edge and the floor behind the sphere
  EXPECT_GT(kept, size_t(kW) * kH / 4);

  r.resetHistory();
  r.renderFrame(b, kFramesA + 1);
  const std::vector<float> hr = r.readImage(kCausticsIlluminationHistory);
  const std::vector<float> motionReset = r.readImage(passes::res::kMotion);
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    if (pos[4 * i + 3] > 0.0f) {
      ASSERT_EQ(hr[4 * i + 3], 1.0f) << "after resetHistory, pixel " << i;
    }
    ASSERT_EQ(motionReset[4 * i], 0.0f) << "after resetHistory, pixel " << i;
    ASSERT_EQ(motionReset[4 * i + 1], 0.0f) << "after resetHistory, pixel " << i;
  }
  EXPECT_TRUE(allFinite(hr));
  EXPECT_TRUE(allFinite(r.readImage(kCausticsIlluminationDenoised)));
}

// (d) Finite everywhere: a view of bare floor far from the focus (no deposit: exactly zero after
// the filter), the history after resetHistory, the denoised mixed layer; composite sums the
// denoised layers (compositeLayers = illumination + mixed: hdr is their sum).
TEST_F(DenoiseTest, FiniteAndZeroWithoutCaustics) {
  passes::FrameSettings s = settings(0.5f, true);
  s.compositeLayers = passes::kCompositeIllumination | passes::kCompositeMixed;
  passes::Renderer r(device(), scene(), s);
  const shader::GpuCamera empty = camera({1.5f, 0.4f, 1.5f}, {1.9f, 0.0f, 1.9f});
  const shader::GpuCamera focus = camera(kEye, kFocus);
  const std::vector<std::string> outputs = {passes::res::kCausticsIlluminationDenoised,
                                            passes::res::kCausticsMixedDenoised,
                                            passes::res::kCausticsIlluminationHistory,
                                            passes::res::kCausticsMixedHistory, passes::res::kHdr};
  for (uint32_t f = 0; f < 5; ++f) {
    if (f == 2) r.resetHistory();
    r.renderFrame(f < 3 ? empty : focus, f);
    ASSERT_TRUE(r.denoiseRan());
    for (const auto& name : outputs) {
      ASSERT_TRUE(r.resources().has(name)) << name;
      EXPECT_TRUE(allFinite(r.readImage(name))) << name << ", frame " << f;
    }
    const std::vector<float> raw = r.readCaustics(kCausticsIllumination);
    const std::vector<float> den = r.readImage(kCausticsIlluminationDenoised);
    const std::vector<float> mixed = r.readImage(passes::res::kCausticsMixedDenoised);
    const std::vector<float> hdr = r.readImage(passes::res::kHdr);
    if (f < 3) {
      ASSERT_TRUE(std::all_of(raw.begin(), raw.end(), [](float v) { return v == 0.0f; }))
          << "the far view should receive no caustic (frame " << f << ")";
      EXPECT_TRUE(std::all_of(den.begin(), den.end(), [](float v) { return v == 0.0f; }))
          << "zero caustics must stay zero (frame " << f << ")";
    } else {
      EXPECT_GT(*std::max_element(den.begin(), den.end()), 0.0f);
    }
    for (size_t i = 0; i < size_t(kW) * kH; ++i) {
      for (size_t ch = 0; ch < 3; ++ch) {
        const float sum = den[4 * i + ch] + mixed[4 * i + ch];
        ASSERT_NEAR(hdr[4 * i + ch], sum, 1e-5f * std::abs(sum) + 1e-7f)
            << "hdr vs denoised layers, pixel " << i << " channel " << ch << ", frame " << f;
      }
    }
  }
}

// The tile skip (shared/denoise.h kDenoiseTile) only skips work: with it and without it the
// denoised layers agree, frame after frame, on a view where most tiles are black; skipped pixels
// are exactly 0 in both. (Not bit for bit: the two shader paths may round a fused multiply-add
// differently, seen as 1 ulp at frame 3 on lavapipe.) Frames 4-7 move the camera sideways, so
// the caustic leaves tiles it lit: their stale output must be cleared (denoise_tile_lists'
// clear entries), since an unlisted tile keeps what it holds.
TEST_F(DenoiseTest, TileSkipChangesNothing) {
  const glm::vec3 right = glm::vec3(passes::lookAtCameraToWorld(kEye, kFocus)[0]);
  passes::FrameSettings on = settings(0.5f, true), off = on;
  off.denoiser.skipInactiveTiles = false;
  passes::Renderer a(device(), scene(), on), b(device(), scene(), off);
  for (uint32_t f = 0; f < 8; ++f) {
    const glm::vec3 shift = float(f < 4 ? 0 : f - 3) * 0.25f * right;
    const shader::GpuCamera cam = camera(kEye + shift, kFocus + shift);
    a.renderFrame(cam, f);
    b.renderFrame(cam, f);
    const std::vector<float> da = a.readCausticLayer(kCausticsIllumination);
    const std::vector<float> db = b.readCausticLayer(kCausticsIllumination);
    ASSERT_EQ(da.size(), db.size());
    size_t black = 0;
    for (size_t i = 0; i < da.size(); ++i) {
      ASSERT_NEAR(da[i], db[i], 1e-5f * std::max(std::abs(db[i]), 1e-3f))
          << "frame " << f << ", pixel " << i / 3;
      ASSERT_EQ(da[i] == 0.0f, db[i] == 0.0f) << "frame " << f << ", pixel " << i / 3;
      black += da[i] == 0.0f;
    }
    EXPECT_GT(black, 0u) << "frame " << f << ": no black pixel, nothing to skip";
  }
}

// (e) Motion vectors. Frame 1: zero everywhere (no previous camera). Frame 2, the camera moved by
// d along its right axis: a point at linear depth z moved by -d f / z px horizontally
// (f = H / (2 tan(yfov / 2)) px), 0 vertically; background 0.
TEST_F(DenoiseTest, MotionVectorsMatchTheCameraTranslation) {
  passes::FrameSettings s = settings(1.0f, false);
  s.caustics = false;
  passes::Renderer r(device(), scene(), s);
  const glm::mat4 toWorld = passes::lookAtCameraToWorld(kEye, kFocus);
  const glm::vec3 right = glm::vec3(toWorld[0]);
  const float d = 0.05f;
  r.renderFrame(camera(kEye, kFocus), 0);
  const std::vector<float> m0 = r.readImage(passes::res::kMotion);
  EXPECT_TRUE(std::all_of(m0.begin(), m0.end(), [](float v) { return v == 0.0f; }));
  r.renderFrame(camera(kEye + d * right, kFocus + d * right), 1);
  const std::vector<float> m = r.readImage(passes::res::kMotion);
  const std::vector<float> pos = r.readImage(passes::res::kPosition);
  const double f = 0.5 * double(kH) / std::tan(0.5 * double(kYfov));
  size_t checked = 0;
  double worst = 0.0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const float z = pos[4 * i + 3];
    if (z <= 0.0f) {
      EXPECT_EQ(m[4 * i], 0.0f);
      EXPECT_EQ(m[4 * i + 1], 0.0f);
      continue;
    }
    const double expected = -double(d) * f / double(z);
    worst =
        std::max({worst, std::abs(double(m[4 * i]) - expected), std::abs(double(m[4 * i + 1]))});
    EXPECT_NEAR(m[4 * i], expected, 0.01) << "pixel " << i << " at depth " << z;
    EXPECT_NEAR(m[4 * i + 1], 0.0, 0.01) << "pixel " << i;
    ++checked;
  }
  std::cout << "motion vectors: " << checked << " pixels, worst error " << worst << " px\n";
  EXPECT_GT(checked, size_t(kW) * kH / 2);
}

// The a-trous chain (no GPU): every iteration count 1..8 reads the temporal image first, never
// writes what it reads, has a descriptor set for each step and ends in the output.
// Skip what a scene does not need: without a Monte Carlo light (glass_sphere: one point light, no
// sky) direct_sampled is 0 and the denoiser leaves it alone, while the caustic layers are
// filtered; a sky set later (the viewer's slider) brings it back with a fresh history, and the
// denoised sky light keeps the raw frame's mean.
TEST_F(DenoiseTest, DirectSampledIsDenoisedOnlyWithAMonteCarloLight) {
  ASSERT_FALSE(scene().hasSampledLight()) << "glass_sphere has a point light and no sky";
  passes::Renderer r(device(), scene(), settings(0.5f, true));
  const shader::GpuCamera cam = camera(kEye, kFocus);
  auto resets = [&] { return r.stats().at("denoise_history_resets"); };
  for (uint32_t f = 0; f < 2; ++f) {
    r.renderFrame(cam, f);
    ASSERT_TRUE(r.denoiseRan());
    EXPECT_FALSE(r.sampledDenoiseRan()) << "frame " << f;
    const std::vector<float> raw = r.readImage(passes::res::kDirectSampled);
    for (size_t i = 0; i < raw.size(); i += 4) {
      ASSERT_TRUE(raw[i] == 0.0f && raw[i + 1] == 0.0f && raw[i + 2] == 0.0f)
          << "direct_sampled without a Monte Carlo light must be 0: pixel " << i / 4 << ", frame "
          << f;
    }
    const std::vector<float> caustic = r.readCausticLayer(kCausticsIllumination);
    EXPECT_GT(*std::max_element(caustic.begin(), caustic.end()), 0.0f)
        << "the caustic layer is still filtered (frame " << f << ")";
  }
  const double before = resets();
  scene().setEnvironmentLevels({1.0f, 1.0f, 1.0f}, 0.5f, 0.0f);
  ASSERT_TRUE(scene().hasSampledLight());
  r.renderFrame(cam, 2);
  EXPECT_TRUE(r.sampledDenoiseRan());
  EXPECT_EQ(resets(), before + 1.0) << "the sky's first frame must start without history";
  const std::vector<float> raw = r.readImage(passes::res::kDirectSampled);
  const std::vector<float> den = r.readImage(passes::res::kDirectSampledDenoised);
  ASSERT_TRUE(allFinite(den));
  double rawSum = 0.0, denSum = 0.0;
  for (size_t i = 0; i < raw.size(); i += 4) {
    for (size_t c = 0; c < 3; ++c) {
      rawSum += double(raw[i + c]);
      denSum += double(den[i + c]);
    }
  }
  ASSERT_GT(rawSum, 0.0) << "the sky lights nothing";
  EXPECT_NEAR(denSum / rawSum, 1.0, 1e-3) << "the denoised sky light's mean";
  scene().setEnvironmentLevels({1.0f, 1.0f, 1.0f}, 0.0f, 0.0f);
  EXPECT_FALSE(scene().hasSampledLight());
  r.renderFrame(cam, 3);
  EXPECT_FALSE(r.sampledDenoiseRan());
}

TEST(DenoiseLogic, AtrousChainEndsInTheOutput) {
  for (uint32_t n = 1; n <= 8; ++n) {
    int src = 0;
    for (uint32_t i = 0; i < n; ++i) {
      const int dst = passes::atrousTarget(i, n);
      EXPECT_NE(src, dst) << "iteration " << i << " of " << n;
      EXPECT_NO_THROW(passes::atrousSetIndex(src, dst)) << src << " -> " << dst;
      src = dst;
    }
    EXPECT_EQ(src, 3) << n << " iterations";
  }
  EXPECT_THROW(passes::atrousSetIndex(3, 1), std::logic_error);
}

// Absurd denoiser settings fail at construction, naming the setting.
TEST_F(DenoiseTest, RejectsAbsurdSettings) {
  auto expectThrow = [&](passes::FrameSettings s, const std::string& what) {
    try {
      passes::Renderer r(device(), scene(), s);
      ADD_FAILURE() << "no error for " << what;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  passes::FrameSettings s = settings(0.5f, true);
  s.denoiser.maxHistory = 0;
  expectThrow(s, "maxHistory");
  s = settings(0.5f, true);
  s.denoiser.atrousIterations = 9;
  expectThrow(s, "atrousIterations");
  s = settings(0.5f, true);
  s.denoiser.atrousWideIterations = 9;
  expectThrow(s, "atrousWideIterations");
  s = settings(0.5f, true);
  s.denoiser.clampSigma = -1.0f;
  expectThrow(s, "clampSigma");
  s = settings(0.5f, true);
  s.denoiser.sigmaLuminance = 0.0f;
  expectThrow(s, "sigmaLuminance");
}

}  // namespace
}  // namespace caustics::test
