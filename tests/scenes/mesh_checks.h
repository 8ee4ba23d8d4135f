// Topology and geometry checks shared by the scene tests: welding by exact position, edge
// manifoldness, orientation, signed volume.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace caustics::scenes::test {

struct TriangleSoup {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
};

struct Topology {
  size_t weldedVertices = 0;
  size_t edges = 0;
  size_t boundaryOrNonManifoldEdges = 0;  // undirected edges not used by exactly two triangles
  size_t misorientedEdges = 0;            // directed edges used twice in the same direction
  size_t degenerateTriangles = 0;         // two corners welded together
  int eulerCharacteristic = 0;            // V - E + F
};

// Welds vertices whose positions are bit-identical, then counts edge uses.
inline Topology analyzeTopology(const TriangleSoup& soup) {
  std::map<std::array<uint32_t, 3>, uint32_t> weld;
  std::vector<uint32_t> remap(soup.positions.size());
  for (size_t i = 0; i < soup.positions.size(); ++i) {
    std::array<uint32_t, 3> key{};
    std::memcpy(key.data(), &soup.positions[i], sizeof(key));
    remap[i] = weld.try_emplace(key, static_cast<uint32_t>(weld.size())).first->second;
  }
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  Topology t;
  t.weldedVertices = weld.size();
  for (size_t k = 0; k + 2 < soup.indices.size(); k += 3) {
    const uint32_t v[3] = {remap[soup.indices[k]], remap[soup.indices[k + 1]],
                           remap[soup.indices[k + 2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      ++t.degenerateTriangles;
      continue;
    }
    for (int e = 0; e < 3; ++e)
      ++directed[{v[e], v[(e + 1) % 3]}];
  }
  std::map<std::pair<uint32_t, uint32_t>, int> undirected;
  for (const auto& [edge, count] : directed) {
    if (count != 1) t.misorientedEdges += static_cast<size_t>(count - 1);
    undirected[{std::min(edge.first, edge.second), std::max(edge.first, edge.second)}] += count;
  }
  t.edges = undirected.size();
  for (const auto& [edge, count] : undirected) {
    if (count != 2) ++t.boundaryOrNonManifoldEdges;
  }
  const size_t faces = soup.indices.size() / 3 - t.degenerateTriangles;
  t.eulerCharacteristic =
      static_cast<int>(t.weldedVertices) - static_cast<int>(t.edges) + static_cast<int>(faces);
  return t;
}

// Divergence theorem: positive for a closed, outward-oriented mesh.
inline double signedVolume(const TriangleSoup& soup) {
  double v = 0.0;
  for (size_t k = 0; k + 2 < soup.indices.size(); k += 3) {
    const glm::dvec3 a(soup.positions[soup.indices[k]]);
    const glm::dvec3 b(soup.positions[soup.indices[k + 1]]);
    const glm::dvec3 c(soup.positions[soup.indices[k + 2]]);
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

// Triangles whose winding disagrees with their vertex normals (geometric normal . mean vertex
// normal <= 0), or whose area is zero.
inline size_t windingMismatches(const std::vector<glm::vec3>& positions,
                                const std::vector<glm::vec3>& normals,
                                const std::vector<uint32_t>& indices) {
  size_t bad = 0;
  for (size_t k = 0; k + 2 < indices.size(); k += 3) {
    const glm::dvec3 a(positions[indices[k]]);
    const glm::dvec3 b(positions[indices[k + 1]]);
    const glm::dvec3 c(positions[indices[k + 2]]);
    const glm::dvec3 g = glm::cross(b - a, c - a);
    const glm::dvec3 n = glm::dvec3(normals[indices[k]]) + glm::dvec3(normals[indices[k + 1]]) +
                         glm::dvec3(normals[indices[k + 2]]);
    if (!(glm::dot(g, n) > 0.0)) ++bad;
  }
  return bad;
}

}  // namespace caustics::scenes::test
