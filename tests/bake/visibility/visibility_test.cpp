// computeVisibility on analytic scenes: culling, solid angles, robustness, determinism.
#include "caustics/bake/visibility.h"

#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "alpha_test.h"
#include "caustics/bake/error.h"
#include "test_scenes.h"

namespace caustics::bake {
namespace {

using formats::CullReason;
using test::addInstance;
using test::addMaterial;
using test::addMesh;
using test::addRect;
using test::MaterialClass;

constexpr double kPi = std::numbers::pi;

// A mirror facing +z at the origin, a point light on its axis at z = 4, and optionally a large
// diffuse wall between them at z = 2.
Scene mirrorAndLight(bool wall) {
  Scene s;
  s.gltfPath = "mirror.gltf";
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  const uint32_t paint = addMaterial(s, "paint", MaterialClass::Diffuse);
  addRect(s, "mirror", mirror, {0, 0, 0}, {0, 0, 1}, 1.0f, 1.0f);
  if (wall) addRect(s, "wall", paint, {0, 0, 2}, {0, 0, 1}, 10.0f, 10.0f);
  s.lights.push_back(test::pointLight("key", {0, 0, 4}));
  return s;
}

TEST(Visibility, LightBehindWallIsCulledNoSpecularVisible) {
  const VisibilityResult open = computeVisibility(mirrorAndLight(false));
  ASSERT_EQ(open.lights.size(), 1u);
  EXPECT_EQ(open.lights[0].cull, CullReason::None);  // control: without the wall it is kept

  const VisibilityResult walled = computeVisibility(mirrorAndLight(true));
  ASSERT_EQ(walled.specularInstances.size(), 1u);
  EXPECT_EQ(walled.specularInstances[0].instance, 0u);
  EXPECT_EQ(walled.lights[0].cull, CullReason::NoSpecularVisible);
  EXPECT_TRUE(walled.lights[0].visibleInstances.empty());
  EXPECT_TRUE(walled.lights[0].samples.empty());
  EXPECT_EQ(walled.lights[0].specularFluxShare, 0.0f);
}

TEST(Visibility, GlassSphereIsKeptWithItsSolidAngle) {
  Scene s;
  const uint32_t paint = addMaterial(s, "paint", MaterialClass::Diffuse);
  const uint32_t glass = addMaterial(s, "glass", MaterialClass::Specular);
  addRect(s, "floor", paint, {0, -2, 0}, {0, 1, 0}, 10.0f, 10.0f);
  addInstance(s, "ball", addMesh(s, "ball", test::sphereGeometry(glass, 1.0f)));
  s.lights.push_back(test::pointLight("key", {0, 0, 5}));
  const VisibilityResult v = computeVisibility(s);
  ASSERT_EQ(v.specularInstances.size(), 1u);
  EXPECT_EQ(v.specularInstances[0].instance, 1u);
  EXPECT_EQ(v.specularInstances[0].cls, MaterialClass::Specular);
  EXPECT_NEAR(v.specularInstances[0].boundsMax.y, 1.0f, 1e-6f);
  EXPECT_NEAR(v.specularInstances[0].area, 4.0 * kPi, 4.0 * kPi * 0.01);  // tessellated sphere
  const LightVisibility& lv = v.lights[0];
  EXPECT_EQ(lv.cull, CullReason::None);
  ASSERT_EQ(lv.visibleInstances.size(), 1u);
  EXPECT_EQ(lv.visibleInstances[0], 0u);
  // Only the cap facing the light is lit: the sphere subtends 2 pi (1 - sqrt(1 - R^2/d^2)).
  const double omega = 2.0 * kPi * (1.0 - std::sqrt(1.0 - 1.0 / 25.0));
  EXPECT_NEAR(lv.specularFluxShare, omega / (4.0 * kPi), 0.03 * omega / (4.0 * kPi));
  for (const VisibleSample& sample : lv.samples) {
    ASSERT_GT(sample.position.z, 0.0f) << "a sample on the far side of the sphere is lit";
  }
}

TEST(Visibility, NoSpecularMaterialCullsEveryLight) {
  Scene s;
  const uint32_t paint = addMaterial(s, "paint", MaterialClass::Diffuse);
  addRect(s, "floor", paint, {0, 0, 0}, {0, 1, 0}, 10.0f, 10.0f);
  s.lights.push_back(test::pointLight("a", {0, 1, 0}));
  s.lights.push_back(test::directionalLight("sun", {0, -1, 0}));
  s.lights.push_back(test::pointLight("dark", {0, 1, 0}, 0.0f));
  const VisibilityResult v = computeVisibility(s);
  EXPECT_TRUE(v.specularInstances.empty());
  ASSERT_EQ(v.lights.size(), 3u);
  EXPECT_EQ(v.lights[0].cull, CullReason::NoSpecularInScene);
  EXPECT_EQ(v.lights[1].cull, CullReason::NoSpecularInScene);
  EXPECT_EQ(v.lights[2].cull, CullReason::ZeroIntensity);  // the light's own reason comes first
}

TEST(Visibility, ZeroIntensityOrBlackColourIsCulled) {
  Scene s = mirrorAndLight(false);
  s.lights[0].intensity = 0.0f;
  s.lights.push_back(test::pointLight("black", {0, 0, 4}));
  s.lights.back().color = glm::vec3(0.0f);
  s.lights.push_back(test::pointLight("blue", {0, 0, 4}));
  s.lights.back().color = glm::vec3(0.0f, 0.0f, 1.0f);
  const VisibilityResult v = computeVisibility(s);
  EXPECT_EQ(v.lights[0].cull, CullReason::ZeroIntensity);
  EXPECT_EQ(v.lights[1].cull, CullReason::ZeroIntensity);
  EXPECT_EQ(v.lights[2].cull, CullReason::None);  // one channel suffices
}

TEST(Visibility, SpotPointingAwayFromTheMirrorIsCulled) {
  Scene s = mirrorAndLight(false);
  s.lights.clear();
  s.lights.push_back(test::spotLight("away", {0, 0, 4}, {0, 0, 1}, 0.5f));
  s.lights.push_back(test::spotLight("toward", {0, 0, 4}, {0, 0, -1}, 0.5f));
  // The mirror (half-size 0.5 at distance 4, ~7 degrees) is outside a narrow cone aimed beside it.
  s.lights.push_back(test::spotLight("beside", {0, 0, 4}, {1, 0, -1}, 0.3f));
  const VisibilityResult v = computeVisibility(s);
  EXPECT_EQ(v.lights[0].cull, CullReason::NoSpecularVisible);
  EXPECT_EQ(v.lights[1].cull, CullReason::None);
  EXPECT_EQ(v.lights[2].cull, CullReason::NoSpecularVisible);
}

TEST(Visibility, RangeLimitsPointLights) {
  Scene s = mirrorAndLight(false);
  s.lights[0].range = 3.9f;  // the mirror's nearest point is 4 away
  EXPECT_EQ(computeVisibility(s).lights[0].cull, CullReason::NoSpecularVisible);
  s.lights[0].range = 4.5f;
  EXPECT_EQ(computeVisibility(s).lights[0].cull, CullReason::None);
}

TEST(Visibility, ClosedMirrorSphereAroundAPointLightTakesAllItsFlux) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addInstance(s, "shell", addMesh(s, "shell", test::sphereGeometry(mirror, 2.0f)),
              glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)));
  s.lights.push_back(test::pointLight("inside", {1.3f, 2.2f, 2.9f}));
  const VisibilityResult v = computeVisibility(s);
  EXPECT_EQ(v.lights[0].cull, CullReason::None);
  EXPECT_NEAR(v.lights[0].specularFluxShare, 1.0f, 0.02f);
}

TEST(Visibility, DiscSolidAngleMatchesTheAnalyticValue) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addInstance(s, "disc", addMesh(s, "disc", test::discGeometry(mirror, 0.5f)));
  const double d = 2.0, r = 0.5;
  s.lights.push_back(test::pointLight("onAxis", {0, 0, static_cast<float>(d)}));
  const VisibilityResult v = computeVisibility(s);
  const double omega = 2.0 * kPi * (1.0 - d / std::sqrt(d * d + r * r));
  const double expected = omega / (4.0 * kPi);
  EXPECT_NEAR(v.lights[0].specularFluxShare, expected, 0.03 * expected);
  // The weights are the solid angles themselves.
  double sum = 0.0;
  for (const VisibleSample& sample : v.lights[0].samples)
    sum += static_cast<double>(sample.weight);
  EXPECT_NEAR(sum, omega, 0.03 * omega);
}

TEST(Visibility, SpotShareUsesTheFalloffWeightedCone) {
  // A mirror that fills the whole cone (radius tan 0.6 = 0.68 at distance 1) takes all the flux,
  // whatever the falloff; one that fills the inner cone only (radius tan 0.3 = 0.31) takes the
  // falloff-weighted inner share: (1 - cos 0.3) / ((1 - cos 0.3) + (cos 0.3 - cos 0.6) / 3).
  for (const bool inner : {false, true}) {
    Scene s;
    const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
    if (inner) {
      addInstance(s, "disc", addMesh(s, "disc", test::discGeometry(mirror, std::tan(0.3f))),
                  glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1, 0, 0)));
    } else {
      addRect(s, "floor", mirror, {0, 0, 0}, {0, 1, 0}, 4.0f, 4.0f);
    }
    s.lights.push_back(test::spotLight("spot", {0, 1, 0}, {0, -1, 0}, 0.6f, 0.3f));
    const VisibilityResult v = computeVisibility(s);
    const double ci = std::cos(0.3), co = std::cos(0.6);
    const double expected = inner ? (1.0 - ci) / ((1.0 - ci) + (ci - co) / 3.0) : 1.0;
    EXPECT_NEAR(v.lights[0].specularFluxShare, expected, 0.02 * expected) << "inner " << inner;
  }
}

TEST(Visibility, DirectionalShareIsProjectedAreaOverTheSceneShadow) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  const uint32_t paint = addMaterial(s, "paint", MaterialClass::Diffuse);
  addRect(s, "mirror", mirror, {0, 0, 0}, {0, 1, 0}, 1.0f, 1.0f);
  addRect(s, "floor", paint, {0, -0.01f, 0}, {0, 1, 0}, 4.0f, 4.0f);
  s.lights.push_back(test::directionalLight("sun", {0, -1, 0}));
  const VisibilityResult v = computeVisibility(s);
  EXPECT_EQ(v.lights[0].cull, CullReason::None);
  // Under a vertical sun the mirror's projected area is 1 m^2, the scene box's shadow 16 m^2.
  EXPECT_NEAR(v.lights[0].specularFluxShare, 1.0 / 16.0, 1e-4);
  double sum = 0.0;
  for (const VisibleSample& sample : v.lights[0].samples)
    sum += static_cast<double>(sample.weight);
  EXPECT_NEAR(sum, 1.0, 1e-4);
}

TEST(Visibility, EverySpecularInstanceIsSampledEvenWhenTiny) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addRect(s, "huge", mirror, {0, 0, 0}, {0, 1, 0}, 100.0f, 100.0f);
  addRect(s, "tiny", mirror, {20, 1, 0}, {0, 1, 0}, 1e-3f, 1e-3f);  // 1e-10 of the area
  s.lights.push_back(test::pointLight("key", {20, 2, 0}));
  const VisibilityOptions o;  // 65536 samples: the tiny mirror's share would be 7e-6 of one
  const VisibilityResult v = computeVisibility(s, o);
  ASSERT_EQ(v.specularInstances.size(), 2u);
  ASSERT_EQ(v.lights[0].visibleInstances.size(), 2u);
  size_t onTiny = 0;
  for (const VisibleSample& sample : v.lights[0].samples)
    onTiny += sample.specularInstance == 1;
  EXPECT_EQ(onTiny, o.minSamplesPerInstance);
  // The tiny mirror shadows its patch of the huge one but its own solid angle is tiny; the sum
  // stays the huge mirror's (a plane seen from 2 m: half the sphere minus the far part).
  EXPECT_GT(v.lights[0].specularFluxShare, 0.4f);
}

TEST(Visibility, ClassAndBoundsComeFromSpecularGeometryOnly) {
  Scene s;
  const uint32_t paint = addMaterial(s, "paint", MaterialClass::Diffuse);
  const uint32_t lacquer = addMaterial(s, "lacquer", MaterialClass::Mixed);
  const uint32_t chrome = addMaterial(s, "chrome", MaterialClass::Specular);
  Mesh m;
  m.name = "car";
  m.geometries.push_back(test::gridGeometry(paint));
  m.geometries.push_back(test::gridGeometry(lacquer));
  for (glm::vec3& p : m.geometries.back().positions)
    p += glm::vec3(0, 0, 1);
  s.meshes.push_back(m);
  addInstance(s, "mixedOnly", 0);
  m.geometries.push_back(test::gridGeometry(chrome));
  for (glm::vec3& p : m.geometries.back().positions)
    p += glm::vec3(0, 0, 2);
  s.meshes.push_back(m);
  addInstance(s, "withChrome", 1);
  addInstance(s, "diffuseOnly", addMesh(s, "wall", test::gridGeometry(paint)));
  s.lights.push_back(test::pointLight("key", {0, 0, 5}));
  const VisibilityResult v = computeVisibility(s);
  ASSERT_EQ(v.specularInstances.size(), 2u);
  EXPECT_EQ(v.specularInstances[0].cls, MaterialClass::Mixed);
  EXPECT_EQ(v.specularInstances[1].cls, MaterialClass::Specular);
  EXPECT_FLOAT_EQ(v.specularInstances[0].boundsMin.z, 1.0f);  // not the diffuse grid at z = 0
  EXPECT_FLOAT_EQ(v.specularInstances[1].boundsMax.z, 2.0f);
  EXPECT_NEAR(v.specularInstances[1].area, 2.0f, 1e-6f);
}

// A scene with every kind of decision, transformed by x -> offset + scale * x.
Scene robustnessScene(float scale, glm::vec3 offset) {
  Scene s;
  const uint32_t paint = addMaterial(s, "paint", MaterialClass::Diffuse);
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  const uint32_t glass = addMaterial(s, "glass", MaterialClass::Specular);
  addRect(s, "floor", paint, {0, 0, 0}, {0, 1, 0}, 20.0f, 20.0f);
  addRect(s, "mirrorOnFloor", mirror, {0, 0, 0}, {0, 1, 0}, 1.0f, 1.0f);  // coplanar
  addRect(s, "wall", paint, {3, 0, 0}, {1, 0, 0}, 4.0f, 4.0f);
  addInstance(s, "ballOnFloor", addMesh(s, "ball", test::sphereGeometry(glass, 0.5f, 16, 32)),
              glm::translate(glm::mat4(1.0f), glm::vec3(-3, 0.5f, 0)));
  s.lights.push_back(test::pointLight("above", {0, 3, 0}));
  s.lights.push_back(test::pointLight("behindWall", {6, 0.5f, 0}));
  s.lights.push_back(test::spotLight("upward", {0, 3, 0}, {0, 1, 0}, 0.5f));
  s.lights.push_back(test::directionalLight("sun", {0.2f, -1, 0.1f}));
  s.lights.push_back(test::pointLight("nearBall", {-3, 0.5f, 3}));
  s.lights.push_back(test::spotLight("grazing", {-1.5f, 0.25f, 0}, {1, 0, 0}, 0.2f));
  const glm::mat4 t =
      glm::translate(glm::mat4(1.0f), offset) * glm::scale(glm::mat4(1.0f), glm::vec3(scale));
  for (Instance& i : s.instances)
    i.transform = t * i.transform;
  for (Light& l : s.lights) {
    l.position = glm::vec3(t * glm::vec4(l.position, 1.0f));
    l.range *= scale;
  }
  return s;
}

TEST(Visibility, RobustOffsetsGiveTheSameDecisionsAtAnyScaleAndOffset) {
  const VisibilityResult base = computeVisibility(robustnessScene(1.0f, glm::vec3(0.0f)));
  // The expected decisions, so a scale-independent wrong answer fails too.
  const CullReason expected[] = {CullReason::None,
                                 CullReason::NoSpecularVisible,
                                 CullReason::NoSpecularVisible,
                                 CullReason::None,
                                 CullReason::None,
                                 CullReason::None};
  ASSERT_EQ(base.lights.size(), std::size(expected));
  for (size_t l = 0; l < base.lights.size(); ++l) {
    EXPECT_EQ(base.lights[l].cull, expected[l]) << "light " << l;
  }
  EXPECT_EQ(base.lights[0].visibleInstances, (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(base.lights[4].visibleInstances, (std::vector<uint32_t>{0, 1}));
  // The grazing spot, 0.25 above the floor, lights the mirror lying on it at ~10 degrees.
  EXPECT_EQ(base.lights[5].visibleInstances, (std::vector<uint32_t>{0}));

  struct Variant {
    float scale;
    glm::vec3 offset;
  };
  for (const Variant& variant : {Variant{1e-3f, glm::vec3(0.0f)}, Variant{1e4f, glm::vec3(0.0f)},
                                 Variant{1.0f, glm::vec3(1e5f, 1e5f, 1e5f)}}) {
    const VisibilityResult v = computeVisibility(robustnessScene(variant.scale, variant.offset));
    for (size_t l = 0; l < base.lights.size(); ++l) {
      SCOPED_TRACE("scale " + std::to_string(variant.scale) + ", offset " +
                   std::to_string(variant.offset.x) + ", light " + std::to_string(l));
      EXPECT_EQ(v.lights[l].cull, base.lights[l].cull);
      EXPECT_EQ(v.lights[l].visibleInstances, base.lights[l].visibleInstances);
      // Solid angles and projected-area ratios are scale invariant.
      // (3%: at 1e5 the ball's float vertices are quantized to 1/128, ~1% of its radius.)
      EXPECT_NEAR(v.lights[l].specularFluxShare, base.lights[l].specularFluxShare,
                  0.03 * static_cast<double>(base.lights[l].specularFluxShare) + 1e-7);
    }
  }
}

TEST(Visibility, DeterministicForAnyThreadCount) {
  Scene s = robustnessScene(1.0f, glm::vec3(0.0f));
  VisibilityOptions o;
  o.samples = 20000;  // several chunks per light
  o.threads = 1;
  const VisibilityResult one = computeVisibility(s, o);
  o.threads = 2;
  const VisibilityResult two = computeVisibility(s, o);
  o.threads = 5;
  const VisibilityResult five = computeVisibility(s, o);
  for (const VisibilityResult* other : {&two, &five}) {
    ASSERT_EQ(other->lights.size(), one.lights.size());
    for (size_t l = 0; l < one.lights.size(); ++l) {
      const LightVisibility& a = one.lights[l];
      const LightVisibility& b = other->lights[l];
      EXPECT_EQ(a.cull, b.cull);
      EXPECT_EQ(a.specularFluxShare, b.specularFluxShare);  // bitwise
      EXPECT_EQ(a.visibleInstances, b.visibleInstances);
      ASSERT_EQ(a.samples.size(), b.samples.size());
      for (size_t i = 0; i < a.samples.size(); ++i) {
        ASSERT_EQ(a.samples[i].position, b.samples[i].position);
        ASSERT_EQ(a.samples[i].weight, b.samples[i].weight);
        ASSERT_EQ(a.samples[i].specularInstance, b.samples[i].specularInstance);
      }
    }
  }
  // A different seed moves the samples (the seed is actually used).
  o.seed = 7;
  const VisibilityResult reseeded = computeVisibility(s, o);
  ASSERT_FALSE(reseeded.lights[0].samples.empty());
  EXPECT_NE(reseeded.lights[0].samples[0].position, one.lights[0].samples[0].position);
}

// --- area lights (docs/bake-visibility.md, "Area lights") ---------------------------------------

TEST(Visibility, EmissivePanelFacingAGlassSphereIsAKeptAreaLight) {
  const Scene s = test::panelAndGlassSphere({0, 0, -1}, false);
  ASSERT_EQ(s.lights.size(), 1u);
  const Light& l = s.lights[0];
  EXPECT_EQ(l.type, formats::LightType::Area);
  EXPECT_EQ(l.name, "panel emitter 0");
  EXPECT_EQ(l.emitterInstance, 1u);
  EXPECT_EQ(l.emitterGeometry, 0u);
  EXPECT_NEAR(l.area, 0.125f, 1e-6f);
  EXPECT_NEAR(glm::length(l.position - glm::vec3(0, 0, 5)), 0.0f, 1e-6f);
  EXPECT_NEAR(glm::length(l.direction - glm::vec3(0, 0, -1)), 0.0f, 1e-6f);
  EXPECT_NEAR(l.radius, std::sqrt(0.25f * 0.25f + 0.125f * 0.125f), 1e-6f);
  EXPECT_FALSE(l.twoSided);
  // Lambertian: power = pi L A per channel.
  EXPECT_NEAR(areaLightPowerPerRadiance(l), kPi * 0.125, 1e-6);

  const VisibilityResult vis = computeVisibility(s);
  const LightVisibility& lv = vis.lights[0];
  EXPECT_EQ(lv.cull, CullReason::None);
  EXPECT_EQ(lv.visibleInstances, std::vector<uint32_t>{0});
  // A small emitter facing a sphere of radius R at distance d sends the share sin^2(alpha) =
  // (R / d)^2 of its power into it (the cosine-weighted solid angle of the sphere's cone over pi).
  EXPECT_NEAR(lv.specularFluxShare, 0.04, 0.04 * 0.05);
}

TEST(Visibility, OneSidedPanelFacingAwayIsCulledAndTwoSidedIsKept) {
  const VisibilityResult away = computeVisibility(test::panelAndGlassSphere({0, 0, 1}, false));
  EXPECT_EQ(away.lights[0].cull, CullReason::NoSpecularVisible);
  EXPECT_TRUE(away.lights[0].samples.empty());

  const Scene both = test::panelAndGlassSphere({0, 0, 1}, true);
  EXPECT_TRUE(both.lights[0].twoSided);
  EXPECT_NEAR(areaLightPowerPerRadiance(both.lights[0]), 2.0 * kPi * 0.125, 1e-6);
  const VisibilityResult vis = computeVisibility(both);
  EXPECT_EQ(vis.lights[0].cull, CullReason::None);
  // The back face sends the sphere what the front face did, out of twice the power.
  EXPECT_NEAR(vis.lights[0].specularFluxShare, 0.02, 0.02 * 0.05);
}

TEST(Visibility, AreaLightBehindAWallIsCulledAndItsOwnTrianglesDoNotOcclude) {
  // A wall between the panel and the sphere occludes every pair.
  Scene walled = test::panelAndGlassSphere({0, 0, -1}, false);
  const uint32_t paint = addMaterial(walled, "paint", MaterialClass::Diffuse);
  addRect(walled, "wall", paint, {0, 0, 3}, {0, 0, 1}, 10.0f, 10.0f);
  EXPECT_EQ(computeVisibility(walled).lights[0].cull, CullReason::NoSpecularVisible);
  // The panel subdivided into a fine grid: rays start on its own triangles and edges.
  Scene fine = test::panelAndGlassSphere({0, 0, -1}, false);
  fine.meshes[fine.instances[1].mesh].geometries[0] =
      test::gridGeometry(fine.meshes[fine.instances[1].mesh].geometries[0].material, 16);
  const VisibilityResult vis = computeVisibility(fine);
  EXPECT_EQ(vis.lights[0].cull, CullReason::None);
  EXPECT_NEAR(vis.lights[0].specularFluxShare, 0.04, 0.04 * 0.05);
}

TEST(Visibility, EmissiveFactorZeroMakesNoLight) {
  Scene s = test::panelAndGlassSphere({0, 0, -1}, false);
  ASSERT_EQ(s.lights.size(), 1u);
  s.lights.clear();
  s.materials[1].params.emissive = {0.0f, 0.0f, 0.0f};
  EXPECT_EQ(addAreaLights(s), 0u);
  s.materials[1].params.emissive = {1.0f, 1.0f, 1.0f};
  s.materials[1].params.emissiveStrength = 0.0f;
  EXPECT_EQ(addAreaLights(s), 0u);
  EXPECT_TRUE(s.lights.empty());
  // Made by hand with intensity 0 anyway: culled as zero intensity, no rays.
  s.materials[1].params.emissiveStrength = 1.0f;
  addAreaLights(s);
  s.lights[0].intensity = 0.0f;
  EXPECT_EQ(computeVisibility(s).lights[0].cull, CullReason::ZeroIntensity);
  // An emitter whose triangles have no area emits nothing, whatever its light says.
  s.lights[0].intensity = 1.0f;
  for (glm::vec3& p : s.meshes[s.instances[1].mesh].geometries[0].positions)
    p.y = 0.0f;
  EXPECT_EQ(computeVisibility(s).lights[0].cull, CullReason::ZeroIntensity);
}

TEST(Visibility, AreaLightWithoutSpecularSurfacesIsCulledNoSpecularInScene) {
  Scene s = test::panelAndGlassSphere({0, 0, -1}, false);
  s.materials[0].cls = MaterialClass::Diffuse;  // the ball is paint now
  EXPECT_EQ(computeVisibility(s).lights[0].cull, CullReason::NoSpecularInScene);
}

TEST(Visibility, MalformedAreaLightsAreRejected) {
  Scene s = test::panelAndGlassSphere({0, 0, -1}, false);
  s.lights[0].emitterGeometry = 1;
  EXPECT_THROW(computeVisibility(s), BakeError);
  s = test::panelAndGlassSphere({0, 0, -1}, false);
  s.lights[0].area = 0.0f;
  EXPECT_THROW(computeVisibility(s), BakeError);
  VisibilityOptions o;
  o.raysPerAreaSample = 9;  // more than the 8 bits of a sample's mask
  EXPECT_THROW(computeVisibility(test::panelAndGlassSphere({0, 0, -1}, false), o), BakeError);
}

TEST(Visibility, MalformedInputNamesTheObject) {
  Scene s = mirrorAndLight(false);
  s.meshes[0].geometries[0].indices[4] = 99;
  try {
    computeVisibility(s);
    FAIL() << "an out-of-range index was accepted";
  } catch (const BakeError& e) {
    EXPECT_NE(std::string(e.what()).find("mirror.gltf: mesh 'mirror_mesh' (0) geometry 0"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("99"), std::string::npos) << e.what();
  }
  s = mirrorAndLight(false);
  s.lights[0].intensity = -1.0f;
  try {
    computeVisibility(s);
    FAIL() << "a negative intensity was accepted";
  } catch (const BakeError& e) {
    EXPECT_NE(std::string(e.what()).find("light 'key' (0)"), std::string::npos) << e.what();
  }
  s = mirrorAndLight(false);
  s.lights[0] = test::spotLight("wide", {0, 0, 4}, {0, 0, -1}, 2.0f);
  EXPECT_THROW(computeVisibility(s), BakeError);
  s = mirrorAndLight(false);
  s.instances[0].transform[0][0] = std::nanf("");
  EXPECT_THROW(computeVisibility(s), BakeError);
  s = mirrorAndLight(false);
  VisibilityOptions o;
  o.samples = 0;
  EXPECT_THROW(computeVisibility(s, o), BakeError);
}

// --- alpha coverage (docs/bake-visibility.md, "Alpha") --------------------------------------

// 8 x 8 alpha texels: `hole` where both texel coordinates lie in [lo, hi], `outside` elsewhere.
std::shared_ptr<const TexelChannel> holeTexels(uint16_t outside, uint16_t hole, uint32_t lo,
                                               uint32_t hi) {
  auto t = std::make_shared<TexelChannel>();
  t->width = t->height = 8;
  t->texels.assign(64, outside);
  for (uint32_t y = lo; y <= hi; ++y)
    for (uint32_t x = lo; x <= hi; ++x)
      t->texels[y * 8 + x] = hole;
  return t;
}

// mirrorAndLight's mirror (z = 0) and light (z = 4) with a 2 x 2 card halfway, at z = 2, in
// place of the wall: every ray from the light to the mirror crosses the card within
// [-0.25, 0.25]^2, i.e. uv [0.375, 0.625]^2 (u = x / 2 + 0.5, v = 0.5 - y / 2, v down as glTF).
Scene cardScene(formats::AlphaMode mode, std::shared_ptr<const TexelChannel> texels,
                float factor = 1.0f, float cutoff = 0.5f,
                const formats::TextureTransform& transform = {}, Wrap wrap = Wrap::Repeat) {
  Scene s = mirrorAndLight(false);
  const uint32_t card = addMaterial(s, "card", MaterialClass::Diffuse);
  Material& m = s.materials[card];
  m.params.alphaMode = mode;
  m.params.alphaCutoff = cutoff;
  m.params.baseColor[3] = factor;
  m.params.textureTransforms[formats::kSlotBaseColor] = transform;
  if (texels) m.alphaTexture = AlphaTexture{std::move(texels), wrap, wrap};
  Geometry g = test::gridGeometry(card);
  for (const glm::vec3& p : g.positions)
    g.uvs.emplace_back(p.x + 0.5f, 0.5f - p.y);
  addInstance(s, "card", addMesh(s, "card_mesh", std::move(g)),
              test::placeRect({0, 0, 2}, {0, 0, 1}, 2.0f, 2.0f));
  return s;
}

TEST(Visibility, ALightSeenOnlyThroughAMaskedCardsCutOutIsKept) {
  using formats::AlphaMode;
  const VisibilityResult open = computeVisibility(mirrorAndLight(false));
  ASSERT_EQ(open.lights[0].cull, CullReason::None);
  const float share = open.lights[0].specularFluxShare;
  // Texels 2..5 of 8 (uv [0.25, 0.75), the card's middle metre) are cut out (alpha 0).
  const auto hole = holeTexels(65535, 0, 2, 5);

  // An opaque card blocks the mirror whatever its texture holds: culled.
  const VisibilityResult opaque = computeVisibility(cardScene(AlphaMode::Opaque, hole));
  EXPECT_EQ(opaque.lights[0].cull, CullReason::NoSpecularVisible);
  // Masked, the light sees the whole mirror through the cut-out: kept, with the open share.
  const VisibilityResult masked = computeVisibility(cardScene(AlphaMode::Mask, hole));
  EXPECT_EQ(masked.lights[0].cull, CullReason::None);
  EXPECT_FLOAT_EQ(masked.lights[0].specularFluxShare, share);
  EXPECT_EQ(masked.lights[0].samples.size(), open.lights[0].samples.size());
  // The same card with the hole beside the rays' crossing (texels 0..1): culled.
  const VisibilityResult beside =
      computeVisibility(cardScene(AlphaMode::Mask, holeTexels(65535, 0, 0, 1)));
  EXPECT_EQ(beside.lights[0].cull, CullReason::NoSpecularVisible);

  // The cutoff decides: a hole of alpha 0.4 is cut out at cutoff 0.5, kept opaque at 0.3.
  const auto faint = holeTexels(65535, 26214, 2, 5);  // 0.4 * 65535
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, faint, 1.0f, 0.5f)).lights[0].cull,
            CullReason::None);
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, faint, 1.0f, 0.3f)).lights[0].cull,
            CullReason::NoSpecularVisible);
  // baseColorFactor alpha multiplies the texel: 0.75 x 0.4 = 0.3 < 0.35; and a factor below
  // the cutoff cuts the whole card away (no texture needed).
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, faint, 0.75f, 0.35f)).lights[0].cull,
            CullReason::None);
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, nullptr, 0.25f, 0.5f)).lights[0].cull,
            CullReason::None);
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, nullptr, 0.5f, 0.5f)).lights[0].cull,
            CullReason::NoSpecularVisible);

  // Blend transmits 1 - alpha: any alpha below 1 lets light through, alpha 1 blocks.
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Blend, faint)).lights[0].cull, CullReason::None);
  const auto full = holeTexels(65535, 65535, 0, 0);
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Blend, full)).lights[0].cull,
            CullReason::NoSpecularVisible);
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Blend, nullptr, 0.99f)).lights[0].cull,
            CullReason::None);
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Blend, full, 0.99f)).lights[0].cull,
            CullReason::None);
}

TEST(Visibility, TheBaseColourTextureTransformAndWrapMoveTheCutOut) {
  using formats::AlphaMode;
  // The hole is texels 0..2 (uv [0, 0.375)); the rays cross uv [0.375, 0.625]: blocked.
  const auto corner = holeTexels(65535, 0, 0, 2);
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, corner)).lights[0].cull,
            CullReason::NoSpecularVisible);
  // Offset -0.3 moves the crossing to [0.075, 0.325]: inside the hole.
  formats::TextureTransform shift;
  shift.offset = {-0.3f, -0.3f};
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, corner, 1.0f, 0.5f, shift)).lights[0].cull,
            CullReason::None);
  // Scale 0.5 maps it to [0.1875, 0.3125]: inside too.
  formats::TextureTransform half;
  half.scale = {0.5f, 0.5f};
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, corner, 1.0f, 0.5f, half)).lights[0].cull,
            CullReason::None);
  // Offset -1: REPEAT wraps [-0.625, -0.375] back onto the opaque middle, CLAMP_TO_EDGE reads
  // the hole's edge texel.
  formats::TextureTransform away;
  away.offset = {-1.0f, -1.0f};
  EXPECT_EQ(computeVisibility(cardScene(AlphaMode::Mask, corner, 1.0f, 0.5f, away, Wrap::Repeat))
                .lights[0]
                .cull,
            CullReason::NoSpecularVisible);
  EXPECT_EQ(
      computeVisibility(cardScene(AlphaMode::Mask, corner, 1.0f, 0.5f, away, Wrap::ClampToEdge))
          .lights[0]
          .cull,
      CullReason::None);
}

TEST(AlphaTest, TextureTransformIsTheExtensionsMatrix) {
  // KHR_texture_transform's README example: offset (0, 1), rotation pi/2, scale 0.5 "utilizes
  // only the lower left quadrant of the source image" (u in [0, 0.5], v in [0.5, 1], v down).
  formats::TextureTransform t;
  t.offset = {0.0f, 1.0f};
  t.rotation = 1.57079632679f;
  t.scale = {0.5f, 0.5f};
  auto expectNear = [](glm::dvec2 a, glm::dvec2 b) {
    EXPECT_NEAR(a.x, b.x, 1e-6);
    EXPECT_NEAR(a.y, b.y, 1e-6);
  };
  expectNear(detail::applyTextureTransform(t, {0, 0}), {0.0, 1.0});
  expectNear(detail::applyTextureTransform(t, {1, 0}), {0.0, 0.5});
  expectNear(detail::applyTextureTransform(t, {0, 1}), {0.5, 1.0});
  expectNear(detail::applyTextureTransform(t, {1, 1}), {0.5, 0.5});
  // The README's GLSL listing (its transpose, KhronosGroup/glTF#1563) would send (1, 0) to
  // (0, 1.5), outside the image: the line above is what tells them apart.
  expectNear(detail::applyTextureTransform({}, {0.3, -7.0}), {0.3, -7.0});
}

TEST(AlphaTest, NearestTexelFollowsTheWrapModes) {
  TexelChannel row;  // 4 x 1: 0, 1/3, 2/3, 1
  row.width = 4;
  row.height = 1;
  row.texels = {0, 21845, 43690, 65535};
  auto at = [&](double u, Wrap w) { return detail::sampleNearest(row, w, Wrap::Repeat, {u, 0.5}); };
  EXPECT_EQ(at(0.0, Wrap::Repeat), 0.0f);
  EXPECT_EQ(at(0.26, Wrap::Repeat), 21845.0f / 65535.0f);
  EXPECT_EQ(at(0.99, Wrap::Repeat), 1.0f);
  EXPECT_EQ(at(1.0, Wrap::Repeat), 0.0f);  // texel 4 wraps to 0
  EXPECT_EQ(at(-0.1, Wrap::Repeat), 1.0f);
  EXPECT_EQ(at(-0.1, Wrap::ClampToEdge), 0.0f);
  EXPECT_EQ(at(7.5, Wrap::ClampToEdge), 1.0f);
  EXPECT_EQ(at(1.1, Wrap::MirroredRepeat), 1.0f);   // texel 4 mirrors to 3
  EXPECT_EQ(at(1.8, Wrap::MirroredRepeat), 0.0f);   // texel 7 mirrors to 0
  EXPECT_EQ(at(-0.1, Wrap::MirroredRepeat), 0.0f);  // texel -1 mirrors to 0
  EXPECT_EQ(at(std::nan(""), Wrap::Repeat), 0.0f);
  EXPECT_EQ(at(1e30, Wrap::Repeat), at(0.0, Wrap::Repeat)) << "huge coordinates stay in range";
  // Rows from the top: v in [0, 1/h) is row 0.
  TexelChannel column;
  column.width = 1;
  column.height = 2;
  column.texels = {0, 65535};
  EXPECT_EQ(detail::sampleNearest(column, Wrap::Repeat, Wrap::Repeat, {0.5, 0.25}), 0.0f);
  EXPECT_EQ(detail::sampleNearest(column, Wrap::Repeat, Wrap::Repeat, {0.5, 0.75}), 1.0f);
}

TEST(AlphaTest, CoverageOfAWholeSurface) {
  using detail::AlphaCoverage;
  using formats::AlphaMode;
  Material m;
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Opaque);
  m.params.baseColor[3] = 0.0f;
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Opaque) << "OPAQUE ignores alpha";
  m.params.alphaMode = AlphaMode::Mask;
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Transparent);
  m.params.baseColor[3] = 0.5f;  // == cutoff: kept (glTF: alpha >= cutoff is opaque)
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Opaque);
  m.alphaTexture = AlphaTexture{holeTexels(65535, 0, 2, 5)};
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Tested);
  m.params.alphaMode = AlphaMode::Blend;
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Transparent) << "0.5 x every texel < 1";
  m.params.baseColor[3] = 1.0f;
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Tested);
  m.alphaTexture = AlphaTexture{holeTexels(65535, 65535, 0, 0)};
  EXPECT_EQ(detail::alphaCoverage(m), AlphaCoverage::Opaque);
}

}  // namespace
}  // namespace caustics::bake
