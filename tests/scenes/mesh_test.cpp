// Primitive shapes of the scene generator: closedness, orientation, analytic volumes and normals.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "caustics/scenes/arcade.h"
#include "caustics/scenes/gltf_builder.h"
#include "caustics/scenes/mesh.h"
#include "caustics/scenes/water.h"
#include "mesh_checks.h"

namespace caustics::scenes {
namespace {

using test::analyzeTopology;
using test::signedVolume;
using test::TriangleSoup;
using test::windingMismatches;

constexpr double kPi = std::numbers::pi;

TriangleSoup soup(const MeshData& m) {
  return {m.positions, m.indices};
}

// Closed, consistently oriented, outward (positive volume), winding agrees with normals.
void expectClosedSolid(const MeshData& m, int expectedEuler = 2) {
  const test::Topology t = analyzeTopology(soup(m));
  EXPECT_EQ(t.boundaryOrNonManifoldEdges, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_EQ(t.degenerateTriangles, 0u);
  EXPECT_EQ(t.eulerCharacteristic, expectedEuler);
  EXPECT_GT(signedVolume(soup(m)), 0.0);
  EXPECT_EQ(windingMismatches(m.positions, m.normals, m.indices), 0u);
}

void expectUnitNormals(const MeshData& m) {
  for (size_t i = 0; i < m.normals.size(); ++i) {
    ASSERT_NEAR(glm::length(glm::dvec3(m.normals[i])), 1.0, 1e-6) << "normal " << i;
  }
}

// Volume of the inscribed polyhedron of a UV sphere: per latitude band a frustum-like slice of
// the polygonal prism; computed here independently as the sum of tetrahedra over the same grid.
TEST(UvSphere, ClosedWithProperPolesAndAnalyticNormals) {
  const double radius = 0.25;
  const int segments = 64;
  const int rings = 32;
  const MeshData m = makeUvSphere(radius, segments, rings);
  expectClosedSolid(m);
  expectUnitNormals(m);
  // Two pole fans + (rings - 2) quad bands.
  EXPECT_EQ(m.triangleCount(), static_cast<size_t>(2 * segments * (rings - 1)));
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 p(m.positions[i]);
    ASSERT_NEAR(glm::length(p), radius, 1e-6) << "vertex " << i;
    ASSERT_NEAR(glm::length(p / radius - glm::dvec3(m.normals[i])), 0.0, 1e-6) << "normal " << i;
  }
  // The inscribed polyhedron has a little less volume than the sphere: < 1% at 64 x 32.
  const double sphere = 4.0 / 3.0 * kPi * radius * radius * radius;
  const double v = signedVolume(soup(m));
  EXPECT_LT(v, sphere);
  EXPECT_GT(v, 0.99 * sphere);
}

TEST(Box, ClosedWithExactVolume) {
  const glm::dvec3 h(0.5, 0.25, 1.5);
  const MeshData m = makeBox(h);
  expectClosedSolid(m);
  EXPECT_NEAR(signedVolume(soup(m)), 8.0 * h.x * h.y * h.z, 1e-12);
}

TEST(InvertedBox, FacesInward) {
  const glm::dvec3 h(1.0, 2.0, 3.0);
  const MeshData m = makeInvertedBox(h);
  const test::Topology t = analyzeTopology(soup(m));
  EXPECT_EQ(t.boundaryOrNonManifoldEdges, 0u);
  EXPECT_EQ(t.misorientedEdges, 0u);
  EXPECT_NEAR(signedVolume(soup(m)), -8.0 * h.x * h.y * h.z, 1e-9);
  EXPECT_EQ(windingMismatches(m.positions, m.normals, m.indices), 0u);
  // Every normal points toward the centre.
  for (size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_LT(glm::dot(glm::dvec3(m.positions[i]), glm::dvec3(m.normals[i])), 0.0);
  }
}

TEST(Tube, ClosedTorusLikeSolid) {
  const double ri = 0.30;
  const double ro = 0.32;
  const double h = 0.1;
  const int segments = 256;
  const MeshData m = makeTube(ri, ro, h, segments);
  expectClosedSolid(m, /*genus 1:*/ 0);
  expectUnitNormals(m);
  EXPECT_EQ(m.triangleCount(), static_cast<size_t>(8 * segments));
  // Inscribed polygons: area = (n/2) r^2 sin(2 pi / n).
  const double polygon = 0.5 * segments * std::sin(2.0 * kPi / segments);
  const double tube = polygon * (ro * ro - ri * ri) * h;
  EXPECT_NEAR(signedVolume(soup(m)), tube, 1e-5 * tube);  // float positions
  // The inner wall faces the axis.
  size_t inward = 0;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 p(m.positions[i]);
    const glm::dvec3 n(m.normals[i]);
    const double r = std::hypot(p.x, p.z);
    if (std::abs(r - ri) < 1e-6 && std::abs(n.y) < 1e-9) {
      EXPECT_LT(n.x * p.x + n.z * p.z, 0.0);
      ++inward;
    }
  }
  EXPECT_EQ(inward, 2u * (segments + 1));
}

TEST(Lathe, CreasesSplitNormalsAndSmoothPointsShareThem) {
  // A cylinder with a crease at both rims and a smooth midpoint on its wall.
  const ProfilePoint profile[] = {
      {0.0, 0.0, true, {}}, {1.0, 0.0, true, {}}, {1.0, 0.5, false, {}},
      {1.0, 1.0, true, {}}, {0.0, 1.0, true, {}},
  };
  const int segments = 32;
  const MeshData m = makeLathe(profile, segments, false);
  expectClosedSolid(m);
  // Rings: bottom pole, rim (bottom side), rim (wall side), middle, rim (wall), rim (top), pole.
  EXPECT_EQ(m.vertexCount(), static_cast<size_t>(2 * segments + 5 * (segments + 1)));
  const double polygon = 0.5 * segments * std::sin(2.0 * kPi / segments);
  EXPECT_NEAR(signedVolume(soup(m)), polygon, 1e-6 * polygon);  // float positions
  // Wall normals are horizontal (the smooth midpoint averages two parallel edges).
  for (size_t i = 0; i < m.positions.size(); ++i) {
    if (m.positions[i].y == 0.5f) {
      EXPECT_NEAR(m.normals[i].y, 0.0, 1e-7);
    }
  }
}

TEST(Lathe, RejectsOpenProfileOffTheAxis) {
  const ProfilePoint profile[] = {{0.5, 0.0, false, {}}, {0.5, 1.0, false, {}}};
  EXPECT_THROW(makeLathe(profile, 16, false), std::logic_error);
}

ArcadeBandParams testBand() {
  ArcadeBandParams a;
  a.xBegin = -4.0;
  a.xEnd = 4.0;
  a.columnX = {-3.0, -1.0, 1.0, 3.0};
  a.archRadius = 0.7;
  a.springY = 3.0;
  a.topY = 4.0;
  a.zCenter = 0.0;
  a.depth = 0.5;
  a.arcSegments = 32;
  return a;
}

TEST(ArcadeBand, ClosedWithArchOpeningsCutOut) {
  const ArcadeBandParams a = testBand();
  const MeshData m = makeArcadeBand(a);
  const int bays = static_cast<int>(a.columnX.size()) - 1;
  // The openings are notches in the band's underside (open below, toward the columns), so the
  // band stays a topological ball.
  expectClosedSolid(m);
  expectUnitNormals(m);
  // Volume: slab minus the half-polygon openings (inscribed, n segments per semicircle).
  const int n = a.arcSegments;
  const double halfPolygon = 0.5 * n * a.archRadius * a.archRadius * std::sin(kPi / n);
  const double expected =
      ((a.xEnd - a.xBegin) * (a.topY - a.springY) - bays * halfPolygon) * a.depth;
  EXPECT_NEAR(signedVolume(soup(m)), expected, 1e-6 * expected);  // float positions
  // Nothing of the band lies inside an opening's circle.
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 p(m.positions[i]);
    for (int b = 0; b < bays; ++b) {
      const double xc = 0.5 * (a.columnX[b] + a.columnX[b + 1]);
      EXPECT_GE(std::hypot(p.x - xc, p.y - a.springY), a.archRadius - 1e-6);
    }
  }
}

TEST(ArcadeBand, RejectsArchWiderThanBay) {
  ArcadeBandParams a = testBand();
  a.archRadius = 1.1;  // half bay is 1.0
  EXPECT_THROW(makeArcadeBand(a), std::invalid_argument);
  a = testBand();
  a.arcSegments = 30;  // not a multiple of 4
  EXPECT_THROW(makeArcadeBand(a), std::invalid_argument);
}

WaterVolumeParams testWater() {
  WaterVolumeParams w;
  w.xMin = -1.0;
  w.xMax = 1.5;
  w.zMin = -0.5;
  w.zMax = 0.75;
  w.bottomY = -1.0;
  w.meanY = -0.1;
  w.cellsX = 50;
  w.cellsZ = 25;
  w.waves = {{0.02, 0.5, 0.3, 0.1}, {0.01, 0.3, 1.9, 2.0}};
  return w;
}

TEST(WaterVolume, ClosedAndMatchesTheHeightField) {
  const WaterVolumeParams w = testWater();
  const MeshData m = makeWaterVolume(w);
  expectClosedSolid(m);
  expectUnitNormals(m);
  // Volume against a fine midpoint-rule integral of h - bottom (piecewise-linear top: O(dx^2)).
  double integral = 0.0;
  const int fine = 1000;
  const double dx = (w.xMax - w.xMin) / fine;
  const double dz = (w.zMax - w.zMin) / fine;
  for (int i = 0; i < fine; ++i) {
    for (int j = 0; j < fine; ++j) {
      const double x = w.xMin + (i + 0.5) * dx;
      const double z = w.zMin + (j + 0.5) * dz;
      integral += (waterHeight(w, x, z) - w.bottomY) * dx * dz;
    }
  }
  EXPECT_NEAR(signedVolume(soup(m)), integral, 1e-3 * integral);
  // Top vertices carry the analytic normal normalize(-h_x, 1, -h_z).
  size_t checked = 0;
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const glm::dvec3 p(m.positions[i]);
    const glm::dvec3 n(m.normals[i]);
    if (n.y > 0.5) {
      ASSERT_NEAR(p.y, waterHeight(w, p.x, p.z), 1e-6);
      const glm::dvec2 g = waterGradient(w, p.x, p.z);
      ASSERT_NEAR(glm::length(n - glm::normalize(glm::dvec3(-g.x, 1.0, -g.y))), 0.0, 1e-6);
      ++checked;
    }
  }
  EXPECT_EQ(checked, static_cast<size_t>((w.cellsX + 1) * (w.cellsZ + 1)));
}

TEST(WaterVolume, GradientMatchesFiniteDifferences) {
  const WaterVolumeParams w = testWater();
  const double eps = 1e-6;
  for (const glm::dvec2 q : {glm::dvec2(0.1, 0.2), glm::dvec2(-0.7, 0.5), glm::dvec2(1.2, -0.3)}) {
    const glm::dvec2 g = waterGradient(w, q.x, q.y);
    const double gx =
        (waterHeight(w, q.x + eps, q.y) - waterHeight(w, q.x - eps, q.y)) / (2.0 * eps);
    const double gz =
        (waterHeight(w, q.x, q.y + eps) - waterHeight(w, q.x, q.y - eps)) / (2.0 * eps);
    EXPECT_NEAR(g.x, gx, 1e-6);
    EXPECT_NEAR(g.y, gz, 1e-6);
  }
}

TEST(WaterVolume, RejectsSurfaceBelowBottom) {
  WaterVolumeParams w = testWater();
  w.meanY = w.bottomY + 0.01;  // amplitudes sum to 0.03
  EXPECT_THROW(makeWaterVolume(w), std::invalid_argument);
}

TEST(Grid, FacesCrossOfItsEdges) {
  const MeshData m = makeGrid({0, 0, 1}, {2, 0, 0}, {0, 0, -1}, 3, 2);
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_EQ(windingMismatches(m.positions, m.normals, m.indices), 0u);
  for (const glm::vec3& n : m.normals)
    EXPECT_EQ(n, glm::vec3(0, 1, 0));
}

TEST(MeshAppend, MirroringTransformKeepsOutwardOrientation) {
  MeshData mirrored;
  mirrored.append(makeBox(glm::dvec3(1.0, 2.0, 3.0)),
                  glm::scale(glm::dmat4(1.0), glm::dvec3(-1.0, 1.0, 1.0)));
  expectClosedSolid(mirrored);
  EXPECT_NEAR(signedVolume(soup(mirrored)), 48.0, 1e-9);
}

TEST(LookRotation, MapsMinusZOntoForwardAndKeepsUp) {
  const glm::dvec3 forward = glm::normalize(glm::dvec3(1.0, -0.5, -2.0));
  const glm::dquat q = lookRotation(forward * 3.0, {0.0, 1.0, 0.0});
  EXPECT_NEAR(glm::length(q), 1.0, 1e-12);
  EXPECT_GE(q.w, 0.0);
  EXPECT_NEAR(glm::length(q * glm::dvec3(0.0, 0.0, -1.0) - forward), 0.0, 1e-12);
  const glm::dvec3 up = q * glm::dvec3(0.0, 1.0, 0.0);
  EXPECT_NEAR(glm::dot(up, forward), 0.0, 1e-12);
  EXPECT_GT(up.y, 0.0);
  // Right-handed: local +X is right of the view.
  EXPECT_NEAR(glm::length(q * glm::dvec3(1.0, 0.0, 0.0) -
                          glm::normalize(glm::cross(forward, glm::dvec3(0.0, 1.0, 0.0)))),
              0.0, 1e-12);
  EXPECT_THROW(lookRotation({0.0, 2.0, 0.0}, {0.0, 1.0, 0.0}), std::logic_error);
}

TEST(LerpIndex, EndpointsAreExact) {
  EXPECT_EQ(lerpIndex(-1.53, 1.53, 0, 192), -1.53);
  EXPECT_EQ(lerpIndex(-1.53, 1.53, 192, 192), 1.53);
  EXPECT_DOUBLE_EQ(lerpIndex(0.0, 1.0, 1, 4), 0.25);
}

}  // namespace
}  // namespace caustics::scenes
