// Emissive geometry as area lights (docs/bake-visibility.md, "Area lights"): the world-space shape
// of an (instance, geometry) whose material emits, its emitted power, points spread over it, and
// the pass that turns every emitter of a cleaned scene into a formats::LightType::Area light.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/bake/scene.h"

namespace caustics::bake {

// The emitted radiance of a material, W/(sr m^2) linear RGB: emissiveFactor times
// KHR_materials_emissive_strength's emissiveStrength (glTF: emission = factor * strength).
glm::vec3 emittedRadiance(const formats::MaterialParams& params);
// The material emits: the radiance's largest component is positive.
bool isEmissive(const formats::MaterialParams& params);

// World-space shape of geometry `geometry` of instance `instance` (every indexed triangle).
struct EmitterShape {
  double area = 0.0;              // m^2
  glm::dvec3 centroid{0.0};       // area-weighted mean of the triangles' centroids
  glm::dvec3 direction{0, 1, 0};  // unit area-weighted mean front normal; +y when they cancel
  // The front normals cancel (|mean normal| < 1e-3 of the area: a closed or folded emitter): it
  // emits into every direction, so the light is made two-sided and `direction` is +y.
  bool normalsCancel = false;
  // Every triangle's front normal is within 1e-3 rad of `direction`: one plane, one hemisphere.
  bool flat = true;
  double radius = 0.0;  // the largest distance of a used vertex from `centroid`
};
// The front face is the counter-clockwise one in the glTF's sense: its world normal is
// cross(v1 - v0, v2 - v0) of the transformed vertices, times sign(det) of the instance's linear
// part (glTF "Meshes": a negative determinant reverses the winding). The runtime uses the same.
EmitterShape emitterShape(const Scene& scene, uint32_t instance, uint32_t geometry);

// An area light's total emitted power per unit radiance, m^2 sr: a Lambertian emitter of
// radiance L emits pi * L * A from each emitting face, so this is pi * A, times 2 when two-sided.
double areaLightPowerPerRadiance(const Light& light);

// A point of an emitter and its unit front normal there (world space).
struct EmitterSample {
  glm::dvec3 position{0.0};
  glm::dvec3 normal{0, 1, 0};
};
// `count` points spread uniformly by area: a Hammersley set (stratified along the cumulative
// triangle area, the radical inverse of the index across), mapped to each triangle with the
// square-root parametrization (Turk 1990). Deterministic; empty for a geometry without area.
std::vector<EmitterSample> sampleEmitter(const Scene& scene, uint32_t instance, uint32_t geometry,
                                         uint32_t count);

// "<instance name> emitter <geometry index>".
std::string areaLightName(const Scene& scene, uint32_t instance, uint32_t geometry);

// Appends one Light{type = Area} per (instance, geometry) whose material isEmissive and whose
// world area is positive, in instance then geometry order: color = emissiveFactor, intensity =
// emissiveStrength, position = centroid, direction = mean front normal, area, radius, twoSided =
// the material's doubleSided or normalsCancel. Run it after mesh cleanup and Morton ordering, so
// the emitter indices are the package's. Returns how many it added.
size_t addAreaLights(Scene& scene);

}  // namespace caustics::bake
