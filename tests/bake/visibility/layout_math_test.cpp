// The geometry behind fitLayouts: hulls, minimal rectangles, cones, pyramids, solid angles.
#include "layout_math.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <glm/ext/matrix_clip_space.hpp>

namespace caustics::bake::detail {
namespace {

constexpr double kPi = std::numbers::pi;

// Deterministic pseudo-random numbers in [0, 1) (a 64-bit LCG's high bits).
struct Lcg {
  uint64_t state = 12345;
  double next() {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(state >> 11) * 0x1p-53;
  }
};

TEST(LayoutMath, RectangleSolidAngleOfACubeFaceIsASixthOfTheSphere) {
  EXPECT_NEAR(rectangleSolidAngle(-1, 1, -1, 1), 4.0 * kPi / 6.0, 1e-12);
  // Additive over a split, and small rectangles tend to their area.
  EXPECT_NEAR(rectangleSolidAngle(-1, 0.3, -1, 1) + rectangleSolidAngle(0.3, 1, -1, 1),
              4.0 * kPi / 6.0, 1e-12);
  EXPECT_NEAR(rectangleSolidAngle(-1e-3, 1e-3, -1e-3, 1e-3), 4e-6, 1e-11);
}

TEST(LayoutMath, HullContainsEveryPointCounterClockwise) {
  Lcg rng;
  std::vector<glm::dvec2> points;
  for (int i = 0; i < 5000; ++i) {
    const double r = std::sqrt(rng.next()), a = 2.0 * kPi * rng.next();
    points.emplace_back(3.0 * r * std::cos(a), r * std::sin(a));
  }
  const std::vector<glm::dvec2> hull = convexHull(points);
  ASSERT_GE(hull.size(), 3u);
  for (size_t i = 0; i < hull.size(); ++i) {
    const glm::dvec2 a = hull[i], b = hull[(i + 1) % hull.size()];
    for (const glm::dvec2& p : points) {
      const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
      ASSERT_GE(cross, -1e-12) << "point outside hull edge " << i;
    }
  }
}

TEST(LayoutMath, MinAreaRectRecoversARotatedRectangle) {
  Lcg rng;
  const double angle = 0.4, w = 3.0, h = 0.5;
  const glm::dvec2 ex(std::cos(angle), std::sin(angle)), ey(-ex.y, ex.x), c(1.0, -2.0);
  std::vector<glm::dvec2> points;
  for (double sx : {-0.5, 0.5}) {
    for (double sy : {-0.5, 0.5})
      points.push_back(c + sx * w * ex + sy * h * ey);
  }
  for (int i = 0; i < 1000; ++i) {
    points.push_back(c + (rng.next() - 0.5) * w * ex + (rng.next() - 0.5) * h * ey);
  }
  const OrientedRect r = minAreaRect(points);
  EXPECT_NEAR(r.angle, angle, 1e-9);
  EXPECT_NEAR(r.x1 - r.x0, w, 1e-9);
  EXPECT_NEAR(r.y1 - r.y0, h, 1e-9);
  // An axis-aligned square keeps the unrolled frame (angle 0, not 90 degrees).
  const OrientedRect square = minAreaRect({{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0.5}});
  EXPECT_EQ(square.angle, 0.0);
  EXPECT_DOUBLE_EQ(square.x1 - square.x0, 1.0);
  // Collinear points: the axis-aligned box.
  const OrientedRect line = minAreaRect({{0, 0}, {1, 1}, {2, 2}});
  EXPECT_EQ(line.angle, 0.0);
  EXPECT_DOUBLE_EQ(line.x1, 2.0);
}

TEST(LayoutMath, BoundingConeOfACircleAndOfAnOutlier) {
  // Directions on a circle 30 degrees around an axis: the cone is that circle.
  const glm::dvec3 axis = glm::normalize(glm::dvec3(1, 2, 3));
  const glm::dvec3 t = glm::normalize(glm::cross(axis, glm::dvec3(0, 0, 1)));
  const glm::dvec3 b = glm::cross(axis, t);
  std::vector<glm::dvec3> dirs;
  const double theta = 30.0 * kPi / 180.0;
  for (int i = 0; i < 64; ++i) {
    const double a = 2.0 * kPi * i / 64;
    dirs.push_back(std::cos(theta) * axis + std::sin(theta) * (std::cos(a) * t + std::sin(a) * b));
  }
  Cone cone = boundingCone(dirs);
  EXPECT_NEAR(cone.halfAngle, theta, 1e-9);
  EXPECT_NEAR(glm::dot(cone.axis, axis), 1.0, 1e-9);
  // A tight cluster plus one direction 100 degrees away: the mean axis needs ~100 degrees, the
  // minimal cone ~50.
  dirs.assign(200, glm::dvec3(0, 0, -1));
  dirs.push_back(glm::dvec3(std::sin(100.0 * kPi / 180.0), 0.0, -std::cos(100.0 * kPi / 180.0)));
  cone = boundingCone(dirs);
  EXPECT_LT(cone.halfAngle, 52.0 * kPi / 180.0);
  for (const glm::dvec3& d : dirs)
    EXPECT_GE(glm::dot(d, cone.axis), std::cos(cone.halfAngle) - 1e-12);
}

TEST(LayoutMath, CubeTilesPartitionATriangle) {
  // Clipped to every tile, a triangle's pieces lie in their tiles and add up to its area.
  for (uint32_t n : {1u, 3u}) {
    const DirectionRegions regions =
        DirectionRegions::cubeTiles({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, n);
    EXPECT_EQ(regions.size(), 6u * n * n);
    const glm::dvec3 a(3, -1, 0.5), b(-2, 2, 1), c(-1, -3, -2);
    double area = 0.0;
    regions.clipTriangle(a, b, c, [&](int r, const std::vector<glm::dvec3>& poly) {
      ASSERT_GE(poly.size(), 3u);
      for (size_t i = 1; i + 1 < poly.size(); ++i) {
        area += 0.5 * glm::length(glm::cross(poly[i] - poly[0], poly[i + 1] - poly[0]));
      }
      for (const glm::dvec3& q : poly) {
        // On the boundary within rounding: nudge toward the tile's centre before testing.
        const glm::dvec3 centre = regions.region(static_cast<size_t>(r)).centerDirection();
        EXPECT_TRUE(regions.region(static_cast<size_t>(r)).contains(q + 1e-9 * centre));
      }
    });
    EXPECT_NEAR(area, 0.5 * glm::length(glm::cross(b - a, c - a)), 1e-9);
    EXPECT_EQ(regions.classify({0, 0, 0}), -1);
    const int r = regions.classify({0.1, -0.2, 5});
    ASSERT_GE(r, 0);
    EXPECT_TRUE(regions.region(static_cast<size_t>(r)).contains({0.1, -0.2, 5}));
  }
}

TEST(LayoutMath, ProjectionsMatchGlm) {
  const glm::dmat4 p = perspectiveZO(-0.2, 0.5, -0.1, 0.3, 0.5, 20.0);
  const glm::dmat4 gp = glm::frustumRH_ZO(-0.1, 0.25, -0.05, 0.15, 0.5, 20.0);
  const glm::dmat4 o = orthographicZO(-1, 2, -3, 4, 0.5, 9);
  const glm::dmat4 go = glm::orthoRH_ZO(-1.0, 2.0, -3.0, 4.0, 0.5, 9.0);
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      EXPECT_NEAR(p[c][r], gp[c][r], 1e-12);
      EXPECT_NEAR(o[c][r], go[c][r], 1e-12);
    }
  }
  // View matrices are rigid and right-handed, looking down -z.
  const Frame f = rollFrame(frameLookingAlong({1, -2, 0.5}), 0.3);
  EXPECT_NEAR(glm::dot(glm::cross(f.right, f.up), -f.forward), 1.0, 1e-12);
  const glm::dmat4 v = viewMatrix({1, 2, 3}, f);
  const glm::dvec4 ahead = v * glm::dvec4(glm::dvec3(1, 2, 3) + 2.0 * f.forward, 1.0);
  EXPECT_NEAR(ahead.z, -2.0, 1e-12);
  EXPECT_NEAR(ahead.x, 0.0, 1e-12);
}

}  // namespace
}  // namespace caustics::bake::detail
