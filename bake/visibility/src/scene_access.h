// Shared by visibility and layouts: scene validation, world-space transforms, light models.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/bake/scene.h"

namespace caustics::bake::detail {

inline bool isSpecularClass(formats::MaterialClass c) {
  return c == formats::MaterialClass::Specular || c == formats::MaterialClass::Mixed;
}

// "light 'key' (2)", "mesh 'Box' (0) geometry 1", ...: the object part of a BakeError.
std::string describeLight(const Scene& scene, uint32_t light);
std::string describeGeometry(const Scene& scene, uint32_t mesh, uint32_t geometry);
std::string describeInstance(const Scene& scene, uint32_t instance);

// Throws BakeError (naming the object) for anything computeVisibility/fitLayouts cannot trust:
// indices out of range, a triangle list not a multiple of 3, non-finite positions or transforms,
// projective transforms, and invalid lights (see validateLight).
void validateScene(const Scene& scene);

// Object -> world in double precision. The rounding of the glTF float matrix is the only error.
inline glm::dvec3 toWorld(const glm::dmat4& m, const glm::vec3& p) {
  return glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0));
}

// World-space specular/mixed triangles of one instance, referenced vertices only (deduplicated per
// geometry), in geometry order.
struct SpecularMesh {
  std::vector<glm::dvec3> positions;
  std::vector<uint32_t> indices;  // triangle list into positions
};
SpecularMesh buildSpecularMesh(const Scene& scene, uint32_t instance);

// Light model (KHR_lights_punctual, and area lights), in double precision.
struct LightModel {
  formats::LightType type = formats::LightType::Point;
  glm::dvec3 position{0.0};
  glm::dvec3 direction{0.0, 0.0, -1.0};  // unit, the direction light travels
  double range = 0.0;                    // 0: infinite
  double cosOuter = 0.0, cosInner = 1.0;
  // glTF spot falloff: t = clamp(cos * scale + offset, 0, 1), attenuation = t^2.
  double spotScale = 1.0, spotOffset = 0.0;
  // Luminous intensity (cd) or illuminance (lux) after colour: intensity * luminance(color).
  // Area: the emitted radiance's luminance (cd/m^2).
  double power = 0.0;
  bool emits = false;      // intensity > 0 and some colour channel > 0 (area: and area > 0)
  double halfAngle = 0.0;  // directional: half the angular diameter (radians)
  // Area: the emitter's world area, radius around `position` (its centroid; `direction` is its
  // mean front normal) and sidedness.
  double area = 0.0, radius = 0.0;
  bool twoSided = false;
};
LightModel makeLightModel(const Light& light);

// The glTF spot attenuation for a direction whose cosine with the spot axis is cosAngle.
inline double spotFalloff(const LightModel& m, double cosAngle) {
  const double t = glm::clamp(cosAngle * m.spotScale + m.spotOffset, 0.0, 1.0);
  return t * t;
}
// The integral of spotFalloff over the sphere of directions (sr): 2 pi int_{cosOuter}^{1} f(c) dc.
double spotFalloffSolidAngle(const LightModel& m);

}  // namespace caustics::bake::detail
