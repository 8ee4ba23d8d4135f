// Set 1 of the caustic pipeline layout: the photon-sphere resources (shared/photon.h).
// Include after shared/scene_types.h and shared/photon.h. Define PHOTON_SET_GBUFFER to declare
// the camera and G-buffer images (photon_map only).
#ifndef CAUSTICS_SHADERS_PASSES_PHOTON_SET_GLSL
#define CAUSTICS_SHADERS_PASSES_PHOTON_SET_GLSL

layout(set = 1, binding = 0) uniform accelerationStructureEXT photonTlas;
layout(set = 1, binding = 1, scalar) buffer PhotonRecords {
  PhotonRecord photonRecords[];
};
layout(set = 1, binding = 2, scalar) buffer PhotonCountersBlock {
  PhotonCounters photonCounters;
  uint photonObjectCounts[];
};
layout(set = 1, binding = 3, scalar) buffer PhotonSlots {
  uint photonSlots[];
};
layout(set = 1, binding = 5, scalar) buffer PhotonSlices {
  uint photonSlices[];
};
layout(set = 1, binding = 6, scalar) readonly buffer PhotonFrameBlock {
  PhotonFrame photonFrame;
};
layout(set = 1, binding = 12, scalar) buffer PhotonStatsBlock {
  PhotonStats photonStats;
};
// Same-traversal variant (partially bound / placeholder-sized unless selected).
layout(set = 1, binding = 13) uniform accelerationStructureEXT photonSceneTlas;
layout(set = 1, binding = 14, scalar) buffer PhotonCandidates {
  uvec2 photonCandidates[];
};

#ifdef PHOTON_SET_GBUFFER
layout(set = 1, binding = 8, scalar) readonly buffer PhotonCamera {
  GpuCamera camera;
};
layout(set = 1, binding = kPhotonBindingPosition, rgba32f) uniform readonly image2D gPosition;
layout(set = 1, binding = kPhotonBindingNormal, rgba16f) uniform readonly image2D gNormal;
layout(set = 1, binding = kPhotonBindingMaterial, rgba16f) uniform readonly image2D gMaterial;
layout(set = 1, binding = kPhotonBindingAlbedo, rgba8) uniform readonly image2D gAlbedo;
layout(set = 1, binding = kPhotonBindingCoat, rgba16f) uniform readonly image2D gCoat;
#endif

#endif
