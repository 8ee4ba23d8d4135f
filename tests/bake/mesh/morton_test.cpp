#include "caustics/bake/morton.h"

#include <algorithm>
#include <array>
#include <random>

#include <gtest/gtest.h>

#include "caustics/bake/error.h"
#include "test_meshes.h"

namespace caustics::bake {
namespace {

using Triangle = std::array<float, 9>;

// The triangle set as a sorted list of position triples (corner order kept: winding matters).
std::vector<Triangle> triangleMultiset(const Geometry& g) {
  std::vector<Triangle> out;
  for (size_t t = 0; t < g.indices.size() / 3; ++t) {
    Triangle tri;
    for (size_t k = 0; k < 3; ++k) {
      const glm::vec3 p = g.positions[g.indices[3 * t + k]];
      tri[3 * k] = p.x;
      tri[3 * k + 1] = p.y;
      tri[3 * k + 2] = p.z;
    }
    out.push_back(tri);
  }
  std::sort(out.begin(), out.end());
  return out;
}

double meanConsecutiveCentroidDistance(const Geometry& g) {
  const auto centroid = [&](size_t t) {
    return (g.positions[g.indices[3 * t]] + g.positions[g.indices[3 * t + 1]] +
            g.positions[g.indices[3 * t + 2]]) /
           3.0f;
  };
  double sum = 0.0;
  const size_t n = g.indices.size() / 3;
  for (size_t t = 1; t < n; ++t) {
    sum += static_cast<double>(glm::length(centroid(t) - centroid(t - 1)));
  }
  return sum / static_cast<double>(n - 1);
}

// Shuffles triangles (Fisher-Yates with our own index draw: reproducible across standard
// libraries) and vertices.
Geometry shuffledGrid(uint32_t n, uint32_t seed) {
  Geometry g = test::grid(n);
  std::mt19937 rng(seed);
  const auto draw = [&](size_t bound) { return static_cast<size_t>(rng() % bound); };
  const size_t triangles = g.indices.size() / 3;
  for (size_t t = triangles - 1; t > 0; --t) {
    const size_t other = draw(t + 1);
    for (size_t k = 0; k < 3; ++k) {
      std::swap(g.indices[3 * t + k], g.indices[3 * other + k]);
    }
  }
  std::vector<uint32_t> perm(g.positions.size());
  for (uint32_t i = 0; i < perm.size(); ++i) {
    perm[i] = i;
  }
  for (size_t i = perm.size() - 1; i > 0; --i) {
    std::swap(perm[i], perm[draw(i + 1)]);
  }
  Geometry out = g;
  for (size_t v = 0; v < perm.size(); ++v) {
    out.positions[perm[v]] = g.positions[v];
    out.uvs[perm[v]] = g.uvs[v];
  }
  for (uint32_t& i : out.indices) {
    i = perm[i];
  }
  return out;
}

TEST(Morton, EncodeInterleavesBits) {
  EXPECT_EQ(mortonEncode63(1, 0, 0), 1u);
  EXPECT_EQ(mortonEncode63(0, 1, 0), 2u);
  EXPECT_EQ(mortonEncode63(0, 0, 1), 4u);
  EXPECT_EQ(mortonEncode63(2, 0, 0), 8u);
  EXPECT_EQ(mortonEncode63(0b101, 0b011, 0b110), 0b101'110'011u);  // bits z y x per level
  EXPECT_EQ(mortonEncode63(0x1fffff, 0x1fffff, 0x1fffff), (uint64_t{1} << 63) - 1);
  EXPECT_EQ(mortonEncode63(1u << 20, 0, 0), uint64_t{1} << 60);
  // Only 21 bits per axis take part.
  EXPECT_EQ(mortonEncode63(1u << 21, 1u << 22, 0xffe00000u), 0u);
}

TEST(Morton, SortMakesTrianglesCoherentAndKeepsTheSet) {
  Scene scene = test::sceneWith({shuffledGrid(64, 7)});
  const Geometry before = scene.meshes[0].geometries[0];
  const double shuffledDistance = meanConsecutiveCentroidDistance(before);
  mortonSortTriangles(scene);
  const Geometry& after = scene.meshes[0].geometries[0];
  const double sortedDistance = meanConsecutiveCentroidDistance(after);
  // Random order on a 64 x 64 grid: ~0.52 * 64 ≈ 33 apart. Z-order: mostly adjacent cells.
  EXPECT_GT(shuffledDistance, 20.0);
  EXPECT_LT(sortedDistance, 2.0);
  EXPECT_LT(sortedDistance, shuffledDistance / 15.0);

  EXPECT_EQ(triangleMultiset(after), triangleMultiset(before));
  ASSERT_EQ(after.positions.size(), before.positions.size());
  ASSERT_EQ(after.uvs.size(), before.uvs.size());
  // uvs travel with their positions (the grid's uv is position / n).
  for (size_t v = 0; v < after.positions.size(); ++v) {
    EXPECT_EQ(after.uvs[v], glm::vec2(after.positions[v].x / 64, after.positions[v].y / 64));
  }
  // First-use vertex order: each index is at most one past the largest seen so far.
  uint32_t next = 0;
  for (const uint32_t i : after.indices) {
    ASSERT_LE(i, next);
    if (i == next) ++next;
  }
  EXPECT_EQ(next, after.positions.size());
}

TEST(Morton, SortIsDeterministicAndIdempotent) {
  Scene a = test::sceneWith({shuffledGrid(32, 1), test::uvSphere(16, 8)});
  Scene b = a;
  mortonSortTriangles(a);
  mortonSortTriangles(b);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.meshes[0].geometries[i].indices, b.meshes[0].geometries[i].indices);
    EXPECT_EQ(a.meshes[0].geometries[i].positions, b.meshes[0].geometries[i].positions);
  }
  Scene again = a;
  mortonSortTriangles(again);
  EXPECT_EQ(again.meshes[0].geometries[0].indices, a.meshes[0].geometries[0].indices);
  EXPECT_EQ(again.meshes[0].geometries[0].positions, a.meshes[0].geometries[0].positions);
}

TEST(Morton, UnusedVerticesMoveToTheEndAndEmptyGeometriesPass) {
  Geometry g;
  g.positions = {{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  g.normals = {{1, 0, 0}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  g.indices = {1, 2, 3};
  Scene scene = test::sceneWith({g, Geometry{}});
  mortonSortTriangles(scene);
  const Geometry& out = scene.meshes[0].geometries[0];
  EXPECT_EQ(out.indices, (std::vector<uint32_t>{0, 1, 2}));
  ASSERT_EQ(out.positions.size(), 4u);
  EXPECT_EQ(out.positions[3], glm::vec3(9, 9, 9));
  EXPECT_EQ(out.normals[3], glm::vec3(1, 0, 0));
  EXPECT_TRUE(scene.meshes[0].geometries[1].indices.empty());
}

TEST(Morton, MalformedGeometryThrowsAndChangesNothing) {
  Geometry bad = test::grid(2);
  bad.indices.back() = 1000;
  Scene scene = test::sceneWith({shuffledGrid(4, 3), bad});
  const Geometry before = scene.meshes[0].geometries[0];
  try {
    mortonSortTriangles(scene);
    ADD_FAILURE() << "no error for an index out of range";
  } catch (const BakeError& e) {
    EXPECT_NE(std::string(e.what()).find("mesh 'Glass' (mesh 0), geometry 1"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("is 1000"), std::string::npos) << e.what();
  }
  EXPECT_EQ(scene.meshes[0].geometries[0].indices, before.indices);
}

}  // namespace
}  // namespace caustics::bake
