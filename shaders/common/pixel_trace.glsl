// The shared preamble of the per-pixel ray-tracing passes (shading.rgen, observation.rgen; host:
// runtime/passes/src/pixel_trace.cpp): scene set 0 with the TLAS, set 1 = {0..3, 7: G-buffer
// storage images, 4: the pass's output (rgba32f)}, push constants TracePush, and the G-buffer texel
// decoded. Include once, after the #version and GL_EXT_ray_tracing lines.
#ifndef CAUSTICS_COMMON_PIXEL_TRACE_GLSL
#define CAUSTICS_COMMON_PIXEL_TRACE_GLSL

#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#define CAUSTICS_SCENE_TLAS
#include "common/scene.glsl"
#include "common/lighting.glsl"
#include "common/gbuffer.glsl"

layout(push_constant, scalar) uniform Push {
  TracePush pc;
};
layout(set = 1, binding = kPassBindingPosition, rgba32f) uniform readonly image2D gPosition;
layout(set = 1, binding = kPassBindingNormal, rgba16f) uniform readonly image2D gNormal;
layout(set = 1, binding = kPassBindingAlbedo, rgba8) uniform readonly image2D gAlbedo;
layout(set = 1, binding = kPassBindingMaterial, rgba16f) uniform readonly image2D gMaterial;
layout(set = 1, binding = kPassBindingOutput, rgba32f) uniform writeonly image2D outImage;
layout(set = 1, binding = kPassBindingCoat, rgba16f) uniform readonly image2D gCoat;

GbufferTexel loadGbuffer(ivec2 pixel) {
  GbufferTexel g = decodeGbuffer(imageLoad(gPosition, pixel), imageLoad(gNormal, pixel),
                                 imageLoad(gAlbedo, pixel), imageLoad(gMaterial, pixel));
  if (hasGbufferCoat(g)) applyGbufferCoat(g, imageLoad(gCoat, pixel));
  return g;
}

#endif  // CAUSTICS_COMMON_PIXEL_TRACE_GLSL
