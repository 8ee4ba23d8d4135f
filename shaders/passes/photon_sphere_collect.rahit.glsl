#version 460
// Photon-sphere any-hit, same-traversal variant (hit group kPhotonHitGroupCollect, selected by
// the sphere instances' SBT offset in the scene+spheres TLAS). The closest hit is not known yet
// while traversal runs, so nothing is deposited here: the sphere's slot and entry t go into the
// ray's bounded candidate list (photonCandidates[launch * kPhotonMaxCandidates + n], n counted
// in the scene payload's photonCandidates), and caustic_trace's raygen deposits after the trace
// (photon_gather.glsl: t <= the closest hit, then the second-trace estimator). The intersection
// is ignored, so the scene's closest hit is unaffected and every sphere is visited once
// (NO_DUPLICATE_ANY_HIT).
// Host binds: set 1 = passes/photon_set.glsl (candidates at binding 14).
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "shared/photon.h"
#include "passes/photon_set.glsl"

layout(location = 0) rayPayloadInEXT CausticHit hit;

void main() {
  uint n = hit.photonCandidates;
  if (n < kPhotonMaxCandidates) {
    uvec3 id = gl_LaunchIDEXT;
    uvec3 size = gl_LaunchSizeEXT;
    uint ray = (id.z * size.y + id.y) * size.x + id.x;
    photonCandidates[ray * kPhotonMaxCandidates + n] =
        uvec2(gl_InstanceCustomIndexEXT + uint(gl_PrimitiveID), floatBitsToUint(gl_HitTEXT));
  }
  hit.photonCandidates = n + 1u;
  ignoreIntersectionEXT;
}
