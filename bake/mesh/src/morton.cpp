#include "caustics/bake/morton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "caustics/bake/error.h"

namespace caustics::bake {
namespace {

// Spreads the low 21 bits of v so that bit i lands on bit 3i (shift-and-mask, 5 steps).
uint64_t spreadBits3(uint32_t v) {
  uint64_t x = v & 0x1fffffu;
  x = (x | x << 32) & 0x1f00000000ffffull;
  x = (x | x << 16) & 0x1f0000ff0000ffull;
  x = (x | x << 8) & 0x100f00f00f00f00full;
  x = (x | x << 4) & 0x10c30c30c30c30c3ull;
  x = (x | x << 2) & 0x1249249249249249ull;
  return x;
}

std::string describe(const Mesh& mesh, size_t meshIndex, size_t geometryIndex) {
  return "mesh '" + mesh.name + "' (mesh " + std::to_string(meshIndex) + "), geometry " +
         std::to_string(geometryIndex);
}

void validate(const Geometry& g, const std::filesystem::path& file, const std::string& object) {
  if (g.indices.size() % 3 != 0) {
    throw BakeError(file, object,
                    "index count " + std::to_string(g.indices.size()) + " is not a multiple of 3");
  }
  if (g.indices.size() / 3 >= std::numeric_limits<uint32_t>::max() ||
      g.positions.size() >= std::numeric_limits<uint32_t>::max()) {
    throw BakeError(file, object, "more elements than 32-bit indices can address");
  }
  if ((!g.normals.empty() && g.normals.size() != g.positions.size()) ||
      (!g.uvs.empty() && g.uvs.size() != g.positions.size())) {
    throw BakeError(file, object,
                    std::to_string(g.normals.size()) + " normals and " +
                        std::to_string(g.uvs.size()) + " uvs for " +
                        std::to_string(g.positions.size()) + " positions (need 0 or one each)");
  }
  for (size_t i = 0; i < g.indices.size(); ++i) {
    const uint32_t v = g.indices[i];
    if (v >= g.positions.size()) {
      throw BakeError(file, object,
                      "index " + std::to_string(i) + " is " + std::to_string(v) +
                          ", but there are " + std::to_string(g.positions.size()) + " vertices");
    }
    const glm::vec3& p = g.positions[v];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
      throw BakeError(file, object, "vertex " + std::to_string(v) + " has a non-finite position");
    }
  }
}

template <typename T>
std::vector<T> permuted(const std::vector<T>& values, const std::vector<uint32_t>& newToOld) {
  std::vector<T> out;
  if (values.empty()) return out;
  out.reserve(newToOld.size());
  for (const uint32_t old : newToOld) {
    out.push_back(values[old]);
  }
  return out;
}

void sortGeometry(Geometry& g) {
  const size_t triangleCount = g.indices.size() / 3;
  std::vector<glm::dvec3> centroids(triangleCount);
  glm::dvec3 lo(std::numeric_limits<double>::max());
  glm::dvec3 hi(std::numeric_limits<double>::lowest());
  for (size_t t = 0; t < triangleCount; ++t) {
    const glm::dvec3 c =
        (glm::dvec3(g.positions[g.indices[3 * t]]) + glm::dvec3(g.positions[g.indices[3 * t + 1]]) +
         glm::dvec3(g.positions[g.indices[3 * t + 2]])) /
        3.0;
    centroids[t] = c;
    lo = glm::min(lo, c);
    hi = glm::max(hi, c);
  }

  // (code, input index) pairs: sorting them is a stable sort by code.
  std::vector<std::pair<uint64_t, uint32_t>> order(triangleCount);
  const double extent = triangleCount > 0 ? std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}) : 0;
  constexpr double kCells = 2097152.0;  // 2^21 per axis
  const double scale = extent > 0.0 ? kCells / extent : 0.0;
  for (size_t t = 0; t < triangleCount; ++t) {
    uint32_t q[3];
    for (int a = 0; a < 3; ++a) {
      q[a] = static_cast<uint32_t>(std::clamp((centroids[t][a] - lo[a]) * scale, 0.0, kCells - 1));
    }
    order[t] = {mortonEncode63(q[0], q[1], q[2]), static_cast<uint32_t>(t)};
  }
  std::sort(order.begin(), order.end());

  // First-use vertex order along the sorted triangles; unused vertices go last.
  std::vector<uint32_t> oldToNew(g.positions.size(), std::numeric_limits<uint32_t>::max());
  std::vector<uint32_t> newToOld;
  newToOld.reserve(g.positions.size());
  std::vector<uint32_t> indices;
  indices.reserve(g.indices.size());
  for (const auto& [code, t] : order) {
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t old = g.indices[3 * size_t{t} + k];
      if (oldToNew[old] == std::numeric_limits<uint32_t>::max()) {
        oldToNew[old] = static_cast<uint32_t>(newToOld.size());
        newToOld.push_back(old);
      }
      indices.push_back(oldToNew[old]);
    }
  }
  for (size_t v = 0; v < g.positions.size(); ++v) {
    if (oldToNew[v] == std::numeric_limits<uint32_t>::max()) {
      newToOld.push_back(static_cast<uint32_t>(v));
    }
  }
  g.positions = permuted(g.positions, newToOld);
  g.normals = permuted(g.normals, newToOld);
  g.uvs = permuted(g.uvs, newToOld);
  g.indices = std::move(indices);
}

}  // namespace

uint64_t mortonEncode63(uint32_t x, uint32_t y, uint32_t z) {
  return spreadBits3(x) | spreadBits3(y) << 1 | spreadBits3(z) << 2;
}

void mortonSortTriangles(Scene& scene) {
  // Validate everything first: a BakeError leaves the scene unchanged.
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    for (size_t gi = 0; gi < scene.meshes[m].geometries.size(); ++gi) {
      validate(scene.meshes[m].geometries[gi], scene.gltfPath, describe(scene.meshes[m], m, gi));
    }
  }
  for (Mesh& mesh : scene.meshes) {
    for (Geometry& g : mesh.geometries) {
      sortGeometry(g);
    }
  }
}

}  // namespace caustics::bake
