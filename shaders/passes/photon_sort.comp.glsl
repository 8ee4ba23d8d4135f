#version 460
// photon_spheres, step 1: scatters the frame's records into their objects' AABB slices (one
// thread per record): slot = slices[object] + atomicAdd(cursor[object]); AABB = the record's
// sphere bounds; slots[slot] = record index. The BLAS of an object builds exactly its count of
// slots. The cursors reuse photonObjectCounts, cleared by the host.
// Host: set 1 = passes/photon_set.glsl (+ AABBs at binding 4); push constants: none.
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/photon.h"
layout(set = 1, binding = 1, scalar) readonly buffer PhotonRecords { PhotonRecord photonRecords[]; };
layout(set = 1, binding = 2, scalar) buffer PhotonCountersBlock {
  PhotonCounters photonCounters;
  uint photonObjectCounts[];
};
layout(set = 1, binding = 3, scalar) writeonly buffer PhotonSlots { uint photonSlots[]; };
layout(set = 1, binding = 4, scalar) writeonly buffer PhotonAabbs { float photonAabbs[]; };
layout(set = 1, binding = 5, scalar) readonly buffer PhotonSlices { uint photonSlices[]; };

layout(local_size_x = 64) in;

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= photonCounters.records) return;
  PhotonRecord r = photonRecords[i];
  uint slot = photonSlices[r.object] + atomicAdd(photonObjectCounts[r.object], 1u);
  photonSlots[slot] = i;
  uint b = 6u * slot;
  photonAabbs[b + 0u] = r.position.x - r.radius;
  photonAabbs[b + 1u] = r.position.y - r.radius;
  photonAabbs[b + 2u] = r.position.z - r.radius;
  photonAabbs[b + 3u] = r.position.x + r.radius;
  photonAabbs[b + 4u] = r.position.y + r.radius;
  photonAabbs[b + 5u] = r.position.z + r.radius;
}
