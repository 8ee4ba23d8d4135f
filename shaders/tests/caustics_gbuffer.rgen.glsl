#version 460
// Test-only camera G-buffer for the caustic tests (tests/runtime/caustics): one primary ray per
// pixel writes `gbuffer.position` as the G-buffer pass does (xyz world position, w linear view
// depth, 0 where nothing is hit), using the pixel <-> NDC mapping of rasterization
// (pixel centre (x + 0.5) / width * 2 - 1).
// Host binds: set 0 bindings 0-4 (passes/caustic_scene.glsl), 8 camera, 9 position (storage,
// GENERAL); push constants CausticPush (unused).
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"

layout(set = 0, binding = 8, scalar) readonly buffer Camera {
  GpuCamera camera;
};
layout(set = 0, binding = 9, rgba32f) uniform writeonly image2D gbufferPosition;

layout(location = 0) rayPayloadEXT CausticHit hit;

void main() {
  vec2 ndc = (vec2(gl_LaunchIDEXT.xy) + 0.5) / vec2(gl_LaunchSizeEXT.xy) * 2.0 - 1.0;
  vec4 target = camera.projInverse * vec4(ndc, 0.5, 1.0);
  vec3 dir = normalize(mat3(camera.viewInverse) * (target.xyz / target.w));
  hit.t = -1.0;
  traceRayEXT(sceneTlas, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 0, camera.position, 0.0, dir, 1e30, 0);
  vec4 outPos = vec4(0.0);
  if (hit.t > 0.0) outPos = vec4(hit.position, -(camera.view * vec4(hit.position, 1.0)).z);
  imageStore(gbufferPosition, ivec2(gl_LaunchIDEXT.xy), outPos);
}
