// Small scenes built directly in the bake IR for the visibility and layout tests.
#pragma once

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "caustics/bake/emitters.h"
#include "caustics/bake/scene.h"

namespace caustics::bake::test {

using formats::MaterialClass;

inline uint32_t addMaterial(Scene& s, const std::string& name, MaterialClass cls) {
  Material m;
  m.name = name;
  m.cls = cls;
  s.materials.push_back(m);
  return static_cast<uint32_t>(s.materials.size() - 1);
}

// An n x n grid over the unit square [-0.5, 0.5]^2 of the XY plane, normal +z.
inline Geometry gridGeometry(uint32_t material, uint32_t n = 1) {
  Geometry g;
  g.material = material;
  for (uint32_t j = 0; j <= n; ++j) {
    for (uint32_t i = 0; i <= n; ++i) {
      g.positions.emplace_back(-0.5f + static_cast<float>(i) / static_cast<float>(n),
                               -0.5f + static_cast<float>(j) / static_cast<float>(n), 0.0f);
    }
  }
  for (uint32_t j = 0; j < n; ++j) {
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      g.indices.insert(g.indices.end(), {a, b, d, a, d, c});
    }
  }
  return g;
}

// A closed UV sphere at the origin.
inline Geometry sphereGeometry(uint32_t material, float radius, uint32_t rings = 32,
                               uint32_t segments = 64) {
  Geometry g;
  g.material = material;
  const double pi = std::numbers::pi;
  const double rad = static_cast<double>(radius);
  g.positions.emplace_back(0.0f, radius, 0.0f);
  for (uint32_t r = 1; r < rings; ++r) {
    const double theta = pi * r / rings;
    for (uint32_t s = 0; s < segments; ++s) {
      const double phi = 2.0 * pi * s / segments;
      g.positions.emplace_back(static_cast<float>(rad * std::sin(theta) * std::cos(phi)),
                               static_cast<float>(rad * std::cos(theta)),
                               static_cast<float>(rad * std::sin(theta) * std::sin(phi)));
    }
  }
  g.positions.emplace_back(0.0f, -radius, 0.0f);
  const uint32_t south = static_cast<uint32_t>(g.positions.size() - 1);
  auto ring = [&](uint32_t r, uint32_t s) { return 1 + (r - 1) * segments + s % segments; };
  for (uint32_t s = 0; s < segments; ++s) {
    g.indices.insert(g.indices.end(), {0, ring(1, s + 1), ring(1, s)});
    g.indices.insert(g.indices.end(), {south, ring(rings - 1, s), ring(rings - 1, s + 1)});
  }
  for (uint32_t r = 1; r + 1 < rings; ++r) {
    for (uint32_t s = 0; s < segments; ++s) {
      const uint32_t a = ring(r, s), b = ring(r, s + 1), c = ring(r + 1, s), d = ring(r + 1, s + 1);
      g.indices.insert(g.indices.end(), {a, b, d, a, d, c});
    }
  }
  return g;
}

// A disc of the given radius in the XY plane at the origin, normal +z (a fan).
inline Geometry discGeometry(uint32_t material, float radius, uint32_t segments = 256) {
  Geometry g;
  g.material = material;
  g.positions.emplace_back(0.0f, 0.0f, 0.0f);
  for (uint32_t s = 0; s < segments; ++s) {
    const double phi = 2.0 * std::numbers::pi * s / segments;
    const double rad = static_cast<double>(radius);
    g.positions.emplace_back(static_cast<float>(rad * std::cos(phi)),
                             static_cast<float>(rad * std::sin(phi)), 0.0f);
  }
  for (uint32_t s = 0; s < segments; ++s) {
    g.indices.insert(g.indices.end(), {0, 1 + s, 1 + (s + 1) % segments});
  }
  return g;
}

inline uint32_t addMesh(Scene& s, const std::string& name, Geometry g) {
  Mesh m;
  m.name = name;
  m.geometries.push_back(std::move(g));
  s.meshes.push_back(std::move(m));
  return static_cast<uint32_t>(s.meshes.size() - 1);
}

inline uint32_t addInstance(Scene& s, const std::string& name, uint32_t mesh,
                            const glm::mat4& transform = glm::mat4(1.0f)) {
  s.instances.push_back({name, mesh, transform});
  return static_cast<uint32_t>(s.instances.size() - 1);
}

// Maps the unit square of the XY plane (normal +z) to a width x height rectangle centred at
// `centre` whose normal is `normal`.
inline glm::mat4 placeRect(glm::vec3 centre, glm::vec3 normal, float width, float height) {
  const glm::vec3 n = glm::normalize(normal);
  const glm::vec3 helper = std::abs(n.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 t = glm::normalize(glm::cross(helper, n));
  const glm::vec3 b = glm::cross(n, t);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(t * width, 0.0f);
  m[1] = glm::vec4(b * height, 0.0f);
  m[2] = glm::vec4(n, 0.0f);
  m[3] = glm::vec4(centre, 1.0f);
  return m;
}

// A rectangle instance (shares one unit-square mesh per material).
inline uint32_t addRect(Scene& s, const std::string& name, uint32_t material, glm::vec3 centre,
                        glm::vec3 normal, float width, float height, uint32_t grid = 1) {
  const uint32_t mesh = addMesh(s, name + "_mesh", gridGeometry(material, grid));
  return addInstance(s, name, mesh, placeRect(centre, normal, width, height));
}

inline Light pointLight(const std::string& name, glm::vec3 position, float intensity = 10.0f) {
  Light l;
  l.name = name;
  l.type = formats::LightType::Point;
  l.position = position;
  l.intensity = intensity;
  return l;
}

inline Light spotLight(const std::string& name, glm::vec3 position, glm::vec3 direction,
                       float outer, float inner = 0.0f, float intensity = 10.0f) {
  Light l = pointLight(name, position, intensity);
  l.type = formats::LightType::Spot;
  l.direction = direction;
  l.outerConeAngle = outer;
  l.innerConeAngle = inner;
  return l;
}

inline Light directionalLight(const std::string& name, glm::vec3 direction,
                              float intensity = 10.0f) {
  Light l;
  l.name = name;
  l.type = formats::LightType::Directional;
  l.direction = direction;
  l.intensity = intensity;
  return l;
}

// A glass sphere of radius 1 at the origin (instance 0) and an emissive 0.5 x 0.25 panel
// (instance 1) centred at (0, 0, 5) whose front face looks along `normal`, made an area light the
// way the baker does (addAreaLights). Radiance (1, 0.5, 0.25) * 4.
inline Scene panelAndGlassSphere(glm::vec3 normal, bool doubleSided) {
  Scene s;
  s.gltfPath = "area.gltf";
  const uint32_t glass = addMaterial(s, "glass", MaterialClass::Specular);
  const uint32_t panel = addMaterial(s, "panel", MaterialClass::Diffuse);
  s.materials[panel].params.emissive = {1.0f, 0.5f, 0.25f};
  s.materials[panel].params.emissiveStrength = 4.0f;
  s.materials[panel].params.doubleSided = doubleSided;
  addInstance(s, "ball", addMesh(s, "ball", sphereGeometry(glass, 1.0f)));
  addRect(s, "panel", panel, {0, 0, 5}, normal, 0.5f, 0.25f);
  addAreaLights(s);
  return s;
}

}  // namespace caustics::bake::test
