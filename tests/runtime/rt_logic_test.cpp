// Logic of the rt layer that needs no GPU: instance records, transforms, Morton ordering.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>
#include <stdexcept>

#include <glm/gtc/matrix_transform.hpp>

#include "caustics/rt/morton.h"
#include "caustics/rt/tlas.h"
#include "caustics/vk/check.h"

namespace caustics::rt {
namespace {

// The bit fields of AsInstanceRecord land where VkAccelerationStructureInstanceKHR has them (the
// static_asserts in tlas.cpp cover sizes and byte offsets; bit fields need a round trip).
TEST(AsInstanceRecord, BitFieldsMatchVulkan) {
  formats::AsInstanceRecord r{};
  for (int i = 0; i < 12; ++i)
    r.transform[i / 4][i % 4] = float(i) + 0.5f;
  r.instanceCustomIndex = 0xabcdef;
  r.mask = 0x5a;
  r.instanceShaderBindingTableRecordOffset = 0x123456;
  r.flags = 0xc3;
  r.accelerationStructureReference = 0x1122334455667788ull;
  VkAccelerationStructureInstanceKHR v;
  std::memcpy(&v, &r, sizeof(v));
  for (int i = 0; i < 12; ++i)
    EXPECT_EQ(v.transform.matrix[i / 4][i % 4], float(i) + 0.5f);
  EXPECT_EQ(v.instanceCustomIndex, 0xabcdefu);
  EXPECT_EQ(v.mask, 0x5au);
  EXPECT_EQ(v.instanceShaderBindingTableRecordOffset, 0x123456u);
  EXPECT_EQ(v.flags, 0xc3u);
  EXPECT_EQ(v.accelerationStructureReference, 0x1122334455667788ull);
}

TEST(Instances, TransformIsRowMajor3x4) {
  const glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)) *
                      glm::scale(glm::mat4(1.0f), glm::vec3(4, 5, 6));
  float t[3][4];
  toInstanceTransform(m, t);
  const float expected[3][4] = {{4, 0, 0, 1}, {0, 5, 0, 2}, {0, 0, 6, 3}};
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(t[r][c], expected[r][c]) << r << "," << c;
  }
  glm::mat4 projective(1.0f);
  projective[2][3] = -1.0f;
  EXPECT_THROW(toInstanceTransform(projective, t), vk::VulkanError);
}

TEST(Instances, MakeInstanceChecksFieldWidths) {
  const auto r = makeInstance(glm::mat4(1.0f), 0xdead0000, 7, 0x3, 2,
                              VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR);
  EXPECT_EQ(r.instanceCustomIndex, 7u);
  EXPECT_EQ(r.mask, 3u);
  EXPECT_EQ(r.instanceShaderBindingTableRecordOffset, 2u);
  EXPECT_EQ(r.accelerationStructureReference, 0xdead0000u);
  EXPECT_THROW(makeInstance(glm::mat4(1.0f), 1, 1u << 24, 1, 0), vk::VulkanError);
  EXPECT_THROW(makeInstance(glm::mat4(1.0f), 1, 0, 1, 1u << 24), vk::VulkanError);
}

TEST(Morton, CodesInterleaveAxes) {
  EXPECT_EQ(mortonCode({0, 0, 0}), 0u);
  EXPECT_EQ(mortonCode({1, 1, 1}), 0x3fffffffu);
  EXPECT_EQ(mortonCode({1, 0, 0}), 0x24924924u);  // x bits at positions 2, 5, 8, ...
  EXPECT_EQ(mortonCode({0, 1, 0}), 0x12492492u);
  EXPECT_EQ(mortonCode({0, 0, 1}), 0x09249249u);
  EXPECT_EQ(mortonCode({-3, 7, NAN}), mortonCode({0, 1, 0}));  // clamped; NaN -> 0
}

TEST(Morton, OrderIsAStablePermutationAlongTheCurve) {
  const std::vector<glm::vec3> points = {{1, 1, 1}, {0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {0, 1, 0}};
  const auto order = mortonOrder(points);
  EXPECT_EQ(order, (std::vector<uint32_t>{1, 3, 4, 2, 0}));  // z < y < x bit weights
  EXPECT_TRUE(mortonOrder({}).empty());
}

// A shuffled grid of triangles comes back in an order whose consecutive centroids are close:
// the property lavapipe's in-order BVH split needs.
TEST(Morton, SortTrianglesRestoresLocality) {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
  const int n = 32;
  for (int y = 0; y <= n; ++y) {
    for (int x = 0; x <= n; ++x)
      positions.emplace_back(float(x), float(y), 0.0f);
  }
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      const uint32_t i = uint32_t(y * (n + 1) + x);
      indices.insert(indices.end(), {i, i + 1, i + n + 2});
      indices.insert(indices.end(), {i, i + n + 2, i + n + 1});
    }
  }
  // Shuffle the triangles.
  const size_t triangles = indices.size() / 3;
  std::vector<uint32_t> perm(triangles);
  std::iota(perm.begin(), perm.end(), 0u);
  std::shuffle(perm.begin(), perm.end(), std::mt19937(7));
  std::vector<uint32_t> shuffled;
  for (uint32_t t : perm)
    shuffled.insert(shuffled.end(), &indices[3 * t], &indices[3 * t] + 3);

  auto pathLength = [&](const std::vector<uint32_t>& idx) {
    double length = 0;
    glm::vec3 prev(0);
    for (size_t t = 0; t < idx.size() / 3; ++t) {
      const glm::vec3 c =
          (positions[idx[3 * t]] + positions[idx[3 * t + 1]] + positions[idx[3 * t + 2]]) / 3.0f;
      if (t) length += double(glm::length(c - prev));
      prev = c;
    }
    return length;
  };
  std::vector<uint32_t> sorted = shuffled;
  const auto order = mortonSortTriangles(positions, sorted);
  ASSERT_EQ(order.size(), triangles);
  // The permutation maps new triangles to old ones exactly.
  for (size_t k = 0; k < triangles; ++k) {
    for (int j = 0; j < 3; ++j)
      ASSERT_EQ(sorted[3 * k + j], shuffled[3 * order[k] + j]);
  }
  std::vector<uint32_t> check = order;
  std::sort(check.begin(), check.end());
  for (size_t k = 0; k < triangles; ++k)
    ASSERT_EQ(check[k], k);
  // A Z-order walk over a grid is within a small factor of the shortest path (~1 per triangle);
  // a random order averages ~n/2 per step.
  EXPECT_LT(pathLength(sorted), 2.5 * double(triangles));
  EXPECT_GT(pathLength(shuffled), 8.0 * double(triangles));
}

TEST(Morton, SortTrianglesRejectsBadInput) {
  std::vector<glm::vec3> positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  std::vector<uint32_t> bad = {0, 1};
  EXPECT_THROW(mortonSortTriangles(positions, bad), std::invalid_argument);
  std::vector<uint32_t> outOfRange = {0, 1, 3};
  try {
    mortonSortTriangles(positions, outOfRange);
    FAIL() << "must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 0 uses vertex 3 of 3"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace caustics::rt
