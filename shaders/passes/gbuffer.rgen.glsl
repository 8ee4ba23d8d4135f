#version 460
// The ray-traced G-buffer (FrameSettings::gbuffer = RayTraced, docs/runtime.md "gbuffer"): one
// primary ray per pixel centre from the camera, the closest hit's texel written by
// common/gbuffer_encode.glsl exactly as the raster pass writes it, its tangent frame from the hit
// triangle's edges (the raster pass's screen derivatives give the same J on a triangle). A miss
// writes the raster pass's clear values (background). Alpha: the any-hit test of every ray
// (common/alpha_test.glsl): MASK as the raster's discard, BLEND with the ray's hash instead of the
// pixel's (the same coverage on average). The front side is the geometric normal's (as the
// caustic paths decide it), so mirrored instances need no special case.
// Why: GPUs without much raster hardware (the H100: traversal on the SMs, few graphics units)
// draw the G-buffer slower than they trace it (docs/bench/README.md).
// Host: set 0 = scene with the TLAS, set 1 = the G-buffer as storage images (kPassBinding*:
// position, normal, albedo, material, coat, motion); miss 0 = observation.rmiss, hit group 0 =
// observation.rchit + alpha_test.rahit.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_scalar_block_layout : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#define CAUSTICS_SCENE_TLAS
#include "common/scene.glsl"
#include "common/payload.glsl"
#include "common/gbuffer_encode.glsl"

layout(set = 1, binding = kPassBindingPosition, rgba32f) uniform writeonly image2D gPosition;
layout(set = 1, binding = kPassBindingNormal, rgba16f) uniform writeonly image2D gNormal;
layout(set = 1, binding = kPassBindingAlbedo, rgba8) uniform writeonly image2D gAlbedo;
layout(set = 1, binding = kPassBindingMaterial, rgba16f) uniform writeonly image2D gMaterial;
layout(set = 1, binding = kPassBindingCoat, rgba16f) uniform writeonly image2D gCoat;
layout(set = 1, binding = kPassBindingMotion, rg32f) uniform writeonly image2D gMotion;

layout(location = 0) rayPayloadEXT HitPayload payload;

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  // The pixel centre's ray, as the rasterizer samples it.
  vec2 ndc = (vec2(pixel) + 0.5) / camera.resolution * 2.0 - 1.0;
  vec4 v = camera.projInverse * vec4(ndc, 0.5, 1.0);
  vec3 d = normalize(mat3(camera.viewInverse) * (v.xyz / v.w));
  traceRayEXT(tlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 0, camera.position, 0.0, d, 1e30, 0);
  if (payload.t < 0.0) {
    // The raster pass's clear values: w = -1 marks the background (common/gbuffer.glsl).
    imageStore(gPosition, pixel, vec4(0.0));
    imageStore(gNormal, pixel, vec4(0.0, 0.0, 0.0, -1.0));
    imageStore(gAlbedo, pixel, vec4(0.0));
    imageStore(gMaterial, pixel, vec4(0.0, 0.0, 0.0, -1.0));
    imageStore(gMotion, pixel, vec4(0.0));
    return;
  }
  SceneTriangle t = loadTriangle(payload.instance, payload.geometry, payload.primitive);
  SurfaceHit h = surfaceOf(t, payload.bary);
  SurfaceFrame f;
  mat3 toWorld = mat3(t.instance.objectToWorld);
  f.e1 = toWorld * (t.v1.position - t.v0.position);
  f.e2 = toWorld * (t.v2.position - t.v0.position);
  f.du1 = vec2(t.v1.u, t.v1.v) - vec2(t.v0.u, t.v0.v);
  f.du2 = vec2(t.v2.u, t.v2.v) - vec2(t.v0.u, t.v0.v);
  bool frontSide = dot(d, h.geometryNormal) < 0.0;
  bool withCoat = materials[h.material].clearcoat > 0.0;  // gbuffer.coat is full size then
  GbufferOut o = encodeGbuffer(h.material, h.position, h.normal, h.uv, frontSide, f, withCoat);
  imageStore(gPosition, pixel, o.position);
  imageStore(gNormal, pixel, o.normal);
  imageStore(gAlbedo, pixel, o.albedo);
  imageStore(gMaterial, pixel, o.material);
  imageStore(gMotion, pixel, vec4(o.motion, 0.0, 0.0));
  if (withCoat) imageStore(gCoat, pixel, o.coat);
}
