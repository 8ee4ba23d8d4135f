#version 460
// Intersection of the photon spheres (procedural AABBs of the photon-sphere BLASes): reports the
// point of the ray segment [tMin, tMax] closest to the sphere centre when it lies inside the
// sphere (the segment enters or ends in the sphere). The any-hit shaders decide what counts.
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
  float t = clamp(dot(r.position - o, d) / dot(d, d), gl_RayTminEXT, gl_RayTmaxEXT);
  vec3 c = o + t * d - r.position;
  if (dot(c, c) <= r.radius * r.radius) reportIntersectionEXT(t, 0u);
}
