#version 460
// Intersection of the photon spheres (procedural AABBs of the photon-sphere BLASes): reports the
// ray segment [tMin, tMax] when it meets the sphere, at t = the entry point clamped to the segment
// (tMin when it starts inside). The entry, not the point closest to the centre: a same-traversal
// ray (photon_sphere_collect.rahit) that ends on a surface inside the sphere entered it before
// its closest hit, so the sphere is reported at t <= that hit (the closest point can lie beyond
// it, where traversal would drop it). The any-hit shaders decide what counts.
// Slot of a sphere = instance custom index (its object's first slot) + primitive index.
// Host binds: set 1 = passes/photon_set.glsl; no specialization constants.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/photon.h"
#include "passes/photon_set.glsl"

void main() {
  PhotonRecord r = photonRecords[photonSlots[gl_InstanceCustomIndexEXT + gl_PrimitiveID]];
  vec3 o = gl_WorldRayOriginEXT;
  vec3 d = gl_WorldRayDirectionEXT;
  // |o + t d - p|^2 = r^2: t = tc -+ sqrt(h / dd), tc the closest approach (ray-sphere).
  float dd = dot(d, d);
  float tc = dot(r.position - o, d) / dd;
  vec3 c = o + tc * d - r.position;
  float h = r.radius * r.radius - dot(c, c);
  if (h < 0.0) return;
  float hw = sqrt(h / dd);
  if (tc + hw < gl_RayTminEXT || tc - hw > gl_RayTmaxEXT) return;
  reportIntersectionEXT(max(tc - hw, gl_RayTminEXT), 0u);
}
