// fitLayouts: coverage, tightness, splitting, texture arrays and ray budgets.
#include "caustics/bake/layout.h"

#include <cmath>
#include <numbers>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <glm/ext/matrix_clip_space.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "caustics/bake/error.h"
#include "test_scenes.h"

namespace caustics::bake {
namespace {

using formats::LightViewRecord;
using formats::Projection;
using test::addInstance;
using test::addMaterial;
using test::addMesh;
using test::addRect;
using test::MaterialClass;

glm::dmat4 toGlm(const formats::Mat4& m) {
  return glm::dmat4(glm::make_mat4(m.data()));
}

glm::dvec4 clipOf(const LightViewRecord& v, const glm::dvec3& p) {
  return toGlm(v.proj) * toGlm(v.view) * glm::dvec4(p, 1.0);
}

// Inside the Vulkan clip volume (|x|, |y| <= w, 0 <= z <= w), with a relative tolerance for
// points fitted exactly onto a side.
bool insideClip(const LightViewRecord& v, const glm::dvec3& p, double tol = 1e-4) {
  const glm::dvec4 c = clipOf(v, p);
  return c.w > 0.0 && std::abs(c.x) <= (1.0 + tol) * c.w && std::abs(c.y) <= (1.0 + tol) * c.w &&
         c.z >= -tol * c.w && c.z <= (1.0 + tol) * c.w;
}

// The frustum's tangent extents x/-z, y/-z and near/far from a perspectiveZO matrix.
struct Frustum {
  double tx0, tx1, ty0, ty1, n, f;
};
Frustum frustumOf(const LightViewRecord& v) {
  double p[16];
  for (int i = 0; i < 16; ++i)
    p[i] = static_cast<double>(v.proj[static_cast<size_t>(i)]);
  Frustum fr;
  fr.tx1 = (1.0 + p[8]) / p[0], fr.tx0 = (p[8] - 1.0) / p[0];
  fr.ty1 = (1.0 + p[9]) / p[5], fr.ty0 = (p[9] - 1.0) / p[5];
  fr.n = p[14] / p[10];
  fr.f = p[14] / (p[10] + 1.0);
  return fr;
}

glm::dvec3 viewForward(const LightViewRecord& v) {
  return -glm::dvec3(glm::vec3(v.view[2], v.view[6], v.view[10]));  // row 2 of the view is "back"
}

std::vector<glm::dvec3> worldVertices(const Scene& s, uint32_t instance) {
  std::vector<glm::dvec3> out;
  const Instance& inst = s.instances[instance];
  for (const Geometry& g : s.meshes[inst.mesh].geometries) {
    for (const glm::vec3& p : g.positions) {
      out.emplace_back(glm::dmat4(inst.transform) * glm::dvec4(glm::dvec3(p), 1.0));
    }
  }
  return out;
}

// Every vertex of every specular instance a light sees is inside one of its views listing it.
void expectCovered(const Scene& s, const VisibilityResult& vis, const LayoutResult& layout,
                   uint32_t light) {
  for (uint32_t k : vis.lights[light].visibleInstances) {
    for (const glm::dvec3& p : worldVertices(s, vis.specularInstances[k].instance)) {
      bool covered = false;
      for (const LightViewRecord& v : layout.views) {
        if (v.light != light) continue;
        if (!std::binary_search(v.instances.begin(), v.instances.end(), k)) continue;
        covered = covered || insideClip(v, p);
      }
      ASSERT_TRUE(covered) << "light " << light << ": vertex (" << p.x << ", " << p.y << ", " << p.z
                           << ") of specular instance " << k << " is in no view";
    }
  }
}

Scene mirrorFacingLight(glm::vec3 centre) {
  Scene s;
  s.gltfPath = "layout.gltf";
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addRect(s, "mirror", mirror, centre, {0, 0, 1}, 1.0f, 1.0f);
  s.lights.push_back(test::pointLight("key", {0, 0, 0}));
  return s;
}

TEST(Layout, OneMirrorGetsATightFrustum) {
  const Scene s = mirrorFacingLight({0, 0, -4});
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  ASSERT_EQ(layout.views.size(), 1u);
  const LightViewRecord& v = layout.views[0];
  EXPECT_EQ(v.projection, Projection::Perspective);
  EXPECT_EQ(v.instances, std::vector<uint32_t>{0});
  // The mirror's angular half-extent from the light is atan(0.5 / 4) on each side.
  const double t = std::tan(std::atan(0.5 / 4.0));
  const Frustum f = frustumOf(v);
  EXPECT_NEAR(f.tx0, -t, 1e-4);
  EXPECT_NEAR(f.tx1, t, 1e-4);
  EXPECT_NEAR(f.ty0, -t, 1e-4);
  EXPECT_NEAR(f.ty1, t, 1e-4);
  EXPECT_NEAR(f.n, 0.9 * 4.0, 1e-4);
  EXPECT_NEAR(f.f, 1.1 * 4.0, 1e-4);
  EXPECT_NEAR(viewForward(v).z, -1.0, 1e-6);
  // The whole per-light texel budget, one array, one ray per texel.
  EXPECT_EQ(v.resolution, 512u);
  ASSERT_EQ(layout.textureArrays.size(), 1u);
  EXPECT_EQ(layout.textureArrays[0].resolution, 512u);
  EXPECT_EQ(layout.textureArrays[0].layers, 1u);
  EXPECT_EQ(v.rayBudget, 512u * 512u);
}

TEST(Layout, OffCentreFrustumTouchesTheMirrorOnEverySide) {
  const Scene s = mirrorFacingLight({1.5f, 0.3f, -4});
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  ASSERT_EQ(layout.views.size(), 1u);
  const LightViewRecord& v = layout.views[0];
  const Frustum f = frustumOf(v);
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const glm::dvec3& p : worldVertices(s, 0)) {
    const glm::dvec4 q = toGlm(v.view) * glm::dvec4(p, 1.0);
    ASSERT_LT(q.z, 0.0);
    x0 = std::min(x0, q.x / -q.z), x1 = std::max(x1, q.x / -q.z);
    y0 = std::min(y0, q.y / -q.z), y1 = std::max(y1, q.y / -q.z);
  }
  EXPECT_NEAR(f.tx0, x0, 1e-4);
  EXPECT_NEAR(f.tx1, x1, 1e-4);
  EXPECT_NEAR(f.ty0, y0, 1e-4);
  EXPECT_NEAR(f.ty1, y1, 1e-4);
  EXPECT_GT(f.tx0 + f.tx1 + f.ty0 + f.ty1, -10.0);  // finite
  expectCovered(s, vis, layout, 0);
}

TEST(Layout, ProjectionMatchesGlmZeroToOneConventions) {
  const Scene s = mirrorFacingLight({1.5f, 0.3f, -4});
  const LayoutResult layout = fitLayouts(s, computeVisibility(s));
  const Frustum f = frustumOf(layout.views[0]);
  const glm::dmat4 reference =
      glm::frustumRH_ZO(f.n * f.tx0, f.n * f.tx1, f.n * f.ty0, f.n * f.ty1, f.n, f.f);
  const glm::dmat4 ours = toGlm(layout.views[0].proj);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(ours[c][r], reference[c][r], 1e-5 * (1.0 + std::abs(reference[c][r])))
          << "element (row " << r << ", column " << c << ")";
    }
  }
}

// Eight 2 x 2 mirrors on a circle of radius 3 around a point light, facing it; the ones at 45
// degrees straddle cube faces.
Scene ringOfMirrors() {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  for (int k = 0; k < 8; ++k) {
    const double a = k * std::numbers::pi / 4.0;
    const glm::vec3 c(static_cast<float>(3.0 * std::cos(a)), 0.0f,
                      static_cast<float>(3.0 * std::sin(a)));
    addRect(s, "mirror" + std::to_string(k), mirror, c, -c, 2.0f, 2.0f, 4);
  }
  s.lights.push_back(test::pointLight("centre", {0, 0, 0}));
  return s;
}

TEST(Layout, RingOfMirrorsIsSplitAndEveryVertexIsCovered) {
  const Scene s = ringOfMirrors();
  const VisibilityResult vis = computeVisibility(s);
  ASSERT_EQ(vis.lights[0].visibleInstances.size(), 8u);
  const LayoutResult layout = fitLayouts(s, vis);
  EXPECT_GE(layout.views.size(), 2u);
  EXPECT_LE(layout.views.size(), 6u);
  expectCovered(s, vis, layout, 0);
  uint64_t texels = 0;
  for (const LightViewRecord& v : layout.views) {
    EXPECT_FALSE(v.instances.empty());
    EXPECT_TRUE(std::is_sorted(v.instances.begin(), v.instances.end()));
    EXPECT_GT(v.rayBudget, 0u);  // every face sees lit mirrors
    EXPECT_GT(frustumOf(v).n, 0.0);
    texels += uint64_t{v.resolution} * v.resolution;
  }
  EXPECT_LE(texels, 512u * 512u);  // shares of one light's budget

  // A narrow maximum half-angle tiles each cube face; coverage still holds.
  LayoutOptions narrow;
  narrow.maxHalfAngle = static_cast<float>(20.0 * std::numbers::pi / 180.0);
  const LayoutResult tiled = fitLayouts(s, vis, narrow);
  EXPECT_GT(tiled.views.size(), layout.views.size());
  expectCovered(s, vis, tiled, 0);
  for (const LightViewRecord& v : tiled.views) {
    const Frustum f = frustumOf(v);
    // Each tile spans at most 20 degrees around its centre, and the refit axis is never worse.
    EXPECT_LE(std::max({-f.tx0, f.tx1, -f.ty0, f.ty1}),
              std::tan(20.0 * std::numbers::pi / 180.0) + 1e-6);
  }
}

TEST(Layout, ClosedMirrorSphereNeedsAllSixFaces) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addInstance(s, "shell", addMesh(s, "shell", test::sphereGeometry(mirror, 2.0f, 16, 32)));
  s.lights.push_back(test::pointLight("inside", {0.2f, 0.1f, -0.3f}));
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  EXPECT_EQ(layout.views.size(), 6u);
  expectCovered(s, vis, layout, 0);
}

TEST(Layout, UnitMirrorUnderAVerticalSunGetsAUnitBox) {
  for (float degrees : {0.0f, 30.0f}) {
    SCOPED_TRACE("mirror rotated by " + std::to_string(degrees) + " degrees");
    Scene s;
    const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
    const uint32_t rect = addRect(s, "mirror", mirror, {2, 0, -1}, {0, 1, 0}, 1.0f, 1.0f);
    s.instances[rect].transform =
        glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::vec3(0, 1, 0)) *
        s.instances[rect].transform;
    s.lights.push_back(test::directionalLight("sun", {0, -1, 0}));
    const VisibilityResult vis = computeVisibility(s);
    const LayoutResult layout = fitLayouts(s, vis);
    ASSERT_EQ(layout.views.size(), 1u);
    const LightViewRecord& v = layout.views[0];
    EXPECT_EQ(v.projection, Projection::Orthographic);
    // The minimal rectangle follows the mirror's own edges whatever its rotation.
    EXPECT_NEAR(2.0 / static_cast<double>(v.proj[0]), 1.0, 1e-4);
    EXPECT_NEAR(2.0 / static_cast<double>(v.proj[5]), 1.0, 1e-4);
    EXPECT_NEAR(viewForward(v).y, -1.0, 1e-6);
    expectCovered(s, vis, layout, 0);
    for (const glm::dvec3& p : worldVertices(s, 0)) {
      const glm::dvec4 c = clipOf(v, p);
      EXPECT_GT(c.z, 0.0);  // off the near and far planes: the depth margin
      EXPECT_LT(c.z, 1.0);
    }
  }
}

TEST(Layout, OrthographicMatchesGlmZeroToOneConventions) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addRect(s, "mirror", mirror, {0, 0, 0}, {0, 1, 0}, 2.0f, 1.0f);
  s.lights.push_back(test::directionalLight("sun", {0.3f, -1, 0.2f}));
  const LayoutResult layout = fitLayouts(s, computeVisibility(s));
  const glm::dmat4 ours = toGlm(layout.views[0].proj);
  const double hw = 1.0 / ours[0][0], hh = 1.0 / ours[1][1];
  const double n = ours[3][2] / ours[2][2];  // -n/(f-n) over -1/(f-n)
  const double f = n - 1.0 / ours[2][2];
  const glm::dmat4 reference = glm::orthoRH_ZO(-hw, hw, -hh, hh, n, f);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(ours[c][r], reference[c][r], 1e-5);
  }
}

TEST(Layout, SpotConeClampsTheFrustumWhenGeometryIsWider) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addRect(s, "floor", mirror, {0.5f, 0, 0}, {0, 1, 0}, 20.0f, 20.0f, 4);
  s.lights.push_back(test::spotLight("spot", {0, 2, 0}, {0, -1, 0}, 0.3f));
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  ASSERT_EQ(layout.views.size(), 1u);
  const LightViewRecord& v = layout.views[0];
  EXPECT_NEAR(viewForward(v).y, -1.0, 1e-6);  // the axis is the spot direction
  const Frustum f = frustumOf(v);
  const double t = std::tan(0.3);
  EXPECT_NEAR(f.tx0, -t, 1e-4);
  EXPECT_NEAR(f.tx1, t, 1e-4);
  EXPECT_NEAR(f.ty0, -t, 1e-4);
  EXPECT_NEAR(f.ty1, t, 1e-4);
  EXPECT_NEAR(f.n, 0.9 * 2.0, 1e-4);  // the floor right under the spot

  // A small mirror well inside the cone gets a frustum fitted to it, not to the cone.
  Scene small;
  const uint32_t m2 = addMaterial(small, "mirror", MaterialClass::Specular);
  addRect(small, "tile", m2, {0, 0, 0}, {0, 1, 0}, 0.2f, 0.2f);
  small.lights.push_back(test::spotLight("spot", {0, 2, 0}, {0, -1, 0}, 0.5f));
  const LayoutResult fitted = fitLayouts(small, computeVisibility(small));
  ASSERT_EQ(fitted.views.size(), 1u);
  const Frustum g = frustumOf(fitted.views[0]);
  EXPECT_NEAR(g.tx1, 0.05, 1e-4);
  EXPECT_NEAR(g.ty0, -0.05, 1e-4);
}

TEST(Layout, WideSpotIsSplitAndCoversItsCone) {
  Scene s;
  const uint32_t mirror = addMaterial(s, "mirror", MaterialClass::Specular);
  addRect(s, "floor", mirror, {0, 0, 0}, {0, 1, 0}, 40.0f, 40.0f, 40);
  const float outer = 1.3f;  // 74 degrees, wider than the 60-degree maximum
  s.lights.push_back(test::spotLight("flood", {0, 1, 0}, {0.2f, -1, 0}, outer));
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  EXPECT_GE(layout.views.size(), 2u);
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.2, -1, 0));
  size_t inCone = 0;
  for (const glm::dvec3& p : worldVertices(s, 0)) {
    const glm::dvec3 d = glm::normalize(p - glm::dvec3(0, 1, 0));
    if (glm::dot(d, axis) < std::cos(static_cast<double>(outer))) continue;
    ++inCone;
    bool covered = false;
    for (const LightViewRecord& v : layout.views)
      covered = covered || insideClip(v, p);
    ASSERT_TRUE(covered) << "(" << p.x << ", " << p.z << ") is lit but in no view";
  }
  EXPECT_GT(inCone, 20u);
}

TEST(Layout, LightsOfOneResolutionShareATextureArray) {
  Scene s = mirrorFacingLight({0, 0, -4});
  s.lights[0].position = {-0.3f, 0, 0};
  s.lights.push_back(test::pointLight("fill", {0.3f, 0, 0}));
  s.lights.push_back(test::pointLight("off", {0, 0, 0}, 0.0f));  // culled: no view
  VisibilityResult vis = computeVisibility(s);
  LayoutResult layout = fitLayouts(s, vis);
  ASSERT_EQ(layout.views.size(), 2u);
  ASSERT_EQ(layout.textureArrays.size(), 1u);
  EXPECT_EQ(layout.textureArrays[0].resolution, 512u);
  EXPECT_EQ(layout.textureArrays[0].layers, 2u);
  for (uint32_t i = 0; i < 2; ++i) {
    EXPECT_EQ(layout.views[i].light, i);
    EXPECT_EQ(layout.views[i].textureArray, 0u);
    EXPECT_EQ(layout.views[i].layer, i);
  }

  // The ring's centre light is split into smaller views than a light high above the ring (one
  // view): two arrays, sorted, and every (array, layer) slot used once.
  Scene ring = ringOfMirrors();
  ring.lights.push_back(test::pointLight("above", {0, 20, 0}));
  vis = computeVisibility(ring);
  LayoutOptions o;
  o.texelBudget = 1024 * 1024;
  layout = fitLayouts(ring, vis, o);
  std::set<std::pair<uint32_t, uint32_t>> slots;
  for (const LightViewRecord& v : layout.views) {
    ASSERT_LT(v.textureArray, layout.textureArrays.size());
    EXPECT_EQ(layout.textureArrays[v.textureArray].resolution, v.resolution);
    EXPECT_LT(v.layer, layout.textureArrays[v.textureArray].layers);
    EXPECT_TRUE(slots.insert({v.textureArray, v.layer}).second);
  }
  EXPECT_GE(layout.textureArrays.size(), 2u);
  for (size_t a = 1; a < layout.textureArrays.size(); ++a) {
    EXPECT_LT(layout.textureArrays[a - 1].resolution, layout.textureArrays[a].resolution);
  }
}

TEST(Layout, RayBudgetsFollowFlux) {
  Scene s = mirrorFacingLight({0, 0, -4});
  s.lights.push_back(test::pointLight("twice", {0, 0, 0}, 2.0f * s.lights[0].intensity));
  const VisibilityResult vis = computeVisibility(s);
  LayoutResult layout = fitLayouts(s, vis);
  ASSERT_EQ(layout.views.size(), 2u);
  const double ratio = static_cast<double>(layout.views[1].rayBudget) / layout.views[0].rayBudget;
  EXPECT_NEAR(ratio, 2.0, 0.02);
  EXPECT_EQ(uint64_t{layout.views[0].rayBudget} + layout.views[1].rayBudget, 2u * 512u * 512u);

  LayoutOptions o;
  o.rayBudget = 999;
  layout = fitLayouts(s, vis, o);
  EXPECT_EQ(layout.views[0].rayBudget + layout.views[1].rayBudget, 999u);
  EXPECT_EQ(layout.views[0].rayBudget, 333u);
}

TEST(Layout, DeterministicForAnyThreadCount) {
  Scene s = ringOfMirrors();
  s.lights.push_back(test::spotLight("spot", {0, 2, 0}, {0, -1, 0.3f}, 1.2f));
  s.lights.push_back(test::directionalLight("sun", {0.1f, -1, 0.2f}));
  const VisibilityResult vis = computeVisibility(s);
  LayoutOptions o;
  o.threads = 1;
  const LayoutResult one = fitLayouts(s, vis, o);
  o.threads = 2;
  const LayoutResult two = fitLayouts(s, vis, o);
  ASSERT_EQ(one.views.size(), two.views.size());
  for (size_t i = 0; i < one.views.size(); ++i) {
    EXPECT_EQ(one.views[i].view, two.views[i].view);
    EXPECT_EQ(one.views[i].proj, two.views[i].proj);
    EXPECT_EQ(one.views[i].instances, two.views[i].instances);
    EXPECT_EQ(one.views[i].rayBudget, two.views[i].rayBudget);
  }
}

// --- area lights and the sun's disc --------------------------------------------------------------

// The runtime starts a ray of an area view at an emitter point e in the texel's direction: every
// direction from e toward the covered geometry must be inside a view, i.e. centroid + (t - e).
void expectAreaRaysCovered(const Scene& s, const VisibilityResult& vis, const LayoutResult& layout,
                           uint32_t light) {
  const Light& l = s.lights[light];
  const std::vector<EmitterSample> emitter =
      sampleEmitter(s, l.emitterInstance, l.emitterGeometry, 64);
  for (uint32_t k : vis.lights[light].visibleInstances) {
    for (const glm::dvec3& t : worldVertices(s, vis.specularInstances[k].instance)) {
      for (const EmitterSample& e : emitter) {
        const glm::dvec3 d = t - e.position;
        if (!l.twoSided && !(glm::dot(d, e.normal) > 0.0)) continue;  // no light that way
        const glm::dvec3 q = glm::dvec3(l.position) + d;
        bool covered = false;
        for (const LightViewRecord& v : layout.views)
          covered = covered || (v.light == light && insideClip(v, q));
        ASSERT_TRUE(covered) << "the ray from (" << e.position.x << ", " << e.position.y << ", "
                             << e.position.z << ") to (" << t.x << ", " << t.y << ", " << t.z
                             << ") is in no view";
      }
    }
  }
}

TEST(Layout, AreaLightViewsHoldTheTargetsBoundsEnlargedByTheEmitterRadius) {
  const Scene s = test::panelAndGlassSphere({0, 0, -1}, false);
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  ASSERT_EQ(layout.views.size(), 1u);
  const LightViewRecord& v = layout.views[0];
  EXPECT_EQ(v.projection, Projection::Perspective);
  EXPECT_EQ(v.instances, std::vector<uint32_t>{0});
  EXPECT_GT(v.rayBudget, 0u);
  // Every corner of the sphere's bounds grown by the radius is in front of the panel: all inside.
  const double r = static_cast<double>(s.lights[0].radius);
  const SpecularInstance& si = vis.specularInstances[0];
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 lo = glm::dvec3(si.boundsMin) - r, hi = glm::dvec3(si.boundsMax) + r;
    const glm::dvec3 p(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    EXPECT_TRUE(insideClip(v, p)) << "corner " << c;
  }
  expectAreaRaysCovered(s, vis, layout, 0);
  // Tight: the view is the grown box's cone, barely wider than the box's own bound (the
  // tangent of the box half-width 1.28 at the near face's distance 3.72).
  const Frustum f = frustumOf(v);
  const double t = (1.0 + r) / (5.0 - 1.0 - r);
  EXPECT_NEAR(f.tx1 - f.tx0, 2.0 * t, 0.02 * t);
  EXPECT_NEAR(f.ty1 - f.ty0, 2.0 * t, 0.02 * t);
}

TEST(Layout, OneSidedAreaLightCoversItsHemisphereNotTheCube) {
  // The panel at the sphere's equator, facing +x: half the sphere is behind its plane.
  Scene s;
  s.gltfPath = "hemisphere.gltf";
  const uint32_t glass = addMaterial(s, "glass", MaterialClass::Specular);
  const uint32_t panel = addMaterial(s, "panel", MaterialClass::Diffuse);
  s.materials[panel].params.emissive = {1.0f, 1.0f, 1.0f};
  addInstance(s, "ball", addMesh(s, "ball", test::sphereGeometry(glass, 1.0f)));
  addRect(s, "panel", panel, {0, 0, 0}, {1, 0, 0}, 0.2f, 0.2f);
  addAreaLights(s);
  const VisibilityResult vis = computeVisibility(s);
  ASSERT_EQ(vis.lights[0].cull, formats::CullReason::None);
  const LayoutResult layout = fitLayouts(s, vis);
  ASSERT_FALSE(layout.views.empty());
  expectAreaRaysCovered(s, vis, layout, 0);
  // Straight behind the panel: no light goes there, and no view looks there.
  for (const glm::dvec3& behind : {glm::dvec3(-0.5, 0, 0), glm::dvec3(-0.5, 0.3, -0.2)}) {
    for (const LightViewRecord& v : layout.views)
      EXPECT_FALSE(insideClip(v, behind, 0.0)) << behind.x << ", " << behind.y << ", " << behind.z;
  }
  // Two-sided, the same panel needs views both ways.
  s.materials[panel].params.doubleSided = true;
  s.lights.clear();
  addAreaLights(s);
  const VisibilityResult both = computeVisibility(s);
  const LayoutResult around = fitLayouts(s, both);
  bool behindCovered = false;
  for (const LightViewRecord& v : around.views)
    behindCovered = behindCovered || insideClip(v, glm::dvec3(-0.5, 0, 0));
  EXPECT_TRUE(behindCovered);
  expectAreaRaysCovered(s, both, around, 0);
}

TEST(Layout, AreaLightIndicesFollowTheScenesInstances) {
  // Two panels on two instances of one two-geometry mesh: each light's views are its own.
  Scene s = test::panelAndGlassSphere({0, 0, -1}, false);
  Mesh& panels = s.meshes[s.instances[1].mesh];
  panels.geometries.push_back(panels.geometries[0]);  // geometry 1: the same quad, emissive too
  addInstance(s, "panel 2", s.instances[1].mesh,
              glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -10)) *
                  glm::rotate(glm::mat4(1.0f), float(std::numbers::pi), glm::vec3(0, 1, 0)) *
                  glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, -5)) * s.instances[1].transform);
  s.lights.clear();
  ASSERT_EQ(addAreaLights(s), 4u);
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  for (uint32_t l = 0; l < 4; ++l) {
    SCOPED_TRACE(s.lights[l].name);
    EXPECT_EQ(s.lights[l].emitterInstance, l < 2 ? 1u : 2u);
    EXPECT_EQ(s.lights[l].emitterGeometry, l % 2);
    EXPECT_EQ(vis.lights[l].cull, formats::CullReason::None);
    expectAreaRaysCovered(s, vis, layout, l);
  }
}

TEST(Layout, SunsDiscWidensTheOrthographicBoxForItsCone) {
  // A glass sphere of radius 1 under a vertical sun: a 2 x 2 box without a disc; with one of
  // angular diameter 2a, every ray up to a off the axis that reaches the sphere starts inside.
  Scene s;
  const uint32_t glass = addMaterial(s, "glass", MaterialClass::Specular);
  addInstance(s, "ball", addMesh(s, "ball", test::sphereGeometry(glass, 1.0f)));
  s.lights.push_back(test::directionalLight("sun", {0, -1, 0}));
  const double halfWidth0 =
      1.0 / static_cast<double>(fitLayouts(s, computeVisibility(s)).views[0].proj[0]);
  EXPECT_NEAR(halfWidth0, 1.0, 2e-3);  // the 64-gon's minimal rectangle
  const double a = 0.1;
  s.lights[0].angularDiameter = static_cast<float>(2.0 * a);
  const VisibilityResult vis = computeVisibility(s);
  const LayoutResult layout = fitLayouts(s, vis);
  ASSERT_EQ(layout.views.size(), 1u);
  const LightViewRecord& v = layout.views[0];
  const double hw = 1.0 / static_cast<double>(v.proj[0]), hh = 1.0 / static_cast<double>(v.proj[5]);
  EXPECT_GT(hw, halfWidth0 + 2.0 * std::tan(a));  // at least the sphere's depth times tan(a)
  const glm::dmat4 view = toGlm(v.view);
  for (const glm::dvec3& t : worldVertices(s, 0)) {
    const glm::dvec3 q(view * glm::dvec4(t, 1.0));  // view space: the eye plane is z = 0
    ASSERT_LT(q.z, 0.0);
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 8.0;
      const glm::dvec3 d(std::sin(a) * std::cos(phi), std::sin(a) * std::sin(phi), -std::cos(a));
      const glm::dvec3 start = q - (q.z / d.z) * d;  // back along d to z = 0
      EXPECT_LE(std::abs(start.x), hw * (1.0 + 1e-6));
      EXPECT_LE(std::abs(start.y), hh * (1.0 + 1e-6));
    }
  }
}

TEST(Layout, RejectsAbsurdOptionsAndForeignVisibility) {
  const Scene s = mirrorFacingLight({0, 0, -4});
  const VisibilityResult vis = computeVisibility(s);
  LayoutOptions o;
  o.maxHalfAngle = 0.01f;
  EXPECT_THROW(fitLayouts(s, vis, o), BakeError);
  o = {};
  o.minResolution = 100;
  EXPECT_THROW(fitLayouts(s, vis, o), BakeError);
  o = {};
  o.minResolution = 4096;  // above maxResolution
  EXPECT_THROW(fitLayouts(s, vis, o), BakeError);
  Scene other = s;
  other.lights.push_back(test::pointLight("extra", {1, 1, 1}));
  try {
    fitLayouts(other, vis);
    FAIL() << "a visibility result of another scene was accepted";
  } catch (const BakeError& e) {
    EXPECT_NE(std::string(e.what()).find("1 lights, the scene 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace caustics::bake
