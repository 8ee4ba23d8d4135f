// Reading the generated glTF back (tinygltf) for the structural tests: typed accessor reads, node
// transforms, lights and cameras in world space, and a brute-force ray caster over all triangles.
#pragma once

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <tiny_gltf.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace caustics::scenes::test {

inline tinygltf::Model loadGltf(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err;
  std::string warn;
  if (!loader.LoadASCIIFromFile(&model, &err, &warn, path.string())) {
    throw std::runtime_error("cannot load '" + path.string() + "': " + err);
  }
  if (!warn.empty())
    throw std::runtime_error("'" + path.string() + "' loads with warnings: " + warn);
  return model;
}

template <typename T>
std::vector<T> readAccessor(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(static_cast<size_t>(index));
  const tinygltf::BufferView& v = m.bufferViews.at(static_cast<size_t>(a.bufferView));
  const tinygltf::Buffer& b = m.buffers.at(static_cast<size_t>(v.buffer));
  const size_t offset = v.byteOffset + a.byteOffset;
  if (v.byteStride != 0 && v.byteStride != sizeof(T)) throw std::runtime_error("strided accessor");
  if (offset + a.count * sizeof(T) > b.data.size() || a.count * sizeof(T) > v.byteLength) {
    throw std::runtime_error("accessor " + std::to_string(index) + " exceeds its buffer");
  }
  std::vector<T> out(a.count);
  std::memcpy(out.data(), b.data.data() + offset, a.count * sizeof(T));
  return out;
}

inline glm::dmat4 nodeMatrix(const tinygltf::Node& n) {
  glm::dmat4 t(1.0);
  if (n.translation.size() == 3)
    t[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  glm::dmat4 r(1.0);
  if (n.rotation.size() == 4) {
    r = glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  }
  glm::dmat4 s(1.0);
  if (n.scale.size() == 3) {
    s[0][0] = n.scale[0];
    s[1][1] = n.scale[1];
    s[2][2] = n.scale[2];
  }
  return t * r * s;
}

// A light with its node's world transform applied (the generator's nodes are all roots).
struct WorldLight {
  std::string name;
  std::string type;
  double intensity = 0.0;
  glm::dvec3 position{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};  // where the light travels
  double innerCone = 0.0;
  double outerCone = 0.0;
};

inline std::vector<WorldLight> worldLights(const tinygltf::Model& m) {
  std::vector<WorldLight> out;
  for (const tinygltf::Node& node : m.nodes) {
    const auto it = node.extensions.find("KHR_lights_punctual");
    if (it == node.extensions.end()) continue;
    const int index = it->second.Get("light").GetNumberAsInt();
    const tinygltf::Light& l = m.lights.at(static_cast<size_t>(index));
    const glm::dmat4 x = nodeMatrix(node);
    WorldLight w;
    w.name = l.name;
    w.type = l.type;
    w.intensity = l.intensity;
    w.position = glm::dvec3(x[3]);
    w.direction = glm::normalize(glm::dvec3(x * glm::dvec4(0.0, 0.0, -1.0, 0.0)));
    w.innerCone = l.spot.innerConeAngle;
    w.outerCone = l.spot.outerConeAngle;
    out.push_back(w);
  }
  return out;
}

// Every triangle of every mesh node in world space, with its mesh node and material.
struct WorldTriangle {
  glm::dvec3 a, b, c;
  int node = -1;
  int material = -1;
};

inline std::vector<WorldTriangle> worldTriangles(const tinygltf::Model& m) {
  std::vector<WorldTriangle> out;
  for (size_t ni = 0; ni < m.nodes.size(); ++ni) {
    const tinygltf::Node& node = m.nodes[ni];
    if (node.mesh < 0) continue;
    const glm::dmat4 x = nodeMatrix(node);
    for (const tinygltf::Primitive& p : m.meshes.at(static_cast<size_t>(node.mesh)).primitives) {
      const auto positions = readAccessor<glm::vec3>(m, p.attributes.at("POSITION"));
      const auto indices = readAccessor<uint32_t>(m, p.indices);
      for (size_t k = 0; k + 2 < indices.size(); k += 3) {
        auto world = [&](uint32_t i) {
          return glm::dvec3(x * glm::dvec4(glm::dvec3(positions.at(i)), 1.0));
        };
        out.push_back({world(indices[k]), world(indices[k + 1]), world(indices[k + 2]),
                       static_cast<int>(ni), p.material});
      }
    }
  }
  return out;
}

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  const WorldTriangle* triangle = nullptr;
};

// Moller-Trumbore against every triangle, both faces (a ray stops at whatever it meets first).
inline Hit castRay(const std::vector<WorldTriangle>& tris, const glm::dvec3& o, const glm::dvec3& d,
                   double tMin = 1e-6) {
  Hit best;
  for (const WorldTriangle& tri : tris) {
    const glm::dvec3 e1 = tri.b - tri.a;
    const glm::dvec3 e2 = tri.c - tri.a;
    const glm::dvec3 p = glm::cross(d, e2);
    const double det = glm::dot(e1, p);
    if (std::abs(det) < 1e-14) continue;
    const double inv = 1.0 / det;
    const glm::dvec3 s = o - tri.a;
    const double u = glm::dot(s, p) * inv;
    if (u < 0.0 || u > 1.0) continue;
    const glm::dvec3 q = glm::cross(s, e1);
    const double v = glm::dot(d, q) * inv;
    if (v < 0.0 || u + v > 1.0) continue;
    const double t = glm::dot(e2, q) * inv;
    if (t > tMin && t < best.t) {
      best.t = t;
      best.triangle = &tri;
    }
  }
  return best;
}

// Well-spread unit directions (Fibonacci sphere).
inline std::vector<glm::dvec3> sphereDirections(int count) {
  std::vector<glm::dvec3> dirs;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < count; ++i) {
    const double y = 1.0 - 2.0 * (i + 0.5) / count;
    const double r = std::sqrt(1.0 - y * y);
    const double phi = golden * i;
    dirs.push_back({r * std::cos(phi), y, r * std::sin(phi)});
  }
  return dirs;
}

inline double numberOr(const tinygltf::Value& object, const char* key, double fallback) {
  if (!object.IsObject() || !object.Has(key)) return fallback;
  return object.Get(key).GetNumberAsDouble();
}

}  // namespace caustics::scenes::test
