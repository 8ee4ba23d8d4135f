// Reference mode (FrameSettings::reference; docs/runtime.md, "Reference") through the full
// Renderer on a validated device: the analytic mirror caustic, exact visibility where the
// real-time depth test leaks light, the progressive photon-mapping radius schedule, the mixed
// caustic's consistency with the illumination caustic, finite layers.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "caustic_harness.h"
#include "caustics/passes/photon_passes.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "shared/optics.h"
#include "shared/photon.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

constexpr uint32_t kW = 64;
constexpr uint32_t kH = 64;
constexpr uint32_t kMapRes = 32;
constexpr float kFloorRho = 0.8f;
constexpr float kIntensity = 2.0f;         // cd (W/sr) of the light at (0, 1, 0)
constexpr float kViewMirrorRho = 0.8f;     // base colour of the viewing mirror (metal: F0)
const glm::vec3 kImage(2.0f, 1.0f, 0.0f);  // the light mirrored by the light mirror x = 1
constexpr float kCardHeight = 0.02f;
const glm::vec3 kCardTarget(-0.1f, 0.0f, 0.0f);
const glm::vec3 kCardEye = kCardTarget + 2.5f * glm::vec3(0.0f, 0.8192f, 0.5736f);  // 55 deg

std::filesystem::path tempDir(const std::string& name) {
  const auto d = std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "reference" / name;
  std::filesystem::create_directories(d);
  return d;
}

TestMaterial material(float rho, float metallic, float roughness) {
  return TestMaterial(glm::vec4(rho, rho, rho, 1.0f), metallic, roughness);
}

// The caustic test's mirror scene (floor y = 0, albedo 0.8; a perfect light mirror x = 1 facing
// -x; a 2 cd light at (0, 1, 0): a caustic patch on the floor), plus
// - viewMirror: photon_test's viewing mirror z = -1 (metal 0.8) showing the floor caustic;
// - card: a black (albedo 0) vertical card in the plane z = 0, 2 cm high, facing +z. The light
//   and its mirror image lie in the card's plane, so it casts no shadow (edge-on), but it hides
//   the lit floor just behind it from kCardEye (55 degrees above the floor, 2.5 m away) at a depth
//   difference (<= 2 cm / sin 55 = 2.4 cm) below the real-time depth test's tolerance (1 % of
//   2.5 m + 2 mm = 2.7 cm).
std::filesystem::path writeScene(const std::filesystem::path& dir, bool viewMirror, bool card) {
  std::vector<TestMaterial> materials = {material(kFloorRho, 0.0f, 1.0f),  // floor
                                         material(1.0f, 1.0f, 0.0f),       // light mirror
                                         material(kViewMirrorRho, 1.0f, 0.0f),
                                         material(0.0f, 0.0f, 1.0f)};  // black card
  std::vector<TestMesh> meshes = {
      makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
      makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 1)};
  if (viewMirror) {
    meshes.push_back(makeQuad({-1.6f, 0.01f, -1.0f}, {2.5f, 0, 0}, {0, 1.0f, 0}, {0, 0, 1}, 2));
  }
  if (card)
    meshes.push_back(makeQuad({-0.6f, 0, 0}, {1.0f, 0, 0}, {0, kCardHeight, 0}, {0, 0, 1}, 3));
  return writeGltf(dir, "reference", meshes, materials, {{{0, 1, 0}, kIntensity}});
}

// Is floor point p lit through the light mirror (margin > 0 shrinks the mirror)?
bool inLightMirrorPatch(glm::vec3 p, float margin) {
  if (p.x >= 1.0f) return false;
  const float t = (kImage.x - 1.0f) / (kImage.x - p.x);
  const glm::vec3 c = kImage + t * (p - kImage);
  return c.y >= 0.05f + margin && c.y <= 1.2f - margin && std::abs(c.z) <= 0.8f - margin;
}

// The floor's caustic: the direct light of the mirrored source (docs/runtime.md, "Units").
float mirroredDirect(glm::vec3 p) {
  const glm::vec3 l = kImage - p;
  const float d = glm::length(l);
  return shader::lambertPointLight(glm::vec3(kFloorRho), glm::vec3(kIntensity), l.y / d, d).x;
}

struct Frame {
  std::vector<float> mixed, illumination;
  std::map<std::string, double> stats;
  std::vector<std::string> passes;
  std::vector<uint32_t> records;  // raw PhotonRecord words
};

struct Render {
  std::vector<Frame> frames;
  std::vector<float> position, normal;         // G-buffer of frame 0
  std::vector<glm::vec3> illumination, mixed;  // means over the frames
};

class ReferenceTest : public VulkanTest {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped()) return;
    setenv("CAUSTICS_SPIRV_DIR", CAUSTICS_SPIRV_DIR, 1);
  }

  Render render(const std::filesystem::path& gltf, const formats::Package& package,
                const shader::GpuCamera& cam, uint32_t frames, float raysPerTexel, bool reference) {
    scene::GpuScene s(device(), package, gltf);
    passes::FrameSettings settings;
    settings.width = kW;
    settings.height = kH;
    settings.mapResolution = kMapRes;
    settings.raysPerTexel = raysPerTexel;
    settings.seed = 11;
    settings.reference = reference;
    passes::Renderer r(device(), s, settings);
    Render out;
    out.illumination.assign(size_t(kW) * kH, glm::vec3(0.0f));
    out.mixed.assign(size_t(kW) * kH, glm::vec3(0.0f));
    for (uint32_t f = 0; f < frames; ++f) {
      r.renderFrame(cam, f);
      Frame fr;
      fr.mixed = r.readCaustics(passes::res::kCausticsMixed);
      fr.illumination = r.readCaustics(passes::res::kCausticsIllumination);
      fr.stats = r.stats();
      fr.passes = r.lastPasses();
      fr.records = r.readWords(passes::kPhotonRecords);
      if (f == 0) {
        out.position = r.readImage(passes::res::kPosition);
        out.normal = r.readImage(passes::res::kNormal);
      }
      // (4) every frame finite, nothing dropped as NaN/Inf.
      const auto finite = [](const std::vector<float>& v) {
        return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
      };
      EXPECT_TRUE(finite(fr.mixed)) << "frame " << f;
      EXPECT_TRUE(finite(fr.illumination)) << "frame " << f;
      EXPECT_EQ(fr.stats.at("invalid"), 0.0) << "frame " << f;
      if (fr.stats.count("photon_invalid")) {
        EXPECT_EQ(fr.stats.at("photon_invalid"), 0.0);
      }
      EXPECT_EQ(fr.stats.at("saturated"), 0.0) << "frame " << f;
      for (size_t i = 0; i < out.illumination.size(); ++i) {
        out.illumination[i] += glm::vec3(fr.illumination[3 * i], fr.illumination[3 * i + 1],
                                         fr.illumination[3 * i + 2]) /
                               float(frames);
        out.mixed[i] +=
            glm::vec3(fr.mixed[3 * i], fr.mixed[3 * i + 1], fr.mixed[3 * i + 2]) / float(frames);
      }
      out.frames.push_back(std::move(fr));
    }
    return out;
  }
};

glm::vec3 at(const std::vector<float>& rgba, size_t i) {
  return {rgba[4 * i], rgba[4 * i + 1], rgba[4 * i + 2]};
}

shader::GpuCamera camera(glm::vec3 eye, glm::vec3 target, float yfov) {
  return passes::makeCamera(passes::lookAtCameraToWorld(eye, target), yfov, kW, kH, 0.05f, 100.0f);
}

// (3) The radius schedule of progressive photon mapping: r_i = r_1 i^((alpha - 1) / 2).
TEST(ReferenceRadius, FollowsTheKnausZwickerSchedule) {
  EXPECT_FLOAT_EQ(passes::referencePhotonRadiusFactor(0), 1.0f);
  for (uint32_t frame : {1u, 3u, 9u, 99u, 4095u}) {
    const double i = double(frame) + 1.0;
    EXPECT_NEAR(passes::referencePhotonRadiusFactor(frame), std::pow(i, -1.0 / 6.0), 1e-6)
        << "frame " << frame;
    // Knaus & Zwicker's ratio r_{i+1}^2 / r_i^2 = (i + alpha) / (i + 1), up to O(1 / i^2).
    const double r0 = passes::referencePhotonRadiusFactor(frame - 1);
    const double r1 = passes::referencePhotonRadiusFactor(frame);
    const double alpha = passes::kReferencePhotonAlpha;
    EXPECT_NEAR(r1 * r1 / (r0 * r0), (i - 1.0 + alpha) / i, 1.0 / ((i - 1.0) * (i - 1.0)) + 1e-6)
        << "frame " << frame;
  }
  // Any alpha in (0, 1) shrinks the radius, alpha = 1 keeps it.
  EXPECT_LT(passes::referencePhotonRadiusFactor(7, 0.5f), passes::referencePhotonRadiusFactor(7));
  EXPECT_FLOAT_EQ(passes::referencePhotonRadiusFactor(7, 1.0f), 1.0f);
}

// (1) The mirror scene in reference mode: the floor caustic equals the mirrored light's direct
// light (illumination caustic: every texel traced, exact density, exact visibility) and is zero
// outside the mirror's reflection.
TEST_F(ReferenceTest, MirrorCausticEqualsMirroredDirectLight) {
  const auto gltf = writeScene(tempDir("mirror"), false, false);
  const formats::Package package = bake(gltf);
  const glm::vec3 eye(-0.3f, 1.9f, 2.0f);
  const auto cam = camera(eye, {-0.3f, 0.2f, -0.7f}, 1.0f);
  const Render ref = render(gltf, package, cam, 4, 16.0f, true);
  EXPECT_GT(ref.frames.front().stats.at("visibility_rays"), 0.0);

  // (1) Direct floor pixels inside the patch (3 cm margin: a pixel's footprint is ~4 cm).
  double sum = 0.0, expected = 0.0;
  size_t n = 0, outsideNonZero = 0, outside = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const glm::vec3 p = at(ref.position, i);
    if (ref.position[4 * i + 3] <= 0.0f || std::abs(p.y) > 1e-3f) continue;
    if (std::abs(p.x) > 1.9f || std::abs(p.z) > 1.9f) continue;
    if (inLightMirrorPatch(p, 0.03f)) {
      sum += double(ref.illumination[i].x);
      expected += double(mirroredDirect(p));
      ++n;
    } else if (!inLightMirrorPatch(p, -0.08f)) {
      ++outside;
      if (ref.illumination[i].x != 0.0f) ++outsideNonZero;
    }
  }
  ASSERT_GT(n, 300u) << "the camera must see the floor patch";
  const double ratio = sum / expected;
  std::cout << "reference: floor caustic / mirrored direct light = " << ratio << " over " << n
            << " pixels\n";
  EXPECT_NEAR(ratio, 1.0, 0.02);
  EXPECT_GT(outside, 50u);
  EXPECT_EQ(outsideNonZero, 0u) << "caustic light outside the mirror's reflection";
  writePng(tempDir("mirror") / "illumination.png", kW, kH, ref.illumination, 20.0f);
}

// (3) With photon_test's viewing mirror, in reference mode: the caustic seen in the mirror
// (mixed caustic, progressive photon mapping with the shrinking radius) equals the mirror's
// reflectance x the same floor points' caustic seen directly (illumination caustic); the
// records' radii shrink by the schedule.
TEST_F(ReferenceTest, MixedCausticMatchesReflectanceTimesDirect) {
  const auto gltf = writeScene(tempDir("mixed"), true, false);
  const formats::Package package = bake(gltf);
  const glm::vec3 eye(-0.3f, 1.9f, 2.0f);
  const auto cam = camera(eye, {-0.3f, 0.2f, -0.7f}, 1.0f);
  constexpr uint32_t kFrames = 8;
  const Render ref = render(gltf, package, cam, kFrames, 16.0f, true);
  const Frame& f0 = ref.frames.front();
  EXPECT_EQ(f0.passes, (std::vector<std::string>{"gbuffer", "shading", "observation", "light_maps",
                                                 "photon_map", "photon_spheres", "caustic_trace",
                                                 "composite"}));

  // Viewing-mirror pixels whose floor point the camera also sees directly.: viewing-mirror pixels
  // whose floor point the camera also sees directly.
  double sumMixed = 0.0, sumExpected = 0.0;
  size_t m = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const glm::vec3 p = at(ref.position, i);
    if (ref.position[4 * i + 3] <= 0.0f || std::abs(p.z + 1.0f) > 1e-3f) continue;
    glm::vec3 d = glm::normalize(p - eye);
    const float cosI = std::abs(d.z);
    d.z = -d.z;
    if (d.y >= -1e-3f) continue;
    const glm::vec3 q = p + d * (-p.y / d.y);
    if (std::abs(q.x) > 1.9f || q.z > 1.9f || q.z < -0.95f || !inLightMirrorPatch(q, 0.05f))
      continue;
    const glm::vec4 clip = cam.viewProj * glm::vec4(q, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    if (clip.w <= 0.0f || std::abs(ndc.x) >= 1.0f || std::abs(ndc.y) >= 1.0f) continue;
    const glm::ivec2 ip = glm::clamp(glm::ivec2((ndc * 0.5f + 0.5f) * glm::vec2(kW, kH)),
                                     glm::ivec2(0), glm::ivec2(kW - 1, kH - 1));
    const size_t j = size_t(ip.y) * kW + size_t(ip.x);
    if (ref.position[4 * j + 3] <= 0.0f || glm::length(at(ref.position, j) - q) > 0.06f) continue;
    sumMixed += double(ref.mixed[i].x);
    sumExpected +=
        double(shader::fresnelSchlick(glm::vec3(kViewMirrorRho), cosI).x * ref.illumination[j].x);
    ++m;
  }
  ASSERT_GT(m, 150u) << "the viewing mirror must show the caustic patch";
  const double mixedRatio = sumMixed / sumExpected;
  std::cout << "reference: mirrored caustic / (reflectance x direct caustic) = " << mixedRatio
            << " over " << m << " mirror pixels\n";
  EXPECT_NEAR(mixedRatio, 1.0, 0.05);

  // (3) The records' radii follow r_i = r_1 i^((alpha - 1) / 2): per pixel, frame i vs frame 0
  // (a flat mirror: the radius rule is deterministic, w = alpha L).
  const auto radii = [](const Frame& f) {
    std::map<uint32_t, float> out;
    const size_t count = size_t(f.stats.at("photon_records"));
    for (size_t r = 0; r < count; ++r) {
      shader::PhotonRecord rec;
      std::memcpy(&rec, f.records.data() + r * (sizeof(rec) / 4), sizeof(rec));
      out[rec.pixel] = rec.radius;
    }
    return out;
  };
  const auto r0 = radii(f0);
  ASSERT_GT(r0.size(), 100u);
  for (uint32_t f : {1u, kFrames - 1}) {
    const auto ri = radii(ref.frames[f]);
    const float want = passes::referencePhotonRadiusFactor(f);
    size_t compared = 0, off = 0;
    for (const auto& [pixel, r] : ri) {
      auto it = r0.find(pixel);
      if (it == r0.end()) continue;
      ++compared;
      if (std::abs(r / it->second - want) > 1e-3f * want) ++off;
    }
    EXPECT_GT(compared, 100u);
    EXPECT_EQ(off, 0u) << "frame " << f << ": radius ratio != " << want;
  }

  writePng(tempDir("mixed") / "illumination.png", kW, kH, ref.illumination, 20.0f);
  writePng(tempDir("mixed") / "mixed.png", kW, kH, ref.mixed, 20.0f);
}

// (2) Exact visibility vs the depth test: the black card hides the lit floor just behind it at a
// depth difference below the real-time tolerance. Real time splats that floor's caustic onto the
// card's pixels (light leaks onto the occluder); physically the card is black and edge-on to the
// light, so its pixels have no caustic: the reference gives 0 there, and agrees with the real
// time on the open floor.
TEST_F(ReferenceTest, ExactVisibilityWhereTheDepthTestLeaks) {
  const auto gltf = writeScene(tempDir("card"), false, true);
  const formats::Package package = bake(gltf);
  // A narrow field of view so that the card covers whole pixels (~1 cm at 2.5 m).
  const auto cam = camera(kCardEye, kCardTarget, 0.25f);
  const Render rt = render(gltf, package, cam, 4, 8.0f, false);
  const Render ref = render(gltf, package, cam, 4, 8.0f, true);

  double cardRt = 0.0, cardRef = 0.0, cardExpected = 0.0, floorRt = 0.0, floorRef = 0.0;
  size_t cardPixels = 0, floorPixels = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    if (ref.position[4 * i + 3] <= 0.0f) continue;
    const glm::vec3 p = at(ref.position, i);
    const glm::vec3 nrm = at(ref.normal, i);
    if (std::abs(p.z) < 1e-3f && nrm.z > 0.9f && p.y > 2e-3f && p.y < kCardHeight - 2e-3f &&
        p.x > -0.58f && p.x < 0.38f) {
      // The floor point hidden behind the card pixel: the camera ray continued to y = 0.
      const glm::vec3 d = glm::normalize(p - kCardEye);
      const glm::vec3 q = p + d * (-p.y / d.y);
      cardRt += double(rt.illumination[i].x);
      cardRef += double(ref.illumination[i].x);
      cardExpected += double(mirroredDirect(q));
      ++cardPixels;
    } else if (std::abs(p.y) < 1e-3f && nrm.y > 0.9f && inLightMirrorPatch(p, 0.03f) &&
               (p.z > 0.03f || p.z < -0.06f)) {
      floorRt += double(rt.illumination[i].x);
      floorRef += double(ref.illumination[i].x);
      ++floorPixels;
    }
  }
  ASSERT_GT(cardPixels, 20u) << "the card must cover whole pixels";
  ASSERT_GT(floorPixels, 300u);
  std::cout << "card pixels " << cardPixels << ": real time " << cardRt / cardPixels
            << ", reference " << cardRef / cardPixels << ", floor behind "
            << cardExpected / cardPixels << "; open floor real time / reference "
            << floorRt / floorRef << "\n";
  // Real time: the hidden floor's caustic leaks onto the card (at least half of it).
  EXPECT_GT(cardRt, 0.5 * cardExpected);
  // Reference: nothing on the black, edge-on card.
  EXPECT_LT(cardRef, 1e-3 * cardExpected);
  // Both agree where nothing hides the floor.
  EXPECT_NEAR(floorRt / floorRef, 1.0, 0.03);

  writePng(tempDir("card") / "realtime.png", kW, kH, rt.illumination, 20.0f);
  writePng(tempDir("card") / "reference.png", kW, kH, ref.illumination, 20.0f);
}

}  // namespace
}  // namespace caustics::test
