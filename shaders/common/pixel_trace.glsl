// The shared preamble of the per-pixel ray-tracing passes (shading.rgen, observation.rgen; host:
// runtime/passes/src/pixel_trace.cpp): scene set 0 with the TLAS, set 1 = {0..3: G-buffer storage
// images, 4: the pass's output (rgba32f)}, push constants TracePush, and the G-buffer texel
// decoded. Include once, after the #version and GL_EXT_ray_tracing lines.
#ifndef CAUSTICS_COMMON_PIXEL_TRACE_GLSL
#define CAUSTICS_COMMON_PIXEL_TRACE_GLSL

#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#define CAUSTICS_SCENE_TLAS
#include "common/scene.glsl"
#include "common/lighting.glsl"

layout(push_constant, scalar) uniform Push {
  TracePush pc;
};
layout(set = 1, binding = kPassBindingPosition, rgba32f) uniform readonly image2D gPosition;
layout(set = 1, binding = kPassBindingNormal, rgba16f) uniform readonly image2D gNormal;
layout(set = 1, binding = kPassBindingAlbedo, rgba8) uniform readonly image2D gAlbedo;
layout(set = 1, binding = kPassBindingMaterial, rgba16f) uniform readonly image2D gMaterial;
layout(set = 1, binding = kPassBindingOutput, rgba32f) uniform writeonly image2D outImage;

// One G-buffer texel (docs/runtime.md, "Resources and formats").
struct GbufferTexel {
  bool background;  // no surface (position.w <= 0)
  vec3 position;
  vec3 normal;       // unit shading normal, on the side the camera sees
  uint material;     // index into materials[]
  bool frontSide;    // the camera sees the geometric front (outside of a closed mesh)
  MaterialSample m;  // textured base colour, metallic, roughness, transmission, class
};

GbufferTexel loadGbuffer(ivec2 pixel) {
  vec4 position = imageLoad(gPosition, pixel);
  vec4 normal = imageLoad(gNormal, pixel);
  vec4 albedo = imageLoad(gAlbedo, pixel);
  vec4 material = imageLoad(gMaterial, pixel);
  GbufferTexel g;
  g.background = position.w <= 0.0 || material.w < 0.0;
  g.position = position.xyz;
  g.normal = g.background ? vec3(0.0, 0.0, 1.0) : normalize(normal.xyz);
  g.material = g.background ? 0u : uint(normal.w + 0.5);
  g.frontSide = albedo.a > 0.5;
  g.m.baseColor = albedo.rgb;
  g.m.metallic = material.x;
  g.m.roughness = material.y;
  g.m.transmission = material.z;
  g.m.alpha = 1.0;
  // The G-buffer keeps no clear coat: its factors (the coat's textures are not applied here).
  g.m.clearcoat = g.background ? 0.0 : materials[g.material].clearcoat;
  g.m.clearcoatRoughness = g.background ? 0.0 : materials[g.material].clearcoatRoughness;
  g.m.materialClass = g.background ? kMaterialDiffuse : uint(material.w + 0.5);
  return g;
}

#endif  // CAUSTICS_COMMON_PIXEL_TRACE_GLSL
