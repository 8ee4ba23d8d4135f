#version 460
// caustic_trace_only: the trace-only baseline of caustic_trace (issue 3 §7; docs/bench/README.md).
// Traces exactly caustic_trace's scene rays: the first segments from one function both use,
// traceTexelRays (passes/caustic_texel_rays.glsl), then each texel ray's later segments (exit
// probes and path segments) from the log caustic_trace wrote this frame (shared/caustics.h,
// CausticSegment; not in reference mode, whose baseline is the first segments), against the same
// TLAS with a minimal closest hit / miss (payload: t only), with no shading, no path and no
// deposit. Its time over the same rays in the same frame bounds what caustic_trace's rays could
// cost: the traversal limit. Not replayed: mixed caustics' photon-sphere tests (photonStats
// sphereTests, their own TLAS). Checked by runtime_caustics_test (TraceOnly*): traceOnlyRays
// equals caustic_trace's raysTraced, and its first segments N x the light maps' covered texels.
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

uint replayed = 0u;  // segments after the first, from the log

void traceTexelRay(TexelRays t, vec2 ndc, vec3 origin, vec3 dir) {
  hitT = -1.0;
  // The same first segment as caustic_trace_body.glsl's traceFirstSegment.
  traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 0, origin, offsetDistance(origin, 0.0),
              dir, 1e30, 0);
  if (pc.logSegments == 0u) return;
  // The rest of caustic_trace's path for this ray, segment by segment as it traced them.
  uint n = min(segmentCounts[texelRayIndex], pc.logSegments);
  for (uint s = 0u; s < n; ++s) {
    CausticSegment g = segments[texelRayIndex * pc.logSegments + s];
    hitT = -1.0;
    traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, g.mask, 0, 0, 0, g.origin, 0.0, g.dir, g.tMax, 0);
  }
  replayed += n;
}

void main() {
  uint traced = traceTexelRays(gl_LaunchIDEXT) + replayed;
  if (traced > 0u) atomicAdd(stats.traceOnlyRays, traced);
}
