#version 460
// Closest hit of the caustic rays (caustic_trace): the hit's world position, interpolated shading
// normal, geometric normal, material and base colour (factor times the base-colour texture at the
// interpolated uv), reconstructed by passes/caustic_hit.glsl (shared with photon_map.rchit).
// Host binds: set 0 as passes/caustic_scene.glsl plus the scene's textures (binding 17,
// kCausticBindingTextures); no specialization constants.
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_nonuniform_qualifier : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"
#include "passes/caustic_hit.glsl"

layout(location = 0) rayPayloadInEXT CausticHit hit;
hitAttributeEXT vec2 bary;

void main() {
  TriangleHit h = reconstructHit(bary);
  STORE_TRIANGLE_HIT(hit, h);
}
