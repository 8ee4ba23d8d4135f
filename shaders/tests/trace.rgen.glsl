#version 460
// Traces an orthographic grid of rays (TraceParams) and stores each ray's TraceHit.
// Host inputs: set 0 = {0: TLAS, 1: TraceHit[size.x * size.y]}, push constants TraceParams.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "tests/trace_test.h"
#include "tests/trace_common.glsl"

layout(set = 0, binding = kTraceBindingTlas) uniform accelerationStructureEXT tlas;
layout(set = 0, binding = kTraceBindingHits, scalar) writeonly buffer Hits {
  TraceHit hits[];
};

layout(location = 0) rayPayloadEXT TraceHit payload;

void main() {
  const uvec2 pixel = gl_LaunchIDEXT.xy;
  const vec3 origin = params.origin + vec3((vec2(pixel) + 0.5) * params.cellSize, 0.0);
  traceRayEXT(tlas, gl_RayFlagsOpaqueEXT, params.cullMask, 0, 1, 0, origin, 0.0, params.direction,
              params.tMax, 0);
  hits[pixel.y * params.size.x + pixel.x] = payload;
}
