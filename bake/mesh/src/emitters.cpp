// Area lights from emissive geometry: world-space area, centroid, mean normal, radius and sample
// points (docs/bake-visibility.md, "Area lights"). Plain double-precision geometry, no OpenMesh.
#include "caustics/bake/emitters.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace caustics::bake {
namespace {

// |sum of area-weighted normals| below this fraction of the area: the normals cancel.
constexpr double kCancelTolerance = 1e-3;
// cos(1e-3 rad): a face within this of the mean normal lies in the emitter's plane direction.
const double kFlatCos = std::cos(1e-3);

struct WorldTriangles {
  std::vector<glm::dvec3> a, b, c;
  double windingSign = 1.0;  // sign(det) of the instance's linear part
};

WorldTriangles worldTriangles(const Scene& scene, uint32_t instance, uint32_t geometry) {
  const Instance& inst = scene.instances.at(instance);
  const Geometry& g = scene.meshes.at(inst.mesh).geometries.at(geometry);
  const glm::dmat4 m(inst.transform);
  WorldTriangles t;
  t.windingSign = glm::determinant(glm::dmat3(m)) < 0.0 ? -1.0 : 1.0;
  auto world = [&](uint32_t i) {
    return glm::dvec3(m * glm::dvec4(glm::dvec3(g.positions[i]), 1.0));
  };
  const size_t n = g.indices.size() / 3;
  t.a.reserve(n), t.b.reserve(n), t.c.reserve(n);
  for (size_t k = 0; k < n; ++k) {
    t.a.push_back(world(g.indices[3 * k]));
    t.b.push_back(world(g.indices[3 * k + 1]));
    t.c.push_back(world(g.indices[3 * k + 2]));
  }
  return t;
}

// Twice the triangle's area along its front normal.
glm::dvec3 frontCross(const WorldTriangles& t, size_t k) {
  return t.windingSign * glm::cross(t.b[k] - t.a[k], t.c[k] - t.a[k]);
}

// Van der Corput radical inverse in base 2 (the second Hammersley coordinate).
double radicalInverse2(uint32_t i) {
  i = (i << 16) | (i >> 16);
  i = ((i & 0x00ff00ffu) << 8) | ((i & 0xff00ff00u) >> 8);
  i = ((i & 0x0f0f0f0fu) << 4) | ((i & 0xf0f0f0f0u) >> 4);
  i = ((i & 0x33333333u) << 2) | ((i & 0xccccccccu) >> 2);
  i = ((i & 0x55555555u) << 1) | ((i & 0xaaaaaaaau) >> 1);
  return static_cast<double>(i) * (1.0 / 4294967296.0);
}

}  // namespace

glm::vec3 emittedRadiance(const formats::MaterialParams& p) {
  return glm::vec3(p.emissive[0], p.emissive[1], p.emissive[2]) * p.emissiveStrength;
}

bool isEmissive(const formats::MaterialParams& p) {
  const glm::vec3 l = emittedRadiance(p);
  return std::max({l.x, l.y, l.z}) > 0.0f;
}

EmitterShape emitterShape(const Scene& scene, uint32_t instance, uint32_t geometry) {
  const WorldTriangles t = worldTriangles(scene, instance, geometry);
  EmitterShape s;
  glm::dvec3 normalSum(0.0), weighted(0.0);
  for (size_t k = 0; k < t.a.size(); ++k) {
    const glm::dvec3 n2 = frontCross(t, k);
    const double area = 0.5 * glm::length(n2);
    s.area += area;
    normalSum += 0.5 * n2;
    weighted += area * (t.a[k] + t.b[k] + t.c[k]) / 3.0;
  }
  if (!(s.area > 0.0)) return s;
  s.centroid = weighted / s.area;
  const double len = glm::length(normalSum);
  s.normalsCancel = !(len >= kCancelTolerance * s.area);
  s.direction = s.normalsCancel ? glm::dvec3(0, 1, 0) : normalSum / len;
  s.flat = !s.normalsCancel;
  for (size_t k = 0; k < t.a.size(); ++k) {
    for (const glm::dvec3* p : {&t.a[k], &t.b[k], &t.c[k]})
      s.radius = std::max(s.radius, glm::length(*p - s.centroid));
    const glm::dvec3 n2 = frontCross(t, k);
    const double l2 = glm::length(n2);
    if (s.flat && l2 > 0.0 && glm::dot(n2 / l2, s.direction) < kFlatCos) s.flat = false;
  }
  return s;
}

double areaLightPowerPerRadiance(const Light& light) {
  return std::numbers::pi * static_cast<double>(light.area) * (light.twoSided ? 2.0 : 1.0);
}

std::vector<EmitterSample> sampleEmitter(const Scene& scene, uint32_t instance, uint32_t geometry,
                                         uint32_t count) {
  const WorldTriangles t = worldTriangles(scene, instance, geometry);
  std::vector<double> cdf;
  cdf.reserve(t.a.size());
  double total = 0.0;
  for (size_t k = 0; k < t.a.size(); ++k) {
    total += 0.5 * glm::length(frontCross(t, k));
    cdf.push_back(total);
  }
  std::vector<EmitterSample> out;
  if (!(total > 0.0)) return out;
  out.reserve(count);
  for (uint32_t j = 0; j < count; ++j) {
    const double u = (j + 0.5) / count * total;
    const size_t k =
        std::min(t.a.size() - 1,
                 static_cast<size_t>(std::upper_bound(cdf.begin(), cdf.end(), u) - cdf.begin()));
    const double below = k == 0 ? 0.0 : cdf[k - 1];
    // The position within the triangle's share of the CDF is the first coordinate, uniform.
    const double u1 = std::clamp((u - below) / (cdf[k] - below), 0.0, 1.0);
    const double u2 = radicalInverse2(j);
    const double r = std::sqrt(u1);
    EmitterSample s;
    s.position = (1.0 - r) * t.a[k] + r * (1.0 - u2) * t.b[k] + r * u2 * t.c[k];
    s.normal = glm::normalize(frontCross(t, k));
    out.push_back(s);
  }
  return out;
}

std::string areaLightName(const Scene& scene, uint32_t instance, uint32_t geometry) {
  return scene.instances.at(instance).name + " emitter " + std::to_string(geometry);
}

size_t addAreaLights(Scene& scene) {
  size_t added = 0;
  for (uint32_t i = 0; i < scene.instances.size(); ++i) {
    const Mesh& mesh = scene.meshes.at(scene.instances[i].mesh);
    for (uint32_t g = 0; g < mesh.geometries.size(); ++g) {
      const formats::MaterialParams& p = scene.materials.at(mesh.geometries[g].material).params;
      if (!isEmissive(p)) continue;
      const EmitterShape shape = emitterShape(scene, i, g);
      if (!(shape.area > 0.0)) continue;
      Light l;
      l.name = areaLightName(scene, i, g);
      l.type = formats::LightType::Area;
      l.color = glm::vec3(p.emissive[0], p.emissive[1], p.emissive[2]);
      l.intensity = p.emissiveStrength;
      l.position = glm::vec3(shape.centroid);
      l.direction = glm::vec3(shape.direction);
      l.emitterInstance = i;
      l.emitterGeometry = g;
      l.area = static_cast<float>(shape.area);
      l.radius = static_cast<float>(shape.radius);
      l.twoSided = p.doubleSided || shape.normalsCancel;
      scene.lights.push_back(std::move(l));
      ++added;
    }
  }
  return added;
}

}  // namespace caustics::bake
