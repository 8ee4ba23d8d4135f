#version 460
// caustic_trace_only: the trace-only baseline of caustic_trace (issue 3 §7; docs/bench/README.md).
// Generates exactly caustic_trace's first-segment rays (same texels, same fractional-N rule, same
// jittered texelRay origins and directions, same RNG stream) and traces them against the same TLAS
// with a minimal closest hit / miss (payload: t only), with no shading, no path and no deposit.
// Its time over the same rays in the same frame bounds what caustic_trace's first segments could
// cost: the traversal limit.
//
// DUPLICATION: the texel loop below copies caustic_trace_body.glsl's main() (up to its first
// traceRayEXT); keep the two in step. Checked by runtime_caustics_test (TraceOnly*): the ray count
// equals N x the light maps' covered texels, the first-segment count of caustic_trace.
//
// Host binds: set 0 as passes/caustic_scene.glsl plus stats (binding 11, CausticStats: adds to
// traceOnlyRays, one atomic per invocation); push constants CausticPush.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/optics.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"

layout(set = 0, binding = 11, scalar) buffer Stats { CausticStats stats; };

layout(location = 0) rayPayloadEXT float hitT;

uint rngState;
float rnd() {
  rngState = pcgHash(rngState);
  return uintToUnitFloat(rngState);
}

void main() {
  uvec3 id = gl_LaunchIDEXT;
  uint view = layerViews[id.z];
  if (view == kCausticNoView) return;
  GpuLightView v = lightViews[view];
  if (v.rayBudget == 0u) return;
  ivec3 texel = ivec3(id);
  if (imageLoad(mapPosition, texel).w == 0.0 || imageLoad(mapMaterial, texel).x == 0u) return;
  vec2 ndc = texelNdc(id.xy, pc.resolution);
  vec2 texelNdcSize = vec2(2.0 / float(pc.resolution));

  float nRays = max(pc.raysPerTexel, 0.0);
  uint whole = uint(floor(nRays));
  float frac = nRays - float(whole);
  uint texelIndex = (id.z * pc.resolution + id.y) * pc.resolution + id.x;
  uint stream = pcgHash(pcgHash(pc.seed) ^ (pc.frame * 0x9E3779B9u));
  uint count = whole + (frac > 0.0 ? 1u : 0u);
  uint traced = 0u;
  for (uint k = 0u; k < count; ++k) {
    if (k == whole) {
      float u = uintToUnitFloat(texelIndex * 2654435769u + stream);
      if (u >= frac) break;
    }
    rngState = pcgHash(stream ^ pcgHash(texelIndex * 64u + k));
    vec2 ndcJ = ndc + (vec2(rnd(), rnd()) - 0.5) * texelNdcSize;
    vec3 origin, dir;
    texelRay(v, ndcJ, origin, dir);
    hitT = -1.0;
    traceRayEXT(sceneTlas, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 0, origin, 1e-4, dir, 1e30, 0);
    traced++;
  }
  if (traced > 0u) atomicAdd(stats.traceOnlyRays, traced);
}
