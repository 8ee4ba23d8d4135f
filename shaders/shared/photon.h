// Mixed caustics (L S+ D S+ E): inverse photon maps as photon spheres (method.md, "Mixed caustics";
// docs/runtime.md, "Mixed caustics"). Shared by runtime/passes/src/photon_*.cpp and the shaders
// photon_map.*, photon_sort.comp, photon_sphere.* and the sphere test in caustic_trace_body.glsl.
//
// Frame: photon_map (raygen per G-buffer pixel with a specular part) writes PhotonRecords and
// per-object counts -> host step (reads the counts) -> photon_spheres (photon_sort.comp scatters
// the records into per-object AABB slices; one BLAS per object, one TLAS) -> caustic_trace tests
// the spheres and adds to `caustics_mixed`.
#ifndef CAUSTICS_SHADERS_SHARED_PHOTON_H
#define CAUSTICS_SHADERS_SHARED_PHOTON_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

// Descriptor set 1 of the caustic pipeline layout (set 0: shared/caustics.h), owned by the photon
// code (PhotonState); photon_map, photon_sort and caustic_trace bind it.
CAUSTICS_CONST(uint, kPhotonSet, 1u);
CAUSTICS_CONST(uint, kPhotonBindingTlas, 0u);       // the photon-sphere TLAS (partially bound)
CAUSTICS_CONST(uint, kPhotonBindingRecords, 1u);    // PhotonRecord[capacity]
CAUSTICS_CONST(uint, kPhotonBindingCounters, 2u);   // PhotonCounters (+ uint per object)
CAUSTICS_CONST(uint, kPhotonBindingSlots, 3u);      // uint per AABB slot: record index
CAUSTICS_CONST(uint, kPhotonBindingAabbs, 4u);      // float[6] per slot (VkAabbPositionsKHR)
CAUSTICS_CONST(uint, kPhotonBindingSlices, 5u);     // uint per object: first slot of its slice
CAUSTICS_CONST(uint, kPhotonBindingFrame, 6u);      // PhotonFrame (host-written per frame)
CAUSTICS_CONST(uint, kPhotonBindingMixed, 7u);      // caustics_mixed accumulation (caustics.h)
CAUSTICS_CONST(uint, kPhotonBindingCamera, 8u);     // GpuCamera
CAUSTICS_CONST(uint, kPhotonBindingPosition, 9u);   // gbuffer.position (rgba32f)
CAUSTICS_CONST(uint, kPhotonBindingNormal, 10u);    // gbuffer.normal (rgba16f)
CAUSTICS_CONST(uint, kPhotonBindingMaterial, 11u);  // gbuffer.material (rgba16f)
CAUSTICS_CONST(uint, kPhotonBindingStats, 12u);     // PhotonStats
// Same-traversal variant: the scene instances plus the photon-sphere BLASes in one TLAS (partially
// bound: only when the frame has records), the per-ray candidate lists (uvec2 (slot, t bits) x
// kPhotonMaxCandidates per caustic_trace launch index).
CAUSTICS_CONST(uint, kPhotonBindingSceneTlas, 13u);
CAUSTICS_CONST(uint, kPhotonBindingCandidates, 14u);
CAUSTICS_CONST(uint, kPhotonBindingKeys, 15u);    // uint per AABB slot: Morton key (photon_sort)
CAUSTICS_CONST(uint, kPhotonBindingAlbedo, 16u);  // gbuffer.albedo (rgba8)
CAUSTICS_CONST(uint, kPhotonBindingCoat, 17u);    // gbuffer.coat (rgba16f; render_passes.h)

// Hit groups / miss shaders of the caustic_trace pipeline (group 0 / miss 0: scene triangles).
CAUSTICS_CONST(uint, kPhotonHitGroupDeposit, 1u);  // rint + rahit: deposits (second trace)
CAUSTICS_CONST(uint, kPhotonMissIndex, 1u);        // photon_sphere.rmiss: no-op
// Same traversal: the sphere instances of the scene+spheres TLAS select hit group 2 (rint +
// photon_sphere_collect.rahit: appends (slot, t) to the ray's candidate list) through their
// instance SBT offset; the scene instances keep offset 0 (caustic.rchit, unchanged).
CAUSTICS_CONST(uint, kPhotonHitGroupCollect, 2u);
// Instance masks in that TLAS: the scene's instances keep the package's bits (formats
// InstanceMask, bits 0-1), the sphere BLASes get bit 7; a scene-only trace culls with 0x7F.
CAUSTICS_CONST(uint, kPhotonSphereMask, 0x80u);
CAUSTICS_CONST(uint, kPhotonSceneOnlyMask, 0x7Fu);
// Bound of a ray's candidate list; more spheres than this on one segment are dropped (counted:
// PhotonStats::candidateOverflows / candidatesDropped).
CAUSTICS_CONST(uint, kPhotonMaxCandidates, 16u);
// PhotonFrame::photonTest: how caustic_trace tests the spheres (FrameSettings::photonTest).
CAUSTICS_CONST(uint, kPhotonTestSecondTrace, 0u);
CAUSTICS_CONST(uint, kPhotonTestSameTraversal, 1u);
// photon_sort.comp modes (PhotonSortPush::mode).
CAUSTICS_CONST(uint, kPhotonSortScatter, 0u);  // records -> slots, keys, AABBs
CAUSTICS_CONST(uint, kPhotonSortStep, 1u);     // one bitonic compare-exchange step per slice
CAUSTICS_CONST(uint, kPhotonSortAabbs, 2u);    // sorted slots -> AABBs
CAUSTICS_CONST(uint, kPhotonSortLocal, 3u);    // the steps with j < 128 in shared memory
CAUSTICS_CONST(uint, kPhotonPayloadLocation, 1u);
// A light hit gathers a record only when their normals agree (same surface side; rejects spheres
// reaching around corners onto another surface).
CAUSTICS_CONST(float, kPhotonNormalCos, 0.5f);
// Floor of the cone width, relative to pixelSpread * path length: keeps spheres at a focus finite.
CAUSTICS_CONST(float, kPhotonMinWidthFraction, 0.1f);

// One inverse-photon-map entry: a diffuse point a camera path reached after >= 1 specular event.
struct PhotonRecord {
  vec3 position;  // world
  float radius;   // integration sphere (docs/runtime.md, "Mixed caustics": the radius rule)
  vec3 normal;    // world shading normal on the camera path's side, unit
  uint pixel;     // owning pixel, y * width + x
  // T_cam * (n_r / n_s)^2 * (rho / pi) / (pi r^2): a light segment of flux Phi ending inside the
  // sphere adds weight * Phi to the pixel (photon-mapping estimate, method.md (2)).
  vec3 weight;
  uint object;  // package instance (the BLAS this sphere goes into)
};
CAUSTICS_ASSERT_SIZE(PhotonRecord, 48);

// Written by photon_map (atomics); followed by one uint count per object (package instance).
struct PhotonCounters {
  uint records;    // records written (<= capacity)
  uint requested;  // records wanted (> records: the capacity overflowed)
  uint specularPixels;
  uint _pad0;
};
CAUSTICS_ASSERT_SIZE(PhotonCounters, 16);

// Host-written before caustic_trace (and photon_sort) of each frame.
struct PhotonFrame {
  uint sphereCount;  // 0: no sphere test at all (empty map: nothing was built)
  uint objects;
  uint width;
  uint capacity;      // records
  float pixelSpread;  // camera pixel angle alpha = 2 tan(fovY / 2) / height (radians)
  float radiusScale;  // k of the radius rule
  uint photonTest;    // kPhotonTestSecondTrace / kPhotonTestSameTraversal
  uint _pad1;
};
CAUSTICS_ASSERT_SIZE(PhotonFrame, 32);

struct PhotonStats {
  uint sphereHits;          // record deposits (a light segment ended inside a sphere)
  uint sphereTests;         // sphere tests (one per light hit on a diffuse/mixed surface)
  uint candidateOverflows;  // same traversal: segments whose candidate list overflowed
  uint invalid;             // NaN/Inf deposits dropped (must stay 0)
  uint saturated;           // fixed point: saturated adds
  uint candidatesDropped;   // same traversal: candidates past kPhotonMaxCandidates
  uint candidates;          // same traversal: candidates collected (t <= closest hit or not)
  uint _pad2;
};
CAUSTICS_ASSERT_SIZE(PhotonStats, 32);

// Push constants of photon_sort.comp (its own pipeline layout: set 0 + set 1 + this range).
struct PhotonSortPush {
  uint mode;         // kPhotonSort*
  uint k;            // bitonic: size of the sequences being merged (power of two)
  uint j;            // bitonic: compare distance
  uint slots;        // kPhotonSortAabbs: slots to visit
  vec4 boundsMin;    // Morton keys: the scene's bounds (xyz), quantized to 10 bits per axis
  vec4 boundsScale;  // xyz = 1023 / extent
};
CAUSTICS_ASSERT_SIZE(PhotonSortPush, 48);

// Payload of photon_map's own closest hit / miss (location 0): the caustic hit plus the surface
// curvature along the ray cone (for the cone's spread at the next specular event).
struct PhotonHit {
  vec3 position;
  float t;  // < 0: miss
  vec3 normal;
  uint material;
  vec3 geoNormal;
  uint instance;
  vec2 uv;  // texture coordinates at the hit (the raygen evaluates the material there)
  uint _padUv;
  float curvature;  // mean normal curvature of the hit triangle, for the stored normal (1/m)
};
CAUSTICS_ASSERT_SIZE(PhotonHit, 64);

// Payload of the sphere traces (location kPhotonPayloadLocation).
struct PhotonGather {
  vec3 phi;  // flux of the light segment
  uint _pad0;
  vec3 position;  // the segment's end (the light hit)
  uint _pad1;
  vec3 normal;  // light hit's shading normal on the light's side
  uint _pad2;
};
CAUSTICS_ASSERT_SIZE(PhotonGather, 48);

CAUSTICS_SHADER_END

#endif  // CAUSTICS_SHADERS_SHARED_PHOTON_H
