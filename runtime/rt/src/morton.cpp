#include "caustics/rt/morton.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace caustics::rt {

namespace {

// Spreads the low 10 bits of v so that two zero bits separate consecutive bits.
uint32_t spreadBits(uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

uint32_t quantize(float x) {
  if (!(x > 0.0f)) return 0;  // also NaN
  if (x >= 1.0f) return 1023;
  return static_cast<uint32_t>(x * 1023.0f + 0.5f);
}

}  // namespace

uint32_t mortonCode(const glm::vec3& p) {
  return (spreadBits(quantize(p.x)) << 2) | (spreadBits(quantize(p.y)) << 1) |
         spreadBits(quantize(p.z));
}

std::vector<uint32_t> mortonOrder(std::span<const glm::vec3> points) {
  std::vector<uint32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0u);
  if (points.empty()) return order;
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const glm::vec3& p : points) {
    for (int a = 0; a < 3; ++a) {
      if (std::isfinite(p[a])) {
        lo[a] = std::min(lo[a], p[a]);
        hi[a] = std::max(hi[a], p[a]);
      }
    }
  }
  glm::vec3 scale(0.0f);
  for (int a = 0; a < 3; ++a) {
    if (!(hi[a] > lo[a])) {
      lo[a] = 0.0f;  // flat or empty axis: every point maps to 0
      continue;
    }
    scale[a] = 1.0f / (hi[a] - lo[a]);
  }
  std::vector<uint32_t> codes(points.size());
  for (size_t i = 0; i < points.size(); ++i)
    codes[i] = mortonCode((points[i] - lo) * scale);
  std::stable_sort(order.begin(), order.end(),
                   [&codes](uint32_t a, uint32_t b) { return codes[a] < codes[b]; });
  return order;
}

std::vector<uint32_t> mortonSortTriangles(std::span<const glm::vec3> positions,
                                          std::span<uint32_t> indices) {
  if (indices.size() % 3 != 0) {
    throw std::invalid_argument("mortonSortTriangles: " + std::to_string(indices.size()) +
                                " indices is not a multiple of 3");
  }
  const size_t triangles = indices.size() / 3;
  std::vector<glm::vec3> centroids(triangles);
  for (size_t t = 0; t < triangles; ++t) {
    glm::vec3 c(0.0f);
    for (int k = 0; k < 3; ++k) {
      const uint32_t i = indices[3 * t + k];
      if (i >= positions.size()) {
        throw std::invalid_argument("mortonSortTriangles: triangle " + std::to_string(t) +
                                    " uses vertex " + std::to_string(i) + " of " +
                                    std::to_string(positions.size()));
      }
      c += positions[i];
    }
    centroids[t] = c / 3.0f;
  }
  std::vector<uint32_t> order = mortonOrder(centroids);
  std::vector<uint32_t> sorted(indices.size());
  for (size_t k = 0; k < triangles; ++k) {
    for (int j = 0; j < 3; ++j)
      sorted[3 * k + j] = indices[3 * size_t(order[k]) + j];
  }
  std::copy(sorted.begin(), sorted.end(), indices.begin());
  return order;
}

}  // namespace caustics::rt
