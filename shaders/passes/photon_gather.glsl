// The photon-sphere test of caustic_trace (mixed caustics; docs/runtime.md, "Mixed caustics"),
// two variants chosen per frame by PhotonFrame::photonTest (FrameSettings::photonTest):
// - second trace: a light-ray segment that ends on a diffuse or mixed surface after >= 1
//   specular event traces the photon-sphere TLAS (set 1) with a second traceRayEXT over the
//   segment's last eps, ending at its closest hit; the intersection shader reports every sphere
//   this piece reaches and the any-hit shader (photon_sphere_body.glsl) deposits weight * Phi
//   into the owning pixel of `caustics_mixed` when the hit lies inside the sphere. tMax = the
//   closest hit, so no sphere beyond the segment's end is ever counted.
// - same traversal: tracePath's segment trace (traceLightSegment) runs against one TLAS holding
//   the scene and the sphere BLASes; photon_sphere_collect.rahit appends every sphere the ray
//   enters to a bounded per-ray list, and gatherPhotonSpheres deposits the candidates entered at
//   t <= the closest hit that pass the same estimator (hit inside the sphere, normals agree).
// Both skip the spheres when the frame built none (sphereCount 0).
// Include after shared/photon.h, shared/scene_types.h, the payload `hit` (CausticHit, location 0)
// and the stats buffer; the includer provides maxComponent() and CAUSTICS_FIXED_POINT.
#ifndef CAUSTICS_SHADERS_PASSES_PHOTON_GATHER_GLSL
#define CAUSTICS_SHADERS_PASSES_PHOTON_GATHER_GLSL

#include "passes/photon_set.glsl"
#include "common/ray_offset.glsl"

layout(location = 1) rayPayloadEXT PhotonGather photonGather;

// caustics_mixed (set 1, binding 7; layout shared/caustics.h), written here by the raygen in the
// same-traversal variant (common/caustics.glsl is bound to the illumination buffer already).
layout(set = 1, binding = 7, scalar) buffer PhotonMixedWords {
  uint mixedWords[];
};
#if CAUSTICS_FIXED_POINT
uint addMixedWord(uint index, float v, float u) {
  uint add = uint(min(floor(v / kCausticFixedScale + u), 4294967040.0));
  if (add == 0u) return 0u;
  uint old = atomicAdd(mixedWords[index], add);
  if (old > kCausticFixedSaturated - add) {
    atomicMax(mixedWords[index], kCausticFixedSaturated);
    return 1u;
  }
  return 0u;
}
#else
layout(set = 1, binding = 7, scalar) buffer PhotonMixedFloats {
  float mixedFloats[];
};
uint addMixedWord(uint index, float v, float u) {
  if (v != 0.0) atomicAdd(mixedFloats[index], v);
  return 0u;
}
#endif

bool photonSameTraversal() {
  return photonFrame.photonTest == kPhotonTestSameTraversal && photonFrame.sphereCount != 0u;
}

// tracePath's segment trace. Same traversal: the scene+spheres TLAS, not forced opaque (the
// scene's triangles are opaque geometry, the spheres' AABBs are not, so their any-hit runs), the
// candidate count reset first.
void traceLightSegment(vec3 origin, vec3 d) {
  hit.t = -1.0;
  hit.photonCandidates = 0u;
  if (photonSameTraversal()) {
    traceRayEXT(photonSceneTlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 0, origin, 0.0, d, 1e30, 0);
  } else {
    traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 0, origin, 0.0, d, 1e30, 0);
  }
}

// The exit probe of tracePath (common/ray_offset.glsl exitProbe): diffuse instances only (and
// the spheres in the same traversal, so the candidates are those of the segment that ends on
// the receiver), over [0, tMax].
void traceExitProbe(vec3 origin, vec3 d, float tMax) {
  hit.t = -1.0;
  hit.photonCandidates = 0u;
  if (photonSameTraversal()) {
    traceRayEXT(photonSceneTlas, gl_RayFlagsNoneEXT, kMaskDiffuse | kPhotonSphereMask, 0, 0, 0,
                origin, 0.0, d, tMax, 0);
  } else {
    traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, kMaskDiffuse, 0, 0, 0, origin, 0.0, d, tMax, 0);
  }
}

// x: the light hit, n: its shading normal on the light's side, d: the segment's unit direction,
// phi: the flux arriving at x.
void gatherPhotonSpheres(vec3 x, vec3 n, vec3 d, vec3 phi) {
  if (photonFrame.sphereCount == 0u) return;
  if (photonFrame.photonTest == kPhotonTestSameTraversal) {
    // The candidates of the trace that ended at x (hit.t, hit.photonCandidates: the last
    // traceLightSegment). Spheres entered beyond the closest hit are not where the segment ends.
    uint count = hit.photonCandidates;
    uint kept = min(count, kPhotonMaxCandidates);
    if (count > kPhotonMaxCandidates) {
      atomicAdd(photonStats.candidateOverflows, 1u);
      atomicAdd(photonStats.candidatesDropped, count - kPhotonMaxCandidates);
    }
    if (count != 0u) atomicAdd(photonStats.candidates, count);
    uvec3 id = gl_LaunchIDEXT;
    uint ray = (id.z * gl_LaunchSizeEXT.y + id.y) * gl_LaunchSizeEXT.x + id.x;
    for (uint c = 0u; c < kept; ++c) {
      uvec2 e = photonCandidates[ray * kPhotonMaxCandidates + c];
      if (uintBitsToFloat(e.y) > hit.t) continue;
      PhotonRecord r = photonRecords[photonSlots[e.x]];
      vec3 dx = x - r.position;
      if (dot(dx, dx) > r.radius * r.radius || dot(r.normal, n) < kPhotonNormalCos) continue;
      vec3 radiance = r.weight * phi;
      if (any(isnan(radiance)) || any(isinf(radiance))) {
        atomicAdd(photonStats.invalid, 1u);
        continue;
      }
      // The any-hit's stochastic rounding (same hash), so the variants round alike.
      float u = uintToUnitFloat(pcgHash(r.pixel ^ floatBitsToUint(phi.x)));
      uint base = r.pixel * kCausticWordsPerPixel;
      uint sat = addMixedWord(base, radiance.r, u);
      sat |= addMixedWord(base + 1u, radiance.g, u);
      sat |= addMixedWord(base + 2u, radiance.b, u);
      atomicAdd(mixedWords[base + kCausticCountWord], 1u);  // the deposit count (shared/caustics.h)
      atomicAdd(photonStats.sphereHits, 1u);
      if (sat != 0u) atomicAdd(photonStats.saturated, 1u);
    }
    atomicAdd(photonStats.sphereTests, 1u);
    return;
  }
  // Any segment through x meets every sphere AABB that contains x, and the any-hit keeps only
  // spheres containing x, so the length only sets the cost: a few offsets (relative, so it stays
  // short at every scene scale and far from the origin; common/ray_offset.glsl).
  float eps = max(4.0 * offsetDistance(x, 0.0), 1e-12);
  photonGather.phi = phi;
  photonGather.position = x;
  photonGather.normal = n;
  traceRayEXT(photonTlas, gl_RayFlagsNoOpaqueEXT | gl_RayFlagsSkipClosestHitShaderEXT, 0xFF,
              kPhotonHitGroupDeposit, 0, kPhotonMissIndex, x - d * eps, 0.0, d, eps, 1);
  atomicAdd(photonStats.sphereTests, 1u);
}

#endif
