// Light-space layouts: fitted frusta / ortho boxes, map resolutions, texture-array grouping and
// ray budgets (docs/bake-visibility.md, "Light-space layouts").
#pragma once

#include <cstdint>
#include <vector>

#include "caustics/bake/scene.h"
#include "caustics/bake/visibility.h"
#include "caustics/formats/package.h"

namespace caustics::bake {

struct LayoutOptions {
  // A perspective view is split when the visible geometry spans a cone wider than this
  // half-angle (radians) around its axis. Valid range: [5 degrees, 89 degrees].
  float maxHalfAngle = 1.0471976f;  // 60 degrees
  // Texels per kept light, shared by its views in proportion to their projected extents.
  uint32_t texelBudget = 512 * 512;
  // Powers of two, minResolution <= maxResolution <= 16384.
  uint32_t minResolution = 64;
  uint32_t maxResolution = 2048;
  // Total caustic rays per frame across all views (0: one per texel), shared in proportion to the
  // flux reaching specular surfaces through each view.
  uint64_t rayBudget = 0;
  // Worker threads (lights are fitted in parallel); 0: as VisibilityOptions::threads. The result
  // does not depend on it.
  uint32_t threads = 0;
};

struct LayoutResult {
  std::vector<formats::TextureArrayRecord> textureArrays;  // sorted by resolution, ascending
  std::vector<formats::LightViewRecord> views;             // by light, then view
};

// One or more views per kept light (lights whose visibility was culled get none). Every visible
// specular instance of a light is inside the union of its views' frusta; each frustum is fitted
// tightly to the world-space vertices of the specular geometry it covers. Throws BakeError when
// the visibility result does not belong to the scene or the options are absurd.
LayoutResult fitLayouts(const Scene& scene, const VisibilityResult& visibility,
                        const LayoutOptions& options = {});

}  // namespace caustics::bake
