// Caustic passes on a validated device (lavapipe on CPU machines): light_maps + caustic_trace
// against analytic answers (docs/runtime.md, "Caustic tracing").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <numeric>

#include "caustic_harness.h"
#include "shared/optics.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

constexpr uint32_t kW = 96;
constexpr uint32_t kH = 96;

std::filesystem::path tempDir(const std::string& name) {
  const auto d = std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "caustics" / name;
  std::filesystem::create_directories(d);
  return d;
}

passes::FrameSettings baseSettings() {
  passes::FrameSettings s;
  s.width = kW;
  s.height = kH;
  s.mapResolution = 64;
  s.raysPerTexel = 1.0f;
  s.maxDepth = 3;
  s.seed = 1;
  return s;
}

bool allFinite(const std::vector<glm::vec3>& img) {
  return std::all_of(img.begin(), img.end(), [](const glm::vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
  });
}

// --- the mirror scene ---------------------------------------------------------------------------
// A diffuse floor (albedo 0.8) at y = 0, a perfect mirror (metallic 1, roughness 0, base colour 1)
// in the plane x = 1 facing -x (y in [0.05, 1.2], z in [-0.8, 0.8]), a 2 cd point light at
// (0, 1, 0). The reflected light on the floor is the direct light of the mirror image at (2, 1, 0)
// where the line from the image to the floor point crosses the mirror rectangle.
constexpr float kLightI = 2.0f;
constexpr float kAlbedo = 0.8f;
const glm::vec3 kLight(0.0f, 1.0f, 0.0f);
const glm::vec3 kImage(2.0f, 1.0f, 0.0f);

std::filesystem::path writeMirrorScene(const std::filesystem::path& dir) {
  const std::vector<TestMaterial> materials = {
      {{kAlbedo, kAlbedo, kAlbedo, 1.0f}, 0.0f, 1.0f},  // floor
      {{1.0f, 1.0f, 1.0f, 1.0f}, 1.0f, 0.0f}};          // mirror
  const std::vector<TestMesh> meshes = {
      makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
      makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 1)};
  return writeGltf(dir, "mirror", meshes, materials, {{kLight, kLightI}});
}

shader::GpuCamera mirrorCamera() {
  return makeCamera({-0.4f, 2.6f, 0.0f}, {-0.4f, 0.0f, 0.0f}, {1, 0, 0}, 1.1f, kW, kH);
}

// Is floor point p lit through the mirror? `margin` shrinks (> 0) or grows (< 0) the rectangle.
bool inReflection(glm::vec3 p, float margin) {
  if (p.x >= 1.0f) return false;
  const float t = (kImage.x - 1.0f) / (kImage.x - p.x);  // where the image->p line meets x = 1
  const glm::vec3 c = kImage + t * (p - kImage);
  return c.y >= 0.05f + margin && c.y <= 1.2f - margin && std::abs(c.z) <= 0.8f - margin;
}

float mirroredDirect(glm::vec3 p) {
  const glm::vec3 toImage = kImage - p;
  const float d = glm::length(toImage);
  return shader::lambertPointLight(glm::vec3(kAlbedo), glm::vec3(kLightI), toImage.y / d, d).x;
}

bool isFloor(const glm::vec4& pos) {
  return pos.w > 0.0f && std::abs(pos.y) < 1e-3f;
}

class CausticsTest : public VulkanTest {};

class MirrorTest : public CausticsTest, public ::testing::WithParamInterface<bool> {};

// THE MIRROR TEST: caustic radiance = direct light of the mirrored source, pixel by pixel (in
// 6x6-pixel blocks against noise) and on average; zero outside the reflection.
TEST_P(MirrorTest, ReflectionEqualsMirroredLight) {
  const bool fixedPoint = GetParam();
  const auto gltf = writeMirrorScene(tempDir(fixedPoint ? "mirror_fixed" : "mirror_float"));
  passes::CausticOptions options;
  options.forceFixedPoint = fixedPoint;
  auto settings = baseSettings();
  settings.raysPerTexel = 16.0f;
  CausticHarness h(device(), bake(gltf), gltf, mirrorCamera(), settings, options);
  ASSERT_EQ(h.fixedPoint(), fixedPoint || !device().caps().bufferFloat32AtomicAdd);
  constexpr uint32_t kFrames = 8;  // 128 rays per texel
  std::vector<std::vector<glm::vec3>> frames;
  std::vector<glm::vec3> img(size_t(kW) * kH, glm::vec3(0.0f));
  for (uint32_t f = 0; f < kFrames; ++f) {
    settings.frame = f;
    frames.push_back(h.frame(settings));
    for (size_t i = 0; i < img.size(); ++i)
      img[i] += frames.back()[i] / float(kFrames);
  }
  EXPECT_EQ(h.ran(), (std::vector<std::string>{"light_maps", "caustic_trace"}));
  ASSERT_TRUE(allFinite(img));
  const auto stats = h.stats();
  EXPECT_GT(stats.at("rays_traced"), 0.0);
  EXPECT_EQ(stats.at("invalid"), 0.0);
  EXPECT_EQ(stats.at("saturated"), 0.0);
  EXPECT_EQ(stats.at("lights_traced"), 1.0);
  EXPECT_EQ(stats.at("lights_skipped"), 0.0);

  const auto& pos = h.positions();
  std::vector<glm::vec3> analytic(img.size(), glm::vec3(0.0f));
  for (size_t i = 0; i < img.size(); ++i) {
    if (isFloor(pos[i]) && inReflection(glm::vec3(pos[i]), 0.0f))
      analytic[i] = glm::vec3(mirroredDirect(glm::vec3(pos[i])));
  }
  const auto dir = tempDir(fixedPoint ? "mirror_fixed" : "mirror_float");
  writePng(dir / "caustics.png", kW, kH, img, 20.0f);
  writePng(dir / "analytic.png", kW, kH, analytic, 20.0f);
  double sumC = 0.0, sumA = 0.0;
  size_t inside = 0, outsideNonZero = 0, outside = 0;
  for (size_t i = 0; i < img.size(); ++i) {
    const glm::vec3 p(pos[i]);
    if (isFloor(pos[i]) && inReflection(p, 0.03f)) {
      sumC += double(img[i].x);
      sumA += double(mirroredDirect(p));
      ++inside;
      // Grey light, grey albedo: every channel carries the same estimate.
      EXPECT_NEAR(img[i].y, img[i].x, 1e-4f * (1.0f + img[i].x));
    } else if (!(isFloor(pos[i]) && inReflection(p, -0.06f))) {
      ++outside;
      if (img[i] != glm::vec3(0.0f)) ++outsideNonZero;
    }
  }
  ASSERT_GT(inside, 1500u) << "the camera must see the reflected patch";
  ASSERT_GT(outside, 1000u);
  EXPECT_EQ(outsideNonZero, 0u) << "caustic radiance outside the reflection";
  EXPECT_NEAR(sumC / sumA, 1.0, 0.03)
      << "mean caustic " << sumC / inside << " vs mirrored direct " << sumA / inside;
  // 6x6 blocks fully inside the patch: within 4 standard errors (from the spread of the frames)
  // plus 3 % (pixel-footprint approximation of the splat).
  int blocks = 0, bad = 0;
  double maxRelErr = 0.0;
  for (uint32_t by = 0; by + 6 <= kH; by += 6) {
    for (uint32_t bx = 0; bx + 6 <= kW; bx += 6) {
      double c = 0.0, a = 0.0;
      std::vector<double> perFrame(kFrames, 0.0);
      bool full = true;
      for (uint32_t y = by; y < by + 6 && full; ++y) {
        for (uint32_t x = bx; x < bx + 6; ++x) {
          const size_t i = size_t(y) * kW + x;
          if (!isFloor(pos[i]) || !inReflection(glm::vec3(pos[i]), 0.03f)) {
            full = false;
            break;
          }
          c += double(img[i].x);
          a += double(mirroredDirect(glm::vec3(pos[i])));
          for (uint32_t f = 0; f < kFrames; ++f)
            perFrame[f] += double(frames[f][i].x);
        }
      }
      if (!full) continue;
      ++blocks;
      double var = 0.0;
      for (double v : perFrame)
        var += (v - c) * (v - c);
      const double stdErr = std::sqrt(var / (kFrames - 1) / kFrames);
      if (std::abs(c - a) > 4.0 * stdErr + 0.03 * a) {
        ++bad;
        ADD_FAILURE() << "block (" << bx << ", " << by << "): caustic " << c / 36 << " vs "
                      << a / 36 << " (standard error " << stdErr / 36 << ")";
      }
      maxRelErr = std::max(maxRelErr, std::abs(c / a - 1.0));
    }
  }
  EXPECT_GT(blocks, 30);
  EXPECT_EQ(bad, 0);
  std::cout << "mirror: mean caustic / mirrored direct = " << sumC / sumA << ", " << blocks
            << " blocks, largest block error " << maxRelErr * 100.0 << " %\n";
}
INSTANTIATE_TEST_SUITE_P(Accumulation, MirrorTest, ::testing::Values(false, true),
                         [](const auto& p) { return p.param ? "FixedPoint" : "Float"; });

TEST_F(CausticsTest, SameSeedIsBitIdenticalDifferentSeedsDiffer) {
  const auto gltf = writeMirrorScene(tempDir("mirror_seed"));
  const auto settings = baseSettings();
  CausticHarness h(device(), bake(gltf), gltf, mirrorCamera(), settings);
  h.frame(settings);
  const auto a = h.words();
  h.frame(settings);
  const auto b = h.words();
  auto other = settings;
  other.seed = 2;
  h.frame(other);
  const auto c = h.words();
  auto later = settings;
  later.frame = 1;
  h.frame(later);
  const auto d = h.words();
  ASSERT_EQ(a.size(), size_t(kW) * kH * 3);
  EXPECT_TRUE(a == b) << "same seed and frame must give a bit-identical caustic buffer";
  EXPECT_FALSE(a == c) << "seeds 1 and 2 gave the same buffer";
  EXPECT_FALSE(a == d) << "frames 0 and 1 gave the same buffer";
  EXPECT_GT(std::count_if(a.begin(), a.end(), [](uint32_t w) { return w != 0; }), 1000);
}

// Error against a long accumulation falls as N^-1/2 with the rays per texel (fractional N too).
TEST_F(CausticsTest, ErrorFallsAsInverseSquareRootOfRays) {
  const auto gltf = writeMirrorScene(tempDir("mirror_convergence"));
  auto settings = baseSettings();
  CausticHarness h(device(), bake(gltf), gltf, mirrorCamera(), settings);
  auto refSettings = settings;
  refSettings.raysPerTexel = 16.0f;
  refSettings.seed = 1000;
  const auto ref = h.accumulate(refSettings, 16);  // 256 rays per texel
  const auto& pos = h.positions();
  std::vector<size_t> region;
  double refMean = 0.0;
  for (size_t i = 0; i < ref.size(); ++i) {
    if (isFloor(pos[i]) && inReflection(glm::vec3(pos[i]), 0.03f)) {
      region.push_back(i);
      refMean += double(ref[i].x);
    }
  }
  ASSERT_GT(region.size(), 1000u);
  refMean /= double(region.size());
  const std::vector<float> rays = {0.25f, 0.5f, 1.0f, 2.0f, 4.0f};
  std::vector<double> lx, ly;
  for (float n : rays) {
    double mse = 0.0;
    const uint32_t trials = 2;
    for (uint32_t t = 0; t < trials; ++t) {
      auto s = settings;
      s.raysPerTexel = n;
      s.seed = 10 + t;
      const auto img = h.frame(s);
      for (size_t i : region)
        mse += double(img[i].x - ref[i].x) * double(img[i].x - ref[i].x);
    }
    const double rel = std::sqrt(mse / double(region.size() * trials)) / refMean;
    lx.push_back(std::log(n));
    ly.push_back(std::log(rel));
  }
  const double mx = std::accumulate(lx.begin(), lx.end(), 0.0) / double(lx.size());
  const double my = std::accumulate(ly.begin(), ly.end(), 0.0) / double(ly.size());
  double sxy = 0.0, sxx = 0.0;
  for (size_t i = 0; i < lx.size(); ++i) {
    sxy += (lx[i] - mx) * (ly[i] - my);
    sxx += (lx[i] - mx) * (lx[i] - mx);
  }
  const double slope = sxy / sxx;
  EXPECT_GT(slope, -0.65);
  EXPECT_LT(slope, -0.35);
  std::cout << "caustic error slope (log-log, rays per texel 0.25..4): " << slope << "\n";
}

// A scene without specular material: the baker culls its light, no pass runs, nothing traced.
TEST_F(CausticsTest, DiffuseSceneDispatchesNothing) {
  const std::vector<TestMaterial> materials = {{{0.8f, 0.8f, 0.8f, 1.0f}, 0.0f, 1.0f}};
  const std::vector<TestMesh> meshes = {
      makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
      makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 0)};
  const auto gltf =
      writeGltf(tempDir("diffuse"), "diffuse", meshes, materials, {{kLight, kLightI}});
  const auto settings = baseSettings();
  formats::Package pkg = bake(gltf);
  EXPECT_TRUE(pkg.lightViews.empty());
  CausticHarness h(device(), std::move(pkg), gltf, mirrorCamera(), settings);
  const auto img = h.frame(settings);
  EXPECT_TRUE(h.ran().empty()) << "passes ran: " << h.ran().size();
  const auto stats = h.stats();
  EXPECT_EQ(stats.at("rays_traced"), 0.0);
  EXPECT_EQ(stats.at("lights_traced"), 0.0);
  EXPECT_EQ(stats.at("lights_skipped"), 1.0);
  EXPECT_TRUE(std::all_of(img.begin(), img.end(), [](glm::vec3 v) { return v == glm::vec3(0); }));
}

// A view with zero ray budget dispatches nothing (its light counts as skipped).
TEST_F(CausticsTest, ZeroRayBudgetDispatchesNothing) {
  const auto gltf = writeMirrorScene(tempDir("mirror_budget"));
  const auto settings = baseSettings();
  formats::Package pkg = bake(gltf);
  ASSERT_FALSE(pkg.lightViews.empty());
  for (auto& v : pkg.lightViews)
    v.rayBudget = 0;
  CausticHarness h(device(), std::move(pkg), gltf, mirrorCamera(), settings);
  const auto img = h.frame(settings);
  const auto stats = h.stats();
  EXPECT_EQ(stats.at("rays_traced"), 0.0);
  EXPECT_EQ(stats.at("lights_traced"), 0.0);
  EXPECT_EQ(stats.at("lights_skipped"), 1.0);
  EXPECT_TRUE(std::all_of(img.begin(), img.end(), [](glm::vec3 v) { return v == glm::vec3(0); }));
}

// FrameSettings::caustics = false skips both passes; the buffer holds zeros.
TEST_F(CausticsTest, CausticsOffSkipsPasses) {
  const auto gltf = writeMirrorScene(tempDir("mirror_off"));
  auto settings = baseSettings();
  settings.caustics = false;
  CausticHarness h(device(), bake(gltf), gltf, mirrorCamera(), settings);
  const auto img = h.frame(settings);
  EXPECT_TRUE(h.ran().empty());
  EXPECT_TRUE(std::all_of(img.begin(), img.end(), [](glm::vec3 v) { return v == glm::vec3(0); }));
}

// scenes/glass_sphere: the brightest caustic pixel is the ball-lens focus at (-1/12, 0, 0).
TEST_F(CausticsTest, GlassSphereFocus) {
  const auto gltf =
      std::filesystem::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
  auto settings = baseSettings();
  settings.raysPerTexel = 4.0f;
  const glm::vec3 focus(-1.0f / 12.0f, 0.0f, 0.0f);
  const auto camera =
      makeCamera(focus + glm::vec3(-0.8f, 0.6f, 0.8f), focus, {0, 1, 0}, 0.6f, kW, kH);
  CausticHarness h(device(), bake(gltf), gltf, camera, settings);
  const auto img = h.accumulate(settings, 2);
  ASSERT_TRUE(allFinite(img));
  EXPECT_EQ(h.stats().at("invalid"), 0.0);
  size_t best = 0;
  for (size_t i = 0; i < img.size(); ++i) {
    if (img[i].x + img[i].y + img[i].z > img[best].x + img[best].y + img[best].z) best = i;
  }
  const glm::vec4 clip = camera.viewProj * glm::vec4(focus, 1.0f);
  const glm::vec2 px = (glm::vec2(clip) / clip.w * 0.5f + 0.5f) * glm::vec2(kW, kH);
  const glm::vec2 bestPx(float(best % kW) + 0.5f, float(best / kW) + 0.5f);
  EXPECT_LT(glm::length(bestPx - px), 3.0f)
      << "brightest caustic pixel (" << bestPx.x << ", " << bestPx.y << ") vs the focus at ("
      << px.x << ", " << px.y << ")";
  // ~180x the direct irradiance before Fresnel losses (scenes/README.md): far above direct light.
  const float direct = 0.8f * CAUSTICS_INV_PI * 2.4f;
  EXPECT_GT(img[best].x, 10.0f * direct);
  writePng(tempDir("glass_sphere") / "glass_sphere_caustics.png", kW, kH, img, 0.5f);
}

// scenes/metal_ring: the catacaustic's cusp lies on the floor at (0.141, 0, 0).
TEST_F(CausticsTest, MetalRingCusp) {
  const auto gltf =
      std::filesystem::path(CAUSTICS_SOURCE_DIR) / "scenes/metal_ring/metal_ring.gltf";
  auto settings = baseSettings();
  settings.mapResolution = 128;
  settings.raysPerTexel = 2.0f;
  const auto camera = makeCamera({0.0f, 1.5f, 0.0f}, {0, 0, 0}, {-1, 0, 0}, 0.55f, kW, kH);
  CausticHarness h(device(), bake(gltf), gltf, camera, settings);
  const auto img = h.accumulate(settings, 2);
  ASSERT_TRUE(allFinite(img));
  writePng(tempDir("metal_ring") / "metal_ring_caustics.png", kW, kH, img, 1.0f);
  // Brightest floor pixel near the x axis (|z| < 1.5 cm) inside the ring's far half.
  const auto& pos = h.positions();
  size_t best = SIZE_MAX;
  for (size_t i = 0; i < img.size(); ++i) {
    const glm::vec4 p = pos[i];
    if (!isFloor(p) || std::abs(p.z) > 0.015f || p.x < 0.0f || p.x > 0.28f) continue;
    if (best == SIZE_MAX || img[i].x > img[best].x) best = i;
  }
  ASSERT_NE(best, SIZE_MAX);
  EXPECT_NEAR(pos[best].x, 0.141f, 0.02f) << "cusp radiance " << img[best].x;
}

}  // namespace
}  // namespace caustics::test
