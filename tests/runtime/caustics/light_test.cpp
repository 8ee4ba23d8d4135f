// Physically based light (docs/runtime.md, "Light"): no hidden light, the environment (constant
// and equirectangular, importance sampled), area lights (emissive triangles) in the shading pass
// and as caustic sources, directional sources with an angular size. Analytic answers on small
// scenes, through the full Renderer on a validated device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include "caustic_harness.h"
#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "shared/optics.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr double kPiD = 3.14159265358979;
constexpr float kRho = 0.5f;  // the floor's albedo

std::filesystem::path tempDir(const std::string& name) {
  const auto d = std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "light" / name;
  std::filesystem::create_directories(d);
  return d;
}

TestMaterial diffuse(float rho) {
  return TestMaterial(glm::vec4(rho, rho, rho, 1.0f), 0.0f, 1.0f);
}

// An emissive material: radiance = factor * strength (KHR_materials_emissive_strength), black
// base colour so it reflects nothing.
TestMaterial emitter(float radiance, bool doubleSided = false) {
  TestMaterial m(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f), 0.0f, 1.0f);
  m.extra = {
      {"emissiveFactor", {1.0, 1.0, 1.0}},
      {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", radiance}}}}},
      {"doubleSided", doubleSided}};
  return m;
}

// Per-pixel layers averaged over frames.
struct Layers {
  uint32_t width = 0, height = 0;
  std::vector<float> position, direct, sampled, observation, illumination;  // 4 / 3 floats
  size_t at(uint32_t x, uint32_t y) const { return size_t(y) * width + x; }
  glm::vec3 pos(size_t i) const {
    return {position[4 * i], position[4 * i + 1], position[4 * i + 2]};
  }
  bool surface(size_t i) const { return position[4 * i + 3] > 0.0f; }
};

class LightTest : public VulkanTest {
 protected:
  // Renders `frames` frames (frame index 0..frames-1) of the package with `overrides` applied.
  Layers render(const std::filesystem::path& gltf, formats::Package package,
                const shader::GpuCamera& camera, uint32_t frames, bool caustics = false,
                const scene::LightOverrides& overrides = {}, bool reference = false) {
    scene::applyLightOverrides(package.environment, overrides);
    scene::GpuScene s(device(), std::move(package), gltf);
    passes::FrameSettings settings;
    settings.width = uint32_t(camera.resolution.x);
    settings.height = uint32_t(camera.resolution.y);
    settings.caustics = caustics;
    settings.mixedCaustics = false;
    settings.reference = reference;
    passes::Renderer r(device(), s, settings);
    Layers out;
    out.width = settings.width;
    out.height = settings.height;
    const size_t n = size_t(out.width) * out.height;
    out.direct.assign(n * 4, 0.0f);
    out.sampled.assign(n * 4, 0.0f);
    out.observation.assign(n * 4, 0.0f);
    out.illumination.assign(n * 3, 0.0f);
    auto add = [&](std::vector<float>& sum, const std::vector<float>& v) {
      for (size_t i = 0; i < sum.size() && i < v.size(); ++i)
        sum[i] += v[i] / float(frames);
    };
    for (uint32_t f = 0; f < frames; ++f) {
      shader::GpuCamera c = camera;
      c.frame = f;
      r.renderFrame(c, f);
      add(out.direct, r.readImage(passes::res::kDirect));
      add(out.sampled, r.readImage(passes::res::kDirectSampled));
      add(out.observation, r.readImage(passes::res::kObservation));
      if (caustics) add(out.illumination, r.readCaustics(passes::res::kCausticsIllumination));
    }
    out.position = r.readImage(passes::res::kPosition);
    return out;
  }
};

shader::GpuCamera lookAt(glm::vec3 eye, glm::vec3 target, float yfovDeg, uint32_t w, uint32_t h) {
  return passes::makeCamera(passes::lookAtCameraToWorld(eye, target), glm::radians(yfovDeg), w, h,
                            0.01f, 100.0f);
}

// A floor y = 0 of albedo kRho (20 x 20 m).
TestMesh floorMesh(uint32_t material) {
  return makeQuad({-10, 0, -10}, {20, 0, 0}, {0, 0, 20}, {0, 1, 0}, material);
}

// ---- Environment ---------------------------------------------------------------------------

// A white-ish unoccluded plane under a constant environment L reads rho L: every cosine-weighted
// environment ray leaves the scene (visibility 1), so the estimate rho L V is exact per sample.
// The background reads L, nothing else adds light.
TEST_F(LightTest, UnoccludedPlaneUnderAConstantEnvironmentReadsRhoL) {
  const auto dir = tempDir("constant_env");
  const auto gltf = writeGltf(dir, "plane", {floorMesh(0)}, {diffuse(kRho)}, {});
  scene::LightOverrides o;
  o.environment = "0.25,0.5,1";
  const Layers l =
      render(gltf, bake(gltf), lookAt({0, 3, 6}, {0, 0, 0}, 60.0f, 48, 32), 1, false, o);
  int plane = 0, background = 0;
  const float rho = std::round(kRho * 255.0f) / 255.0f;  // the G-buffer's RGBA8 albedo
  for (size_t i = 0; i < size_t(l.width) * l.height; ++i) {
    const glm::vec3 expect = l.surface(i) ? rho * glm::vec3(0.25f, 0.5f, 1.0f) : glm::vec3(0.0f);
    for (int c = 0; c < 3; ++c) {
      if (l.surface(i)) {
        ASSERT_NEAR(l.sampled[4 * i + c], expect[c], 1e-5f) << "pixel " << i;
        ASSERT_EQ(l.direct[4 * i + c], 0.0f) << "pixel " << i;  // no ambient, no lights
      } else {
        ASSERT_NEAR(l.direct[4 * i + c], (c == 0 ? 0.25f : c == 1 ? 0.5f : 1.0f), 1e-6f);
        ASSERT_EQ(l.sampled[4 * i + c], 0.0f);
      }
    }
    (l.surface(i) ? plane : background)++;
  }
  EXPECT_GT(plane, 300);
  EXPECT_GT(background, 100);
}

// An equirectangular map (64 x 32): sky 1 above the horizon with a 4 x 2-texel sun patch of 400
// at theta ~ 30 degrees, and 50 below theta = 135 degrees (light the plane cannot see: the map
// sampling draws most of its directions there and they must be rejected, not counted). The
// plane's outgoing radiance is (rho / pi) * sum over the upper-hemisphere texels of L_t * (the
// texel's cosine-weighted solid angle), integrated here finely; the MIS estimate (cosine + map
// samples, balance heuristic) converges to it.
TEST_F(LightTest, EnvironmentMapImportanceSamplingConvergesToTheIrradianceIntegral) {
  const auto dir = tempDir("env_map");
  constexpr uint32_t W = 64, H = 32;
  image::Image map;
  map.width = W;
  map.height = H;
  image::Layer rgb = image::makeLayer("", {"R", "G", "B"}, W, H);
  auto texel = [&](uint32_t x, uint32_t y) {
    if (y >= 24) return 50.0f;                                // theta > 135 degrees
    if (y >= 5 && y < 7 && x >= 20 && x < 24) return 400.0f;  // the sun patch
    return 1.0f;
  };
  for (uint32_t y = 0; y < H; ++y)
    for (uint32_t x = 0; x < W; ++x)
      for (int c = 0; c < 3; ++c)
        rgb.pixels[(size_t(y) * W + x) * 3 + size_t(c)] = texel(x, y);
  map.layers.push_back(rgb);
  image::writeExr(dir / "sky.exr", map);
  // The expected radiance: (rho / pi) * integral of L cos(theta) dOmega over the upper
  // hemisphere, texel values nearest (the GPU's bilinear lookup moves a little energy between
  // neighbours: within the tolerance).
  double irradiance = 0.0;
  const int sub = 16;
  for (uint32_t y = 0; y < H / 2; ++y) {
    for (uint32_t x = 0; x < W; ++x) {
      for (int j = 0; j < sub; ++j) {
        const double theta = kPiD * (y + (j + 0.5) / sub) / H;
        // dOmega = 2 pi^2 sin(theta) du dv
        irradiance += double(texel(x, y)) * std::cos(theta) * 2.0 * kPiD * kPiD * std::sin(theta) /
                      (double(W) * H * sub);
      }
    }
  }
  const double expected = double(kRho) / kPiD * irradiance;
  const auto gltf = writeGltf(dir, "plane", {floorMesh(0)}, {diffuse(kRho)}, {});
  scene::LightOverrides o;
  o.environment = (dir / "sky.exr").string();
  const Layers l =
      render(gltf, bake(gltf), lookAt({0, 3, 5}, {0, 0, 0}, 50.0f, 32, 24), 48, false, o);
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < size_t(l.width) * l.height; ++i) {
    if (!l.surface(i)) continue;
    sum += double(l.sampled[4 * i]);
    ++n;
  }
  ASSERT_GT(n, 200);
  const double mean = sum / n;
  std::cout << "[ env map ] plane radiance " << mean << ", expected " << expected << "\n";
  EXPECT_NEAR(mean, expected, 0.02 * expected);
}

// A black environment map lights nothing and is seen as black: the same image as no
// environment at all, bit for bit (the shading pass traces no environment ray for it).
TEST_F(LightTest, BlackEnvironmentMapRendersLikeNoEnvironment) {
  const auto dir = tempDir("black_env");
  image::Image map;
  map.width = 8;
  map.height = 4;
  map.layers.push_back(image::makeLayer("", {"R", "G", "B"}, 8, 4));
  image::writeExr(dir / "black.exr", map);
  const auto gltf = writeGltf(
      dir, "lit", {floorMesh(0), makeQuad({-1, 1, -1}, {2, 0, 0}, {0, 0, 2}, {0, 1, 0}, 0)},
      {diffuse(kRho)}, {{{0, 3, 0}, 5.0f}});
  const formats::Package p = bake(gltf);
  const shader::GpuCamera cam = lookAt({0, 4, 5}, {0, 0, 0}, 60.0f, 32, 24);
  scene::LightOverrides black;
  black.environment = (dir / "black.exr").string();
  const Layers a = render(gltf, p, cam, 2);
  const Layers b = render(gltf, p, cam, 2, false, black);
  EXPECT_EQ(a.direct, b.direct);
  EXPECT_EQ(a.sampled, b.sampled);
  EXPECT_EQ(a.observation, b.observation);
  for (size_t i = 0; i < b.sampled.size(); ++i) {
    if (i % 4 == 3) continue;  // alpha
    ASSERT_EQ(b.sampled[i], 0.0f);
  }
}

// ---- Area lights ---------------------------------------------------------------------------

// The floor's radiance under a downward-facing emissive disc (radius r at height h, radiance
// L) against a point light at the disc's centre with the disc's on-axis radiant intensity
// I = L A: a Lambertian emitter's intensity falls as cos(theta_y) = h / d off its axis, so the
// point light's radiance times h / d is what the disc must give; at h = 20 r they agree within
// 1 % (the exact on-axis ratio is h^2 / (h^2 + r^2) = 0.9975).
TEST_F(LightTest, SmallEmissiveDiscApproachesThePointLightOfItsIntensity) {
  const auto dir = tempDir("small_disc");
  const float r = 0.05f, h = 20.0f * r, L = 400.0f;
  const uint32_t segments = 32;
  const float area = 0.5f * segments * r * r * std::sin(2.0f * kPi / segments);  // the polygon
  const auto discGltf =
      writeGltf(dir, "disc", {floorMesh(0), makeDisc({0, h, 0}, r, {0, -1, 0}, segments, 1)},
                {diffuse(kRho), emitter(L)}, {});
  const auto pointGltf =
      writeGltf(dir, "point", {floorMesh(0)}, {diffuse(kRho)}, {{{0, h, 0}, L * area}});
  const formats::Package disc = bake(discGltf);
  ASSERT_EQ(std::count_if(
                disc.lights.begin(), disc.lights.end(),
                [](const formats::LightRecord& l) { return l.type == formats::LightType::Area; }),
            1);
  const shader::GpuCamera cam = lookAt({0.0f, 0.6f, 0.9f}, {0, 0, 0}, 40.0f, 48, 32);
  const Layers a = render(discGltf, disc, cam, 8);
  const Layers b = render(pointGltf, bake(pointGltf), cam, 1);
  double sa = 0.0, sb = 0.0;
  int n = 0;
  for (size_t i = 0; i < size_t(a.width) * a.height; ++i) {
    if (!a.surface(i) || glm::length(a.pos(i)) > 0.25f || a.pos(i).y > 1e-3f) continue;
    EXPECT_EQ(a.direct[4 * i], 0.0f) << "an area light's light is sampled, not in direct";
    sa += double(a.sampled[4 * i]);
    sb += double(b.direct[4 * i]) * double(h / glm::length(glm::vec3(0, h, 0) - a.pos(i)));
    ++n;
  }
  ASSERT_GT(n, 40);
  std::cout << "[ small disc ] disc " << sa / n << ", point light " << sb / n << "\n";
  EXPECT_NEAR(sa / sb, 1.0, 0.01);
}

// A large disc (r = 1 at h = 0.5): at distance s from its axis the irradiance is
// E = pi L / 2 * (1 - (h^2 + s^2 - r^2) / sqrt((h^2 + s^2 + r^2)^2 - 4 r^2 s^2)) (the view
// factor of a parallel disc; on the axis pi L r^2 / (r^2 + h^2)), so the floor reads
// (rho / pi) E.
TEST_F(LightTest, LargeEmissiveDiscGivesTheAnalyticOnAxisIrradiance) {
  const auto dir = tempDir("large_disc");
  const float r = 1.0f, h = 0.5f, L = 2.0f;
  const uint32_t segments = 96;
  const auto gltf =
      writeGltf(dir, "disc", {floorMesh(0), makeDisc({0, h, 0}, r, {0, -1, 0}, segments, 1)},
                {diffuse(kRho), emitter(L)}, {});
  // The camera looks under the disc from the side, low.
  const Layers l =
      render(gltf, bake(gltf), lookAt({0.0f, 0.35f, 1.3f}, {0, 0, 0}, 30.0f, 64, 48), 64);
  const float rho = std::round(kRho * 255.0f) / 255.0f;  // the G-buffer's RGBA8 albedo
  double sum = 0.0, expected = 0.0;
  int n = 0;
  for (size_t i = 0; i < size_t(l.width) * l.height; ++i) {
    const glm::vec3 p = l.pos(i);
    const float s2 = p.x * p.x + p.z * p.z;
    if (!l.surface(i) || p.y > 1e-3f || s2 > 0.3f * 0.3f) continue;
    sum += double(l.sampled[4 * i]);
    const double a = double(h * h + s2 + r * r);
    const double e =
        0.5 * (1.0 - double(h * h + s2 - r * r) / std::sqrt(a * a - 4.0 * double(r * r * s2)));
    expected += double(rho * L) * e;  // (rho / pi) * pi L * view factor
    ++n;
  }
  ASSERT_GT(n, 20);
  std::cout << "[ large disc ] floor " << sum / n << ", analytic " << expected / n << " (" << n
            << " px)\n";
  // The polygon's 96 sides cut 0.07 % of the disc's area.
  EXPECT_NEAR(sum / expected, 1.0, 0.02);
}

// An emissive disc above a glass sphere casts the sphere's caustic, with the flux of a point
// light of the disc's intensity at its centre (the disc is small: its caustic is that of the
// point light, a little softer).
TEST_F(LightTest, AnEmissiveDiscCastsTheCausticOfItsPointLight) {
  const auto dir = tempDir("disc_caustic");
  const float r = 0.03f, L = 2000.0f;
  const uint32_t segments = 24;
  const float area = 0.5f * segments * r * r * std::sin(2.0f * kPi / segments);
  const glm::vec3 centre(0, 0.8f, 0), lightPos(0, 3.0f, 0);
  const TestMesh sphere = makeSphere(centre, 0.5f, 24, 48, 1);
  const auto discGltf =
      writeGltf(dir, "disc", {floorMesh(0), sphere, makeDisc(lightPos, r, {0, -1, 0}, segments, 2)},
                {diffuse(kRho), solidGlass(), emitter(L)}, {});
  const auto pointGltf = writeGltf(dir, "point", {floorMesh(0), sphere},
                                   {diffuse(kRho), solidGlass()}, {{lightPos, L * area}});
  const formats::Package disc = bake(discGltf);
  bool kept = false;
  for (const auto& l : disc.lights)
    kept |= l.type == formats::LightType::Area && !l.culled;
  ASSERT_TRUE(kept) << "the emitter sees the sphere: it must be kept";
  const shader::GpuCamera cam = lookAt({0.0f, 1.2f, 2.6f}, {0, 0, 0}, 45.0f, 64, 48);
  const Layers a = render(discGltf, disc, cam, 8, true);
  const Layers b = render(pointGltf, bake(pointGltf), cam, 8, true);
  double fa = 0.0, fb = 0.0, peakA = 0.0, peakB = 0.0;
  for (size_t i = 0; i < size_t(a.width) * a.height; ++i) {
    fa += double(a.illumination[3 * i]);
    fb += double(b.illumination[3 * i]);
    peakA = std::max(peakA, double(a.illumination[3 * i]));
    peakB = std::max(peakB, double(b.illumination[3 * i]));
  }
  std::cout << "[ disc caustic ] flux " << fa << " vs point " << fb << ", peak " << peakA << " vs "
            << peakB << "\n";
  ASSERT_GT(fb, 0.0);
  EXPECT_NEAR(fa / fb, 1.0, 0.05);
  EXPECT_GT(peakA, 0.3 * peakB);  // still a focus
}

// ---- Directional sources with an angular size ----------------------------------------------

// Geometric optics of a ball lens under a sun straight above (light travelling -y): rays
// uniform over the sphere's cross-section, their directions uniform in the source's cone of
// half-angle alpha, refracted in and out of an exact sphere (Snell, exact Fresnel weights), landing
// on the floor y = 0. Returns {flux within radius w of the axis, its second moment E[r^2]} for a
// unit irradiance (pure transmission paths: what reaches the floor through two interfaces).
std::pair<double, double> ballLensSpot(glm::dvec3 centre, double radius, double ior, double alpha,
                                       double w, int rays) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  double flux = 0.0, m2 = 0.0;
  const double cell = kPiD * radius * radius / rays;  // each ray's share of the cross-section
  auto fresnel = [](double cosI, double eta) {
    const double sin2T = eta * eta * (1.0 - cosI * cosI);
    if (sin2T >= 1.0) return 1.0;
    const double cosT = std::sqrt(1.0 - sin2T);
    const double rs = (eta * cosI - cosT) / (eta * cosI + cosT);
    const double rp = (cosI - eta * cosT) / (cosI + eta * cosT);
    return 0.5 * (rs * rs + rp * rp);
  };
  auto refract = [](glm::dvec3 d, glm::dvec3 n, double eta, bool& tir) {
    const double cosI = -glm::dot(d, n);
    const double k = 1.0 - eta * eta * (1.0 - cosI * cosI);
    tir = k < 0.0;
    return tir ? d : eta * d + (eta * cosI - std::sqrt(k)) * n;
  };
  for (int i = 0; i < rays; ++i) {
    // Direction in the cone around -y (uniform in solid angle), origin above the sphere on a
    // plane normal to it: uniform over the sphere's cross-section seen along the direction.
    const double c = 1.0 - u(rng) * (1.0 - std::cos(alpha)), s = std::sqrt(1.0 - c * c);
    const double phi = 2.0 * kPiD * u(rng);
    const glm::dvec3 d(s * std::cos(phi), -c, s * std::sin(phi));
    const glm::dvec3 t1 = glm::normalize(
        glm::cross(d, std::abs(d.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1)));
    const glm::dvec3 t2 = glm::cross(d, t1);
    const double rr = radius * std::sqrt(u(rng)), pp = 2.0 * kPiD * u(rng);
    const glm::dvec3 o = centre - 2.0 * radius * d + rr * (std::cos(pp) * t1 + std::sin(pp) * t2);
    // Entry.
    const glm::dvec3 oc = o - centre;
    const double b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - radius * radius);
    if (disc <= 0.0) continue;
    const glm::dvec3 p1 = o + (-b - std::sqrt(disc)) * d;
    const glm::dvec3 n1 = glm::normalize(p1 - centre);
    bool tir = false;
    const glm::dvec3 d1 = glm::normalize(refract(d, n1, 1.0 / ior, tir));
    double weight = 1.0 - fresnel(-glm::dot(d, n1), 1.0 / ior);
    // Exit: the chord's far end.
    const glm::dvec3 p2 = p1 + (-2.0 * glm::dot(p1 - centre, d1)) * d1;
    const glm::dvec3 n2 = glm::normalize(centre - p2);  // facing the ray (inside)
    const glm::dvec3 d2 = refract(d1, n2, ior, tir);
    if (tir) continue;
    weight *= 1.0 - fresnel(-glm::dot(d1, n2), ior);
    if (d2.y >= 0.0) continue;
    const glm::dvec3 q = p2 + (-p2.y / d2.y) * d2;
    const double r2 = q.x * q.x + q.z * q.z;
    if (r2 > w * w) continue;
    // Irradiance 1 normal to d over the cross-section: flux per ray = cell (times cos(tilt) of
    // the plane vs the floor: the source's irradiance is given normal to its direction).
    flux += weight * cell;
    m2 += weight * cell * r2;
  }
  return {flux, m2 / flux};
}

// A ball lens (R = 0.5, IOR 1.5, centre 0.75 above the floor: the floor in its paraxial focal
// plane, f = n R / (2 (n - 1)) = 0.75 from the centre) under a directional light straight down,
// once a delta direction and once a source of 12 degrees (exaggerated, the sun's is 0.53): the
// focus spreads. The caustic's flux and second moment E[r^2] within 0.35 of the axis, measured
// from the caustic layer (irradiance E = pi L / rho over each floor pixel's footprint), match the
// geometric optics of an exact sphere (ballLensSpot) for both sources, and the spread the disc
// adds, E[r^2](disc) - E[r^2](delta) (about (f alpha)^2 / 2 for the image of the source), within
// 10 %.
TEST_F(LightTest, ASourceWithAnAngularSizeSpreadsTheBallLensFocusAsGeometricOpticsPredicts) {
  const auto dir = tempDir("sun_disc");
  constexpr float kR = 0.5f, kCentreY = 0.75f, kWindow = 0.35f, kE = 4.0f;
  constexpr double kEd = kE;
  constexpr double kDiameter = 12.0 * kPiD / 180.0;
  const TestMesh sphere = makeSphere({0, kCentreY, 0}, kR, 64, 128, 1);
  // A camera low (20 degrees) sees the floor under the sphere within the window.
  const shader::GpuCamera cam = lookAt({0.0f, 0.855f, 2.35f}, {0, 0, 0}, 12.0f, 192, 96);
  struct Spot {
    double flux = 0.0, m2 = 0.0;
  };
  auto measure = [&](double diameter, const std::string& name) {
    const auto gltf = writeGltf(dir, name, {floorMesh(0), sphere}, {diffuse(kRho), solidGlass()},
                                {}, {TestDirectionalLight{{0, -1, 0}, kE, float(diameter)}});
    const Layers l = render(gltf, bake(gltf), cam, 16, true);
    Spot s;
    double m2 = 0.0;
    for (uint32_t y = 0; y + 1 < l.height; ++y) {
      for (uint32_t x = 0; x + 1 < l.width; ++x) {
        const size_t i = l.at(x, y);
        const size_t ix = l.at(x + 1, y), iy = l.at(x, y + 1);
        if (!l.surface(i) || !l.surface(ix) || !l.surface(iy)) continue;
        const glm::vec3 p = l.pos(i);
        if (p.y > 1e-3f || l.pos(ix).y > 1e-3f || l.pos(iy).y > 1e-3f) continue;
        const double r2 = double(p.x * p.x + p.z * p.z);
        if (r2 > double(kWindow * kWindow)) continue;
        const double area = double(glm::length(glm::cross(l.pos(ix) - p, l.pos(iy) - p)));
        const double e = kPiD * double(l.illumination[3 * i]) / double(kRho);
        s.flux += e * area;
        m2 += e * area * r2;
      }
    }
    s.m2 = m2 / s.flux;
    return s;
  };
  const Spot delta = measure(0.0, "delta"), disc = measure(kDiameter, "disc");
  const auto [cpuFluxDelta, cpuM2Delta] =
      ballLensSpot({0, kCentreY, 0}, double(kR), 1.5, 0.0, double(kWindow), 400000);
  const auto [cpuFluxDisc, cpuM2Disc] =
      ballLensSpot({0, kCentreY, 0}, double(kR), 1.5, 0.5 * kDiameter, double(kWindow), 400000);
  const double f = 1.5 * double(kR) / (2.0 * 0.5);
  std::cout << "[ sun disc ] flux delta " << delta.flux << " (optics " << kEd * cpuFluxDelta
            << "), disc " << disc.flux << " (" << kEd * cpuFluxDisc << "); E[r^2] delta "
            << delta.m2 << " (" << cpuM2Delta << "), disc " << disc.m2 << " (" << cpuM2Disc
            << "); spread added " << disc.m2 - delta.m2 << " (optics " << cpuM2Disc - cpuM2Delta
            << ", paraxial (f alpha)^2 / 2 = " << 0.5 * std::pow(f * 0.5 * kDiameter, 2) << ")\n";
  // Measured (lavapipe, 16 frames): flux 2.367 / 2.380 and 2.360 / 2.365, E[r^2] 0.01411 /
  // 0.01410, spread added 0.002496 / 0.002494.
  EXPECT_NEAR(delta.flux / (kEd * cpuFluxDelta), 1.0, 0.03);
  EXPECT_NEAR(disc.flux / (kEd * cpuFluxDisc), 1.0, 0.03);
  EXPECT_NEAR(delta.m2 / cpuM2Delta, 1.0, 0.05);
  EXPECT_NEAR((disc.m2 - delta.m2) / (cpuM2Disc - cpuM2Delta), 1.0, 0.1);
  EXPECT_GT(cpuM2Disc - cpuM2Delta, 0.5 * 0.5 * std::pow(f * 0.5 * kDiameter, 2));
}

// An emissive texture scales the emission where the camera sees it and where it lights: a disc
// with a uniform grey texture (sRGB 188 = linear 0.5029) reads factor * strength * 0.5029 seen
// from below and lights the floor like an untextured disc of that radiance.
TEST_F(LightTest, AnEmissiveTextureScalesTheVisibleEmissionAndTheLightItCasts) {
  const auto dir = tempDir("emissive_texture");
  const std::vector<uint8_t> grey(16 * 16 * 3, 188);
  image::writePngRgb8(dir / "grey.png", 16, 16, grey);
  const float grey188 = std::pow((188.0f / 255.0f + 0.055f) / 1.055f, 2.4f);
  const float r = 0.05f, h = 1.0f, L = 400.0f;
  TestMaterial textured = emitter(L);
  textured.baseColorTexture = "grey.png";              // the document's only texture (index 0) ...
  textured.extra["emissiveTexture"] = {{"index", 0}};  // ... also its emissive texture
  const TestMesh disc = makeDisc({0, h, 0}, r, {0, -1, 0}, 32, 1);
  const auto texGltf =
      writeGltf(dir, "textured", {floorMesh(0), disc}, {diffuse(kRho), textured}, {});
  const auto plainGltf =
      writeGltf(dir, "plain", {floorMesh(0), disc}, {diffuse(kRho), emitter(L * grey188)}, {});
  // Seen from below: the visible emission.
  const shader::GpuCamera up = lookAt({0.0f, 0.3f, 0.3f}, {0, h, 0}, 20.0f, 32, 32);
  const Layers seen = render(texGltf, bake(texGltf), up, 1);
  int discPixels = 0;
  for (size_t i = 0; i < size_t(seen.width) * seen.height; ++i) {
    if (!seen.surface(i) || seen.pos(i).y < h - 1e-3f) continue;
    EXPECT_NEAR(seen.direct[4 * i], L * grey188, 0.01f * L * grey188) << "pixel " << i;
    ++discPixels;
  }
  EXPECT_GT(discPixels, 20);
  // The light it casts on the floor.
  const shader::GpuCamera cam = lookAt({0.0f, 0.6f, 0.9f}, {0, 0, 0}, 40.0f, 48, 32);
  const Layers a = render(texGltf, bake(texGltf), cam, 8);
  const Layers b = render(plainGltf, bake(plainGltf), cam, 8);
  double sa = 0.0, sb = 0.0;
  for (size_t i = 0; i < size_t(a.width) * a.height; ++i) {
    if (!a.surface(i) || a.pos(i).y > 1e-3f || glm::length(a.pos(i)) > 0.25f) continue;
    sa += double(a.sampled[4 * i]);
    sb += double(b.sampled[4 * i]);
  }
  ASSERT_GT(sb, 0.0);
  std::cout << "[ emissive texture ] floor " << sa << " vs untextured at the mean " << sb << "\n";
  EXPECT_NEAR(sa / sb, 1.0, 0.02);
}

// The environment's noise goes through the denoiser with the caustic layers: a floor with a ball
// on it under a constant sky (the ball's contact shadow is the noisy part). After 8 frames of a
// still camera the denoised direct_sampled is closer to the converged image (64 raw frames) than
// one raw frame, by RMSE, and keeps its mean.
TEST_F(LightTest, TheEnvironmentsNoiseIsDenoisedAndKeepsItsMean) {
  const auto dir = tempDir("env_denoise");
  const TestMesh ball = makeSphere({0, 0.3f, 0}, 0.3f, 12, 24, 0);
  const auto gltf = writeGltf(dir, "sky", {floorMesh(0), ball}, {diffuse(kRho)}, {});
  formats::Package p = bake(gltf);
  scene::LightOverrides sky;
  sky.environment = "0.5";
  scene::applyLightOverrides(p.environment, sky);
  scene::GpuScene s(device(), std::move(p), gltf);
  const shader::GpuCamera cam = lookAt({0.0f, 1.2f, 1.8f}, {0, 0.1f, 0}, 45.0f, 64, 48);
  const size_t n = 64 * 48;
  auto frames = [&](bool denoise, uint32_t count, std::vector<float>* first) {
    passes::FrameSettings f;
    f.width = 64;
    f.height = 48;
    f.denoise = denoise;
    f.mixedCaustics = false;
    passes::Renderer r(device(), s, f);
    std::vector<float> mean(n, 0.0f), last;
    for (uint32_t i = 0; i < count; ++i) {
      shader::GpuCamera c = cam;
      c.frame = i;
      r.renderFrame(c, i);
      last =
          r.readImage(denoise ? passes::res::kDirectSampledDenoised : passes::res::kDirectSampled);
      if (i == 0 && first) *first = last;
      for (size_t k = 0; k < n; ++k)
        mean[k] += last[4 * k] / float(count);
    }
    if (denoise) {
      for (size_t k = 0; k < n; ++k)
        mean[k] = last[4 * k];  // the 8th frame's denoised image
    }
    return mean;
  };
  std::vector<float> raw1;
  const std::vector<float> converged = frames(false, 64, &raw1);
  const std::vector<float> denoised = frames(true, 8, nullptr);
  double eRaw = 0.0, eDen = 0.0, mRaw = 0.0, mDen = 0.0, mRef = 0.0;
  for (size_t k = 0; k < n; ++k) {
    eRaw += std::pow(double(raw1[4 * k] - converged[k]), 2.0);
    eDen += std::pow(double(denoised[k] - converged[k]), 2.0);
    mRaw += double(raw1[4 * k]);
    mDen += double(denoised[k]);
    mRef += double(converged[k]);
  }
  const double rmseRaw = std::sqrt(eRaw / n), rmseDen = std::sqrt(eDen / n);
  std::cout << "[ env denoise ] RMSE raw frame " << rmseRaw << ", denoised frame 8 " << rmseDen
            << "; mean raw " << mRaw / n << ", denoised " << mDen / n << ", converged " << mRef / n
            << "\n";
  EXPECT_LT(rmseDen, 0.5 * rmseRaw);
  EXPECT_NEAR(mDen / mRef, 1.0, 0.03);
}

// ---- The interface rule (shared/interface.h): thin walls, exact Fresnel, IOR 1 ---------------

// A glass sphere (R = 0.5, centre 0.75 above the floor) under a point light 4 m above the floor,
// seen low from the side, in the reference mode; per floor pixel the ratio of (direct +
// illumination caustics) to the
// unoccluded direct light of the same scene without the sphere, and whether the pixel lies in the
// inner 90 % of the sphere's shadow (its segment to the light passes within 0.9 R of the centre).
struct ShadowRatios {
  std::vector<double> inner;  // ratios over the inner 90 % of the shadow
  double maxRatio = 0.0;      // the brightest 3x3 mean over the floor
};

TestMaterial sphereGlass(float ior, bool volume) {
  TestMaterial m(glm::vec4(1.0f), 0.0f, 0.0f);
  m.extra = {{"extensions",
              {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
               {"KHR_materials_ior", {{"ior", ior}}}}}};
  if (volume) m.extra["extensions"]["KHR_materials_volume"] = {{"thicknessFactor", 1.0}};
  return m;
}

class InterfaceTest : public LightTest {
 protected:
  ShadowRatios shadowRatios(const std::string& name, const TestMaterial& glassMaterial) {
    const auto dir = tempDir("interface_" + name);
    const glm::vec3 centre(0, 0.75f, 0), light(0, 4.0f, 0);
    constexpr float kR = 0.5f;
    const auto withGltf = writeGltf(dir, "with", {floorMesh(0), makeSphere(centre, kR, 48, 96, 1)},
                                    {diffuse(kRho), glassMaterial}, {{light, 16.0f}});
    const auto withoutGltf =
        writeGltf(dir, "without", {floorMesh(0)}, {diffuse(kRho)}, {{light, 16.0f}});
    const shader::GpuCamera cam = lookAt({0.0f, 0.7f, 2.2f}, {0, 0, 0}, 40.0f, 96, 64);
    // Reference mode: exact camera visibility instead of the depth test (whose tolerance loses a
    // few per cent of a grazing floor's splats) and every texel of the light's views.
    const Layers a = render(withGltf, bake(withGltf), cam, 24, true, {}, true);
    const Layers b = render(withoutGltf, bake(withoutGltf), cam, 1);
    ShadowRatios r;
    std::vector<double> ratios(size_t(a.width) * a.height, -1.0);
    for (size_t i = 0; i < ratios.size(); ++i) {
      if (!a.surface(i) || !b.surface(i) || a.pos(i).y > 1e-3f) continue;
      const double unoccluded = double(b.direct[4 * i]);
      if (unoccluded <= 0.0) continue;
      ratios[i] = (double(a.direct[4 * i]) + double(a.illumination[3 * i])) / unoccluded;
    }
    for (uint32_t y = 1; y + 1 < a.height; ++y) {
      for (uint32_t x = 1; x + 1 < a.width; ++x) {
        // The brightest 3x3 mean of floor pixels: a focus, not one pixel's Monte Carlo noise.
        double s = 0.0;
        int n = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const double v = ratios[a.at(x + uint32_t(dx), y + uint32_t(dy))];
            if (v >= 0.0) s += v, ++n;
          }
        if (n == 9) r.maxRatio = std::max(r.maxRatio, s / 9.0);
      }
    }
    for (size_t i = 0; i < ratios.size(); ++i) {
      if (ratios[i] < 0.0) continue;
      const double ratio = ratios[i];
      const glm::vec3 p = a.pos(i), d = light - p;
      const float t = glm::clamp(glm::dot(centre - p, d) / glm::dot(d, d), 0.0f, 1.0f);
      if (glm::length(p + t * d - centre) < 0.9f * kR) r.inner.push_back(ratio);
    }
    return r;
  }
};

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v)
    s += x;
  return v.empty() ? 0.0 : s / double(v.size());
}

// A thin-walled glass sphere (no KHR_materials_volume: glTF's thin wall) bends no light: no floor
// pixel brighter than 1.5x the unoccluded light, and its shadow keeps about (1 - F)^2 of it (one
// Fresnel event per wall crossing, two walls): 0.90 +- 0.06 over the inner 90 % of the shadow.
TEST_F(InterfaceTest, AThinWalledSphereCastsNoFocus) {
  const ShadowRatios r = shadowRatios("thin", sphereGlass(1.5f, false));
  ASSERT_GT(r.inner.size(), 50u);
  std::cout << "[ thin-walled sphere ] shadow mean " << mean(r.inner) << " of unoccluded, max "
            << r.maxRatio << " (" << r.inner.size() << " px)\n";
  EXPECT_LT(r.maxRatio, 1.5);
  EXPECT_NEAR(mean(r.inner), 0.90, 0.06);
}

// The same sphere solid (KHR_materials_volume) is a ball lens: a focus many times the unoccluded
// light.
TEST_F(InterfaceTest, TheSolidSphereFocuses) {
  const ShadowRatios r = shadowRatios("solid", sphereGlass(1.5f, true));
  std::cout << "[ solid sphere ] max " << r.maxRatio << " of unoccluded\n";
  EXPECT_GT(r.maxRatio, 5.0);
}

// IOR 1 with a volume is no interface at all: no Fresnel reflection, no bending; the shadow gets
// the unoccluded light (through the caustic layer) within the Monte Carlo noise.
TEST_F(InterfaceTest, IorOneWithAVolumeIsNoGlass) {
  const ShadowRatios r = shadowRatios("ior1", sphereGlass(1.0f, true));
  ASSERT_GT(r.inner.size(), 50u);
  std::cout << "[ ior 1 sphere ] shadow mean " << mean(r.inner) << ", max " << r.maxRatio << "\n";
  EXPECT_NEAR(mean(r.inner), 1.0, 0.03);
  EXPECT_LT(r.maxRatio, 1.5);
}

// A thin pane (glass without a volume) at 45 degrees under a point light neither shifts nor
// focuses the light: where the segment to the light crosses the pane the floor keeps 1 - F of
// the unoccluded light (F the exact Fresnel at that incidence, about 0.05), and where it misses
// the pane by a margin the caustic layer is empty (no displaced image).
TEST_F(InterfaceTest, AThinPaneAt45DegreesNeitherShiftsNorFocuses) {
  const auto dir = tempDir("interface_pane");
  const glm::vec3 light(0, 4.0f, 0);
  const float a = 0.70710678f;
  // The pane: 1 x 1 m, centre (0, 1.5, 0), tilted 45 degrees about z.
  const glm::vec3 u(a, a, 0), v(0, 0, 1), corner = glm::vec3(0, 1.5f, 0) - 0.5f * u - 0.5f * v;
  const TestMesh pane = makeQuad(corner, u, v, glm::cross(u, v), 1);
  const auto withGltf = writeGltf(dir, "with", {floorMesh(0), pane},
                                  {diffuse(kRho), sphereGlass(1.5f, false)}, {{light, 16.0f}});
  const auto withoutGltf =
      writeGltf(dir, "without", {floorMesh(0)}, {diffuse(kRho)}, {{light, 16.0f}});
  const shader::GpuCamera cam = lookAt({0.0f, 2.5f, 2.5f}, {0, 0, 0}, 50.0f, 96, 64);
  const Layers s = render(withGltf, bake(withGltf), cam, 16, true, {}, true);
  const Layers b = render(withoutGltf, bake(withoutGltf), cam, 1);
  const glm::vec3 n = glm::normalize(glm::cross(u, v));
  double sumRatio = 0.0, sumExpected = 0.0, outsideCaustic = 0.0;
  int inside = 0, outside = 0;
  for (size_t i = 0; i < size_t(s.width) * s.height; ++i) {
    if (!s.surface(i) || !b.surface(i) || s.pos(i).y > 1e-3f) continue;
    const double unoccluded = double(b.direct[4 * i]);
    if (unoccluded <= 0.0) continue;
    const glm::vec3 p = s.pos(i), d = glm::normalize(light - p);
    // Where the segment to the light meets the pane's plane, in the pane's (u, v) coordinates.
    const float t = glm::dot(corner - p, n) / glm::dot(d, n);
    const glm::vec3 q = p + t * d - corner;
    const float su = glm::dot(q, u), sv = glm::dot(q, v);
    const float margin = std::min(std::min(su, 1.0f - su), std::min(sv, 1.0f - sv));
    if (margin > 0.05f) {
      const float cosI = std::abs(glm::dot(d, n));
      sumExpected += 1.0 - double(shader::fresnelDielectric(cosI, 1.0f / 1.5f));
      sumRatio += (double(s.direct[4 * i]) + double(s.illumination[3 * i])) / unoccluded;
      ++inside;
    } else if (margin < -0.05f) {
      outsideCaustic += double(s.illumination[3 * i]) / unoccluded;
      ++outside;
    }
  }
  ASSERT_GT(inside, 100);
  ASSERT_GT(outside, 100);
  std::cout << "[ thin pane 45 deg ] under the pane " << sumRatio / inside << " of unoccluded ("
            << sumExpected / inside << " expected, 1 - F), caustic outside its shadow "
            << outsideCaustic / outside << "\n";
  EXPECT_NEAR(sumRatio / inside, sumExpected / inside, 0.02);
  EXPECT_LT(outsideCaustic / outside, 1e-3);
}

}  // namespace
}  // namespace caustics::test
