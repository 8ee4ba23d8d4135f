// Emissive geometry as area lights: world-space area, centroid, normal, radius, sidedness, power,
// sample points, and which (instance, geometry) pairs become lights.
#include "caustics/bake/emitters.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

namespace caustics::bake {
namespace {

constexpr double kPi = std::numbers::pi;

void expectNear(const glm::dvec3& a, const glm::dvec3& b, double eps = 1e-6) {
  EXPECT_NEAR(a.x, b.x, eps) << "x";
  EXPECT_NEAR(a.y, b.y, eps) << "y";
  EXPECT_NEAR(a.z, b.z, eps) << "z";
}

// The unit square [0, 1]^2 of the XY plane, counter-clockwise seen from +z (front normal +z).
Geometry unitSquare(uint32_t material) {
  Geometry g;
  g.material = material;
  g.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  g.indices = {0, 1, 2, 0, 2, 3};
  return g;
}

// A closed unit cube at the origin, outward-facing.
Geometry unitCube(uint32_t material) {
  Geometry g;
  g.material = material;
  for (int i = 0; i < 8; ++i)
    g.positions.emplace_back(i & 1 ? 0.5f : -0.5f, i & 2 ? 0.5f : -0.5f, i & 4 ? 0.5f : -0.5f);
  g.indices = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
               2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  return g;
}

Material emissive(const std::string& name, glm::vec3 factor, float strength, bool doubleSided) {
  Material m;
  m.name = name;
  m.params.emissive = {factor.x, factor.y, factor.z};
  m.params.emissiveStrength = strength;
  m.params.doubleSided = doubleSided;
  return m;
}

Scene oneEmitter(const Geometry& g, const glm::mat4& transform, bool doubleSided = false) {
  Scene s;
  s.materials.push_back(emissive("panel", {1.0f, 0.5f, 0.25f}, 4.0f, doubleSided));
  s.meshes.push_back({"panel", {g}});
  s.instances.push_back({"lamp", 0, transform});
  return s;
}

TEST(Emitters, RadianceIsFactorTimesStrength) {
  formats::MaterialParams p;
  p.emissive = {0.5f, 0.25f, 0.0f};
  p.emissiveStrength = 8.0f;
  const glm::vec3 l = emittedRadiance(p);
  EXPECT_EQ(l, glm::vec3(4.0f, 2.0f, 0.0f));
  EXPECT_TRUE(isEmissive(p));
  p.emissiveStrength = 0.0f;
  EXPECT_FALSE(isEmissive(p)) << "strength 0";
  p.emissiveStrength = 10.0f;
  p.emissive = {0.0f, 0.0f, 0.0f};
  EXPECT_FALSE(isEmissive(p)) << "factor 0 (glTF's default)";
  EXPECT_FALSE(isEmissive(formats::MaterialParams{}));
}

TEST(Emitters, ScaledRotatedQuadHasItsWorldAreaCentroidNormalAndRadius) {
  // 2 x 3 after scaling, turned to face -x, moved to (5, 1, 2).
  const glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(5, 1, 2)) *
                      glm::rotate(glm::mat4(1.0f), float(-kPi / 2), glm::vec3(0, 1, 0)) *
                      glm::scale(glm::mat4(1.0f), glm::vec3(2, 3, 1));
  const Scene s = oneEmitter(unitSquare(0), m);
  const EmitterShape shape = emitterShape(s, 0, 0);
  EXPECT_NEAR(shape.area, 6.0, 1e-5);
  // The square's centre (0.5, 1.5, 0) after scaling, rotated about y by -90 degrees: (0, 1.5,
  // 1), then moved.
  expectNear(shape.centroid, {5.0, 2.5, 3.0}, 1e-5);
  expectNear(shape.direction, {-1, 0, 0}, 1e-6);
  EXPECT_FALSE(shape.normalsCancel);
  EXPECT_TRUE(shape.flat);
  EXPECT_NEAR(shape.radius, std::sqrt(1.0 + 2.25), 1e-5) << "half the 2 x 3 diagonal";
}

TEST(Emitters, MirroringTransformKeepsTheFrontFace) {
  // glTF: a negative determinant reverses the winding, so the front face is the same face of
  // the mirrored object: +z mirrored in z is -z.
  const Scene s = oneEmitter(unitSquare(0), glm::scale(glm::mat4(1.0f), glm::vec3(1, 1, -1)));
  expectNear(emitterShape(s, 0, 0).direction, {0, 0, -1});
  const Scene x = oneEmitter(unitSquare(0), glm::scale(glm::mat4(1.0f), glm::vec3(-1, 1, 1)));
  expectNear(emitterShape(x, 0, 0).direction, {0, 0, 1});  // mirrored in x: still facing +z
}

TEST(Emitters, ClosedEmitterHasCancellingNormalsAndIsTwoSided) {
  Scene s = oneEmitter(unitCube(0), glm::translate(glm::mat4(1.0f), glm::vec3(0, 2, 0)));
  const EmitterShape shape = emitterShape(s, 0, 0);
  EXPECT_NEAR(shape.area, 6.0, 1e-6);
  EXPECT_TRUE(shape.normalsCancel);
  EXPECT_FALSE(shape.flat);
  expectNear(shape.direction, {0, 1, 0});
  expectNear(shape.centroid, {0, 2, 0});
  EXPECT_NEAR(shape.radius, std::sqrt(0.75), 1e-6);
  ASSERT_EQ(addAreaLights(s), 1u);
  EXPECT_TRUE(s.lights[0].twoSided) << "one-sided material, but it emits into every direction";
  EXPECT_NEAR(areaLightPowerPerRadiance(s.lights[0]), 2.0 * kPi * 6.0, 1e-4);
}

TEST(Emitters, FoldedEmitterIsNotFlat) {
  Geometry g = unitSquare(0);
  g.positions.push_back({1, 0, 1});  // a second face at 90 degrees along the x = 1 edge
  g.indices.insert(g.indices.end(), {1, 4, 2});
  const Scene s = oneEmitter(g, glm::mat4(1.0f));
  const EmitterShape shape = emitterShape(s, 0, 0);
  EXPECT_FALSE(shape.normalsCancel);
  EXPECT_FALSE(shape.flat);
}

TEST(Emitters, SamplesLieOnTheEmitterSpreadByArea) {
  // Three triangles of areas 1, 1 and 3 (the last overlaps the first: sampling does not care).
  Geometry g;
  g.positions = {{0, 0, 0}, {2, 0, 0}, {0, 1, 0}, {4, 0, 0}, {4, 1, 0}, {0, 3, 0}};
  g.indices = {0, 1, 2, 1, 3, 4, 0, 1, 5};
  const Scene s = oneEmitter(g, glm::mat4(1.0f));
  const std::vector<EmitterSample> pts = sampleEmitter(s, 0, 0, 500);
  ASSERT_EQ(pts.size(), 500u);
  glm::dvec3 mean(0.0);
  for (const EmitterSample& p : pts) {
    EXPECT_NEAR(p.position.z, 0.0, 1e-12);
    expectNear(p.normal, {0, 0, 1});
    mean += p.position / 500.0;
  }
  // Uniform by area: the mean is the area-weighted centroid.
  expectNear(mean, emitterShape(s, 0, 0).centroid, 0.02);
  // A degenerate geometry has no points.
  Geometry flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.indices = {0, 1, 2};
  EXPECT_TRUE(sampleEmitter(oneEmitter(flat, glm::mat4(1.0f)), 0, 0, 16).empty());
}

TEST(Emitters, EveryEmissiveInstanceGeometryBecomesOneAreaLight) {
  Scene s;
  s.materials.push_back(emissive("dark", {0, 0, 0}, 10.0f, false));  // factor 0: no light
  s.materials.push_back(emissive("warm", {1.0f, 0.8f, 0.6f}, 3.0f, true));
  s.materials.push_back(emissive("off", {1, 1, 1}, 0.0f, false));  // strength 0: no light
  s.materials.push_back(emissive("cold", {0.2f, 0.4f, 1.0f}, 1.0f, false));
  s.meshes.push_back({"a", {unitSquare(0), unitSquare(1), unitSquare(3)}});
  s.meshes.push_back({"b", {unitSquare(2), unitSquare(3)}});
  s.instances.push_back({"first", 1, glm::mat4(1.0f)});
  s.instances.push_back({"second", 0, glm::scale(glm::mat4(1.0f), glm::vec3(2, 2, 2))});
  Light existing;
  existing.name = "key";
  s.lights.push_back(existing);
  ASSERT_EQ(addAreaLights(s), 3u);
  ASSERT_EQ(s.lights.size(), 4u);
  EXPECT_EQ(s.lights[0].name, "key") << "appended after the scene's lights";
  struct Expect {
    const char* name;
    uint32_t instance, geometry;
    glm::vec3 color;
    float intensity, area;
    bool twoSided;
  };
  const Expect expected[] = {
      {"first emitter 1", 0, 1, {0.2f, 0.4f, 1.0f}, 1.0f, 1.0f, false},
      {"second emitter 1", 1, 1, {1.0f, 0.8f, 0.6f}, 3.0f, 4.0f, true},
      {"second emitter 2", 1, 2, {0.2f, 0.4f, 1.0f}, 1.0f, 4.0f, false},
  };
  for (size_t k = 0; k < 3; ++k) {
    const Light& l = s.lights[k + 1];
    const Expect& e = expected[k];
    SCOPED_TRACE(e.name);
    EXPECT_EQ(l.type, formats::LightType::Area);
    EXPECT_EQ(l.name, e.name);
    EXPECT_EQ(l.emitterInstance, e.instance);
    EXPECT_EQ(l.emitterGeometry, e.geometry);
    EXPECT_EQ(l.color, e.color);
    EXPECT_EQ(l.intensity, e.intensity);
    EXPECT_NEAR(l.area, e.area, 1e-6);
    EXPECT_EQ(l.twoSided, e.twoSided);
    EXPECT_EQ(l.direction, glm::vec3(0, 0, 1));
    EXPECT_NEAR(areaLightPowerPerRadiance(l), kPi * double(e.area) * (e.twoSided ? 2.0 : 1.0),
                1e-5);
  }
}

}  // namespace
}  // namespace caustics::bake
