// Mixed caustics (L S+ D S+ E): inverse photon maps as photon spheres (method.md, "Mixed
// caustics"; docs/runtime.md, "Mixed caustics"). Two passes around a host step:
//
//   photon_map      raygen per G-buffer pixel with a specular part: camera paths by the light-ray
//                   rules; PhotonRecords (shaders/shared/photon.h) + per-object counts.
//   -- host step -- the frame's command buffer is submitted and waited for; the per-object counts
//                   (4 bytes per object) are read back and the AABB slices laid out.
//   photon_spheres  photon_sort.comp scatters the records into per-object AABB slices and
//                   Morton-sorts each slice (bitonic, FrameSettings::photonSort), one BLAS of
//                   procedural AABBs per object (capacity-sized, built with the count), one TLAS
//                   (identity 3x4 transforms), rebuilt every frame; same traversal also one TLAS
//                   of the scene instances plus the sphere BLASes. Skipped when the map is empty.
//   caustic_trace   (caustic_passes.h) tests the spheres (FrameSettings::photonTest): a second
//                   trace per light hit, or candidates of the segment's own trace filtered by
//                   its closest hit; adds to `caustics_mixed`.
//
// Outputs: `caustics_mixed` (cleared by photon_map every frame). Stats: photon_records,
// photon_requested (> records: the capacity overflowed), photon_specular_pixels, photon_objects
// (BLASes built this frame), photon_builds (0 or 1), photon_sphere_tests, photon_sphere_hits,
// photon_invalid, photon_saturated; same traversal: photon_candidates, photon_candidate_overflows
// (segments whose list of kPhotonMaxCandidates overflowed), photon_candidates_dropped.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "caustics/passes/light_maps.h"
#include "caustics/rt/blas.h"
#include "caustics/rt/tlas.h"
#include "shared/photon.h"

namespace caustics::passes {

inline constexpr const char* kPhotonRecords = "photon.records";
inline constexpr const char* kPhotonCounters = "photon.counters";
inline constexpr const char* kPhotonSlots = "photon.slots";
inline constexpr const char* kPhotonAabbs = "photon.aabbs";
inline constexpr const char* kPhotonStats = "photon.stats";

// Set 1 of the caustic pipeline layout (CausticState creates it before its pipelines).
vk::DescriptorSetLayout makePhotonSetLayout(const vk::Device& device);

// The sphere-radius rule r = scale * max(|w|, 0.1 alpha L) / sqrt(pi) (docs/runtime.md): the disc
// of the pixel footprint's area for a cone of width w; alpha = 2 tan(fovY / 2) / height.
float photonPixelSpread(float tanHalfFovY, uint32_t height);

// Reference mode (FrameSettings::reference): progressive photon mapping in the probabilistic
// form of Knaus & Zwicker 2011, each frame an independent estimate whose radius shrinks with the
// frame index i = frame + 1: r_i = r_1 i^((alpha - 1) / 2), so the disc area r_i^2 ~ i^(alpha - 1)
// (their r_{i+1}^2 / r_i^2 = (i + alpha) / (i + 1), asymptotically). Returns the factor
// i^((alpha - 1) / 2) applied to the radius scale k. Pure (tested).
inline constexpr float kReferencePhotonAlpha = 2.0f / 3.0f;
float referencePhotonRadiusFactor(uint32_t frame, float alpha = kReferencePhotonAlpha);

// Per-object AABB slices: object o owns slots [offsets[o], offsets[o] + capacities[o]).
// Capacities grow to the next power of two >= count (at least kMinCapacity) and never shrink, so
// the BLASes are re-created only when an object outgrows its slice. Pure (tested).
struct PhotonSliceLayout {
  static constexpr uint32_t kMinCapacity = 64;
  std::vector<uint32_t> capacities;
  std::vector<uint32_t> offsets;
  uint32_t totalSlots = 0;
  // Grows the capacities for `counts`; returns true when the layout changed.
  bool grow(const std::vector<uint32_t>& counts);
};

class PhotonState {
 public:
  explicit PhotonState(std::shared_ptr<CausticState> caustics) : m_caustics(std::move(caustics)) {}
  void setScene(scene::GpuScene& scene, FrameResources& resources, const FrameSettings& settings);
  bool needed() const { return m_needed; }
  bool mapAvailable() const { return m_needed && m_hasGbuffer; }
  VkDescriptorSet set() const { return m_set; }
  std::shared_ptr<CausticState>& caustics() { return m_caustics; }

  // photon_map: clears the map and the mixed layer, writes the frame constants, traces.
  void cmdMap(FrameContext& ctx);
  // The host step: reads the counts of the completed photon_map.
  void readCounts();
  // photon_spheres: scatter + BLAS/TLAS builds (only when records() > 0).
  void cmdBuildSpheres(FrameContext& ctx);
  uint32_t records() const { return m_recordCount; }
  std::map<std::string, double> stats() const;

 private:
  vk::Buffer m_records, m_counters, m_slots, m_aabbs, m_slices, m_frame, m_keys, m_candidates;
  mutable vk::Buffer m_stats;  // read back by stats() (a staging copy)
  void writeFrame(uint32_t sphereCount);
  void writeSet();
  void createStructures();
  std::shared_ptr<CausticState> m_caustics;
  scene::GpuScene* m_scene = nullptr;
  vk::Device* m_device = nullptr;
  FrameSettings m_settings;
  bool m_needed = false;
  bool m_hasGbuffer = false;
  float m_pixelSpread = 0.0f;
  vk::Buffer* m_camera = nullptr;
  vk::Image* m_position = nullptr;
  vk::Image* m_normal = nullptr;
  vk::Image* m_material = nullptr;
  vk::Image* m_albedo = nullptr;
  vk::Image* m_coat = nullptr;
  uint32_t m_capacity = 0;
  uint32_t m_objects = 0;
  uint32_t m_recordCount = 0, m_requested = 0, m_specularPixels = 0;
  uint32_t m_builtObjects = 0;
  bool m_built = false;
  bool m_ranMap = false;
  std::vector<uint32_t> m_counts;
  PhotonSliceLayout m_layout;
  vk::DescriptorPool m_pool;
  VkDescriptorSet m_set = VK_NULL_HANDLE;
  rt::RtPipeline m_mapPipeline;
  rt::ShaderBindingTable m_mapSbt;
  vk::PipelineLayout m_sortLayout;  // set 0 + set 1 + PhotonSortPush (compute)
  vk::Pipeline m_sortPipeline;
  std::optional<rt::BlasBuilder> m_blases;
  std::optional<rt::TlasBuilder> m_tlas;
  // Same traversal: the scene's instances (mask kPhotonSceneMask, SBT offset 0) and the sphere
  // BLASes (kPhotonSphereMask, SBT offset kPhotonHitGroupCollect) in one TLAS.
  std::optional<rt::TlasBuilder> m_sceneTlas;
  bool m_sameTraversal = false;         // chosen at setScene (the candidate buffer is sized for it)
  uint32_t m_sortSteps = 0;             // bitonic steps recorded this frame
  std::vector<uint32_t> m_blasObjects;  // object of each BLAS
};

class PhotonMapPass : public Pass {
 public:
  explicit PhotonMapPass(std::shared_ptr<PhotonState> state) : m_state(std::move(state)) {}
  std::string_view name() const override { return "photon_map"; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  bool enabled(const FrameContext& ctx) const override;
  void execute(FrameContext& ctx) override;
  bool hostStepAfter() const override { return true; }
  void hostStep(FrameContext& ctx) override;
  std::map<std::string, double> stats() const override { return m_state->stats(); }

 private:
  std::shared_ptr<PhotonState> m_state;
};

class PhotonSpheresPass : public Pass {
 public:
  explicit PhotonSpheresPass(std::shared_ptr<PhotonState> state) : m_state(std::move(state)) {}
  std::string_view name() const override { return "photon_spheres"; }
  PassIo io() const override;
  void setScene(scene::GpuScene&, FrameResources&, const FrameSettings&) override {}
  bool enabled(const FrameContext& ctx) const override;
  void execute(FrameContext& ctx) override;

 private:
  std::shared_ptr<PhotonState> m_state;
};

}  // namespace caustics::passes
