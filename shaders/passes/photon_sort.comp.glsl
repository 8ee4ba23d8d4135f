#version 460
// photon_spheres' compute steps (PhotonSortPush::mode):
// - kPhotonSortScatter (one thread per record): scatters the frame's records into their objects'
//   AABB slices: slot = slices[object] + atomicAdd(cursor[object]); slots[slot] = record index,
//   keys[slot] = the Morton code of the record's position in the scene bounds (30 bits), AABB =
//   the record's sphere bounds. The cursors reuse photonObjectCounts, cleared by the host; the
//   host fills every key with 0xFFFFFFFF first, so a slice's tail (count..capacity) sorts last.
// - kPhotonSortStep (x: pair of a slice, y: object): one compare-exchange step (k, j) of a
//   bitonic sort of (key, slot) within each slice whose power-of-two capacity is >= k. The
//   atomic scatter order is arbitrary; sorted slices give BVH builders that split primitives in
//   input order (lavapipe) spatially coherent leaves.
// - kPhotonSortLocal (x: block of 128 slots of a slice, y: object): the steps with j < 128 in
//   shared memory, one dispatch instead of up to 7: k = 0 sorts each block completely (every
//   k <= min(128, capacity)), k >= 256 finishes that merge stage (j = 64 .. 1).
// - kPhotonSortAabbs (one thread per slot): rewrites the AABBs in the sorted slot order.
// Host: set 1 = passes/photon_set.glsl (+ AABBs at binding 4, keys at 15); push constants
// PhotonSortPush (its own pipeline layout).
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/photon.h"
layout(set = 1, binding = 1, scalar) readonly buffer PhotonRecords {
  PhotonRecord photonRecords[];
};
layout(set = 1, binding = 2, scalar) buffer PhotonCountersBlock {
  PhotonCounters photonCounters;
  uint photonObjectCounts[];
};
layout(set = 1, binding = 3, scalar) buffer PhotonSlots {
  uint photonSlots[];
};
layout(set = 1, binding = 4, scalar) writeonly buffer PhotonAabbs {
  float photonAabbs[];
};
// Per object: first slot of its slice, then (at objects + o) its capacity.
layout(set = 1, binding = 5, scalar) readonly buffer PhotonSlices {
  uint photonSlices[];
};
layout(set = 1, binding = 6, scalar) readonly buffer PhotonFrameBlock {
  PhotonFrame photonFrame;
};
layout(set = 1, binding = 15, scalar) buffer PhotonKeys {
  uint photonKeys[];
};
layout(push_constant, scalar) uniform Push {
  PhotonSortPush pc;
};

layout(local_size_x = 64) in;

const uint kBlock = 128u;  // slots per kPhotonSortLocal workgroup (2 per thread)
shared uint sKeys[kBlock];
shared uint sSlots[kBlock];

// One compare-exchange of pair t of a block at slice index `base` (bitonic, as kPhotonSortStep).
void localStep(uint t, uint base, uint n, uint k, uint j) {
  if (2u * t < n) {
    uint e = 2u * j * (t / j) + (t % j);
    bool ascending = ((base + e) & k) == 0u;
    uint ka = sKeys[e], kb = sKeys[e + j];
    if ((ka > kb) == ascending && ka != kb) {
      sKeys[e] = kb;
      sKeys[e + j] = ka;
      uint s = sSlots[e];
      sSlots[e] = sSlots[e + j];
      sSlots[e + j] = s;
    }
  }
  barrier();
}

// 10 bits -> every third bit of 30 (Morton interleave).
uint spreadBits(uint v) {
  v = (v * 0x00010001u) & 0xFF0000FFu;
  v = (v * 0x00000101u) & 0x0F00F00Fu;
  v = (v * 0x00000011u) & 0xC30C30C3u;
  v = (v * 0x00000005u) & 0x49249249u;
  return v;
}

uint mortonKey(vec3 p) {
  uvec3 q = uvec3(clamp((p - pc.boundsMin.xyz) * pc.boundsScale.xyz, vec3(0.0), vec3(1023.0)));
  return (spreadBits(q.x) << 2) | (spreadBits(q.y) << 1) | spreadBits(q.z);
}

void writeAabb(uint slot, PhotonRecord r) {
  uint b = 6u * slot;
  photonAabbs[b + 0u] = r.position.x - r.radius;
  photonAabbs[b + 1u] = r.position.y - r.radius;
  photonAabbs[b + 2u] = r.position.z - r.radius;
  photonAabbs[b + 3u] = r.position.x + r.radius;
  photonAabbs[b + 4u] = r.position.y + r.radius;
  photonAabbs[b + 5u] = r.position.z + r.radius;
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (pc.mode == kPhotonSortScatter) {
    if (i >= photonCounters.records) return;
    PhotonRecord r = photonRecords[i];
    uint slot = photonSlices[r.object] + atomicAdd(photonObjectCounts[r.object], 1u);
    photonSlots[slot] = i;
    photonKeys[slot] = mortonKey(r.position);
    writeAabb(slot, r);
  } else if (pc.mode == kPhotonSortStep) {
    uint o = gl_WorkGroupID.y;
    uint capacity = photonSlices[photonFrame.objects + o];
    if (pc.k > capacity || 2u * i >= capacity) return;
    // Pair i: the element with bit j clear and its partner l = e + j (Batcher's bitonic network).
    uint e = 2u * pc.j * (i / pc.j) + (i % pc.j);
    uint a = photonSlices[o] + e;
    uint b = a + pc.j;
    bool ascending = (e & pc.k) == 0u;
    uint ka = photonKeys[a], kb = photonKeys[b];
    if ((ka > kb) == ascending && ka != kb) {
      photonKeys[a] = kb;
      photonKeys[b] = ka;
      uint s = photonSlots[a];
      photonSlots[a] = photonSlots[b];
      photonSlots[b] = s;
    }
  } else if (pc.mode == kPhotonSortLocal) {
    uint o = gl_WorkGroupID.y;
    uint capacity = photonSlices[photonFrame.objects + o];
    uint base = gl_WorkGroupID.x * kBlock;
    if (base >= capacity || pc.k > capacity) return;  // uniform per workgroup
    uint n = min(kBlock, capacity);                   // capacities are powers of two >= 64
    uint t = gl_LocalInvocationID.x;
    uint first = photonSlices[o] + base;
    for (uint e = t; e < kBlock; e += 64u) {
      sKeys[e] = e < n ? photonKeys[first + e] : 0xFFFFFFFFu;
      sSlots[e] = e < n ? photonSlots[first + e] : 0u;
    }
    barrier();
    if (pc.k == 0u) {
      for (uint k = 2u; k <= n; k *= 2u) {
        for (uint j = k / 2u; j > 0u; j /= 2u)
          localStep(t, base, n, k, j);
      }
    } else {
      for (uint j = kBlock / 2u; j > 0u; j /= 2u)
        localStep(t, base, n, pc.k, j);
    }
    for (uint e = t; e < n; e += 64u) {
      photonKeys[first + e] = sKeys[e];
      photonSlots[first + e] = sSlots[e];
    }
  } else {
    if (i >= pc.slots || photonKeys[i] == 0xFFFFFFFFu) return;
    writeAabb(i, photonRecords[photonSlots[i]]);
  }
}
