// Any-hit of the photon spheres, second-trace variant (hit group kPhotonHitGroupDeposit): the
// light segment's end (its closest hit, in the payload) lies in the sphere and the surfaces agree
// (normals within kPhotonNormalCos): add weight * Phi to the record's pixel of `caustics_mixed`,
// then ignore the intersection so traversal reports every sphere (geometry flag
// NO_DUPLICATE_ANY_HIT: each sphere once). Entry points photon_sphere.rahit.glsl (float atomics)
// and photon_sphere_fixed.rahit.glsl (fixed point) include this body with CAUSTICS_FIXED_POINT 0
// / 1. Host binds: set 1 = passes/photon_set.glsl (mixed accumulation at binding 7).
#include "shared/scene_types.h"
#include "shared/optics.h"
#include "shared/caustics.h"
#include "shared/photon.h"
#include "passes/photon_set.glsl"

#define CAUSTICS_ACCUM_SET 1
#define CAUSTICS_ACCUM_BINDING 7
#define CAUSTICS_ACCUM_WRITE
#include "common/caustics.glsl"

layout(location = 1) rayPayloadInEXT PhotonGather gather;

void main() {
  PhotonRecord r = photonRecords[photonSlots[gl_InstanceCustomIndexEXT + gl_PrimitiveID]];
  vec3 c = gather.position - r.position;
  if (dot(c, c) <= r.radius * r.radius && dot(r.normal, gather.normal) >= kPhotonNormalCos) {
    vec3 radiance = r.weight * gather.phi;
    if (any(isnan(radiance)) || any(isinf(radiance))) {
      atomicAdd(photonStats.invalid, 1u);
    } else {
      // Stochastic rounding for fixed point: a hash of the record and the flux bits.
      float u = uintToUnitFloat(pcgHash(r.pixel ^ floatBitsToUint(gather.phi.x)));
      uint sat = addCaustic(r.pixel, radiance, u);
      atomicAdd(photonStats.sphereHits, 1u);
      if (sat != 0u) atomicAdd(photonStats.saturated, 1u);
    }
  }
  ignoreIntersectionEXT;
}
