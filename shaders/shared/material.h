// Material helpers shared by the GLSL passes (common/material.glsl) and the C++ side (the
// emitters' texture means in runtime/scene, tests/shaders): one definition of the texture
// transform and the alpha rules (docs/materials.md). Written in the common subset of GLSL and
// C++ (shared/optics.h).
#ifndef CAUSTICS_SHADERS_SHARED_MATERIAL_H
#define CAUSTICS_SHADERS_SHARED_MATERIAL_H

#include "shared/optics.h"

#ifdef __cplusplus
namespace caustics::shader {
#endif

// KHR_texture_transform: uv' = [row0; row1] * (uv, 1), the extension's T * R * S packed by
// runtime/scene (GpuMaterial::uvRow0/uvRow1).
CAUSTICS_FN vec2 transformUv(vec3 row0, vec3 row1, vec2 uv) {
  return vec2(row0.x * uv.x + row0.y * uv.y + row0.z, row1.x * uv.x + row1.y * uv.y + row1.z);
}

// glTF 2.0 §3.9.4 alpha coverage: the share of a hit that the surface covers, in [0, 1]. Opaque
// (mode 0): 1. Mask (1): 1 where alpha >= cutoff, else 0 (cut out). Blend (2): alpha, a thin
// layer that lets 1 - alpha through unchanged (docs/materials.md: the any-hit test keeps the hit
// with probability alpha, so every pass sees transmittance 1 - alpha on average).
CAUSTICS_FN float alphaCoverage(uint mode, float alpha, float cutoff) {
  if (mode == 1u) return alpha >= cutoff ? 1.0f : 0.0f;
  if (mode == 2u) return clamp(alpha, 0.0f, 1.0f);
  return 1.0f;
}

#ifdef __cplusplus
}  // namespace caustics::shader
#endif

#endif  // CAUSTICS_SHADERS_SHARED_MATERIAL_H
