// The photon-sphere test of caustic_trace (mixed caustics; docs/runtime.md, "Mixed caustics"):
// a light-ray segment that ends on a diffuse or mixed surface after >= 1 specular event traces
// the photon-sphere TLAS (set 1) with a second traceRayEXT over the segment's last eps, ending
// at its closest hit; the intersection shader reports every sphere this piece reaches and the
// any-hit shader (photon_sphere_body.glsl) deposits weight * Phi into the owning pixel of
// `caustics_mixed` when the hit lies inside the sphere. tMax = the closest hit, so no sphere
// beyond the segment's end is ever counted. Skipped (no trace) when the frame built no spheres.
// Include after shared/photon.h, shared/scene_types.h and the stats buffer; the includer provides
// maxComponent().
#ifndef CAUSTICS_SHADERS_PASSES_PHOTON_GATHER_GLSL
#define CAUSTICS_SHADERS_PASSES_PHOTON_GATHER_GLSL

#include "passes/photon_set.glsl"

layout(location = 1) rayPayloadEXT PhotonGather photonGather;

// x: the light hit, n: its shading normal on the light's side, d: the segment's unit direction,
// phi: the flux arriving at x.
void gatherPhotonSpheres(vec3 x, vec3 n, vec3 d, vec3 phi) {
  if (photonFrame.sphereCount == 0u) return;
  float eps = 1e-3 * (1.0 + max(abs(x.x), max(abs(x.y), abs(x.z))));
  photonGather.phi = phi;
  photonGather.position = x;
  photonGather.normal = n;
  traceRayEXT(photonTlas, gl_RayFlagsNoOpaqueEXT | gl_RayFlagsSkipClosestHitShaderEXT, 0xFF,
              kPhotonHitGroupDeposit, 0, kPhotonMissIndex, x - d * eps, 0.0, d, eps, 1);
  atomicAdd(photonStats.sphereTests, 1u);
}

#endif
