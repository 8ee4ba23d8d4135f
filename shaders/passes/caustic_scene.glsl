// Scene bindings of caustic_trace (and the passes sharing its layout): set 0, bindings from
// shared/caustics.h. Include after shared/scene_types.h and shared/caustics.h.
#ifndef CAUSTICS_SHADERS_PASSES_CAUSTIC_SCENE_GLSL
#define CAUSTICS_SHADERS_PASSES_CAUSTIC_SCENE_GLSL

layout(set = 0, binding = 0) uniform accelerationStructureEXT sceneTlas;
layout(set = 0, binding = 1, scalar) readonly buffer Vertices {
  GpuVertex vertices[];
};
layout(set = 0, binding = 2, scalar) readonly buffer Indices {
  uint indices[];
};
layout(set = 0, binding = 3, scalar) readonly buffer Geometries {
  GpuGeometry geometries[];
};
layout(set = 0, binding = 4, scalar) readonly buffer Instances {
  GpuInstance instances[];
};
layout(set = 0, binding = 5, scalar) readonly buffer Materials {
  GpuMaterial materials[];
};
layout(set = 0, binding = 6, scalar) readonly buffer Lights {
  GpuLight lights[];
};
layout(set = 0, binding = 7, scalar) readonly buffer LightViews {
  GpuLightView lightViews[];
};
layout(set = 0, binding = 15, scalar) readonly buffer LayerViews {
  uint layerViews[];
};
layout(set = 0, binding = 16, scalar) readonly buffer ViewInstances {
  uint viewInstances[];
};
// The area lights' triangles (world space): where their caustic rays start.
layout(set = 0, binding = kCausticBindingEmitters, scalar) readonly buffer Emitters {
  GpuEmitter emitters[];
};

// The trace-only baseline's segment log (shared/caustics.h): written by caustic_trace, replayed by
// caustic_trace_only. A 1-element stand-in when the baseline is off.
layout(set = 0, binding = kCausticBindingSegmentCounts, scalar) buffer SegmentCounts {
  uint segmentCounts[];
};
layout(set = 0, binding = kCausticBindingSegments, scalar) buffer Segments {
  CausticSegment segments[];
};
// The ray traceTexelRay is called for, among the dispatch's texel rays (texel index times the
// rays a texel may have, plus k; set by passes/caustic_texel_rays.glsl): its slots in the log.
uint texelRayIndex;

// The scene's material textures (common/material.glsl reads them by these names).
layout(set = 0, binding = kCausticBindingTextures) uniform sampler2D textures[];
#include "common/material.glsl"
#include "common/triangle.glsl"

// The light maps of one texture array (one layer per light view).
layout(set = 0, binding = 12,
       rgba32f) uniform image2DArray mapPosition;                        // xyz world, w 1: specular
layout(set = 0, binding = 13, rgba16f) uniform image2DArray mapNormal;   // xyz world shading normal
layout(set = 0, binding = 14, r32ui) uniform uimage2DArray mapMaterial;  // material + 1, 0: none

layout(push_constant, scalar) uniform Push {
  CausticPush pc;
};

// Texel (x, y) of a light view -> NDC of its centre. light_maps rasterizes the same grid: with
// the viewport (0, 0, res, res), pixel (x, y) covers NDC [x, x + 1] * 2 / res - 1 (Vulkan: row 0
// at NDC y = -1), and a triangle covers the pixel iff it contains this centre.
vec2 texelNdc(uvec2 texel, uint resolution) {
  return (vec2(texel) + 0.5) / float(resolution) * 2.0 - 1.0;
}

// The light view's ray through a texel centre, in world space: origin and unit direction.
// Perspective: from the light's position through the texel; orthographic: parallel to the view's
// -z from the texel on the near plane.
void texelRay(GpuLightView v, vec2 ndc, out vec3 origin, out vec3 dir) {
  mat4 invProj = inverse(v.proj);
  vec4 nearP = invProj * vec4(ndc, 0.0, 1.0);
  vec4 farP = invProj * vec4(ndc, 1.0, 1.0);
  vec3 a = nearP.xyz / nearP.w;
  vec3 b = farP.xyz / farP.w;
  if (v.projection == 0u) {
    origin = (v.viewInverse * vec4(0.0, 0.0, 0.0, 1.0)).xyz;
    dir = normalize(mat3(v.viewInverse) * a);
  } else {
    origin = (v.viewInverse * vec4(a, 1.0)).xyz;
    dir = normalize(mat3(v.viewInverse) * (b - a));
  }
}

bool viewCoversInstance(uint view, uint instance) {
  uint word = viewInstances[view * pc.instanceWords + instance / 32u];
  return (word & (1u << (instance % 32u))) != 0u;
}

#endif
