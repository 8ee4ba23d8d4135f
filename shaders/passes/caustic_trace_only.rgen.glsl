#version 460
// caustic_trace_only: the trace-only baseline of caustic_trace (issue 3 §7; docs/bench/README.md).
// Generates exactly caustic_trace's first-segment rays: both take them from one function,
// traceTexelRays (passes/caustic_texel_rays.glsl), and traces them against the same TLAS with a
// minimal closest hit / miss (payload: t only), with no shading, no path and no deposit. Its time
// over the same rays in the same frame bounds what caustic_trace's first segments could cost: the
// traversal limit. Checked by runtime_caustics_test (TraceOnly*): traceOnlyRays equals
// caustic_trace's firstSegmentRays and N x the light maps' covered texels.
//
// Host binds: set 0 as passes/caustic_scene.glsl plus stats (binding 11, CausticStats: adds to
// traceOnlyRays, one atomic per invocation); push constants CausticPush.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/optics.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"

layout(set = 0, binding = 11, scalar) buffer Stats {
  CausticStats stats;
};

layout(location = 0) rayPayloadEXT float hitT;

#include "common/path_rng.glsl"

#include "common/ray_offset.glsl"
#include "passes/caustic_texel_rays.glsl"

void traceTexelRay(TexelRays t, vec2 ndc, vec3 origin, vec3 dir) {
  hitT = -1.0;
  // The same first segment as caustic_trace_body.glsl's traceTexelRay.
  traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 0, origin, offsetDistance(origin, 0.0),
              dir, 1e30, 0);
}

void main() {
  uint traced = traceTexelRays(gl_LaunchIDEXT);
  if (traced > 0u) atomicAdd(stats.traceOnlyRays, traced);
}
