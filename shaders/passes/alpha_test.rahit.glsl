#version 460
// Any hit of the pixel-trace passes (shading, observation; hit group 0 of common/scene.glsl's
// layout): the alpha test (common/alpha_test.glsl) for camera and shadow rays alike.
// Host binds: set 0 = scene (common/scene.glsl); no specialization constants.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#include "common/scene.glsl"
#include "common/alpha_test.glsl"

hitAttributeEXT vec2 bary;

void main() {
  if (!alphaTestKeepsHit(bary, camera.frame)) ignoreIntersectionEXT;
}
