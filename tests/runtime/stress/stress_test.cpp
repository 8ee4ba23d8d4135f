// Numerical-stability stress suite (issue 5): tiny scenes that push the bake + render pipeline to
// its numerical edges (IOR 1 / 1.0001 / 3, total internal reflection at max depth, grazing
// incidence, degenerate and sliver triangles, flipped normals, open glass, coplanar surfaces,
// scene scales 1e-3..1e4, an offset of 1e5, light intensities 0 and 1e9). Every test bakes its
// glTF (mesh cleanup included) and renders through the full Renderer on a validated device
// (48x48 images, 32^2 light maps, 1-2 frames), then asserts: every layer finite, no invalid
// splat, the caustic flux reaching the receivers at most the flux the light sends toward the
// specular surfaces, and the analytic expectation where one exists (docs/runtime.md, "Stress
// tests").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "caustic_harness.h"
#include "caustics/bake/baker.h"
#include "caustics/passes/light_maps.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "shared/caustics.h"
#include "shared/optics.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

constexpr uint32_t kW = 48;
constexpr uint32_t kH = 48;
constexpr uint32_t kMapRes = 32;
constexpr float kFloorRho = 0.8f;

std::filesystem::path tempDir(const std::string& name) {
  const auto d = std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "stress" / name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A glass material patch: KHR_materials_transmission / ior / volume on material `material`.
struct Glass {
  uint32_t material;
  float ior;
  float thickness;  // KHR_materials_volume thicknessFactor: > 0 closed volume
};

// writeGltf (caustic_harness.h) plus the glass extensions on the given materials.
std::filesystem::path writeScene(const std::string& name, const std::vector<TestMesh>& meshes,
                                 const std::vector<TestMaterial>& materials,
                                 const std::vector<TestPointLight>& lights,
                                 const std::vector<TestDirectionalLight>& directional = {},
                                 const std::vector<Glass>& glass = {}) {
  const auto gltf = writeGltf(tempDir(name), name, meshes, materials, lights, directional);
  if (glass.empty()) return gltf;
  nlohmann::json doc;
  std::ifstream(gltf) >> doc;
  for (const Glass& g : glass) {
    doc["materials"][g.material]["extensions"] = {
        {"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
        {"KHR_materials_ior", {{"ior", g.ior}}},
        {"KHR_materials_volume", {{"thicknessFactor", g.thickness}}}};
  }
  doc["extensionsUsed"] = {"KHR_lights_punctual", "KHR_materials_transmission", "KHR_materials_ior",
                           "KHR_materials_volume"};
  std::ofstream(gltf) << doc.dump(1);
  return gltf;
}

TestMaterial diffuse(float rho = kFloorRho) {
  return TestMaterial({rho, rho, rho, 1.0f});
}
TestMaterial metal(float f0) {
  return TestMaterial({f0, f0, f0, 1.0f}, 1.0f, 0.0f);
}
TestMaterial clear() {
  return TestMaterial({1.0f, 1.0f, 1.0f, 1.0f}, 0.0f, 0.0f);
}

// An axis-aligned box, faces counter-clockwise seen from outside with outward normals;
// flipWinding turns it inside out, flipNormals negates the normal attribute only, openBottom
// leaves out the face y = lo.y.
TestMesh makeBox(glm::vec3 lo, glm::vec3 hi, uint32_t material, bool flipWinding = false,
                 bool flipNormals = false, bool openBottom = false) {
  const glm::vec3 e = hi - lo;
  const TestMesh faces[] = {
      makeQuad({lo.x, hi.y, lo.z}, {e.x, 0, 0}, {0, 0, e.z}, {0, 1, 0}, material),
      makeQuad(lo, {e.x, 0, 0}, {0, 0, e.z}, {0, -1, 0}, material),
      makeQuad({hi.x, lo.y, lo.z}, {0, e.y, 0}, {0, 0, e.z}, {1, 0, 0}, material),
      makeQuad(lo, {0, e.y, 0}, {0, 0, e.z}, {-1, 0, 0}, material),
      makeQuad({lo.x, lo.y, hi.z}, {e.x, 0, 0}, {0, e.y, 0}, {0, 0, 1}, material),
      makeQuad(lo, {e.x, 0, 0}, {0, e.y, 0}, {0, 0, -1}, material)};
  TestMesh box;
  box.material = material;
  for (size_t f = 0; f < 6; ++f) {
    if (openBottom && f == 1) continue;
    const uint32_t base = uint32_t(box.positions.size());
    for (size_t v = 0; v < 4; ++v) {
      box.positions.push_back(faces[f].positions[v]);
      box.normals.push_back(flipNormals ? -faces[f].normals[v] : faces[f].normals[v]);
    }
    for (size_t i = 0; i < 6; i += 3) {
      const uint32_t a = base + faces[f].indices[i], b = base + faces[f].indices[i + 1],
                     c = base + faces[f].indices[i + 2];
      box.indices.insert(box.indices.end(), flipWinding ? std::initializer_list<uint32_t>{a, c, b}
                                                        : std::initializer_list<uint32_t>{a, b, c});
    }
  }
  return box;
}

TestMesh floorQuad(float half = 2.0f) {
  return makeQuad({-half, 0, -half}, {2 * half, 0, 0}, {0, 0, 2 * half}, {0, 1, 0}, 0);
}

struct Baked {
  std::filesystem::path gltf;
  formats::Package package;
  std::vector<std::string> warnings;
  nlohmann::json report;
};

Baked bakeAll(const std::filesystem::path& gltf) {
  bake::BakeOptions o;
  o.input = gltf;
  bake::BakeResult r = bake::bakeScene(o);
  return {gltf, std::move(r.package), std::move(r.warnings), std::move(r.report)};
}

bool hasWarning(const Baked& b, const std::string& text) {
  return std::any_of(b.warnings.begin(), b.warnings.end(),
                     [&](const std::string& w) { return w.find(text) != std::string::npos; });
}

struct View {
  glm::vec3 eye, target, up{0, 1, 0};
  float yfov = 1.0f;
  float znear = 0.05f, zfar = 100.0f;
};

shader::GpuCamera camera(const View& v) {
  return passes::makeCamera(passes::lookAtCameraToWorld(v.eye, v.target, v.up), v.yfov, kW, kH,
                            v.znear, v.zfar);
}

struct Result {
  shader::GpuCamera cam;
  std::vector<glm::vec3> illumination, mixed;  // caustic layers, mean over frames
  std::vector<float> direct, position, normal, albedo, material;
  std::vector<std::map<std::string, double>> stats;  // per frame
  size_t nonFinite = 0;                              // NaN/Inf values in any layer, any frame
  bool fixedPoint = false;
};

struct Options {
  uint32_t frames = 1;
  float raysPerTexel = 8.0f;
  uint32_t maxDepth = 3;
  uint32_t seed = 11;
  bool deterministic = false;  // fixed-point accumulation
};

std::vector<glm::vec3> rgb(const std::vector<float>& v) {
  std::vector<glm::vec3> out(v.size() / 3);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = glm::vec3(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
  return out;
}

size_t countNonFinite(const std::vector<float>& v) {
  return size_t(std::count_if(v.begin(), v.end(), [](float x) { return !std::isfinite(x); }));
}

double sum(const std::vector<glm::vec3>& v) {
  double s = 0.0;
  for (const auto& x : v)
    s += double(x.r) + double(x.g) + double(x.b);
  return s;
}

// Sum |a - b| / sum a over all pixels and channels.
double relL1(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  double d = 0.0;
  for (size_t i = 0; i < a.size(); ++i)
    d += std::abs(double(a[i].r) - double(b[i].r)) + std::abs(double(a[i].g) - double(b[i].g)) +
         std::abs(double(a[i].b) - double(b[i].b));
  return d / std::max(sum(a), 1e-30);
}

glm::vec3 pixelPosition(const Result& r, size_t i) {
  return {r.position[4 * i], r.position[4 * i + 1], r.position[4 * i + 2]};
}
bool pixelOnSurface(const Result& r, size_t i) {
  return r.position[4 * i + 3] > 0.0f;
}
bool pixelDiffuse(const Result& r, size_t i) {
  return pixelOnSurface(r, i) &&
         std::lround(r.material[4 * i + 3]) == long(shader::kMaterialDiffuse);
}

// The caustic flux the camera sees arriving on diffuse receivers: per pixel, the splat inverted
// (docs/runtime.md, "Units": L = (rho/pi) Phi / A_pixel, A_pixel = Omega_pixel d^2 / |cos
// theta_v|), at the pixel centre's G-buffer point. Mean of the channels.
double receivedFlux(const Result& r, const std::vector<glm::vec3>& layer) {
  const glm::vec2 half(r.cam.tanHalfFovY * r.cam.aspect, r.cam.tanHalfFovY);
  double flux = 0.0;
  for (uint32_t y = 0; y < kH; ++y) {
    for (uint32_t x = 0; x < kW; ++x) {
      const size_t i = size_t(y) * kW + x;
      if (!pixelDiffuse(r, i)) continue;
      const glm::vec3 p = pixelPosition(r, i);
      const glm::vec3 n =
          glm::normalize(glm::vec3(r.normal[4 * i], r.normal[4 * i + 1], r.normal[4 * i + 2]));
      const float rho = r.albedo[4 * i];
      if (rho <= 0.0f) continue;
      const glm::vec2 ndc((float(x) + 0.5f) / kW * 2.0f - 1.0f,
                          (float(y) + 0.5f) / kH * 2.0f - 1.0f);
      const float omega = shader::planeSolidAngle(ndc * half, 2.0f * half / glm::vec2(kW, kH));
      const glm::vec3 toCam = r.cam.position - p;
      const float d = glm::length(toCam);
      const float cosV = std::max(std::abs(glm::dot(n, toCam / d)), 1e-4f);
      const double area = double(omega) * double(d * d / cosV);
      const glm::vec3 L = layer[i];
      flux += double(CAUSTICS_PI) * (double(L.r) + double(L.g) + double(L.b)) / 3.0 * area /
              double(rho);
    }
  }
  return flux;
}

// Solid angle of triangle (a, b, c) seen from o (Van Oosterom & Strackee 1983).
double triangleSolidAngle(glm::dvec3 a, glm::dvec3 b, glm::dvec3 c) {
  const double la = glm::length(a), lb = glm::length(b), lc = glm::length(c);
  const double num = std::abs(glm::dot(a, glm::cross(b, c)));
  const double den = la * lb * lc + glm::dot(a, b) * lc + glm::dot(a, c) * lb + glm::dot(b, c) * la;
  double omega = 2.0 * std::atan2(num, den);
  if (omega < 0.0) omega += 4.0 * double(CAUSTICS_PI);
  return omega;
}

// The flux a point light of intensity I sends toward the meshes: I * (sum of the triangles'
// solid angles) / crossings, crossings = 2 for closed meshes (every ray that meets a closed
// surface crosses it at least twice: an upper bound, exact for convex ones), 1 for open ones.
double pointFluxToward(const std::vector<TestMesh>& meshes, glm::vec3 light, double intensity,
                       double crossings) {
  double omega = 0.0;
  for (const TestMesh& m : meshes) {
    for (size_t t = 0; t < m.indices.size(); t += 3) {
      omega += triangleSolidAngle(glm::dvec3(m.positions[m.indices[t]] - light),
                                  glm::dvec3(m.positions[m.indices[t + 1]] - light),
                                  glm::dvec3(m.positions[m.indices[t + 2]] - light));
    }
  }
  return intensity * omega / crossings;
}

class StressTest : public VulkanTest {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (!IsSkipped()) setenv("CAUSTICS_SPIRV_DIR", CAUSTICS_SPIRV_DIR, 1);
  }

  Result render(const Baked& b, const View& view, const Options& o = {}) {
    scene::GpuScene s(device(), b.package, b.gltf);
    passes::FrameSettings settings;
    settings.width = kW;
    settings.height = kH;
    settings.mapResolution = kMapRes;
    settings.raysPerTexel = o.raysPerTexel;
    settings.maxDepth = o.maxDepth;
    settings.seed = o.seed;
    settings.deterministic = o.deterministic;
    passes::Renderer renderer(device(), s, settings);
    Result r;
    r.cam = camera(view);
    r.fixedPoint = o.deterministic || passes::causticsFixedPoint(device());
    const size_t n = size_t(kW) * kH;
    r.illumination.assign(n, glm::vec3(0.0f));
    r.mixed.assign(n, glm::vec3(0.0f));
    for (uint32_t f = 0; f < o.frames; ++f) {
      renderer.renderFrame(r.cam, f);
      const auto illum = renderer.readCaustics(passes::res::kCausticsIllumination);
      const auto mixed = renderer.readCaustics(passes::res::kCausticsMixed);
      const auto direct = renderer.readImage(passes::res::kDirect);
      const auto observation = renderer.readImage(passes::res::kObservation);
      const auto hdr = renderer.readImage(passes::res::kHdr);
      r.nonFinite += countNonFinite(illum) + countNonFinite(mixed) + countNonFinite(direct) +
                     countNonFinite(observation) + countNonFinite(hdr);
      const auto i3 = rgb(illum), m3 = rgb(mixed);
      for (size_t i = 0; i < n; ++i) {
        r.illumination[i] += i3[i] / float(o.frames);
        r.mixed[i] += m3[i] / float(o.frames);
      }
      r.stats.push_back(renderer.stats());
      if (f == 0) {
        r.direct = direct;
        r.position = renderer.readImage(passes::res::kPosition);
        r.normal = renderer.readImage(passes::res::kNormal);
        r.albedo = renderer.readImage(passes::res::kAlbedo);
        r.material = renderer.readImage(passes::res::kMaterial);
      }
    }
    return r;
  }

  static double stat(const Result& r, const std::string& key) {
    double s = 0.0;
    for (const auto& f : r.stats) {
      const auto it = f.find(key);
      if (it != f.end()) s += it->second;
    }
    return s;
  }

  // Finite layers, no invalid splat, and the received caustic flux (illumination + mixed) at
  // most `emitted` (with `slack` for the estimator: the splat uses the landing point's footprint,
  // the inversion the pixel centre's). Returns the received flux.
  double expectSane(const Result& r, double emitted, const std::string& what, double slack = 0.03) {
    EXPECT_EQ(r.nonFinite, 0u) << what << ": NaN/Inf in a layer";
    EXPECT_EQ(stat(r, "invalid"), 0.0) << what;
    EXPECT_EQ(stat(r, "photon_invalid"), 0.0) << what;
    if (!r.fixedPoint) {
      EXPECT_EQ(stat(r, "saturated"), 0.0) << what;
    }
    const double received = receivedFlux(r, r.illumination) + receivedFlux(r, r.mixed);
    EXPECT_LE(received, emitted * (1.0 + slack))
        << what
        << ": the caustic flux on the receivers exceeds what the light sends toward the "
           "specular surfaces";
    std::cout << "[stress] " << what << ": received caustic flux " << received << " W, emitted "
              << emitted << " W (ratio " << received / std::max(emitted, 1e-30) << "), rays "
              << stat(r, "rays_traced") << ", deposits " << stat(r, "deposits") << "\n";
    return received;
  }

  void savePng(const Result& r, const std::string& name, float exposure = 1.0f) {
    std::vector<glm::vec3> img(r.illumination.size());
    for (size_t i = 0; i < img.size(); ++i)
      img[i] = r.illumination[i] + r.mixed[i] +
               glm::vec3(r.direct[4 * i], r.direct[4 * i + 1], r.direct[4 * i + 2]);
    writePng(std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "stress" / (name + ".png"), kW,
             kH, img, exposure);
  }
};

// ---- Glass pane over a floor, seen from below the pane ---------------------------------------
// Floor y = 0 (albedo 0.8), a closed glass pane y in [0.5, 0.52], |x|, |z| <= 0.6, a 2 W/sr light
// at (0, 2, 0). The camera sits 5 cm under the pane looking down: it sees only floor inside the
// pane's shadow (|x|, |z| <= 0.63 vs the shadow's 0.8).
const glm::vec3 kPaneLight(0.0f, 2.0f, 0.0f);
constexpr float kPaneIntensity = 2.0f;
const View kUnderPane{{0.0f, 0.45f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 1.9f};

std::vector<TestMesh> paneMeshes() {
  return {floorQuad(), makeBox({-0.6f, 0.5f, -0.6f}, {0.6f, 0.52f, 0.6f}, 1)};
}

Baked paneScene(const std::string& name, float ior) {
  return bakeAll(writeScene(name, paneMeshes(), {diffuse(), clear()},
                            {{kPaneLight, kPaneIntensity}}, {}, {{1, ior, 0.02f}}));
}

double paneEmitted() {
  const auto m = paneMeshes();
  return pointFluxToward({m[1]}, kPaneLight, kPaneIntensity, 2.0);
}

// Mean over the floor pixels of caustic / expected, expected = the unobstructed direct light times
// `transmittance(cos theta)` at the light's incidence angle.
template <class T>
double paneRatio(const Result& r, T transmittance, size_t* count = nullptr) {
  double a = 0.0, e = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < r.illumination.size(); ++i) {
    if (!pixelDiffuse(r, i)) continue;
    const glm::vec3 p = pixelPosition(r, i);
    const glm::vec3 toL = kPaneLight - p;
    const float d = glm::length(toL);
    const float cosL = toL.y / d;
    e += double(
        shader::lambertPointLight(glm::vec3(kFloorRho), glm::vec3(kPaneIntensity), cosL, d).g *
        transmittance(cosL));
    a += double(r.illumination[i].g);
    ++n;
  }
  if (count) *count = n;
  return e > 0.0 ? a / e : 0.0;
}

TEST_F(StressTest, Ior1GlassIsInvisible) {
  // IOR 1: F = 0, no bending: the caustic under the pane is the light the pane does not stop, the
  // unobstructed direct light (the direct layer itself is shadowed: shadow rays stop at glass).
  const Baked b = paneScene("ior1", 1.0f);
  const Result r = render(b, kUnderPane, {.frames = 2, .raysPerTexel = 16.0f});
  savePng(r, "ior1");
  expectSane(r, paneEmitted(), "ior 1.0");
  size_t n = 0;
  const double ratio = paneRatio(
      r, [](float) { return 1.0f; }, &n);
  std::cout << "[stress] ior 1.0: caustic / unobstructed direct light over " << n
            << " floor pixels = " << ratio << "\n";
  EXPECT_GT(n, 2000u);
  EXPECT_NEAR(ratio, 1.0, 0.03);
}

TEST_F(StressTest, Ior10001IsContinuousWithIor1) {
  // ior 1.0001: F ~ 1e-9 and directions bend by ~1e-4 rad: the same image as ior 1 (same seed)
  // up to rays that cross a pixel boundary.
  const Result a = render(paneScene("ior1_ref", 1.0f), kUnderPane);
  const Result b = render(paneScene("ior10001", 1.0001f), kUnderPane);
  expectSane(b, paneEmitted(), "ior 1.0001");
  const double l1 = relL1(a.illumination, b.illumination);
  const double ratio = sum(b.illumination) / sum(a.illumination);
  std::cout << "[stress] ior 1.0001 vs 1.0: sum ratio " << ratio << ", relative L1 " << l1 << "\n";
  EXPECT_NEAR(ratio, 1.0, 2e-3);
  EXPECT_LT(l1, 2e-2);
}

TEST_F(StressTest, Ior3StrongFresnel) {
  // ior 3: R = 0.25 at normal incidence. Through the parallel slab with at most 3 events only the
  // direct pass reaches the floor (an internal round trip needs 4): caustic = direct light times
  // (1 - F(theta))^2, the exit Fresnel equal to the entry one.
  const Baked b = paneScene("ior3", 3.0f);
  const Result r = render(b, kUnderPane, {.frames = 2, .raysPerTexel = 16.0f});
  savePng(r, "ior3");
  expectSane(r, paneEmitted(), "ior 3.0");
  const double ratio = paneRatio(r, [](float c) {
    const float t = 1.0f - shader::fresnelDielectric(c, 1.0f / 3.0f);
    return t * t;
  });
  std::cout << "[stress] ior 3.0: caustic / ((1 - F)^2 direct) = " << ratio << "\n";
  EXPECT_NEAR(ratio, 1.0, 0.04);
}

// ---- Total internal reflection: a light guide ----------------------------------------------
TEST_F(StressTest, TotalInternalReflectionTerminatesAtMaxDepth) {
  // A 3 m glass rod (y in [0.3, 0.4], |z| <= 0.3, ior 1.5) lit only through its end face x = -1.5
  // by a light 10 cm in front of it: every refracted ray is within 41.8 deg of the axis, so it
  // meets the long faces beyond the critical angle and is trapped by TIR until the far end (or
  // max depth). Nothing leaves through the long faces: the floor under the rod gets no caustic.
  const glm::vec3 light(-1.6f, 0.35f, 0.0f);
  const std::vector<TestMesh> meshes = {floorQuad(3.0f),
                                        makeBox({-1.5f, 0.3f, -0.3f}, {1.5f, 0.4f, 0.3f}, 1)};
  const Baked b = bakeAll(
      writeScene("tir", meshes, {diffuse(), clear()}, {{light, 1.0f}}, {}, {{1, 1.5f, 0.1f}}));
  const double emitted = pointFluxToward({meshes[1]}, light, 1.0, 2.0);
  const View under{{0.0f, 0.25f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 1.6f};
  const View above{{0.5f, 3.5f, 3.0f}, {0.5f, 0.0f, 0.0f}, {0, 1, 0}, 1.3f};
  for (uint32_t depth : {3u, 16u, 64u}) {
    const std::string what = "tir max depth " + std::to_string(depth);
    const Result r = render(b, above, {.raysPerTexel = 4.0f, .maxDepth = depth});
    if (depth == 16u) savePng(r, "tir");
    expectSane(r, emitted, what);
    const double first = stat(r, "first_segment_rays");
    EXPECT_GT(first, 0.0) << what;
    EXPECT_LE(first, double(kMapRes) * kMapRes * 6.0 * 4.0) << what;
    EXPECT_LE(stat(r, "rays_traced"), first * (depth + 1)) << what;
    std::cout << "[stress] " << what
              << ": rays_traced / first segments = " << stat(r, "rays_traced") / first << " (bound "
              << depth + 1 << ")\n";
    const Result u = render(b, under, {.raysPerTexel = 4.0f, .maxDepth = depth});
    expectSane(u, emitted, what + " (under)");
    size_t seen = 0;
    double leaked = 0.0;
    for (size_t i = 0; i < u.illumination.size(); ++i) {
      if (!pixelDiffuse(u, i)) continue;
      ++seen;
      leaked += sum({u.illumination[i], u.mixed[i]});
    }
    EXPECT_GT(seen, 2000u) << what;
    EXPECT_EQ(leaked, 0.0) << what << ": light left the rod through a long face";
  }
}

// ---- Grazing incidence on a mirror ----------------------------------------------------------
TEST_F(StressTest, GrazingIncidenceMatchesSchlick) {
  // A directional light (E = 1 W/m^2) travelling 5 deg below the horizon onto a floor mirror
  // (metal, F0 = 0.5, x in [-3, 0], |z| <= 0.5): cos i = sin 5 deg = 0.087, Schlick F = 0.817. The
  // reflected beam rises at 5 deg onto a diffuse wall x = 0.3 (albedo 0.8) at heights
  // [0.026, 0.289]: L = (rho/pi) E F cos(5 deg) there.
  const float a = glm::radians(5.0f);
  const glm::vec3 dir(std::cos(a), -std::sin(a), 0.0f);
  const std::vector<TestMesh> meshes = {
      makeQuad({0.3f, 0, 1}, {0, 0, -2}, {0, 1, 0}, {-1, 0, 0}, 0),
      makeQuad({-3, 0, -0.5f}, {3, 0, 0}, {0, 0, 1}, {0, 1, 0}, 1)};
  const Baked b =
      bakeAll(writeScene("grazing", meshes, {diffuse(), metal(0.5f)}, {}, {{dir, 1.0f}}));
  const Result r = render(b, {{-0.9f, 0.3f, 0.0f}, {0.3f, 0.15f, 0.0f}, {0, 1, 0}, 0.7f},
                          {.frames = 2, .raysPerTexel = 16.0f});
  savePng(r, "grazing");
  const float fresnel = shader::fresnelSchlick(glm::vec3(0.5f), std::sin(a)).x;
  const double emitted = 3.0 * double(std::sin(a));  // E times the mirror's projected area
  const double received = expectSane(r, emitted, "grazing");
  EXPECT_GT(received, 0.5 * double(fresnel) * emitted)
      << "most of the reflected beam lands in view";
  double got = 0.0, expected = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < r.illumination.size(); ++i) {
    const glm::vec3 p = pixelPosition(r, i);
    if (!pixelDiffuse(r, i) || std::abs(p.x - 0.3f) > 1e-3f) continue;
    if (p.y < 0.05f || p.y > 0.26f || std::abs(p.z) > 0.42f) continue;
    got += double(r.illumination[i].g);
    expected += double(kFloorRho / CAUSTICS_PI * fresnel * std::cos(a));
    ++n;
  }
  std::cout << "[stress] grazing: Schlick F " << fresnel << ", wall caustic / expected over " << n
            << " pixels = " << got / expected << "\n";
  EXPECT_GT(n, 50u);
  EXPECT_NEAR(got / expected, 1.0, 0.04);
}

// ---- The mirror scene (photon_test.cpp's) ---------------------------------------------------
// Floor y = 0 (albedo 0.8), a perfect mirror x = 1 facing -x (y in [0.05, 1.2], |z| <= 0.8), a
// 2 W/sr light at (0, 1, 0): the floor caustic is the direct light of the mirrored light at
// (2, 1, 0) inside the patch the mirror's outline projects.
const glm::vec3 kMirrorLight(0.0f, 1.0f, 0.0f);
const glm::vec3 kMirrorImage(2.0f, 1.0f, 0.0f);
const View kMirrorView{{-0.5f, 2.2f, 1.6f}, {0.3f, 0.0f, 0.0f}, {0, 1, 0}, 1.1f};

TestMesh mirrorQuad() {
  return makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 1);
}

// 1 inside the mirror's patch (shrunk by margin), -1 outside it (grown by margin), 0 between.
int mirrorPatch(glm::vec3 p, float margin) {
  if (p.x >= 1.0f - margin) return p.x >= 1.0f + margin ? -1 : 0;
  const float t = (kMirrorImage.x - 1.0f) / (kMirrorImage.x - p.x);
  const glm::vec3 c = kMirrorImage + t * (p - kMirrorImage);
  auto inside = [&](float m) {
    return c.y >= 0.05f + m && c.y <= 1.2f - m && std::abs(c.z) <= 0.8f - m;
  };
  return inside(margin) ? 1 : (inside(-margin) ? 0 : -1);
}

// Mean ratio caustic / mirrored direct light inside the patch; the caustic outside must be 0.
double mirrorRatio(const Result& r, const std::string& what) {
  double got = 0.0, expected = 0.0, outside = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < r.illumination.size(); ++i) {
    if (!pixelDiffuse(r, i)) continue;
    const glm::vec3 p = pixelPosition(r, i);
    const int where = mirrorPatch(p, 0.04f);
    // Outside by more than a pixel footprint (~7 cm here): a splat lands in its pixel, whose
    // centre may lie outside the patch.
    if (mirrorPatch(p, 0.1f) < 0) outside += double(r.illumination[i].g);
    if (where <= 0) continue;
    const glm::vec3 toL = kMirrorImage - p;
    const float d = glm::length(toL);
    expected +=
        double(shader::lambertPointLight(glm::vec3(kFloorRho), glm::vec3(2.0f), toL.y / d, d).g);
    got += double(r.illumination[i].g);
    ++n;
  }
  EXPECT_GT(n, 200u) << what;
  EXPECT_EQ(outside, 0.0) << what << ": caustic outside the mirror's patch";
  std::cout << "[stress] " << what << ": caustic / mirrored direct light over " << n
            << " pixels = " << got / expected << "\n";
  return expected > 0.0 ? got / expected : 0.0;
}

TEST_F(StressTest, DegenerateAndSliverTriangles) {
  // The mirror as 4 triangles fanned from a point 1e-5 m above its bottom edge (one sliver of
  // aspect 1.6e5), plus a repeated-index and a collinear triangle (removed by mesh cleanup), plus
  // a specular mesh made only of degenerate triangles (nothing left: a warning).
  TestMesh m;
  m.material = 1;
  m.positions = {{1, 0.05f, -0.8f}, {1, 0.05f, 0.8f},    {1, 1.2f, 0.8f},
                 {1, 1.2f, -0.8f},  {1, 0.05001f, 0.0f}, {1, 1.2f, 0.0f}};
  m.normals.assign(m.positions.size(), glm::vec3(-1, 0, 0));
  const uint32_t tris[][3] = {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}, {0, 0, 1}, {3, 2, 5}};
  for (const auto& t : tris) {
    const glm::vec3 n =
        glm::cross(m.positions[t[1]] - m.positions[t[0]], m.positions[t[2]] - m.positions[t[0]]);
    const bool ccw = n.x <= 0.0f;  // faces -x
    m.indices.insert(m.indices.end(), {t[0], ccw ? t[1] : t[2], ccw ? t[2] : t[1]});
  }
  const std::vector<TestMesh> meshes = {floorQuad(), m};
  const Baked b =
      bakeAll(writeScene("slivers", meshes, {diffuse(), metal(1.0f)}, {{kMirrorLight, 2.0f}}));
  ASSERT_GE(b.report.at("meshes").size(), 2u);
  EXPECT_EQ(b.report["meshes"][1].at("removed_triangles").get<int>(), 2) << b.report["meshes"][1];
  const Result r = render(b, kMirrorView, {.frames = 2, .raysPerTexel = 16.0f});
  savePng(r, "slivers");
  expectSane(r, pointFluxToward({mirrorQuad()}, kMirrorLight, 2.0, 1.0), "slivers");
  EXPECT_NEAR(mirrorRatio(r, "slivers"), 1.0, 0.03);
}

// A specular mesh whose triangles are all degenerate: the baker drops its emptied geometry, the
// mesh and its instance (a warning naming the mesh), so no view or specular instance refers to
// it. Defence in depth: a package with an empty geometry (not from our baker) is accepted by
// GpuScene (a BLAS geometry without primitives, the geometry numbering kept).
TEST_F(StressTest, AllDegenerateSpecularMesh) {
  TestMesh dead;
  dead.material = 1;
  dead.positions = {{0.5f, 0.5f, 0.5f}, {0.6f, 0.5f, 0.5f}, {0.7f, 0.5f, 0.5f}};
  dead.normals.assign(3, glm::vec3(0, 1, 0));
  dead.indices = {0, 1, 2, 0, 0, 2};
  Baked b = bakeAll(writeScene("all_degenerate", {floorQuad(), mirrorQuad(), dead},
                               {diffuse(), metal(1.0f)}, {{kMirrorLight, 2.0f}}));
  EXPECT_TRUE(hasWarning(b, "no triangles left")) << "the all-degenerate mesh is reported";
  EXPECT_TRUE(hasWarning(b, "no geometry left after mesh cleanup: 1 instance(s) of it removed"));
  ASSERT_EQ(b.package.meshes.size(), 2u) << "the emptied mesh is dropped";
  ASSERT_EQ(b.package.instances.size(), 2u) << "with its instance";
  for (const auto& m : b.package.meshes) {
    for (const auto& g : m.geometries)
      EXPECT_GT(g.indexCount, 0u) << "mesh '" << m.name << "' keeps an empty geometry";
  }
  for (const auto& si : b.package.specularInstances)
    EXPECT_LT(si.instance, b.package.instances.size());
  const Result r = render(b, kMirrorView, {.frames = 2, .raysPerTexel = 16.0f});
  expectSane(r, pointFluxToward({mirrorQuad()}, kMirrorLight, 2.0, 1.0), "all degenerate");
  EXPECT_NEAR(mirrorRatio(r, "all degenerate"), 1.0, 0.03);

  // An empty geometry first in the mirror's mesh (indexCount 0, firstVertex at the end of the
  // vertex buffer, as the baker wrote them before the fix): same image.
  const uint32_t mirrorMesh = b.package.instances[b.package.specularInstances.at(0).instance].mesh;
  formats::GeometryRecord empty = b.package.meshes[mirrorMesh].geometries.at(0);
  empty.firstVertex = uint32_t(b.package.vertices.size());
  empty.vertexCount = 0;
  empty.indexCount = 0;
  empty.firstIndex = uint32_t(b.package.indices.size());
  auto& geometries = b.package.meshes[mirrorMesh].geometries;
  geometries.insert(geometries.begin(), empty);
  const Result e = render(b, kMirrorView, {.frames = 2, .raysPerTexel = 16.0f});
  expectSane(e, pointFluxToward({mirrorQuad()}, kMirrorLight, 2.0, 1.0), "empty geometry");
  EXPECT_LT(relL1(r.illumination, e.illumination), 1e-4) << "an empty geometry changes nothing";
}

TEST_F(StressTest, CoplanarSurfaces) {
  // (a) Two identical coplanar mirrors: whichever the traversal reports, the reflection is the
  // same: the single mirror's analytic caustic.
  {
    const std::vector<TestMesh> meshes = {floorQuad(), mirrorQuad(), mirrorQuad()};
    const Baked b = bakeAll(
        writeScene("coplanar_mirrors", meshes, {diffuse(), metal(1.0f)}, {{kMirrorLight, 2.0f}}));
    const Result r = render(b, kMirrorView, {.frames = 2, .raysPerTexel = 16.0f});
    savePng(r, "coplanar_mirrors");
    expectSane(r, pointFluxToward({mirrorQuad()}, kMirrorLight, 2.0, 1.0), "coplanar mirrors");
    EXPECT_NEAR(mirrorRatio(r, "coplanar mirrors"), 1.0, 0.03);
  }
}

// Glass resting on a floor (bottom face coplanar with it): a path leaving the bottom face starts
// past the floor's plane (the offset), so without the exit probe (common/ray_offset.glsl) it
// missed the floor: mixed caustic on floor / lifted 1 mm = 0.17 measured before.
TEST_F(StressTest, GlassRestingOnFloor) {
  // An ior-1 glass block standing on the floor (its bottom face coplanar with the floor) seen
  // through its top: the light leaving the bottom face lands on the floor at the exit point. Its
  // mixed caustic must match the same block lifted by 1 mm.
  std::vector<Result> results;
  for (float lift : {0.0f, 0.001f}) {
    const std::vector<TestMesh> meshes = {
        floorQuad(), makeBox({-0.3f, lift, -0.3f}, {0.3f, 0.3f + lift, 0.3f}, 1)};
    const std::string name = lift == 0.0f ? "on_floor" : "lifted";
    const Baked b = bakeAll(writeScene("coplanar_" + name, meshes, {diffuse(), clear()},
                                       {{kPaneLight, kPaneIntensity}}, {}, {{1, 1.0f, 0.3f}}));
    results.push_back(render(b, {{0.0f, 1.2f, 0.9f}, {0.0f, 0.1f, 0.0f}, {0, 1, 0}, 0.9f},
                             {.frames = 2, .raysPerTexel = 16.0f}));
    savePng(results.back(), "coplanar_" + name);
    expectSane(results.back(), pointFluxToward({meshes[1]}, kPaneLight, kPaneIntensity, 2.0),
               "glass block " + name);
  }
  const double onFloor = sum(results[0].mixed), lifted = sum(results[1].mixed);
  std::cout << "[stress] glass block on the floor / lifted 1 mm: mixed caustic " << onFloor << " / "
            << lifted << " = " << onFloor / lifted << "; illumination caustic "
            << sum(results[0].illumination) / sum(results[1].illumination) << "\n";
  EXPECT_GT(lifted, 0.0);
  EXPECT_NEAR(onFloor / lifted, 1.0, 0.05);
}

// ---- Flipped normals, open glass -------------------------------------------------------------
TEST_F(StressTest, FlippedNormals) {
  // A glass block (ior 1.5) over the floor: (a) its normal attribute negated: the tracer orients
  // the shading normal toward the incoming side and decides entering/leaving by the winding, so
  // the image is the unflipped one's; (b) its winding reversed (inside out): the baker warns,
  // entering and leaving swap (TIR where light enters): finite and bounded, not physical.
  const View view{{0.0f, 0.45f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 1.9f};
  std::vector<Result> results;
  const char* names[] = {"normal", "flipped_normals", "inside_out"};
  for (int v = 0; v < 3; ++v) {
    const std::vector<TestMesh> meshes = {
        floorQuad(), makeBox({-0.6f, 0.5f, -0.6f}, {0.6f, 0.7f, 0.6f}, 1, v == 2, v == 1)};
    const Baked b =
        bakeAll(writeScene(std::string("flip_") + names[v], meshes, {diffuse(), clear()},
                           {{kPaneLight, kPaneIntensity}}, {}, {{1, 1.5f, 0.2f}}));
    EXPECT_EQ(hasWarning(b, "inside out"), v == 2) << names[v];
    results.push_back(render(b, view, {.raysPerTexel = 8.0f}));
    savePng(results.back(), std::string("flip_") + names[v]);
    expectSane(results.back(), pointFluxToward({meshes[1]}, kPaneLight, kPaneIntensity, 2.0),
               names[v]);
  }
  const double l1 = relL1(results[0].illumination, results[1].illumination);
  std::cout << "[stress] flipped normal attribute vs normal: relative L1 " << l1 << "\n";
  EXPECT_GT(sum(results[0].illumination), 0.0);
  EXPECT_LT(l1, 1e-4);
}

TEST_F(StressTest, OpenRefractiveMeshes) {
  // A glass block without its bottom face and a single glass sheet (ior 1.5, closed-volume
  // material): the baker warns that they are open; light entering them never leaves a medium it
  // "entered": finite and bounded.
  const std::vector<TestMesh> meshes = {
      floorQuad(), makeBox({-0.6f, 0.5f, -0.6f}, {0.0f, 0.7f, 0.6f}, 1, false, false, true),
      makeQuad({0.1f, 0.6f, -0.6f}, {0.5f, 0, 0}, {0, 0, 1.2f}, {0, 1, 0}, 1)};
  const Baked b = bakeAll(writeScene("open_glass", meshes, {diffuse(), clear()},
                                     {{kPaneLight, kPaneIntensity}}, {}, {{1, 1.5f, 0.2f}}));
  size_t open = 0;
  for (const auto& w : b.warnings)
    open += w.find("is open") != std::string::npos;
  EXPECT_EQ(open, 2u) << "both open glass meshes are reported";
  const Result r = render(b, {{0.0f, 0.45f, 0.0f}, {0.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -1.0f}, 1.9f},
                          {.raysPerTexel = 8.0f});
  savePng(r, "open_glass");
  const double received = expectSane(
      r, pointFluxToward({meshes[1], meshes[2]}, kPaneLight, kPaneIntensity, 1.0), "open glass");
  EXPECT_GT(received, 0.0);
}

// ---- Scale and offset ------------------------------------------------------------------------
// The mirror scene plus a thin glass slab (ior 1.5, 2 cm): scaled by s (lights by s^2, so the
// irradiance is unchanged) and moved by `offset`.
struct Stage {
  Baked baked;
  View view;
  double emitted;
};

Stage stageScene(const std::string& name, float s, glm::vec3 offset) {
  std::vector<TestMesh> meshes = {floorQuad(), mirrorQuad(),
                                  makeBox({-1.0f, 0.5f, -0.3f}, {-0.4f, 0.52f, 0.3f}, 2)};
  const glm::vec3 light = kMirrorLight * s + offset;
  for (TestMesh& m : meshes) {
    for (auto& p : m.positions)
      p = p * s + offset;
  }
  const float intensity = 2.0f * s * s;
  Stage st;
  st.baked = bakeAll(writeScene(name, meshes, {diffuse(), metal(1.0f), clear()},
                                {{light, intensity}}, {}, {{2, 1.5f, 0.02f * s}}));
  st.view = {kMirrorView.eye * s + offset,
             kMirrorView.target * s + offset,
             {0, 1, 0},
             kMirrorView.yfov,
             0.05f * s,
             100.0f * s};
  st.emitted = pointFluxToward({meshes[1]}, light, intensity, 1.0) +
               pointFluxToward({meshes[2]}, light, intensity, 2.0);
  return st;
}

TEST_F(StressTest, ScaleInvariance) {
  const Options o{.frames = 1, .raysPerTexel = 8.0f};
  const Stage ref = stageScene("scale_1", 1.0f, glm::vec3(0.0f));
  const Result a = render(ref.baked, ref.view, o);
  savePng(a, "scale_1");
  expectSane(a, ref.emitted, "scale 1");
  for (float s : {1e-3f, 1e4f}) {
    const std::string what = "scale " + std::to_string(s);
    const Stage st = stageScene("scale_" + std::to_string(int(std::log10(s))), s, glm::vec3(0.0f));
    const Result r = render(st.baked, st.view, o);
    savePng(r, "scale_" + std::to_string(int(std::log10(s))));
    expectSane(r, st.emitted, what);
    const double l1 = relL1(a.illumination, r.illumination);
    const double ratio = sum(r.illumination) / sum(a.illumination);
    const double mixedRatio = sum(r.mixed) / std::max(sum(a.mixed), 1e-30);
    std::cout << "[stress] " << what << " vs 1: caustic sum ratio " << ratio << ", relative L1 "
              << l1 << ", mixed sum ratio " << mixedRatio << "\n";
    // The light paths are scale-free (the self-intersection offset is relative): the same rays
    // and the same mixed caustic (no depth test) within 0.1 % / 1 %.
    EXPECT_NEAR(stat(r, "rays_traced") / stat(a, "rays_traced"), 1.0, 1e-3) << what;
    EXPECT_NEAR(mixedRatio, 1.0, 0.01) << what;
    // The camera depth test's absolute term is a fraction of the scene's radius
    // (CausticOptions::depthSceneTolerance), so the illumination caustic is scale-free too
    // (measured: sum ratio 1.0000000, relative L1 1.1e-7 / 1.2e-7 at 1e-3 / 1e4; a fixed 2 mm was
    // +14 % at 1e-3).
    EXPECT_NEAR(ratio, 1.0, 1e-3) << what;
    EXPECT_LT(l1, 1e-3) << what;
  }
}

TEST_F(StressTest, OffsetFromOrigin) {
  const Options o{.frames = 1, .raysPerTexel = 8.0f};
  const Stage ref = stageScene("offset_0", 1.0f, glm::vec3(0.0f));
  const Stage far = stageScene("offset_1e5", 1.0f, glm::vec3(1e5f, 1e5f, 1e5f));
  const Result a = render(ref.baked, ref.view, o);
  const Result r = render(far.baked, far.view, o);
  savePng(r, "offset_1e5");
  expectSane(r, far.emitted, "offset 1e5");
  const double l1 = relL1(a.illumination, r.illumination);
  const double ratio = sum(r.illumination) / sum(a.illumination);
  std::vector<glm::vec3> da(a.illumination.size()), dr(da.size());
  for (size_t i = 0; i < da.size(); ++i) {
    da[i] = glm::vec3(a.direct[4 * i], a.direct[4 * i + 1], a.direct[4 * i + 2]);
    dr[i] = glm::vec3(r.direct[4 * i], r.direct[4 * i + 1], r.direct[4 * i + 2]);
  }
  const double directL1 = relL1(da, dr);
  std::cout << "[stress] offset 1e5 vs origin: caustic sum ratio " << ratio << ", relative L1 "
            << l1 << ", direct relative L1 " << directL1 << "\n";
  // Float spacing at 1e5 is 2^-7 = 7.8 mm (geometry, hit points and the camera transform round
  // to it; the 16-ulp self-intersection offset is 12.5 cm): the caustic's total flux is kept
  // (measured 1.04), its pixels move (relative L1 0.88 measured at 48x48, 6 cm pixels), so only
  // the sum is compared. The shadow rays use the same relative offset (common/ray_offset.glsl;
  // the earlier 1e-4 max(1, |p|) was 10 m here, direct L1 0.095): what is left is the 7.8 mm
  // rounding of the geometry and the camera (direct L1 0.060 measured).
  EXPECT_NEAR(ratio, 1.0, 0.08);
  EXPECT_LT(directL1, 0.08);
}

// ---- Light intensity 0 and 1e9 ---------------------------------------------------------------
TEST_F(StressTest, LightIntensityZeroAndHuge) {
  auto scene = [](const std::string& name, float intensity) {
    return bakeAll(writeScene(name, {floorQuad(), mirrorQuad()}, {diffuse(), metal(1.0f)},
                              {{kMirrorLight, intensity}}));
  };
  const Options o{.frames = 1, .raysPerTexel = 4.0f};
  const Result zero = render(scene("intensity_0", 0.0f), kMirrorView, o);
  expectSane(zero, 0.0, "intensity 0");
  EXPECT_EQ(sum(zero.illumination), 0.0);
  EXPECT_EQ(sum(zero.mixed), 0.0);
  // A light that emits nothing is traced by no ray (caustic_texel_rays.glsl), whether or not the
  // bake gave it a view: a switched-off light costs nothing (the viewer's light toggle).
  std::cout << "[stress] intensity 0: lights_traced " << stat(zero, "lights_traced")
            << ", rays_traced " << stat(zero, "rays_traced") << "\n";
  EXPECT_EQ(stat(zero, "rays_traced"), 0.0);
  const Baked one = scene("intensity_1", 1.0f), huge = scene("intensity_1e9", 1e9f);
  const Result a = render(one, kMirrorView, o);
  const Result b = render(huge, kMirrorView, o);
  expectSane(b, pointFluxToward({mirrorQuad()}, kMirrorLight, 1e9, 1.0), "intensity 1e9");
  if (!b.fixedPoint) {
    // Float accumulation: the caustic is linear in the intensity (the same paths, the flux times
    // 1e9, float rounding ~1e-7 per operation).
    double worst = 0.0;
    size_t n = 0;
    for (size_t i = 0; i < a.illumination.size(); ++i) {
      if (a.illumination[i].g <= 0.0f) continue;
      worst = std::max(
          worst, std::abs(double(b.illumination[i].g) / (1e9 * double(a.illumination[i].g)) - 1.0));
      ++n;
    }
    std::cout << "[stress] intensity 1e9 / 1e9 * intensity 1 over " << n
              << " pixels: worst relative deviation " << worst << "\n";
    EXPECT_GT(n, 100u);
    EXPECT_LT(worst, 1e-4);
  }
  // Fixed point (2^-12 per unit, 2^32 units): a 1e9 caustic (~1e8 W/(sr m^2)) exceeds the word's
  // range; the words saturate at 0xFFFFFFFF (decoded 1.05e6) and the counter says so.
  Options fixed = o;
  fixed.deterministic = true;
  const Result c = render(huge, kMirrorView, fixed);
  EXPECT_EQ(c.nonFinite, 0u);
  EXPECT_GT(stat(c, "saturated"), 0.0) << "saturation must be counted";
  const float full = shader::decodeCausticWord(shader::kCausticFixedSaturated, true);
  size_t saturated = 0;
  for (size_t i = 0; i < a.illumination.size(); ++i) {
    if (a.illumination[i].g * 1e9f > 2.0f * full) {
      EXPECT_NEAR(c.illumination[i].g, full, 1e-6f * full) << "pixel " << i;
      ++saturated;
    }
  }
  std::cout << "[stress] intensity 1e9, fixed point: " << stat(c, "saturated")
            << " saturating adds, " << saturated << " pixels at the ceiling " << full << "\n";
  EXPECT_GT(saturated, 0u);
}

}  // namespace
}  // namespace caustics::test
