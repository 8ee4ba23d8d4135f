// Which specular surfaces each light sees (Embree 3), and light culling (docs/bake-visibility.md).
#pragma once

#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/bake/scene.h"

namespace caustics::bake {

struct VisibilityOptions {
  // Area-weighted sample points on specular/mixed triangles, over the whole scene. The actual
  // count can be higher: every specular instance gets at least minSamplesPerInstance.
  uint32_t samples = 65536;
  // Floor per specular instance, so that a small mirror is never missed by area sampling alone.
  uint32_t minSamplesPerInstance = 16;
  uint64_t seed = 0x5eed;
  // Shadow-ray origin offset, relative to the scene's bounding-box diagonal (plus a floor
  // proportional to the coordinate magnitude: docs/bake-visibility.md, "Robust offsets").
  float relativeOffset = 1e-5f;
  // Area lights: points spread over each emitter (by area), and how many of them each specular
  // sample sends a shadow ray to, in [1, 8] (docs/bake-visibility.md, "Area lights").
  uint32_t emitterSamples = 256;
  uint32_t raysPerAreaSample = 4;
  // Worker threads for BVH build and shadow rays; 0: $CAUSTICS_BAKE_THREADS if set, else all
  // hardware threads. The result does not depend on it.
  uint32_t threads = 0;
};

// A sample on a specular triangle that a light reaches unoccluded.
struct VisibleSample {
  glm::vec3 position;
  uint32_t specularInstance;  // index into VisibilityResult::specularInstances
  // Point/spot: the solid angle (sr) this sample stands for, times the glTF spot cone falloff for
  // spots, so intensity (cd) * weight is flux (lm). Directional: projected area (m^2), so
  // intensity (lux) * weight is flux (lm). Area: the emitter area and solid angle
  // (m^2 sr: A_e cos_e |cos_s| A_s / d^2, averaged over the sample's emitter points), so
  // luminance(radiance) * weight is flux (lm).
  float weight;
};

struct SpecularInstance {
  uint32_t instance = 0;
  glm::vec3 boundsMin{0.0f}, boundsMax{0.0f};  // world space, of its specular geometries
  formats::MaterialClass cls = formats::MaterialClass::Specular;
  float area = 0.0f;  // world-space area of its specular triangles
};

struct LightVisibility {
  uint32_t light = 0;
  formats::CullReason cull = formats::CullReason::None;
  float specularFluxShare = 0.0f;          // [0, 1]
  std::vector<uint32_t> visibleInstances;  // indices into specularInstances, sorted
  std::vector<VisibleSample> samples;      // visible samples, in deterministic order
};

struct VisibilityResult {
  // Instances with at least one specular or mixed geometry (class = the most specular one:
  // Specular if any geometry is Specular, else Mixed), in instance order.
  std::vector<SpecularInstance> specularInstances;
  std::vector<LightVisibility> lights;  // one per scene light, same order
};

// Deterministic for a given scene and options, whatever the thread count. Throws BakeError for
// malformed scenes (index out of range, non-finite data, invalid light) or absurd options.
VisibilityResult computeVisibility(const Scene& scene, const VisibilityOptions& options = {});

}  // namespace caustics::bake
