// Analytic test meshes for mesh cleanup and Morton ordering.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/bake/scene.h"

namespace caustics::bake::test {

// One face of an axis-aligned cube: outward normal n = u x v.
struct CubeFace {
  glm::vec3 n, u, v;
};
inline const CubeFace kCubeFaces[6] = {
    {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
    {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
    {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
};

// A unit cube centred at the origin, 4 vertices per face (24), outward CCW winding, with per-face
// uvs and, if requested, per-face normals. Face f owns vertices 4f..4f+3 and triangles 2f, 2f+1.
inline Geometry splitCube(bool withNormals) {
  Geometry g;
  const glm::vec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  const float su[4] = {-1, 1, 1, -1};
  const float sv[4] = {-1, -1, 1, 1};
  for (uint32_t f = 0; f < 6; ++f) {
    const CubeFace& face = kCubeFaces[f];
    for (int k = 0; k < 4; ++k) {
      g.positions.push_back(0.5f * (face.n + su[k] * face.u + sv[k] * face.v));
      g.uvs.push_back(uv[k]);
      if (withNormals) g.normals.push_back(face.n);
    }
    const uint32_t b = 4 * f;
    g.indices.insert(g.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
  return g;
}

// The same cube with its 8 corners shared (no uvs, no normals).
inline Geometry sharedCube() {
  Geometry split = splitCube(false);
  Geometry g;
  std::vector<uint32_t> remap;
  for (const glm::vec3& p : split.positions) {
    uint32_t found = static_cast<uint32_t>(g.positions.size());
    for (uint32_t i = 0; i < g.positions.size(); ++i) {
      if (g.positions[i] == p) found = i;
    }
    if (found == g.positions.size()) g.positions.push_back(p);
    remap.push_back(found);
  }
  for (const uint32_t i : split.indices) {
    g.indices.push_back(remap[i]);
  }
  return g;
}

// A UV sphere of radius r: (segments + 1) columns, so the u = 0 and u = 1 columns are duplicated
// along the seam, and each pole is one vertex per segment (distinct uvs). Closed once welded.
inline Geometry uvSphere(uint32_t segments, uint32_t rings, float r = 1.0f) {
  Geometry g;
  for (uint32_t j = 0; j <= rings; ++j) {
    const double theta = std::numbers::pi * j / rings;
    for (uint32_t i = 0; i <= segments; ++i) {
      const double phi = 2.0 * std::numbers::pi * i / segments;
      // Exact seam and poles, so welding is what joins them, not luck.
      const double sp = (j == 0 || j == rings) ? 0.0 : std::sin(theta);
      const double cp = j == 0 ? 1.0 : (j == rings ? -1.0 : std::cos(theta));
      const double cphi = i == segments ? 1.0 : std::cos(phi);
      const double sphi = i == segments ? 0.0 : std::sin(phi);
      g.positions.push_back(
          glm::vec3(static_cast<double>(r) * glm::dvec3(sp * cphi, cp, -sp * sphi)));
      g.uvs.push_back(glm::vec2(float(i) / segments, float(j) / rings));
    }
  }
  const uint32_t row = segments + 1;
  for (uint32_t j = 0; j < rings; ++j) {
    for (uint32_t i = 0; i < segments; ++i) {
      const uint32_t a = j * row + i, b = a + 1, c = a + row, d = c + 1;
      // Outward CCW: y up, phi counter-clockwise seen from +y.
      if (j != 0) g.indices.insert(g.indices.end(), {a, c, b});
      if (j != rings - 1) g.indices.insert(g.indices.end(), {b, c, d});
    }
  }
  return g;
}

// An n x n grid of quads in the z = 0 plane, two triangles each, vertices shared.
inline Geometry grid(uint32_t n) {
  Geometry g;
  for (uint32_t y = 0; y <= n; ++y) {
    for (uint32_t x = 0; x <= n; ++x) {
      g.positions.emplace_back(float(x), float(y), 0.0f);
      g.uvs.emplace_back(float(x) / n, float(y) / n);
    }
  }
  for (uint32_t y = 0; y < n; ++y) {
    for (uint32_t x = 0; x < n; ++x) {
      const uint32_t a = y * (n + 1) + x, b = a + 1, c = a + n + 1, d = c + 1;
      g.indices.insert(g.indices.end(), {a, b, d, a, d, c});
    }
  }
  return g;
}

// A scene with one material (transmission as given, otherwise glTF defaults) and one mesh.
inline Scene sceneWith(std::vector<Geometry> geometries, float transmission = 0.0f,
                       std::string meshName = "Glass") {
  Scene scene;
  scene.gltfPath = "test.gltf";
  Material m;
  m.name = "material";
  m.params.transmission = transmission;
  scene.materials.push_back(m);
  Mesh mesh;
  mesh.name = std::move(meshName);
  mesh.geometries = std::move(geometries);
  scene.meshes.push_back(std::move(mesh));
  return scene;
}

inline glm::dvec3 triangleNormal(const Geometry& g, size_t t) {
  const glm::dvec3 a(g.positions[g.indices[3 * t]]);
  const glm::dvec3 b(g.positions[g.indices[3 * t + 1]]);
  const glm::dvec3 c(g.positions[g.indices[3 * t + 2]]);
  return glm::normalize(glm::cross(b - a, c - a));
}

}  // namespace caustics::bake::test
