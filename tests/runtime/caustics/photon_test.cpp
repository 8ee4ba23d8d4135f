// Mixed caustics (photon_map, photon_spheres, the sphere test in caustic_trace) through the full
// Renderer (raster G-buffer) on a validated device (docs/runtime.md, "Mixed caustics").
#include <gtest/gtest.h>
#include <stb_image_write.h>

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

// 192x192: at 96x96 the direct (splat) estimate of this grazing floor reads 3 % low (the camera
// depth test's tolerance rejects part of a pixel's footprint), which is not the mirror's doing.
constexpr uint32_t kW = 192;
constexpr uint32_t kH = 192;
constexpr float kViewMirrorRho = 0.8f;  // base colour of the viewing mirror (metal: F0)
const glm::vec3 kCam(-0.3f, 1.9f, 2.0f);
const glm::vec3 kImage(2.0f, 1.0f, 0.0f);  // the light mirrored by the light mirror x = 1

std::filesystem::path tempDir(const std::string& name) {
  const auto d = std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "photon" / name;
  std::filesystem::create_directories(d);
  return d;
}

// The caustic test's mirror scene (floor y = 0, albedo 0.8; a perfect light mirror x = 1 facing
// -x; a 2 cd light at (0, 1, 0): a caustic patch on the floor) plus a viewing mirror in the plane
// z = -1 facing +z (metal, base colour 0.8), in which the camera sees the floor caustic.
// viewMirrorTexture (an image in dir): the viewing mirror's colour is that base-colour texture
// instead (factor 1).
std::filesystem::path writeScene(const std::filesystem::path& dir,
                                 const std::string& viewMirrorTexture = {}) {
  const auto material = [](float rho, float metallic, float roughness) {
    TestMaterial m;
    m.baseColor = glm::vec4(rho, rho, rho, 1.0f);
    m.metallic = metallic;
    m.roughness = roughness;
    return m;
  };
  std::vector<TestMaterial> materials = {material(0.8f, 0.0f, 1.0f),             // floor
                                         material(1.0f, 1.0f, 0.0f),             // light mirror
                                         material(kViewMirrorRho, 1.0f, 0.0f)};  // viewing mirror
  if (!viewMirrorTexture.empty()) {
    materials[2] = material(1.0f, 1.0f, 0.0f);
    materials[2].baseColorTexture = viewMirrorTexture;
  }
  const std::vector<TestMesh> meshes = {
      makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
      makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 1),
      makeQuad({-1.6f, 0.01f, -1.0f}, {2.5f, 0, 0}, {0, 1.0f, 0}, {0, 0, 1}, 2)};
  return writeGltf(dir,
                   viewMirrorTexture.empty() ? "mirrored_caustic" : "mirrored_caustic_textured",
                   meshes, materials, {{{0, 1, 0}, 2.0f}});
}

shader::GpuCamera camera(glm::vec3 eye, glm::vec3 target, float yfov) {
  return passes::makeCamera(passes::lookAtCameraToWorld(eye, target), yfov, kW, kH, 0.05f, 100.0f);
}

// Is floor point p lit through the light mirror (margin > 0 shrinks the mirror)?
bool inLightMirrorPatch(glm::vec3 p, float margin) {
  if (p.x >= 1.0f) return false;
  const float t = (kImage.x - 1.0f) / (kImage.x - p.x);
  const glm::vec3 c = kImage + t * (p - kImage);
  return c.y >= 0.05f + margin && c.y <= 1.2f - margin && std::abs(c.z) <= 0.8f - margin;
}

struct Frame {
  std::vector<float> mixed, illumination, position, material;
  std::map<std::string, double> stats;
  std::vector<std::string> passes;
  std::vector<uint32_t> records;  // raw PhotonRecord words
};

class PhotonTest : public VulkanTest {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped()) return;
    setenv("CAUSTICS_SPIRV_DIR", CAUSTICS_SPIRV_DIR, 1);
    if (s_gltf.empty()) {
      s_gltf = writeScene(tempDir("scene"));
      s_package = bake(s_gltf);
    }
  }

  // gltf / package: another scene than the shared mirror scene (both or neither).
  std::vector<Frame> render(const shader::GpuCamera& cam, uint32_t frames, float raysPerTexel,
                            float radiusScale,
                            passes::PhotonTest test = passes::PhotonTest::SecondTrace,
                            bool sort = true, const std::filesystem::path* gltf = nullptr,
                            const formats::Package* package = nullptr) {
    scene::GpuScene s(device(), package ? *package : s_package, gltf ? *gltf : s_gltf);
    passes::FrameSettings settings;
    settings.width = kW;
    settings.height = kH;
    settings.mapResolution = 64;
    settings.raysPerTexel = raysPerTexel;
    settings.seed = 7;
    settings.photonRadiusScale = radiusScale;
    settings.photonTest = test;
    settings.photonSort = sort ? passes::PhotonSort::On : passes::PhotonSort::Off;
    passes::Renderer r(device(), s, settings);
    std::vector<Frame> out;
    for (uint32_t f = 0; f < frames; ++f) {
      r.renderFrame(cam, f);
      Frame fr;
      fr.mixed = r.readCaustics(passes::res::kCausticsMixed);
      fr.illumination = r.readCaustics(passes::res::kCausticsIllumination);
      fr.stats = r.stats();
      fr.passes = r.lastPasses();
      if (f == 0) {
        fr.position = r.readImage(passes::res::kPosition);
        fr.material = r.readImage(passes::res::kMaterial);
        fr.records = r.readWords(passes::kPhotonRecords);
      }
      out.push_back(std::move(fr));
    }
    return out;
  }

  static inline std::filesystem::path s_gltf;
  static inline formats::Package s_package;
};

bool finite(const std::vector<float>& v) {
  return std::all_of(v.begin(), v.end(), [](float x) { return std::isfinite(x); });
}

std::vector<glm::vec3> mean(const std::vector<Frame>& frames, bool mixed) {
  std::vector<glm::vec3> m(size_t(kW) * kH, glm::vec3(0.0f));
  for (const Frame& f : frames) {
    const auto& v = mixed ? f.mixed : f.illumination;
    for (size_t i = 0; i < m.size(); ++i)
      m[i] += glm::vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]) / float(frames.size());
  }
  return m;
}

// A viewing-mirror pixel and the floor point it shows: the direct pixel of that point and the
// mirror's reflectance along the camera ray.
struct MirrorPixel {
  size_t pixel, directPixel;
  glm::vec3 floorPoint;
  glm::vec3 reflectance;
};

// f0: the viewing mirror's base colour (metal: Schlick's F0).
std::vector<MirrorPixel> mirrorPixels(const Frame& f, const shader::GpuCamera& cam, float margin,
                                      glm::vec3 f0 = glm::vec3(kViewMirrorRho)) {
  std::vector<MirrorPixel> out;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const glm::vec3 p(f.position[4 * i], f.position[4 * i + 1], f.position[4 * i + 2]);
    if (f.position[4 * i + 3] <= 0.0f || std::abs(p.z + 1.0f) > 1e-3f) continue;
    glm::vec3 d = glm::normalize(p - kCam);
    const float cosI = std::abs(d.z);
    d.z = -d.z;  // reflected by the plane z = -1
    if (d.y >= -1e-3f) continue;
    const glm::vec3 q = p + d * (-p.y / d.y);
    if (std::abs(q.x) > 1.9f || q.z > 1.9f || q.z < -0.95f || !inLightMirrorPatch(q, margin))
      continue;
    const glm::vec4 clip = cam.viewProj * glm::vec4(q, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    if (clip.w <= 0.0f || std::abs(ndc.x) >= 1.0f || std::abs(ndc.y) >= 1.0f) continue;
    const glm::ivec2 ip = glm::clamp(glm::ivec2((ndc * 0.5f + 0.5f) * glm::vec2(kW, kH)),
                                     glm::ivec2(0), glm::ivec2(kW - 1, kH - 1));
    const size_t j = size_t(ip.y) * kW + size_t(ip.x);
    const glm::vec3 pj(f.position[4 * j], f.position[4 * j + 1], f.position[4 * j + 2]);
    if (f.position[4 * j + 3] <= 0.0f || glm::length(pj - q) > 0.05f) continue;  // not seen
    const glm::vec3 reflectance = shader::fresnelSchlick(f0, cosI);  // metal, light-ray rule
    out.push_back({i, j, q, reflectance});
  }
  return out;
}

// Sum over the mirror pixels of the mirrored caustic / (reflectance * the direct caustic), with
// the per-frame invariants (finite layers, no capacity overflow, one build per frame); 0 when
// the layers are not finite or the mirror shows no caustic (reported as failures).
double mirrorConsistency(const std::vector<Frame>& frames, const shader::GpuCamera& cam,
                         const std::string& name) {
  const Frame& f0 = frames.front();
  EXPECT_EQ(f0.passes, (std::vector<std::string>{"gbuffer", "shading", "observation", "light_maps",
                                                 "photon_map", "photon_spheres", "caustic_trace",
                                                 "composite"}));
  for (const Frame& f : frames) {
    EXPECT_TRUE(finite(f.mixed));
    EXPECT_TRUE(finite(f.illumination));
    if (!finite(f.mixed) || !finite(f.illumination)) return 0.0;
    EXPECT_EQ(f.stats.at("photon_invalid"), 0.0);
    EXPECT_EQ(f.stats.at("invalid"), 0.0);
    EXPECT_EQ(f.stats.at("photon_builds"), 1.0);
    EXPECT_EQ(f.stats.at("photon_requested"), f.stats.at("photon_records")) << "capacity overflow";
  }
  EXPECT_GT(f0.stats.at("photon_records"), 500.0);
  EXPECT_GT(f0.stats.at("photon_sphere_hits"), 0.0);
  const auto mixed = mean(frames, true);
  const auto direct = mean(frames, false);
  const auto pixels = mirrorPixels(f0, cam, 0.05f);
  EXPECT_GT(pixels.size(), 2000u) << "the viewing mirror must show the caustic patch";
  if (pixels.empty()) return 0.0;
  double sumMixed = 0.0, sumExpected = 0.0;
  for (const MirrorPixel& m : pixels) {
    sumMixed += double(mixed[m.pixel].x);
    sumExpected += double(m.reflectance.x * direct[m.directPixel].x);
    EXPECT_NEAR(mixed[m.pixel].y, mixed[m.pixel].x, 1e-4f * (1.0f + mixed[m.pixel].x));
  }
  const double ratio = sumMixed / sumExpected;
  std::cout << "mirrored caustic / (reflectance * direct caustic) = " << ratio << " over "
            << pixels.size() << " mirror pixels; records " << f0.stats.at("photon_records")
            << ", sphere hits " << f0.stats.at("photon_sphere_hits") << ", sphere tests "
            << f0.stats.at("photon_sphere_tests") << ", deposits " << f0.stats.at("deposits")
            << ", rays " << f0.stats.at("rays_traced") << "\n";
  std::vector<glm::vec3> png(mixed);
  writePng(tempDir(name) / "mixed.png", kW, kH, png, 20.0f);
  writePng(tempDir(name) / "illumination.png", kW, kH, direct, 20.0f);
  return ratio;
}

// THE CONSISTENCY TEST: the caustic seen in the flat viewing mirror (caustics_mixed) equals the
// same floor points' caustic seen directly (caustics_illumination) times the mirror's reflectance.
TEST_F(PhotonTest, MirroredCausticEqualsDirectTimesReflectance) {
  const auto cam = camera(kCam, {-0.3f, 0.2f, -0.7f}, 1.0f);
  const auto frames = render(cam, 8, 16.0f, 1.0f);
  EXPECT_NEAR(mirrorConsistency(frames, cam, "consistency"), 1.0, 0.02);
}

// The viewing mirror coloured by a base-colour texture (factor 1, a constant sRGB texel): the
// camera paths start at the G-buffer point, which holds the textured material
// (common/gbuffer.glsl), so the mirrored caustic is tinted per channel by Schlick's F0 = the
// texel, and each channel's ratio to reflectance_c x the direct caustic is 1 as for the grey
// factor. (Before the G-buffer fed photon_map, the first event took the factor 1: every channel
// read as an untinted mirror.)
TEST_F(PhotonTest, ATexturedViewingMirrorTintsTheMirroredCausticByItsTexel) {
  const auto dir = tempDir("textured_mirror");
  const uint8_t texel[3] = {255, 160, 90};
  std::vector<uint8_t> png(4 * 4 * 3);
  for (size_t i = 0; i < png.size(); ++i)
    png[i] = texel[i % 3];
  ASSERT_NE(stbi_write_png((dir / "tint.png").c_str(), 4, 4, 3, png.data(), 4 * 3), 0);
  auto srgb = [](uint8_t v) {
    const double c = v / 255.0;
    return float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
  };
  const glm::vec3 tint(srgb(texel[0]), srgb(texel[1]), srgb(texel[2]));
  const auto gltf = writeScene(dir, "tint.png");
  const formats::Package package = bake(gltf);
  const auto cam = camera(kCam, {-0.3f, 0.2f, -0.7f}, 1.0f);
  const auto frames =
      render(cam, 4, 16.0f, 1.0f, passes::PhotonTest::SecondTrace, true, &gltf, &package);
  const auto mixed = mean(frames, true);
  const auto direct = mean(frames, false);
  const auto pixels = mirrorPixels(frames.front(), cam, 0.05f, tint);
  ASSERT_GT(pixels.size(), 2000u);
  glm::dvec3 sumMixed(0.0), sumExpected(0.0);
  for (const MirrorPixel& m : pixels) {
    sumMixed += glm::dvec3(mixed[m.pixel]);
    sumExpected += glm::dvec3(m.reflectance * direct[m.directPixel]);
  }
  const glm::dvec3 ratio = sumMixed / sumExpected;
  std::cout << "textured mirror: mirrored / (Schlick(texel) x direct) = " << ratio.x << ", "
            << ratio.y << ", " << ratio.z << " (texel " << tint.x << ", " << tint.y << ", "
            << tint.z << ")\n";
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(ratio[c], 1.0, 0.03) << "channel " << c;
  writePng(dir / "mixed.png", kW, kH, mixed, 20.0f);
}

// The same-traversal variant (spheres in the scene's TLAS, candidates filtered by the closest
// hit) passes the consistency test and gives the second trace's mixed caustic: both test the
// same segments (the paths' random numbers do not depend on the variant) with the same
// estimator, so the deposits agree up to float-atomic rounding; no candidate list overflows.
TEST_F(PhotonTest, SameTraversalMatchesSecondTrace) {
  const auto cam = camera(kCam, {-0.3f, 0.2f, -0.7f}, 1.0f);
  constexpr uint32_t kFrames = 4;
  const auto second = render(cam, kFrames, 16.0f, 1.0f, passes::PhotonTest::SecondTrace);
  const auto same = render(cam, kFrames, 16.0f, 1.0f, passes::PhotonTest::SameTraversal);
  EXPECT_NEAR(mirrorConsistency(same, cam, "same_traversal"), 1.0, 0.02);
  for (uint32_t f = 0; f < kFrames; ++f) {
    EXPECT_EQ(same[f].stats.at("photon_candidate_overflows"), 0.0) << "frame " << f;
    EXPECT_EQ(same[f].stats.at("photon_candidates_dropped"), 0.0) << "frame " << f;
    EXPECT_EQ(second[f].stats.at("photon_candidates"), 0.0) << "second trace collects nothing";
    // Every deposit was a candidate entered before the closest hit.
    EXPECT_GE(same[f].stats.at("photon_candidates"), same[f].stats.at("photon_sphere_hits"));
    EXPECT_EQ(same[f].stats.at("photon_sphere_tests"), second[f].stats.at("photon_sphere_tests"))
        << "frame " << f;
    EXPECT_NEAR(same[f].stats.at("photon_sphere_hits"), second[f].stats.at("photon_sphere_hits"),
                1e-3 * second[f].stats.at("photon_sphere_hits"))
        << "frame " << f;
  }
  const auto a = mean(second, true);
  const auto b = mean(same, true);
  double sumA = 0.0, sumB = 0.0, absDiff = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    sumA += double(a[i].x);
    sumB += double(b[i].x);
    absDiff += std::abs(double(a[i].x) - double(b[i].x));
  }
  std::cout << "same traversal / second trace mixed sum = " << sumB / sumA
            << ", sum |difference| / sum = " << absDiff / sumA << "\n";
  ASSERT_GT(sumA, 0.0);
  EXPECT_NEAR(sumB / sumA, 1.0, 1e-3);
  EXPECT_LT(absDiff / sumA, 1e-3) << "per-pixel: the same deposits, not only the same total";
}

// Large spheres overlap more than kPhotonMaxCandidates on a segment: the overflow is counted
// (segments and dropped candidates), and only dropped candidates can be missing.
TEST_F(PhotonTest, CandidateOverflowIsCounted) {
  const auto cam = camera(kCam, {-0.3f, 0.2f, -0.7f}, 1.0f);
  const auto second = render(cam, 1, 1.0f, 8.0f, passes::PhotonTest::SecondTrace);
  const auto same = render(cam, 1, 1.0f, 8.0f, passes::PhotonTest::SameTraversal);
  const auto& s = same.front().stats;
  std::cout << "k 8: candidates " << s.at("photon_candidates") << ", overflowing segments "
            << s.at("photon_candidate_overflows") << ", dropped "
            << s.at("photon_candidates_dropped") << ", hits " << s.at("photon_sphere_hits")
            << " (second trace " << second.front().stats.at("photon_sphere_hits") << ")\n";
  EXPECT_GT(s.at("photon_candidate_overflows"), 0.0);
  EXPECT_GE(s.at("photon_candidates_dropped"), s.at("photon_candidate_overflows"));
  EXPECT_LE(s.at("photon_sphere_hits"), second.front().stats.at("photon_sphere_hits"));
  EXPECT_GE(s.at("photon_sphere_hits") + s.at("photon_candidates_dropped"),
            second.front().stats.at("photon_sphere_hits"));
}

// The Morton sort reorders each slice's spheres but keeps the set: the same sphere hits as the
// scatter order, and the sort ran (bitonic steps recorded).
TEST_F(PhotonTest, MortonSortKeepsTheSpheres) {
  const auto cam = camera(kCam, {-0.3f, 0.2f, -0.7f}, 1.0f);
  const auto sorted = render(cam, 1, 1.0f, 1.0f, passes::PhotonTest::SecondTrace, true);
  const auto unsorted = render(cam, 1, 1.0f, 1.0f, passes::PhotonTest::SecondTrace, false);
  EXPECT_GT(sorted.front().stats.at("photon_sort_steps"), 0.0);
  EXPECT_EQ(unsorted.front().stats.at("photon_sort_steps"), 0.0);
  EXPECT_EQ(sorted.front().stats.at("photon_sphere_hits"),
            unsorted.front().stats.at("photon_sphere_hits"));
  EXPECT_GT(sorted.front().stats.at("photon_sphere_hits"), 0.0);
}

// Records come only from pixels whose G-buffer has a specular part, and lie on the floor (the one
// diffuse surface): position, radius > 0, a unit normal facing up, positive weights.
TEST_F(PhotonTest, RecordsOnlyFromSpecularPixels) {
  const auto cam = camera(kCam, {-0.3f, 0.2f, -0.7f}, 1.0f);
  const auto frames = render(cam, 1, 1.0f, 1.0f);
  const Frame& f = frames.front();
  const auto count = static_cast<size_t>(f.stats.at("photon_records"));
  ASSERT_GT(count, 0u);
  ASSERT_GE(f.records.size(), count * 12);
  size_t specularPixels = 0;
  for (size_t i = 0; i < size_t(kW) * kH; ++i) {
    const float cls = f.material[4 * i + 3];
    if (f.position[4 * i + 3] > 0.0f && cls > 0.5f) ++specularPixels;
  }
  EXPECT_EQ(double(specularPixels), f.stats.at("photon_specular_pixels"));
  for (size_t r = 0; r < count; ++r) {
    shader::PhotonRecord rec;
    std::memcpy(&rec, f.records.data() + 12 * r, sizeof(rec));
    ASSERT_LT(rec.pixel, kW * kH);
    const float cls = f.material[4 * size_t(rec.pixel) + 3];
    EXPECT_TRUE(cls > 0.5f) << "record " << r << " of pixel " << rec.pixel << " (class " << cls
                            << ")";
    EXPECT_NEAR(rec.position.y, 0.0f, 1e-3f) << "record " << r;
    EXPECT_GT(rec.radius, 0.0f);
    EXPECT_NEAR(glm::length(rec.normal), 1.0f, 1e-3f);
    EXPECT_GT(rec.normal.y, 0.99f);
    EXPECT_GT(rec.weight.x, 0.0f);
    EXPECT_EQ(rec.object, 0u) << "the floor is instance 0";
  }
}

// No specular pixel in view: no records, no sphere structures, no sphere test, a zero mixed layer
// (while the illumination caustic on the floor is still there).
TEST_F(PhotonTest, NoSpecularPixelBuildsNothing) {
  const auto cam = camera({-1.2f, 1.0f, 1.2f}, {-1.2f, 0.0f, 1.19f}, 0.5f);
  const auto frames = render(cam, 2, 1.0f, 1.0f);
  for (const Frame& f : frames) {
    EXPECT_EQ(f.stats.at("photon_specular_pixels"), 0.0);
    EXPECT_EQ(f.stats.at("photon_records"), 0.0);
    EXPECT_EQ(f.stats.at("photon_builds"), 0.0);
    EXPECT_EQ(f.stats.at("photon_sphere_tests"), 0.0);
    EXPECT_EQ(std::count(f.passes.begin(), f.passes.end(), "photon_spheres"), 0);
    EXPECT_TRUE(std::all_of(f.mixed.begin(), f.mixed.end(), [](float v) { return v == 0.0f; }));
    double illum = 0.0;
    for (float v : f.illumination)
      illum += double(v);
    EXPECT_GT(illum, 0.0) << "the floor in view is lit by the light mirror's caustic";
  }
}

// Bias and variance against the radius scale k and the rays per texel, against reflectance *
// (the direct caustic of 4 frames at 16 rays per texel), in two sets of mirror pixels: the patch's
// interior (5 cm inside its boundary) and a band of +-3 cm around its boundary (the light
// mirror's edges), where a sphere straddling the edge blurs. Larger spheres and more rays: less
// variance.
TEST_F(PhotonTest, RadiusTradesBiasForVariance) {
  const auto cam = camera(kCam, {-0.3f, 0.2f, -0.7f}, 1.0f);
  const auto refFrames = render(cam, 4, 16.0f, 1.0f);
  const auto ref = mean(refFrames, false);
  std::vector<MirrorPixel> interior = mirrorPixels(refFrames.front(), cam, 0.05f), band;
  for (const MirrorPixel& p : mirrorPixels(refFrames.front(), cam, -0.03f)) {
    if (!inLightMirrorPatch(p.floorPoint, 0.03f)) band.push_back(p);
  }
  ASSERT_GT(interior.size(), 2000u);
  ASSERT_GT(band.size(), 50u);
  constexpr uint32_t kFrames = 4;
  struct Stats {
    double bias, relStd;
  };
  const auto measure = [&](const std::vector<Frame>& frames, const std::vector<MirrorPixel>& set) {
    const auto m = mean(frames, true);
    double bias = 0.0, var = 0.0, refSum = 0.0;
    for (const MirrorPixel& p : set) {
      const double expected = double(p.reflectance.x * ref[p.directPixel].x);
      bias += double(m[p.pixel].x) - expected;
      refSum += expected;
      for (const Frame& f : frames) {
        const double d = double(f.mixed[3 * p.pixel]) - double(m[p.pixel].x);
        var += d * d / (kFrames - 1);
      }
    }
    const double n = double(set.size());
    return Stats{bias / refSum, std::sqrt(var / n) / (refSum / n)};
  };
  struct Row {
    float k, rays;
    Stats in, edge;
  };
  std::vector<Row> rows;
  for (float rays : {1.0f, 8.0f}) {
    for (float k : {0.5f, 1.0f, 2.0f, 4.0f}) {
      const auto frames = render(cam, kFrames, rays, k);
      rows.push_back({k, rays, measure(frames, interior), measure(frames, band)});
    }
  }
  std::printf("k     rays/texel  interior: bias  rel. std (1 frame)   edge band: bias  rel. std\n");
  for (const Row& r : rows) {
    std::printf("%-5.2f %-11.0f %+14.4f  %18.4f   %+15.4f  %8.4f\n", double(r.k), double(r.rays),
                r.in.bias, r.in.relStd, r.edge.bias, r.edge.relStd);
  }
  for (size_t base : {size_t(0), size_t(4)}) {
    EXPECT_LT(rows[base + 3].in.relStd, 0.5 * rows[base + 0].in.relStd) << "k 4 vs k 0.5";
  }
  for (size_t k = 0; k < 4; ++k) {
    EXPECT_LT(rows[4 + k].in.relStd, rows[k].in.relStd) << "8 rays per texel vs 1, k " << rows[k].k;
  }
  // Interior: unbiased within 3 % at every k (8 rays per texel): the irradiance here is smooth
  // (linear over a sphere), so the disc average has no bias to show; the edge band's bias (printed)
  // stays within its noise. Sharp caustics (a focus) show the blur: docs/runtime.md.
  for (size_t k = 4; k < 8; ++k) {
    EXPECT_LT(std::abs(rows[k].in.bias), 0.03) << "k " << rows[k].k;
  }
}

}  // namespace
}  // namespace caustics::test
