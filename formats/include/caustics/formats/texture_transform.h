// KHR_texture_transform as a matrix: one definition for the runtime (GpuMaterial::uvRow0 /
// uvRow1, read by shaders/shared/material.h transformUv) and the baker's alpha filter
// (bake/visibility), so both place a texel at the same uv.
#pragma once

#include <array>
#include <cmath>

#include "caustics/formats/package.h"

namespace caustics::formats {

// The transform's two rows of [M | offset], M = R(rotation) S(scale) (TextureTransform):
// uv' = (row0 . (u, v, 1), row1 . (u, v, 1)).
struct TextureTransformRows {
  std::array<double, 3> row0, row1;
};

inline TextureTransformRows textureTransformRows(const TextureTransform& t) {
  // Most transforms do not rotate: no trigonometry then (the baker's filter calls this per hit).
  const double c = t.rotation == 0.0f ? 1.0 : std::cos(double(t.rotation));
  const double s = t.rotation == 0.0f ? 0.0 : std::sin(double(t.rotation));
  const double sx = double(t.scale[0]), sy = double(t.scale[1]);
  return {{c * sx, s * sy, double(t.offset[0])}, {-s * sx, c * sy, double(t.offset[1])}};
}

}  // namespace caustics::formats
