#include "scene_access.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "caustics/bake/error.h"

namespace caustics::bake::detail {
namespace {

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

std::string str(const glm::vec3& v) {
  std::ostringstream s;
  s << '(' << v.x << ", " << v.y << ", " << v.z << ')';
  return s.str();
}

void validateLight(const Scene& scene, uint32_t index) {
  const Light& l = scene.lights[index];
  auto fail = [&](const std::string& what) {
    throw BakeError(scene.gltfPath, describeLight(scene, index), what);
  };
  const uint8_t type = static_cast<uint8_t>(l.type);
  if (type > static_cast<uint8_t>(formats::LightType::Area)) {
    fail("unknown light type " + std::to_string(type));
  }
  if (!std::isfinite(l.intensity) || l.intensity < 0.0f) {
    fail("intensity is " + std::to_string(l.intensity) + " (must be finite and >= 0)");
  }
  if (!finite(l.color) || l.color.x < 0.0f || l.color.y < 0.0f || l.color.z < 0.0f) {
    fail("color is " + str(l.color) + " (must be finite and >= 0)");
  }
  if (!std::isfinite(l.range) || l.range < 0.0f) {
    fail("range is " + std::to_string(l.range) + " (must be finite and >= 0; 0 is infinite)");
  }
  if (l.type != formats::LightType::Directional && !finite(l.position)) {
    fail("position is " + str(l.position) + " (must be finite)");
  }
  if (l.type != formats::LightType::Point) {
    if (!finite(l.direction) || glm::length(glm::dvec3(l.direction)) < 1e-20) {
      fail("direction is " + str(l.direction) + " (must be finite and non-zero)");
    }
  }
  const float halfPi = std::numbers::pi_v<float> / 2.0f;
  if (l.type == formats::LightType::Directional &&
      !(l.angularDiameter >= 0.0f && l.angularDiameter < halfPi)) {
    fail("angularDiameter is " + std::to_string(l.angularDiameter) + " (must be in [0, pi/2))");
  }
  if (l.type == formats::LightType::Area) {
    if (!(std::isfinite(l.area) && l.area > 0.0f)) {
      fail("area is " + std::to_string(l.area) + " (must be finite and > 0)");
    }
    if (!(std::isfinite(l.radius) && l.radius >= 0.0f)) {
      fail("radius is " + std::to_string(l.radius) + " (must be finite and >= 0)");
    }
    if (l.emitterInstance >= scene.instances.size() ||
        l.emitterGeometry >=
            scene.meshes[scene.instances[l.emitterInstance].mesh].geometries.size()) {
      fail("emitter (instance " + std::to_string(l.emitterInstance) + ", geometry " +
           std::to_string(l.emitterGeometry) + ") is not a geometry of the scene");
    }
  }
  if (l.type == formats::LightType::Spot) {
    if (!(l.outerConeAngle > 0.0f && l.outerConeAngle <= halfPi)) {
      fail("outerConeAngle is " + std::to_string(l.outerConeAngle) + " (must be in (0, pi/2])");
    }
    if (!(l.innerConeAngle >= 0.0f && l.innerConeAngle <= l.outerConeAngle)) {
      fail("innerConeAngle is " + std::to_string(l.innerConeAngle) +
           " (must be in [0, outerConeAngle = " + std::to_string(l.outerConeAngle) + "])");
    }
  }
}

}  // namespace

std::string describeLight(const Scene& scene, uint32_t light) {
  return "light '" + scene.lights[light].name + "' (" + std::to_string(light) + ")";
}

std::string describeGeometry(const Scene& scene, uint32_t mesh, uint32_t geometry) {
  return "mesh '" + scene.meshes[mesh].name + "' (" + std::to_string(mesh) + ") geometry " +
         std::to_string(geometry);
}

std::string describeInstance(const Scene& scene, uint32_t instance) {
  return "instance '" + scene.instances[instance].name + "' (" + std::to_string(instance) + ")";
}

void validateScene(const Scene& scene) {
  for (uint32_t m = 0; m < scene.materials.size(); ++m) {
    const uint8_t cls = static_cast<uint8_t>(scene.materials[m].cls);
    if (cls > static_cast<uint8_t>(formats::MaterialClass::Mixed)) {
      throw BakeError(scene.gltfPath, "material '" + scene.materials[m].name + "'",
                      "unknown material class " + std::to_string(cls));
    }
  }
  for (uint32_t mi = 0; mi < scene.meshes.size(); ++mi) {
    const Mesh& mesh = scene.meshes[mi];
    for (uint32_t gi = 0; gi < mesh.geometries.size(); ++gi) {
      const Geometry& g = mesh.geometries[gi];
      auto fail = [&](const std::string& what) {
        throw BakeError(scene.gltfPath, describeGeometry(scene, mi, gi), what);
      };
      if (g.material >= scene.materials.size()) {
        fail("material index " + std::to_string(g.material) +
             " out of range (materials: " + std::to_string(scene.materials.size()) + ")");
      }
      if (g.indices.size() % 3 != 0) {
        fail("index count " + std::to_string(g.indices.size()) + " is not a multiple of 3");
      }
      if (g.positions.size() > UINT32_MAX) fail("more than 2^32 - 1 vertices");
      for (size_t i = 0; i < g.indices.size(); ++i) {
        if (g.indices[i] >= g.positions.size()) {
          fail("index " + std::to_string(i) + " is " + std::to_string(g.indices[i]) +
               ", out of range (positions: " + std::to_string(g.positions.size()) + ")");
        }
      }
      for (size_t v = 0; v < g.positions.size(); ++v) {
        if (!finite(g.positions[v])) {
          fail("position " + std::to_string(v) + " is " + str(g.positions[v]) + " (not finite)");
        }
      }
      // Alpha-tested shadow rays interpolate uvs (alpha_test.h).
      if (!g.uvs.empty() && g.uvs.size() != g.positions.size()) {
        fail(std::to_string(g.uvs.size()) + " uvs for " + std::to_string(g.positions.size()) +
             " positions");
      }
    }
  }
  for (uint32_t m = 0; m < scene.materials.size(); ++m) {
    const Material& mat = scene.materials[m];
    const uint8_t mode = static_cast<uint8_t>(mat.params.alphaMode);
    const float cutoff = mat.params.alphaCutoff, alpha = mat.params.baseColor[3];
    if (mode > static_cast<uint8_t>(formats::AlphaMode::Blend) ||
        !(cutoff >= 0.0f && cutoff <= 1.0f) || !(alpha >= 0.0f && alpha <= 1.0f)) {
      throw BakeError(scene.gltfPath, "material '" + mat.name + "'",
                      "alphaMode " + std::to_string(mode) + ", alphaCutoff " +
                          std::to_string(cutoff) + ", baseColor alpha " + std::to_string(alpha) +
                          " (need a known mode and both in [0, 1])");
    }
    if (mat.alphaTexture && !mat.alphaTexture->alpha) {
      throw BakeError(scene.gltfPath, "material '" + mat.name + "'",
                      "alpha texture without texels");
    }
  }
  for (uint32_t ii = 0; ii < scene.instances.size(); ++ii) {
    const Instance& inst = scene.instances[ii];
    auto fail = [&](const std::string& what) {
      throw BakeError(scene.gltfPath, describeInstance(scene, ii), what);
    };
    if (inst.mesh >= scene.meshes.size()) {
      fail("mesh index " + std::to_string(inst.mesh) +
           " out of range (meshes: " + std::to_string(scene.meshes.size()) + ")");
    }
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) {
        if (!std::isfinite(inst.transform[c][r])) {
          fail("transform element (row " + std::to_string(r) + ", column " + std::to_string(c) +
               ") is not finite");
        }
      }
    }
    // glTF node transforms are affine; a projective last row would make "world space" ill-defined.
    const glm::vec4 row3(inst.transform[0][3], inst.transform[1][3], inst.transform[2][3],
                         inst.transform[3][3]);
    if (std::abs(row3.x) > 1e-5f || std::abs(row3.y) > 1e-5f || std::abs(row3.z) > 1e-5f ||
        std::abs(row3.w - 1.0f) > 1e-5f) {
      fail("transform is not affine: last row is (" + std::to_string(row3.x) + ", " +
           std::to_string(row3.y) + ", " + std::to_string(row3.z) + ", " + std::to_string(row3.w) +
           "), expected (0, 0, 0, 1)");
    }
  }
  // After the instances: an area light names one of their geometries.
  for (uint32_t li = 0; li < scene.lights.size(); ++li)
    validateLight(scene, li);
}

SpecularMesh buildSpecularMesh(const Scene& scene, uint32_t instance) {
  const Instance& inst = scene.instances[instance];
  const glm::dmat4 m(inst.transform);
  SpecularMesh out;
  size_t vertices = 0, indices = 0;
  for (const Geometry& g : scene.meshes[inst.mesh].geometries) {
    if (!isSpecularClass(scene.materials[g.material].cls)) continue;
    vertices += g.positions.size(), indices += g.indices.size();
  }
  out.positions.reserve(vertices);
  out.indices.reserve(indices);
  std::vector<uint32_t> remap;
  for (const Geometry& g : scene.meshes[inst.mesh].geometries) {
    if (!isSpecularClass(scene.materials[g.material].cls) || g.indices.empty()) continue;
    remap.assign(g.positions.size(), UINT32_MAX);
    for (uint32_t idx : g.indices) {
      if (remap[idx] == UINT32_MAX) {
        remap[idx] = static_cast<uint32_t>(out.positions.size());
        out.positions.push_back(toWorld(m, g.positions[idx]));
      }
      out.indices.push_back(remap[idx]);
    }
  }
  return out;
}

LightModel makeLightModel(const Light& light) {
  LightModel m;
  m.type = light.type;
  m.position = glm::dvec3(light.position);
  if (light.type != formats::LightType::Point) {
    m.direction = glm::normalize(glm::dvec3(light.direction));
  }
  m.range = static_cast<double>(light.range);
  const glm::dvec3 c(light.color);
  // Rec. 709 luminance: glTF light colours are linear sRGB; intensity is photometric already.
  const double luminance = 0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z;
  m.power = static_cast<double>(light.intensity) * luminance;
  m.emits = light.intensity > 0.0f && (c.x > 0.0 || c.y > 0.0 || c.z > 0.0);
  m.halfAngle = 0.5 * static_cast<double>(light.angularDiameter);
  if (light.type == formats::LightType::Area) {
    m.area = static_cast<double>(light.area);
    m.radius = static_cast<double>(light.radius);
    m.twoSided = light.twoSided;
    m.emits = m.emits && light.area > 0.0f;
  }
  if (light.type == formats::LightType::Spot) {
    m.cosOuter = std::cos(static_cast<double>(light.outerConeAngle));
    m.cosInner = std::cos(static_cast<double>(light.innerConeAngle));
    // KHR_lights_punctual's reference falloff, including its 0.001 floor on the cosine gap.
    m.spotScale = 1.0 / std::max(0.001, m.cosInner - m.cosOuter);
    m.spotOffset = -m.cosOuter * m.spotScale;
  }
  return m;
}

double spotFalloffSolidAngle(const LightModel& m) {
  // f(c) = clamp((c - cosOuter) / w, 0, 1)^2 with w = 1 / spotScale: a quadratic ramp of width w
  // in cos, then 1 up to c = 1.
  const double w = 1.0 / m.spotScale;
  const double span = 1.0 - m.cosOuter;
  const double integral = w <= span ? w / 3.0 + (span - w) : span * span * span / (3.0 * w * w);
  return 2.0 * std::numbers::pi * integral;
}

}  // namespace caustics::bake::detail
