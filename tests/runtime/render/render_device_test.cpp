// Device tests of the render passes on analytic scenes (validation on: any message fails).
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>

#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "render_test_scenes.h"
#include "shared/optics.h"
#include "shared/render_passes.h"
#include "vk_test_env.h"

namespace fs = std::filesystem;

namespace caustics::test {
namespace {

const fs::path kGlassGltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";

struct Frame {
  uint32_t width = 0, height = 0;
  shader::GpuCamera camera{};
  std::vector<float> position, normal, albedo, material, direct, observation, hdr;
  size_t at(uint32_t x, uint32_t y) const { return 4 * (size_t(y) * width + x); }
};

class RenderTest : public VulkanTest {
 protected:
  static void SetUpTestSuite() {
    s_dir = freshTempDir("device");
    s_analyticGltf = writeAnalyticScene(s_dir);
    s_analyticPkg = s_dir / "analytic.cbk";
    bakePackage(s_analyticGltf, s_analyticPkg);
    s_glassPkg = s_dir / "glass_sphere.cbk";
    bakePackage(kGlassGltf, s_glassPkg);
  }
  static void TearDownTestSuite() {
    if (!std::getenv("CAUSTICS_KEEP_TEST_DIR")) fs::remove_all(s_dir);
  }

  void SetUp() override {
    VulkanTest::SetUp();
    if (!IsSkipped()) setenv("CAUSTICS_SPIRV_DIR", CAUSTICS_SPIRV_DIR, 1);
  }

  // Renders one frame without the caustic passes (they are tested by their own suite).
  Frame render(const fs::path& gltf, const fs::path& pkg, const glm::mat4* cameraToWorld,
               float yfov, uint32_t w, uint32_t h, uint32_t seed = 0) {
    scene::GpuScene s(device(), scene::loadPackage(gltf, pkg), gltf);
    passes::FrameSettings settings;
    settings.width = w;
    settings.height = h;
    settings.caustics = false;
    settings.seed = seed;
    passes::Renderer r(device(), s, settings);
    Frame f;
    f.width = w;
    f.height = h;
    if (cameraToWorld) {
      f.camera = passes::makeCamera(*cameraToWorld, yfov, w, h, 0.01f, 100.0f);
    } else {
      const auto& c = s.package().cameras.at(0);
      const glm::mat4 m = glm::make_mat4(c.transform.data());
      f.camera = passes::makeCamera(m, c.yfov, w, h, c.znear, 100.0f);
    }
    const auto times = r.renderFrame(f.camera, 0);
    EXPECT_FALSE(times.empty());
    for (const auto& t : times)
      EXPECT_GE(t.ms, 0.0) << t.name;
    f.position = r.readImage(passes::res::kPosition);
    f.normal = r.readImage(passes::res::kNormal);
    f.albedo = r.readImage(passes::res::kAlbedo);
    f.material = r.readImage(passes::res::kMaterial);
    f.direct = r.readImage(passes::res::kDirect);
    f.observation = r.readImage(passes::res::kObservation);
    f.hdr = r.readImage(passes::res::kHdr);
    return f;
  }

  static glm::vec2 project(const shader::GpuCamera& c, const glm::vec3& p) {
    const glm::vec4 clip = c.viewProj * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    return (ndc * 0.5f + 0.5f) * c.resolution;
  }

  static inline fs::path s_dir, s_analyticGltf, s_analyticPkg, s_glassPkg;
};

// Direct radiance of the analytic floor at p: Lambert from the point light, rho I cos / (pi d^2)
// (no ambient, no environment: the scene's light alone).
float floorDirect(const glm::vec3& p) {
  const glm::vec3 d = kLightPos - p;
  const float dist = glm::length(d);
  return shader::lambertPointLight(glm::vec3(kFloorAlbedo), glm::vec3(kLightIntensity), d.y / dist,
                                   dist)
      .x;
}

// Where the segment p -> light crosses the occluder's plane y = 1, relative to its rectangle:
// +1 clearly inside (shadowed), -1 clearly outside (lit), 0 near the edge.
int occluderShadow(const glm::vec3& p, const glm::vec3& target, float margin = 0.05f) {
  if ((p.y - 1.0f) * (target.y - 1.0f) >= 0.0f) return -1;
  const float t = (1.0f - p.y) / (target.y - p.y);
  const glm::vec3 s = p + t * (target - p);
  const bool inside = s.x > 1.0f + margin && s.x < 1.6f - margin && std::abs(s.z) < 0.3f - margin;
  const bool outside = s.x < 1.0f - margin || s.x > 1.6f + margin || std::abs(s.z) > 0.3f + margin;
  return inside ? 1 : (outside ? -1 : 0);
}

// The same for the mirror (z = kMirrorZ, |x| <= 2, 0 <= y <= 2), which shadows the floor behind it.
int mirrorShadow(const glm::vec3& p, const glm::vec3& target, float margin = 0.05f) {
  if ((p.z - kMirrorZ) * (target.z - kMirrorZ) >= 0.0f) return -1;
  const float t = (kMirrorZ - p.z) / (target.z - p.z);
  const glm::vec3 s = p + t * (target - p);
  const bool inside = std::abs(s.x) < 2.0f - margin && s.y < 2.0f - margin;
  const bool outside = std::abs(s.x) > 2.0f + margin || s.y > 2.0f + margin;
  return inside ? 1 : (outside ? -1 : 0);
}

// Shadowed by the occluder or the mirror: +1 surely, -1 surely not, 0 near an edge.
int floorShadow(const glm::vec3& p) {
  const int a = occluderShadow(p, kLightPos), b = mirrorShadow(p, kLightPos);
  if (a > 0 || b > 0) return 1;
  return a < 0 && b < 0 ? -1 : 0;
}

glm::mat4 analyticCamera() {
  return passes::lookAtCameraToWorld({1.5f, 3.0f, 3.5f}, {1.0f, 0.0f, -0.5f});
}

TEST_F(RenderTest, GlassSphereUploadsAndGbufferHoldsTheSphere) {
  scene::GpuScene s(device(), scene::loadPackage(kGlassGltf, s_glassPkg), kGlassGltf);
  EXPECT_EQ(s.package().instances.size(), 2u);
  EXPECT_TRUE(s.hasSpecular());
  EXPECT_GE(s.textureCount(), 1u);
  EXPECT_NE(s.tlas().address(), 0u);
  EXPECT_GT(s.vertices().size(), 0u);

  const Frame f = render(kGlassGltf, s_glassPkg, nullptr, 0.0f, 64, 64);
  // The sphere: centre (0, 0.5, 0) (its node), radius from its mesh bounds.
  uint32_t glass = ~0u, sphereMesh = ~0u;
  for (uint32_t i = 0; i < s.package().materials.size(); ++i) {
    if (s.package().materials[i].name == "glass") glass = i;
  }
  for (const auto& inst : s.package().instances) {
    if (inst.name == "glass_sphere") sphereMesh = inst.mesh;
  }
  ASSERT_NE(glass, ~0u);
  ASSERT_NE(sphereMesh, ~0u);
  const auto& g = s.package().meshes[sphereMesh].geometries.at(0);
  const float radius = 0.5f * (g.boundsMax[0] - g.boundsMin[0]);
  const glm::vec3 centre(0.0f, 0.5f, 0.0f);
  const glm::vec2 px = project(f.camera, centre);
  const size_t i = f.at(uint32_t(px.x), uint32_t(px.y));
  EXPECT_EQ(f.normal[i + 3], float(glass)) << "material index at the sphere centre's pixel";
  EXPECT_EQ(f.material[i + 3], float(shader::kMaterialSpecular)) << "class";
  EXPECT_NEAR(f.material[i + 2], 1.0f, 1e-3f) << "transmission";
  const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
  EXPECT_NEAR(glm::length(p - centre), radius, 0.02f * radius) << "G-buffer point on the sphere";
  const glm::vec3 n(f.normal[i], f.normal[i + 1], f.normal[i + 2]);
  EXPECT_GT(glm::dot(n, glm::normalize(f.camera.position - p)), 0.9f) << "normal faces camera";
  EXPECT_NEAR(f.position[i + 3],
              glm::dot(p - f.camera.position, -glm::vec3(f.camera.viewInverse[2])), 1e-3f)
      << "linear view depth";
}

// Smooth glass is deterministic in the observation pass (it follows both lobes): one frame of
// glass_sphere's observation layer equals the mean of 32 (relMSE <= 1e-3; the sky's light at the
// floor hits is the only Monte Carlo part), and no pixel inside the sphere's silhouette is black
// (a clear sphere over a lit floor under a sky: every path sees the floor, its light or the
// sky).
TEST_F(RenderTest, ObservationOfSmoothGlassIsDeterministicAndNeverBlack) {
  // Under a dim sky: with black surroundings a ray that the sphere refracts up into the sky sees
  // black, which is right; the claim is about paths lost, not about a black sky.
  formats::Package pkg = scene::loadPackage(kGlassGltf, s_glassPkg);
  scene::LightOverrides sky;
  sky.environment = "0.05";
  scene::applyLightOverrides(pkg.environment, sky);
  scene::GpuScene s(device(), std::move(pkg), kGlassGltf);
  uint32_t glass = ~0u;
  for (uint32_t i = 0; i < s.package().materials.size(); ++i)
    if (s.package().materials[i].name == "glass") glass = i;
  ASSERT_NE(glass, ~0u);
  passes::FrameSettings settings;
  settings.width = 96;
  settings.height = 72;
  // With the caustic passes: the floor in the sphere's shadow, seen through it, is lit by its
  // caustic only (the mixed layer).
  passes::Renderer r(device(), s, settings);
  const auto& c = s.package().cameras.at(0);
  shader::GpuCamera cam =
      passes::makeCamera(glm::make_mat4(c.transform.data()), c.yfov, 96, 72, c.znear, 100.0f);
  std::vector<float> one, mean, direct, normal;  // direct: the frame-0 composite (hdr)
  constexpr uint32_t kFrames = 32;
  for (uint32_t f = 0; f < kFrames; ++f) {
    cam.frame = f;
    r.renderFrame(cam, f);
    const std::vector<float> o = r.readImage(passes::res::kObservation);
    if (f == 0) {
      one = o;
      mean.assign(o.size(), 0.0f);
      direct = r.readImage(passes::res::kHdr);
      normal = r.readImage(passes::res::kNormal);
    }
    for (size_t i = 0; i < o.size(); ++i)
      mean[i] += o[i] / float(kFrames);
  }
  double rel = 0.0;
  int sphere = 0, black = 0;
  for (size_t p = 0; p < one.size() / 4; ++p) {
    for (int k = 0; k < 3; ++k) {
      const double a = double(one[4 * p + size_t(k)]), b = double(mean[4 * p + size_t(k)]);
      rel += (a - b) * (a - b) / (b * b + 0.01);
    }
    if (uint32_t(normal[4 * p + 3] + 0.5f) == glass && normal[4 * p + 3] >= 0.0f) {
      ++sphere;
      const float l = direct[4 * p] + direct[4 * p + 1] + direct[4 * p + 2];  // the composite
      if (!(l > 0.0f)) ++black;
    }
  }
  rel /= double(one.size() / 4 * 3);
  std::cout << "[ observation ] one frame vs 32: relMSE " << rel << "; " << black << " black of "
            << sphere << " sphere pixels\n";
  EXPECT_LE(rel, 1e-3);
  EXPECT_GT(sphere, 200);
  EXPECT_EQ(black, 0);
}

// The observation's split budget (FrameSettings::observationRayBudget, --observation-budget)
// trades segments for noise, not for light: on glass_sphere under a dim sky, a frame's error
// against the 32-frame mean at the default budget grows as the budget shrinks (splits stop
// sooner and the rest is importance-sampled), while each budget's own 32-frame mean keeps the
// same light (unbiased: within 1 % in total, relMSE to the reference below 2e-3).
// CAUSTICS_OBSERVATION_BUDGET_SCENE=<shipped scene> measures that scene instead (printed; only
// the unbiasedness is asserted there: a scene with no split surface in view has the same error at
// every budget).
TEST_F(RenderTest, ObservationBudgetTradesSegmentsForNoiseNotLight) {
  fs::path gltf = kGlassGltf, pkgPath = s_glassPkg;
  const char* other = std::getenv("CAUSTICS_OBSERVATION_BUDGET_SCENE");
  if (other) {
    gltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes" / other / (std::string(other) + ".gltf");
    pkgPath = s_dir / (std::string(other) + ".cbk");
    bakePackage(gltf, pkgPath);
  }
  formats::Package pkg = scene::loadPackage(gltf, pkgPath);
  scene::LightOverrides sky;
  sky.environment = "0.05";
  scene::applyLightOverrides(pkg.environment, sky);
  scene::GpuScene s(device(), std::move(pkg), gltf);
  const auto& c = s.package().cameras.at(0);
  constexpr uint32_t kW = 96, kH = 72, kFrames = 32;
  struct Result {
    std::vector<float> one, mean;
  };
  auto run = [&](uint32_t budget) {
    passes::FrameSettings settings;
    settings.width = kW;
    settings.height = kH;
    settings.caustics = false;
    settings.observationRayBudget = budget;
    passes::Renderer r(device(), s, settings);
    shader::GpuCamera cam =
        passes::makeCamera(glm::make_mat4(c.transform.data()), c.yfov, kW, kH, c.znear, 100.0f);
    Result out;
    for (uint32_t f = 0; f < kFrames; ++f) {
      cam.frame = f;
      r.renderFrame(cam, f);
      const std::vector<float> o = r.readImage(passes::res::kObservation);
      if (f == 0) {
        out.one = o;
        out.mean.assign(o.size(), 0.0f);
      }
      for (size_t i = 0; i < o.size(); ++i)
        out.mean[i] += o[i] / float(kFrames);
    }
    return out;
  };
  auto relMse = [](const std::vector<float>& a, const std::vector<float>& b) {
    double rel = 0.0;
    for (size_t p = 0; p < a.size() / 4; ++p)
      for (size_t k = 0; k < 3; ++k) {
        const double x = a[4 * p + k], y = b[4 * p + k];
        rel += (x - y) * (x - y) / (y * y + 0.01);
      }
    return rel / double(a.size() / 4 * 3);
  };
  auto total = [](const std::vector<float>& a) {
    double t = 0.0;
    for (size_t p = 0; p < a.size() / 4; ++p)
      t += double(a[4 * p] + a[4 * p + 1] + a[4 * p + 2]);
    return t;
  };
  const Result ref = run(shader::kObservationRayBudget);
  std::vector<double> frameError;
  for (uint32_t budget : {2u, 6u, shader::kObservationRayBudget}) {
    const Result r = budget == shader::kObservationRayBudget ? ref : run(budget);
    const double one = relMse(r.one, ref.mean), mean = relMse(r.mean, ref.mean);
    const double light = total(r.mean) / total(ref.mean);
    std::cout << "[ observation budget " << budget << " ] one frame relMSE " << one
              << ", 32-frame mean relMSE " << mean << ", light " << light << "\n";
    EXPECT_NEAR(light, 1.0, 0.01) << "budget " << budget;
    EXPECT_LT(mean, 2e-3) << "budget " << budget;
    frameError.push_back(one);
  }
  if (other) return;
  EXPECT_GT(frameError[0], frameError[1]);
  EXPECT_GT(frameError[1], frameError[2]);
  EXPECT_LE(frameError[2], 1e-3);
}

TEST_F(RenderTest, GlassSphereShadowsTheFloorThroughTheTlas) {
  const Frame f = render(kGlassGltf, s_glassPkg, nullptr, 0.0f, 64, 64);
  // The glTF's light node and sphere node; the radius from the sphere mesh's bounds.
  const glm::vec3 light(0.25f, 2.0f, 0.0f), centre(0.0f, 0.5f, 0.0f);
  const formats::Package pkg = scene::loadPackage(kGlassGltf, s_glassPkg);
  float radius = 0.0f;
  for (const auto& inst : pkg.instances) {
    if (inst.name == "glass_sphere") {
      const auto& g = pkg.meshes[inst.mesh].geometries.at(0);
      radius = 0.5f * (g.boundsMax[1] - g.boundsMin[1]);
    }
  }
  ASSERT_GT(radius, 0.0f);
  const float albedo = 0.8f, intensity = 10.0f;
  int shadowed = 0, lit = 0;
  for (uint32_t y = 0; y < f.height; ++y) {
    for (uint32_t x = 0; x < f.width; ++x) {
      const size_t i = f.at(x, y);
      if (f.position[i + 3] <= 0.0f || f.normal[i + 3] != 0.0f) continue;  // floor is material 0
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      // Distance of the sphere centre from the segment p -> light.
      const glm::vec3 d = light - p;
      const float t = glm::clamp(glm::dot(centre - p, d) / glm::dot(d, d), 0.0f, 1.0f);
      const float miss = glm::length(p + t * d - centre);
      if (miss < 0.9f * radius) {
        // No hidden light: a shadowed floor point gets nothing directly (its light is caustic).
        EXPECT_EQ(f.direct[i], 0.0f) << "shadowed floor pixel " << x << "," << y;
        ++shadowed;
      } else if (miss > 1.1f * radius) {
        const float dist = glm::length(d);
        const float expected =
            shader::lambertPointLight(glm::vec3(albedo), glm::vec3(intensity), d.y / dist, dist).x;
        EXPECT_NEAR(f.direct[i], expected, 0.02f * expected) << "lit floor pixel " << x << "," << y;
        ++lit;
      }
    }
  }
  EXPECT_GT(shadowed, 10);
  EXPECT_GT(lit, 200);
}

TEST_F(RenderTest, DirectLightOnTheFloorMatchesLambertShadowsAndBackgroundAreBlack) {
  const glm::mat4 cam = analyticCamera();
  const Frame f = render(s_analyticGltf, s_analyticPkg, &cam, glm::radians(70.0f), 64, 64);
  int lit = 0, shadowed = 0, background = 0;
  for (uint32_t y = 0; y < f.height; ++y) {
    for (uint32_t x = 0; x < f.width; ++x) {
      const size_t i = f.at(x, y);
      if (f.position[i + 3] <= 0.0f) {
        // The background: no environment in the scene, so exactly 0 (no constant sky).
        for (int c = 0; c < 3; ++c)
          EXPECT_EQ(f.direct[i + c], 0.0f) << "background pixel " << x << "," << y;
        ++background;
        continue;
      }
      if (f.normal[i + 3] != 0.0f) continue;
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      EXPECT_NEAR(p.y, 0.0f, 1e-4f);
      const int s = floorShadow(p);
      if (s < 0) {
        const float expected = floorDirect(p);
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(f.direct[i + c], expected, 0.02f * expected) << "pixel " << x << "," << y;
        }
        ++lit;
      } else if (s > 0) {
        EXPECT_EQ(f.direct[i], 0.0f) << "shadowed pixel " << x << "," << y;
        ++shadowed;
      }
    }
  }
  EXPECT_GT(lit, 500);
  EXPECT_GT(shadowed, 5);
  EXPECT_GT(background, 0);
  // The floor point directly under the light: L = (rho / pi) I / d^2.
  const glm::vec2 px = project(f.camera, {0.0f, 0.0f, 0.0f});
  const size_t i = f.at(uint32_t(px.x), uint32_t(px.y));
  const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
  ASSERT_LT(glm::length(p), 0.1f);
  EXPECT_NEAR(f.direct[i], floorDirect(p), 0.02f * floorDirect(p));
}

TEST_F(RenderTest, ObservationThroughThePlaneMirrorEqualsTheMirroredFloor) {
  const glm::mat4 cam = analyticCamera();
  const Frame f = render(s_analyticGltf, s_analyticPkg, &cam, glm::radians(70.0f), 64, 64);
  int checked = 0;
  for (uint32_t y = 0; y < f.height; ++y) {
    for (uint32_t x = 0; x < f.width; ++x) {
      const size_t i = f.at(x, y);
      if (f.position[i + 3] <= 0.0f) continue;
      if (f.normal[i + 3] != 2.0f) {
        // Non-specular pixels get no observation radiance.
        EXPECT_EQ(f.observation[i], 0.0f) << x << "," << y;
        continue;
      }
      EXPECT_EQ(f.material[i + 3], float(shader::kMaterialSpecular));
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      const glm::vec3 d = glm::normalize(p - f.camera.position);
      const glm::vec3 r = shader::reflectDirection(d, {0.0f, 0.0f, 1.0f});
      if (r.y > -0.05f) continue;
      const glm::vec3 q = p + (-p.y / r.y) * r;  // floor point seen in the mirror
      if (std::abs(q.x) > kFloorHalf - 0.1f || std::abs(q.z) > kFloorHalf - 0.1f) continue;
      if (occluderShadow(p, q, 0.1f) >= 0 || floorShadow(q) >= 0) continue;
      // A perfect mirror (F = F0 = 1) shows the floor's radiance: direct + ambient.
      const float expected = floorDirect(q);
      EXPECT_NEAR(f.observation[i], expected, 0.02f * expected) << "mirror pixel " << x << "," << y;
      EXPECT_NEAR(f.hdr[i], f.direct[i] + f.observation[i], 1e-5f);
      ++checked;
    }
  }
  EXPECT_GT(checked, 20);
}

TEST_F(RenderTest, NoNanOrInfInAnyLayerAndSameSeedIsBitIdentical) {
  const Frame a = render(kGlassGltf, s_glassPkg, nullptr, 0.0f, 48, 48, 7);
  for (const auto* layer :
       {&a.position, &a.normal, &a.albedo, &a.material, &a.direct, &a.observation, &a.hdr}) {
    for (size_t i = 0; i < layer->size(); ++i) {
      ASSERT_TRUE(std::isfinite((*layer)[i])) << "element " << i;
    }
  }
  // The glass refracts: its pixels see the environment/floor (observation > 0).
  float glassObservation = 0.0f;
  for (size_t i = 0; i < a.observation.size(); i += 4)
    glassObservation += a.observation[i];
  EXPECT_GT(glassObservation, 0.0f);
  const Frame b = render(kGlassGltf, s_glassPkg, nullptr, 0.0f, 48, 48, 7);
  EXPECT_EQ(a.hdr, b.hdr) << "same seed, same image";
}

// --- caustics-render --------------------------------------------------------------------------

TEST_F(RenderTest, CliRefusesAStalePackageNamingTheChangedFile) {
  const fs::path dir = s_dir / "stale";
  fs::create_directories(dir);
  fs::copy_file(kGlassGltf, dir / "glass_sphere.gltf", fs::copy_options::overwrite_existing);
  fs::copy_file(kGlassGltf.parent_path() / "glass_sphere.bin", dir / "glass_sphere.bin",
                fs::copy_options::overwrite_existing);
  bakePackage(dir / "glass_sphere.gltf", dir / "p.cbk");
  {
    std::fstream bin(dir / "glass_sphere.bin", std::ios::in | std::ios::out | std::ios::binary);
    bin.seekp(100);
    const char byte = 0x5A;
    bin.write(&byte, 1);
  }
  std::string out;
  const int rc =
      runRender((dir / "glass_sphere.gltf").string() + " --package " + (dir / "p.cbk").string() +
                    " --out " + (dir / "o.png").string() + " --width 16 --height 16",
                &out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_NE(out.find("glass_sphere.bin"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "o.png"));
  // Bad command lines exit 2.
  EXPECT_EQ(runRender((dir / "glass_sphere.gltf").string() + " --out x.png", &out), 2) << out;
  EXPECT_EQ(runRender((dir / "glass_sphere.gltf").string() + " --package " +
                          (dir / "p.cbk").string() + " --out x.bmp",
                      &out),
            2)
      << out;
  // A missing package is bad input.
  EXPECT_EQ(runRender((dir / "glass_sphere.gltf").string() + " --package " +
                          (dir / "missing.cbk").string() + " --out " + (dir / "o.png").string(),
                      &out),
            1);
  EXPECT_NE(out.find("missing.cbk"), std::string::npos) << out;
}

// The light options: a malformed --environment / --ambient is a bad command line (2), a missing
// map is bad input (1) naming it; nothing is written. A good one is recorded in --timings and
// lights the image (a constant sky: the background reads it).
TEST_F(RenderTest, CliEnvironmentOptionsAreCheckedAndRecorded) {
  const std::string base =
      kGlassGltf.string() + " --package " + s_glassPkg.string() + " --width 16 --height 16 ";
  const fs::path png = s_dir / "env.png", exr = s_dir / "env.exr", t = s_dir / "env.json";
  std::string out;
  for (const char* bad : {"--environment 1,2", "--environment -1", "--environment-intensity -2",
                          "--ambient nan", "--ambient x"}) {
    EXPECT_EQ(runRender(base + bad + " --out " + png.string(), &out), 2) << bad << ": " << out;
    EXPECT_FALSE(fs::exists(png)) << bad;
  }
  EXPECT_EQ(
      runRender(base + "--environment " + (s_dir / "nope.hdr").string() + " --out " + png.string(),
                &out),
      1)
      << out;
  EXPECT_NE(out.find("nope.hdr"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(png));
  ASSERT_EQ(runRender(base + "--no-caustics --environment 0.25,0.5,1 --ambient 0.1 --out " +
                          exr.string() + " --timings " + t.string(),
                      &out),
            0)
      << out;
  std::ifstream timings(t);
  const nlohmann::json j = nlohmann::json::parse(timings);
  EXPECT_EQ(j.at("environment").at("color"), nlohmann::json({0.25, 0.5, 1.0}));
  EXPECT_NEAR(j.at("environment").at("ambient").get<double>(), 0.1, 1e-6);
  const image::Image img = image::readExr(exr);
  // The top-left corner sees the background: the sky's radiance, exactly.
  const image::Layer& direct = img.layer("direct");
  EXPECT_FLOAT_EQ(direct.pixels[0], 0.25f);
  EXPECT_FLOAT_EQ(direct.pixels[1], 0.5f);
  EXPECT_FLOAT_EQ(direct.pixels[2], 1.0f);
}

TEST_F(RenderTest, CliWritesTheExrLayersDeterministically) {
  const fs::path a = s_dir / "a.exr", b = s_dir / "b.exr", t = s_dir / "t.json";
  const std::string base = kGlassGltf.string() + " --package " + s_glassPkg.string() +
                           " --width 32 --height 32 --seed 3 --no-caustics --out ";
  std::string out;
  ASSERT_EQ(runRender(base + a.string() + " --timings " + t.string(), &out), 0) << out;
  ASSERT_EQ(runRender(base + b.string(), &out), 0) << out;
  expectBitIdenticalExrLayers(a, b);
  std::ifstream timings(t);
  std::stringstream buffer;
  buffer << timings.rdbuf();
  const std::string json = buffer.str();
  for (const char* key : {"\"passes\"", "\"gbuffer\"", "\"shading\"", "\"observation\"",
                          "\"composite\"", "\"rays_traced\"", "\"device\"", "\"driver\""}) {
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
  }
}

}  // namespace
}  // namespace caustics::test

namespace caustics::test {
namespace {

// With the caustic passes built in: the composite adds their buffers (hdr = direct + observation
// + caustics_illumination + caustics_mixed) and every layer stays finite.
TEST_F(RenderTest, CliCompositesTheCausticLayers) {
  const fs::path a = s_dir / "caustics.exr";
  std::string out;
  ASSERT_EQ(runRender(kGlassGltf.string() + " --package " + s_glassPkg.string() +
                          " --width 48 --height 48 --seed 1 --out " + a.string(),
                      &out),
            0)
      << out;
  const image::Image img = image::readExr(a);
  const auto& hdr = img.layer("").pixels;
  const auto& direct = img.layer("direct").pixels;
  const auto& observation = img.layer("observation").pixels;
  const auto& illum = img.layer("caustics_illumination").pixels;
  const auto& mixed = img.layer("caustics_mixed").pixels;
  double causticSum = 0.0;
  for (size_t i = 0; i < hdr.size(); ++i) {
    ASSERT_TRUE(std::isfinite(hdr[i]) && std::isfinite(illum[i])) << i;
    causticSum += double(illum[i]);
    const float sum = direct[i] + observation[i] + illum[i] + mixed[i];
    // EXR colour layers are half floats: compare with half precision.
    EXPECT_NEAR(hdr[i], sum, 2e-3f * std::max(1.0f, std::abs(sum))) << "element " << i;
  }
  std::printf("caustics_illumination sum over the image: %g\n", causticSum);
}

}  // namespace
}  // namespace caustics::test
