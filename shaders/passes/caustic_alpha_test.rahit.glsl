#version 460
// Any hit of the caustic and photon paths (caustic_trace, caustic_trace_only, photon_map; hit
// group 0 of passes/caustic_scene.glsl's layout): the alpha test (common/alpha_test.glsl).
// Host binds: set 0 as passes/caustic_scene.glsl; push constants CausticPush (its frame).
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"
#include "common/alpha_test.glsl"

hitAttributeEXT vec2 bary;

void main() {
  if (!alphaTestKeepsHit(bary, pc.frame)) ignoreIntersectionEXT;
}
