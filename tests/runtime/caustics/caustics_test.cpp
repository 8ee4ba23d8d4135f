// Caustic passes on a validated device (lavapipe on CPU machines): light_maps + caustic_trace
// against analytic answers (docs/runtime.md, "Caustic tracing").
#include <gtest/gtest.h>

#include <stb_image_write.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/gtc/type_ptr.hpp>
#include <iostream>
#include <numeric>

#include "caustic_harness.h"
#include "shared/interface.h"
#include "shared/optics.h"
#include "shared/spectral.h"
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

// The reflectance of one surface on the light paths (with RenderFeaturesTest.ObservationReflects
// TheExactFresnelShareAtEveryAngle for observation): a smooth dielectric plane y = 0 (IOR 1.5,
// black base) under a point light at height 0.1 reflects onto a diffuse ceiling y = 1; a ceiling
// point q gets the mirror image's light (image at y = -0.1) times F(theta), theta the incidence
// angle of the path at the plane, cos(theta) = 1.1 / |q - image|. Three cameras look straight up
// at the ceiling where theta is 0, 45 and 80 degrees (rho = 1.1 tan(theta) from the axis).
TEST_F(CausticsTest, ADielectricPlaneReflectsTheExactFresnelShareAtEveryAngle) {
  const auto dir = tempDir("fresnel_plane");
  const glm::vec3 light(0.0f, 0.1f, 0.0f), image(0.0f, -0.1f, 0.0f);
  const float intensity = 1.0f, ceiling = 1.0f;
  const std::vector<TestMaterial> materials = {{{kAlbedo, kAlbedo, kAlbedo, 1.0f}, 0.0f, 1.0f},
                                               {{0.0f, 0.0f, 0.0f, 1.0f}, 0.0f, 0.0f}};
  const std::vector<TestMesh> meshes = {
      makeQuad({-1, ceiling, -1.5f}, {0, 0, 3}, {9, 0, 0}, {0, -1, 0}, 0),  // facing down
      makeQuad({-1, 0, -1.5f}, {3, 0, 0}, {0, 0, 3}, {0, 1, 0}, 1)};         // the dielectric
  const auto gltf = writeGltf(dir, "fresnel_plane", meshes, materials, {{light, intensity}});
  const formats::Package pkg = bake(gltf);
  ASSERT_NE(pkg.materials.at(1).cls, formats::MaterialClass::Diffuse);
  auto settings = baseSettings();
  settings.raysPerTexel = 32.0f;
  settings.mapResolution = 128;
  for (float thetaDeg : {0.0f, 45.0f, 80.0f}) {
    SCOPED_TRACE("theta " + std::to_string(int(thetaDeg)) + " degrees");
    const float rho = (ceiling - image.y) * std::tan(glm::radians(thetaDeg));
    // Straight up from 0.5 below the ceiling: the receiver seen head-on (no grazing footprint).
    const auto cam = makeCamera({rho, ceiling - 0.5f, 0.0f}, {rho, ceiling, 0.0f}, {1, 0, 0},
                                1.2f, kW, kH);
    CausticHarness h(device(), pkg, gltf, cam, settings);
    const std::vector<glm::vec3> img = h.accumulate(settings, 8);
    ASSERT_TRUE(allFinite(img));
    writePng(dir / ("caustics_" + std::to_string(int(thetaDeg)) + ".png"), kW, kH, img, 40.0f);
    const auto& pos = h.positions();
    double sum = 0.0, ref = 0.0;
    int count = 0;
    for (size_t i = 0; i < img.size(); ++i) {
      const glm::vec3 q(pos[i]);
      if (pos[i].w <= 0.0f || std::abs(q.y - ceiling) > 1e-3f) continue;
      const glm::vec3 v = q - image;
      const float d = glm::length(v), cosTheta = v.y / d;
      sum += double(img[i].x);
      ref += double(kAlbedo * CAUSTICS_INV_PI * intensity * cosTheta / (d * d) *
                    shader::fresnelDielectric(cosTheta, 1.0f / 1.5f));
      ++count;
    }
    ASSERT_GT(count, 4000);
    std::cout << "dielectric plane, theta " << thetaDeg
              << ": caustic / (F(theta) x mirrored direct) = " << sum / ref << " (F = "
              << shader::fresnelDielectric(std::cos(glm::radians(thetaDeg)), 1.0f / 1.5f) << ")\n";
    EXPECT_NEAR(sum / ref, 1.0, 0.03);
  }
}

// --- KHR_materials_dispersion ---------------------------------------------------------------
// A glass wedge (IOR 1.5, dispersion 5: V_d = 4, twelve times a crown glass's) extruded along z:
// its top face y = kTop is horizontal, its inclined face rises at kWedge from (0, kTop - w tan)
// to (w, kTop). White light straight down enters the top at normal incidence, meets the inclined
// face at incidence kWedge inside the glass and leaves at theta_t(lambda) = asin(n(lambda) sin):
// it turns toward -x by delta = theta_t - kWedge and lands on the floor y = 0 at
// x - y_exit(x) tan(delta). Each RGB channel is a band of wavelengths (shared/spectral.h
// rgbWeights), so its caustic's centroid is the rgbWeights x Fresnel-weighted mean landing point:
// blue lands farther than red, by Snell's law at their IORs. The channels' flux is that mean
// weight times the beam's: the spectrum sums back to the white flux.
constexpr float kTop = 0.8f, kWedgeWidth = 0.4f, kWedge = 0.5235988f;  // 30 degrees

TestMesh makeWedge(uint32_t material) {
  const float h = kWedgeWidth * std::tan(kWedge), z0 = -0.3f, z1 = 0.3f;
  // Cross-section (x, y), counter-clockwise seen from +z.
  const glm::vec2 a(0.0f, kTop - h), b(kWedgeWidth, kTop), c(0.0f, kTop);
  TestMesh m;
  m.material = material;
  const auto face = [&](std::vector<glm::vec3> q) {  // a planar polygon, CCW seen from outside
    const glm::vec3 n = glm::normalize(glm::cross(q[1] - q[0], q[2] - q[0]));
    const uint32_t base = uint32_t(m.positions.size());
    for (const glm::vec3& v : q) {
      m.positions.push_back(v);
      m.normals.push_back(n);
    }
    for (uint32_t i = 1; i + 1 < q.size(); ++i)
      m.indices.insert(m.indices.end(), {base, base + i, base + i + 1});
  };
  const auto P = [](glm::vec2 p, float z) { return glm::vec3(p.x, p.y, z); };
  face({P(a, z1), P(b, z1), P(c, z1)});                  // front cap (+z)
  face({P(a, z0), P(c, z0), P(b, z0)});                  // back cap (-z)
  face({P(a, z0), P(b, z0), P(b, z1), P(a, z1)});        // inclined face (outward: down, +x)
  face({P(b, z0), P(c, z0), P(c, z1), P(b, z1)});        // top
  face({P(c, z0), P(a, z0), P(a, z1), P(c, z1)});        // vertical face x = 0
  return m;
}

TEST_F(CausticsTest, ADispersivePrismSeparatesRedAndBlueBySnellsLaw) {
  const auto dir = tempDir("dispersion");
  const float kIor = 1.5f, kDispersion = 5.0f;
  const auto render = [&](float dispersion) {
    TestMaterial glass(glm::vec4(1.0f), 0.0f, 0.0f);
    glass.extra = {{"extensions",
                    {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                     {"KHR_materials_volume", {{"thicknessFactor", 0.3}}},
                     {"KHR_materials_ior", {{"ior", kIor}}},
                     {"KHR_materials_dispersion", {{"dispersion", dispersion}}}}}};
    const std::vector<TestMesh> meshes = {
        makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0), makeWedge(1)};
    const auto gltf =
        writeGltf(dir, dispersion > 0.0f ? "prism" : "prism_plain", meshes,
                  {{{kAlbedo, kAlbedo, kAlbedo, 1.0f}, 0.0f, 1.0f}, glass}, {},
                  {TestDirectionalLight{{0, -1, 0}, 1.0f}});
    // Straight down from below the wedge (it never hides the floor): the floor is parallel to
    // the image plane, so every pixel covers the same floor area.
    const auto cam = makeCamera({-0.05f, 0.4f, 0.0f}, {-0.05f, 0.0f, 0.0f}, {0, 0, -1}, 1.2f, kW, kH);
    auto settings = baseSettings();
    settings.raysPerTexel = 16.0f;
    settings.maxDepth = 4;
    CausticHarness h(device(), bake(gltf), gltf, cam, settings);
    std::vector<glm::vec3> img = h.accumulate(settings, 8);
    return std::make_pair(img, h.positions());
  };
  const auto [plainImg, pos] = render(0.0f);
  const auto [img, pos2] = render(kDispersion);
  ASSERT_TRUE(allFinite(img));
  writePng(dir / "prism.png", kW, kH, img, 4.0f);
  writePng(dir / "prism_plain.png", kW, kH, plainImg, 4.0f);
  // Measured: per channel the flux (sum over the floor: equal areas) and the centroid in x.
  glm::dvec3 flux(0.0), plainFlux(0.0), moment(0.0);
  for (size_t i = 0; i < img.size(); ++i) {
    if (!isFloor(pos[i])) continue;
    flux += glm::dvec3(img[i]);
    plainFlux += glm::dvec3(plainImg[i]);
    moment += glm::dvec3(img[i]) * double(pos[i].x);
  }
  const glm::dvec3 centroid = moment / flux;
  // Expected: the weight of wavelength lambda in channel c is rgbWeights(lambda)_c times the
  // Fresnel transmittance of the two faces at n(lambda), its mean landing point over the beam
  // x in [0, w]: w / 2 - y_exit tan(delta) with the mean exit height y_exit = kTop - w tan / 2.
  const auto transmit = [&](float n, float cosInside) {
    return (1.0f - shader::fresnelDielectric(1.0f, 1.0f / n)) *
           (1.0f - shader::fresnelDielectric(cosInside, n));
  };
  const double wedge = double(kWedge), width = double(kWedgeWidth);
  const double yExit = double(kTop) - 0.5 * width * std::tan(wedge);
  glm::dvec3 weight(0.0), landing(0.0);
  const int steps = 4000;
  for (int k = 0; k < steps; ++k) {
    const float lambda = shader::sampleWavelength((float(k) + 0.5f) / steps);
    const float n = shader::dispersionIor(kIor, kDispersion, lambda);
    const double thetaT = std::asin(double(n) * std::sin(wedge));
    const double x = 0.5 * width - yExit * std::tan(thetaT - wedge);
    const glm::dvec3 w = glm::dvec3(shader::rgbWeights(lambda)) *
                         double(transmit(n, std::cos(kWedge))) / double(steps);
    weight += w;
    landing += w * x;
  }
  const glm::dvec3 expected = landing / weight;
  const double plainT = double(transmit(kIor, std::cos(kWedge)));
  std::cout << "prism: centroid x (R, G, B) measured " << centroid.x << ", " << centroid.y << ", "
            << centroid.z << " vs Snell " << expected.x << ", " << expected.y << ", " << expected.z
            << "; flux / no-dispersion flux " << flux.x / plainFlux.x << ", "
            << flux.y / plainFlux.y << ", " << flux.z / plainFlux.z << " vs "
            << weight.x / plainT << ", " << weight.y / plainT << ", " << weight.z / plainT << "\n";
  ASSERT_GT(plainFlux.x, 0.0);
  ASSERT_LT(expected.z, expected.x - 0.03) << "the test must separate blue from red visibly";
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(centroid[c], expected[c], 0.006) << "channel " << c;
    // The spectrum sums back: each channel's flux over the no-dispersion flux is the mean of its
    // weight times the Fresnel change with n(lambda) (within 1 % of 1 per channel).
    EXPECT_NEAR(flux[c] / plainFlux[c], weight[c] / plainT, 0.01) << "channel " << c;
  }
  EXPECT_NEAR((centroid.x - centroid.z) / (expected.x - expected.z), 1.0, 0.1)
      << "red-blue separation";
}

// KHR_materials_clearcoat: the mirror scene with the mirror replaced by a rough diffuse plane under
// a smooth coat of clearcoatFactor 0.6 (the baker makes it Mixed: kReasonClearcoat). The coat
// reflects 0.6 F_c(theta) I toward the floor, F_c the exact dielectric Fresnel of IOR 1.5 at the
// incidence angle theta on the plane (shared/interface.h coatReflectance), 0.024 to 0.034 across
// the patch: the caustic must be the mirrored direct light times that, on average and in the
// patch's near and far halves (theta differs between them).
TEST_F(CausticsTest, AClearcoatReflectsItsFresnelShareOfTheLight) {
  const auto dir = tempDir("clearcoat");
  constexpr float kCoat = 0.6f;
  TestMaterial coated({0.3f, 0.3f, 0.3f, 1.0f}, 0.0f, 1.0f);
  coated.extra = {{"extensions",
                   {{"KHR_materials_clearcoat",
                     {{"clearcoatFactor", kCoat}, {"clearcoatRoughnessFactor", 0.0}}}}}};
  const std::vector<TestMaterial> materials = {{{kAlbedo, kAlbedo, kAlbedo, 1.0f}, 0.0f, 1.0f},
                                               coated};
  const std::vector<TestMesh> meshes = {
      makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
      makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 1)};
  const auto gltf = writeGltf(dir, "clearcoat", meshes, materials, {{kLight, kLightI}});
  const formats::Package pkg = bake(gltf);
  ASSERT_EQ(pkg.materials.at(1).cls, formats::MaterialClass::Mixed);
  ASSERT_NE(pkg.materials.at(1).reasons & formats::kReasonClearcoat, 0u);
  auto settings = baseSettings();
  settings.raysPerTexel = 16.0f;
  CausticHarness h(device(), pkg, gltf, mirrorCamera(), settings);
  const std::vector<glm::vec3> img = h.accumulate(settings, 8);
  ASSERT_TRUE(allFinite(img));
  const auto& pos = h.positions();
  // The coat's reflectance for floor point p: the ray from the light to the plane point c that
  // reflects to p meets the plane x = 1 at cos(theta) = |d.x|.
  const auto coatAt = [&](glm::vec3 p) {
    const float t = (kImage.x - 1.0f) / (kImage.x - p.x);
    const glm::vec3 c = kImage + t * (p - kImage);
    const glm::vec3 d = glm::normalize(c - kLight);
    return shader::coatReflectance(kCoat, std::abs(d.x));
  };
  double sum[2] = {0, 0}, ref[2] = {0, 0};
  float lo = 1.0f, hi = 0.0f;
  std::vector<glm::vec3> analytic(img.size(), glm::vec3(0.0f));
  for (size_t i = 0; i < img.size(); ++i) {
    const glm::vec3 p(pos[i]);
    if (!isFloor(pos[i]) || !inReflection(p, 0.03f)) continue;
    const float r = coatAt(p);
    lo = std::min(lo, r), hi = std::max(hi, r);
    const int half = p.x > 0.0f ? 1 : 0;  // nearer the plane: steeper incidence, less Fresnel
    analytic[i] = glm::vec3(mirroredDirect(p) * r);
    sum[half] += double(img[i].x);
    ref[half] += double(analytic[i].x);
  }
  writePng(dir / "caustics.png", kW, kH, img, 100.0f);
  writePng(dir / "analytic.png", kW, kH, analytic, 100.0f);
  ASSERT_GT(ref[0], 0.0);
  ASSERT_GT(ref[1], 0.0);
  EXPECT_GT(hi, 1.3f * lo) << "the patch must span visibly different Fresnel factors";
  const double all = (sum[0] + sum[1]) / (ref[0] + ref[1]);
  EXPECT_NEAR(all, 1.0, 0.03);
  EXPECT_NEAR(sum[0] / ref[0], 1.0, 0.05) << "far half";
  EXPECT_NEAR(sum[1] / ref[1], 1.0, 0.05) << "near half";
  std::cout << "clearcoat: caustic / (0.6 F_c(theta) x mirrored direct) = " << all << " (far "
            << sum[0] / ref[0] << ", near " << sum[1] / ref[1] << "; 0.6 F_c from " << lo
            << " to " << hi << ")\n";
}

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
  ASSERT_EQ(a.size(), size_t(kW) * kH * shader::kCausticWordsPerPixel);  // RGB + deposit count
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

// A light switched off after the bake (intensity 0 in the light buffer, as the viewer's toggle
// does) keeps its view but traces no ray (caustic_texel_rays.glsl): it costs nothing.
TEST_F(CausticsTest, SwitchedOffLightTracesNoRays) {
  const auto gltf = writeMirrorScene(tempDir("mirror_off"));
  const auto settings = baseSettings();
  formats::Package pkg = bake(gltf);
  ASSERT_FALSE(pkg.lightViews.empty());
  ASSERT_GT(pkg.lightViews[0].rayBudget, 0u);
  {
    formats::Package lit = pkg;
    CausticHarness h(device(), std::move(lit), gltf, mirrorCamera(), settings);
    h.frame(settings);
    ASSERT_GT(h.stats().at("rays_traced"), 0.0) << "the lit light must trace rays";
  }
  for (auto& l : pkg.lights)
    l.intensity = 0.0f;
  CausticHarness h(device(), std::move(pkg), gltf, mirrorCamera(), settings);
  const auto img = h.frame(settings);
  const auto stats = h.stats();
  EXPECT_EQ(stats.at("rays_traced"), 0.0);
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

// --- light maps: the rasterized mask against the trace's texel rays ------------------------------

// A mirror rectangle (corner + s U + r V, s, r in [0, 1]) for the CPU ray test.
struct Rect {
  glm::dvec3 corner, u, v;
};

// The texel-centre ray of caustic_scene.glsl's texelNdc / texelRay, in double, and whether it
// hits `r` (either side, t > 0); `hit` gets the point.
bool texelRayHits(const formats::LightViewRecord& view, uint32_t x, uint32_t y, uint32_t res,
                  const Rect& r, glm::dvec3& hit) {
  const glm::dmat4 proj = glm::dmat4(glm::make_mat4(view.proj.data()));
  const glm::dmat4 viewInv = glm::inverse(glm::dmat4(glm::make_mat4(view.view.data())));
  const glm::dvec2 ndc = (glm::dvec2(x, y) + 0.5) / double(res) * 2.0 - 1.0;
  const glm::dmat4 invProj = glm::inverse(proj);
  const glm::dvec4 n4 = invProj * glm::dvec4(ndc, 0.0, 1.0);
  const glm::dvec4 f4 = invProj * glm::dvec4(ndc, 1.0, 1.0);
  const glm::dvec3 a = glm::dvec3(n4) / n4.w, b = glm::dvec3(f4) / f4.w;
  glm::dvec3 origin, dir;
  if (view.projection == formats::Projection::Perspective) {
    origin = glm::dvec3(viewInv * glm::dvec4(0, 0, 0, 1));
    dir = glm::normalize(glm::dmat3(viewInv) * a);
  } else {
    origin = glm::dvec3(viewInv * glm::dvec4(a, 1.0));
    dir = glm::normalize(glm::dmat3(viewInv) * (b - a));
  }
  const glm::dvec3 n = glm::cross(r.u, r.v);
  const double denom = glm::dot(dir, n);
  if (denom == 0.0) return false;
  const double t = glm::dot(r.corner - origin, n) / denom;
  if (!(t > 1e-4)) return false;
  hit = origin + t * dir;
  // hit - corner = s u + q v (u, v need not be orthogonal): the 2x2 normal equations.
  const glm::dvec3 e = hit - r.corner;
  const double uu = glm::dot(r.u, r.u), uv = glm::dot(r.u, r.v), vv = glm::dot(r.v, r.v);
  const double eu = glm::dot(e, r.u), ev = glm::dot(e, r.v), det = uu * vv - uv * uv;
  const double s = (eu * vv - ev * uv) / det, q = (ev * uu - eu * uv) / det;
  return s >= 0.0 && s <= 1.0 && q >= 0.0 && q <= 1.0;
}

struct MaskResult {
  size_t views = 0, covered = 0, boundary = 0, mismatches = 0;
  size_t behindOccluder = 0;  // covered texels whose centre ray meets `occluder` first
};

// Compares every traced view's lm_position layer with the CPU texel rays on `mirror`: w = 1
// exactly where the centre ray hits it, except on the 1-texel border of the hit region (a centre
// within rounding of an edge); covered texels hold the hit point.
MaskResult checkMask(CausticHarness& h, const formats::Package& pkg, const Rect& mirror,
                     uint32_t res, double positionTolerance, const Rect* occluder = nullptr) {
  MaskResult out;
  for (uint32_t vi = 0; vi < pkg.lightViews.size(); ++vi) {
    const formats::LightViewRecord& view = pkg.lightViews[vi];
    if (view.rayBudget == 0) continue;
    ++out.views;
    const std::vector<glm::vec4> map = h.lightMapPositions(view.layer, view.textureArray);
    EXPECT_EQ(map.size(), size_t(res) * res);
    std::vector<uint8_t> expected(size_t(res) * res, 0);
    std::vector<glm::dvec3> points(expected.size());
    for (uint32_t y = 0; y < res; ++y) {
      for (uint32_t x = 0; x < res; ++x)
        expected[y * res + x] = texelRayHits(view, x, y, res, mirror, points[y * res + x]) ? 1 : 0;
    }
    for (uint32_t y = 0; y < res; ++y) {
      for (uint32_t x = 0; x < res; ++x) {
        const size_t i = size_t(y) * res + x;
        bool onBorder = false;
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int nx = int(x) + dx, ny = int(y) + dy;
            if (nx < 0 || ny < 0 || nx >= int(res) || ny >= int(res)) continue;
            onBorder = onBorder || expected[size_t(ny) * res + size_t(nx)] != expected[i];
          }
        }
        out.boundary += onBorder ? 1 : 0;
        const bool got = map[i].w == 1.0f;
        EXPECT_TRUE(map[i].w == 0.0f || map[i].w == 1.0f)
            << "view " << vi << " texel (" << x << ", " << y << "): w = " << map[i].w;
        if (got != bool(expected[i])) {
          ++out.mismatches;
          EXPECT_TRUE(onBorder) << "view " << vi << " texel (" << x << ", " << y << "): raster "
                                << got << ", texel-centre ray " << int(expected[i])
                                << ", inside the hit region (not its border)";
        } else if (got) {
          ++out.covered;
          // The view's eye (the light, for perspective views): which surface its ray meets first.
          const glm::dvec3 eye(glm::inverse(glm::dmat4(glm::make_mat4(view.view.data()))) *
                               glm::dvec4(0, 0, 0, 1));
          glm::dvec3 o;
          if (occluder && texelRayHits(view, x, y, res, *occluder, o) &&
              glm::length(o - eye) < glm::length(points[i] - eye))
            ++out.behindOccluder;
          const double err = glm::length(glm::dvec3(map[i]) - points[i]);
          EXPECT_LT(err, positionTolerance)
              << "view " << vi << " texel (" << x << ", " << y << "): position (" << map[i].x
              << ", " << map[i].y << ", " << map[i].z << ") vs ray hit (" << points[i].x << ", "
              << points[i].y << ", " << points[i].z << ")";
        }
      }
    }
  }
  return out;
}

TestMesh meshOf(const Rect& r, glm::vec3 normal, uint32_t material) {
  return makeQuad(glm::vec3(r.corner), glm::vec3(r.u), glm::vec3(r.v), normal, material);
}

const std::vector<TestMaterial> kFloorAndMirror = {{{0.8f, 0.8f, 0.8f, 1.0f}, 0.0f, 1.0f},
                                                   {{1.0f, 1.0f, 1.0f, 1.0f}, 1.0f, 0.0f}};

// A point light above a tilted square mirror (one perspective view), a diffuse quad between them
// covering part of it (not drawn: only specular surfaces are rasterized), a diffuse floor.
TEST_F(CausticsTest, LightMapMaskMatchesTexelRaysPerspective) {
  const Rect mirror{{-0.3, 0.5, -0.35}, {0.6, 0.1, 0.0}, {0.0, 0.05, 0.7}};
  const Rect occluder{{-0.1, 1.2, -0.1}, {0.2, 0.0, 0.0}, {0.0, 0.0, 0.2}};
  const glm::vec3 n = glm::normalize(glm::cross(glm::vec3(mirror.u), glm::vec3(mirror.v)));
  const std::vector<TestMesh> meshes = {makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
                                        meshOf(mirror, n, 1), meshOf(occluder, {0, 1, 0}, 0)};
  const auto gltf = writeGltf(tempDir("map_perspective"), "map_perspective", meshes,
                              kFloorAndMirror, {{{0.1f, 2.0f, 0.05f}, 2.0f}});
  formats::Package pkg = bake(gltf);
  ASSERT_EQ(pkg.lightViews.size(), 1u);
  ASSERT_EQ(pkg.lightViews[0].projection, formats::Projection::Perspective);
  const auto settings = baseSettings();
  CausticHarness h(device(), pkg, gltf, mirrorCamera(), settings);
  h.frame(settings);
  EXPECT_EQ(h.ran(), (std::vector<std::string>{"light_maps", "caustic_trace"}));
  EXPECT_EQ(h.lightMapDraws(), 1u) << "one specular geometry in one view";
  const MaskResult r = checkMask(h, pkg, mirror, settings.mapResolution, 2e-3, &occluder);
  EXPECT_GT(r.covered, 1000u) << "the fitted view must see the mirror over most of its texels";
  EXPECT_GT(r.behindOccluder, 20u) << "the mirror behind the diffuse quad must stay in the map";
  EXPECT_LE(r.mismatches, std::max<size_t>(2, r.boundary / 20));
  std::cout << "perspective map: " << r.covered << " texels covered (" << r.behindOccluder
            << " behind the diffuse quad), " << r.mismatches << " border mismatches of "
            << r.boundary << " border texels\n";
}

// A point light just above a wide floor mirror: too wide for one view, so cube-face views.
TEST_F(CausticsTest, LightMapMaskMatchesTexelRaysCubeFaces) {
  const Rect mirror{{-3.0, 0.0, -3.0}, {6.0, 0.0, 0.0}, {0.0, 0.0, 6.0}};
  const std::vector<TestMesh> meshes = {meshOf(mirror, {0, 1, 0}, 1)};
  const auto gltf = writeGltf(tempDir("map_cube"), "map_cube", meshes, kFloorAndMirror,
                              {{{0.2f, 0.5f, -0.1f}, 2.0f}});
  formats::Package pkg = bake(gltf);
  ASSERT_GE(pkg.lightViews.size(), 3u) << "expected cube-face views";
  const auto settings = baseSettings();
  CausticHarness h(device(), pkg, gltf, mirrorCamera(), settings);
  h.frame(settings);
  const MaskResult r = checkMask(h, pkg, mirror, settings.mapResolution, 2e-3);
  EXPECT_GE(r.views, 3u);
  EXPECT_EQ(h.lightMapDraws(), r.views) << "one draw (the mirror) per traced view";
  EXPECT_GT(r.covered, 3000u);
  EXPECT_LE(r.mismatches, std::max<size_t>(2, r.boundary / 20));
  std::cout << "cube-face maps: " << r.views << " views, " << r.covered << " texels covered, "
            << r.mismatches << " border mismatches of " << r.boundary << " border texels\n";
}

// A directional light on a tilted mirror: an orthographic view.
TEST_F(CausticsTest, LightMapMaskMatchesTexelRaysOrthographic) {
  const Rect mirror{{-0.4, 0.3, -0.3}, {0.8, 0.2, 0.0}, {0.0, -0.1, 0.6}};
  const glm::vec3 n = glm::normalize(glm::cross(glm::vec3(mirror.u), glm::vec3(mirror.v)));
  const std::vector<TestMesh> meshes = {makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
                                        meshOf(mirror, n, 1)};
  const auto gltf = writeGltf(tempDir("map_ortho"), "map_ortho", meshes, kFloorAndMirror, {},
                              {{{0.3f, -1.0f, 0.2f}, 3.0f}});
  formats::Package pkg = bake(gltf);
  ASSERT_EQ(pkg.lightViews.size(), 1u);
  ASSERT_EQ(pkg.lightViews[0].projection, formats::Projection::Orthographic);
  const auto settings = baseSettings();
  CausticHarness h(device(), pkg, gltf, mirrorCamera(), settings);
  h.frame(settings);
  EXPECT_EQ(h.lightMapDraws(), 1u);
  const MaskResult r = checkMask(h, pkg, mirror, settings.mapResolution, 2e-3);
  EXPECT_GT(r.covered, 1000u);
  EXPECT_LE(r.mismatches, std::max<size_t>(2, r.boundary / 20));
  std::cout << "orthographic map: " << r.covered << " texels covered, " << r.mismatches
            << " border mismatches of " << r.boundary << " border texels\n";
}

// The raster transform keeps the baked x, y, w (the texel grid) and orders depth front to back
// (reversed: larger is nearer), also past the baked far plane; malformed projections are refused.
TEST(LightMapRasterMatrix, KeepsTheTexelGridAndReversesDepth) {
  formats::LightViewRecord v;
  const glm::mat4 view = glm::lookAtRH(glm::vec3(0, 2, 0), glm::vec3(0, 0, 0), glm::vec3(1, 0, 0));
  const glm::mat4 proj = glm::frustumRH_ZO(-0.3f, 0.5f, -0.4f, 0.2f, 1.0f, 2.5f);
  std::copy_n(glm::value_ptr(view), 16, v.view.begin());
  std::copy_n(glm::value_ptr(proj), 16, v.proj.begin());
  const glm::mat4 m = passes::lightMapRasterMatrix(v, 7);
  float lastDepth = 2.0f;
  for (float y : {1.5f, 1.0f, 0.0f, -3.0f}) {  // depth 0.5 .. 5 from the light (far is 2.5)
    const glm::vec4 p(0.1f, y, -0.05f, 1.0f);
    const glm::vec4 a = proj * view * p, b = m * p;
    EXPECT_NEAR(a.x / a.w, b.x / b.w, 1e-6f);
    EXPECT_NEAR(a.y / a.w, b.y / b.w, 1e-6f);
    const float depth = b.z / b.w;
    EXPECT_GT(depth, 0.0f);
    EXPECT_LE(depth, 1.0f);
    EXPECT_LT(depth, lastDepth) << "depth must fall with the distance from the light";
    lastDepth = depth;
  }
  v.projection = formats::Projection::Orthographic;  // a perspective matrix: refused
  EXPECT_THROW(passes::lightMapRasterMatrix(v, 7), std::invalid_argument);
}

// --- base-colour textures on caustic paths
// --------------------------------------------------------

// The mirror scene with a textured floor: u runs along x, the 8x1 texture's left half is
// kColourA, the right half kColourB (sRGB), so the caustic's channel ratios on either side are
// the decoded texture colours' (a grey light and a white mirror leave them unchanged).
TEST_F(CausticsTest, TexturedReceiverShowsTheTextureColour) {
  const auto dir = tempDir("mirror_textured");
  const uint8_t kColourA[3] = {255, 128, 64}, kColourB[3] = {64, 128, 255};
  std::vector<uint8_t> png(8 * 3);
  for (size_t i = 0; i < 8; ++i) {
    for (size_t c = 0; c < 3; ++c)
      png[3 * i + c] = i < 4 ? kColourA[c] : kColourB[c];
  }
  ASSERT_NE(stbi_write_png((dir / "floor.png").c_str(), 8, 1, 3, png.data(), 8 * 3), 0);
  auto srgb = [](uint8_t v) {
    const double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
  };
  const glm::dvec3 a(srgb(kColourA[0]), srgb(kColourA[1]), srgb(kColourA[2]));
  const glm::dvec3 b(srgb(kColourB[0]), srgb(kColourB[1]), srgb(kColourB[2]));

  const std::vector<TestMaterial> materials = {
      {{kAlbedo, kAlbedo, kAlbedo, 1.0f}, 0.0f, 1.0f, "floor.png"},
      {{1.0f, 1.0f, 1.0f, 1.0f}, 1.0f, 0.0f}};
  TestMesh floor = makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0);
  for (const glm::vec3& p : floor.positions)
    floor.uvs.emplace_back((p.x + 2.4f) / 4.0f, 0.5f);  // u = 0.5 (the colour edge) at x = -0.4
  const std::vector<TestMesh> meshes = {
      floor, makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 1)};
  const auto gltf = writeGltf(dir, "mirror_textured", meshes, materials, {{kLight, kLightI}});
  auto settings = baseSettings();
  settings.raysPerTexel = 16.0f;
  CausticHarness h(device(), bake(gltf), gltf, mirrorCamera(), settings);
  const auto img = h.accumulate(settings, 8);  // 128 rays per texel, as the mirror test
  ASSERT_TRUE(allFinite(img));
  writePng(dir / "caustics.png", kW, kH, img, 20.0f);
  const auto& pos = h.positions();
  // Texels are pure A for u in [1/16, 7/16] and pure B for u in [9/16, 15/16] (bilinear filter):
  // x in [-2.15, -0.65] and [-0.15, 1.35]; 5 cm margins.
  // Every splat of a pixel carries the same colour ratio, so it holds per pixel, noise or not
  // (pixels no ray reached are counted, not compared).
  glm::dvec3 sumA(0.0), sumB(0.0);
  double directA = 0.0;
  size_t nA = 0, nB = 0, empty = 0;
  for (size_t i = 0; i < img.size(); ++i) {
    const glm::vec3 p(pos[i]);
    if (!isFloor(pos[i]) || !inReflection(p, 0.03f)) continue;
    const glm::dvec3 c(img[i]);
    const bool inA = p.x >= -2.1f && p.x <= -0.7f, inB = p.x >= -0.1f && p.x <= 0.9f;
    if (inA) {
      sumA += c;
      directA += double(mirroredDirect(p));
    }
    if (c == glm::dvec3(0.0)) {
      empty += inA || inB ? 1 : 0;
      continue;
    }
    if (inA) {
      ++nA;
      EXPECT_NEAR(c.y / c.x, a.y / a.x, 0.01 * a.y / a.x) << "pixel " << i << " (x " << p.x << ")";
      EXPECT_NEAR(c.z / c.x, a.z / a.x, 0.01 * a.z / a.x) << "pixel " << i << " (x " << p.x << ")";
    } else if (inB) {
      sumB += c;
      ++nB;
      EXPECT_NEAR(c.y / c.z, b.y / b.z, 0.01 * b.y / b.z) << "pixel " << i << " (x " << p.x << ")";
      EXPECT_NEAR(c.x / c.z, b.x / b.z, 0.01 * b.x / b.z) << "pixel " << i << " (x " << p.x << ")";
    }
  }
  ASSERT_GT(nA, 300u);
  ASSERT_GT(nB, 300u);
  EXPECT_LT(empty, (nA + nB) / 50) << "pixels of the reflection without caustic";
  // Colour A's red is 1: the red channel is the untextured mirror test's answer.
  EXPECT_NEAR(sumA.x / directA, 1.0, 0.05);
  std::cout << "textured receiver: A ratios G/R " << sumA.y / sumA.x << " (texture " << a.y / a.x
            << "), B/R " << sumA.z / sumA.x << " (" << a.z / a.x << "); B ratios G/B "
            << sumB.y / sumB.z << " (" << b.y / b.z << "), R/B " << sumB.x / sumB.z << " ("
            << b.x / b.z << "); red vs mirrored direct " << sumA.x / directA << "\n";
}

}  // namespace
}  // namespace caustics::test
