// light_maps: the caustic visibility maps of every light view (method.md, "Illumination
// caustics"; docs/runtime.md, "Caustic tracing"), and the state it shares with caustic_trace.
//
// Per package texture array (views grouped by resolution), three 2D-array images, one layer per
// view: `lm_position.<a>` (RGBA32F world position, w = 1 where the texel centre sees a
// specular/mixed surface of the view's instances, 0 elsewhere), `lm_normal.<a>` (RGBA16F world
// shading normal), `lm_material.<a>` (R32UI material index + 1, 0 = none).
//
// The maps are rasterized, as the method does: per view (layer) with a non-zero ray budget, the
// specular/mixed geometries of the view's instances are drawn with a depth test into that layer
// (single-layer views of the arrays as attachments). Only specular surfaces are drawn: diffuse
// occluders are left to caustic_trace, whose rays start from the light and are traced through the
// whole scene.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "caustics/passes/pass.h"
#include "caustics/rt/rt_pipeline.h"
#include "caustics/rt/sbt.h"
#include "caustics/vk/descriptors.h"
#include "caustics/vk/pipeline.h"
#include "caustics/vk/raster.h"
#include "shared/caustics.h"

namespace caustics::formats {
struct LightViewRecord;
}

namespace caustics::passes {

// Tunables of the caustic passes (documented in docs/runtime.md, "Caustic tracing").
struct CausticOptions {
  std::filesystem::path spirvDir;   // empty: defaultSpirvDir()
  float specularRoughness = 0.1f;   // the baker's specular threshold (ClassifyThresholds)
  float depthRelTolerance = 0.01f;  // camera depth test: 1 % of the depth...
  // ... plus this fraction of the scene's bounding-sphere radius (GpuScene bounds): an absolute
  // term that scales with the scene (a fixed 2 mm was half a 1e-3-scale scene).
  float depthSceneTolerance = 1e-3f;
  bool forceFixedPoint = false;  // tests: the uint fallback even with float atomics
};

// $CAUSTICS_SPIRV_DIR if set, else the build tree's spirv/ folder.
std::filesystem::path defaultSpirvDir();

// Whether the accumulation buffers are fixed point on this device (composite: set the
// specialization constant kCausticsFixedPointConstantId to this).
bool causticsFixedPoint(const vk::Device& device, const CausticOptions& options = {});

// The clip transform light_maps rasterizes view `v` with: the baked projection's x, y and w rows
// (so the texel grid is exactly that of caustic_trace's texelNdc / texelRay) times the view
// matrix, with the depth row replaced by a reversed depth without a far plane: perspective
// z_ndc = n' / w with n' = 1e-3 x the baked near distance, orthographic z_ndc = 1 - (d - n) /
// (1000 (f - n)) for depth d along the view. A surface beyond the baked near/far range (not in
// the fit, but in front of the light) is still drawn, as the ray from the light would hit it.
// Throws std::invalid_argument naming the view when the projection has neither form.
glm::mat4 lightMapRasterMatrix(const formats::LightViewRecord& v, uint32_t viewIndex);

// Names of the light-map images of texture array `a`.
std::string lightMapName(const char* kind, uint32_t array);  // kind: "lm_position", ...
inline constexpr const char* kCausticStatsBuffer = "caustics.stats";
// The trace-only baseline's segment log of an array (lightMapName(kind, a); shared/caustics.h):
// caustic_trace writes it, caustic_trace_only reads it.
inline constexpr const char* kSegmentCounts = "caustics_segment_counts";
inline constexpr const char* kSegments = "caustics_segments";

// Resources and pipelines shared by light_maps and caustic_trace (one per frame graph).
class CausticState {
 public:
  // The stages of the caustic set (set 0) and its push constants: every ray-tracing stage that
  // reads the scene (any-hit: the alpha test, common/alpha_test.glsl).
  static constexpr VkShaderStageFlags kStages =
      VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR |
      VK_SHADER_STAGE_MISS_BIT_KHR | VK_SHADER_STAGE_ANY_HIT_BIT_KHR;
  explicit CausticState(CausticOptions options) : m_options(std::move(options)) {}
  void setScene(scene::GpuScene& scene, FrameResources& resources, const FrameSettings& settings);

  struct MapArray {
    uint32_t resolution = 0;
    uint32_t layers = 0;     // views (image layers: at least 2, so the view is a 2D array)
    bool anyBudget = false;  // some view of it has a non-zero ray budget
    vk::Image position, normal, material;
    vk::Buffer layerViews;  // uint per image layer: light view index, kCausticNoView
    // The trace-only baseline's segment log (shared/caustics.h; 1-element stand-ins without it).
    vk::Buffer segmentCounts, segments;
    VkDescriptorSet set = VK_NULL_HANDLE;
  };

  const CausticOptions& options() const { return m_options; }
  bool fixedPoint() const { return m_fixedPoint; }
  bool needed() const { return m_needed; }
  std::vector<MapArray>& arrays() { return m_arrays; }
  vk::Buffer& accumulation() { return m_accumulation; }
  vk::Buffer& mixed() { return m_mixed; }  // caustics_mixed (photon spheres, photon_passes.h)
  vk::Buffer& stats() { return m_stats; }
  uint32_t lightsTraced() const { return m_lightsTraced; }
  uint32_t lightsSkipped() const { return m_lightsSkipped; }
  const vk::DescriptorSetLayout& setLayout() const { return m_setLayout; }
  const vk::DescriptorSetLayout& photonSetLayout() const { return m_photonSetLayout; }
  const vk::PipelineLayout& layout() const { return m_layout; }
  shader::CausticPush push(const MapArray& a, const FrameSettings& s) const;
  // (Re)writes every set with the camera and G-buffer position (at setScene: never while a
  // command buffer may use the sets).
  void bindFrame(vk::Buffer& camera, vk::Image& gbufferPosition);
  bool boundTo(const vk::Buffer& camera, const vk::Image& gbufferPosition) const {
    return camera.handle() == m_boundCamera && gbufferPosition.view() == m_boundPosition;
  }

  rt::RtPipeline tracePipeline;
  rt::ShaderBindingTable traceSbt;
  // Set 1 of the trace pipeline (photon spheres), written by PhotonState::setScene.
  VkDescriptorSet photonSet = VK_NULL_HANDLE;

 private:
  void writeSet(MapArray& m, vk::Buffer* camera, vk::Image* gbufferPosition);
  CausticOptions m_options;
  scene::GpuScene* m_scene = nullptr;
  float m_sceneRadius = 0.0f;  // half the diagonal of the scene's world bounds
  bool m_fixedPoint = false;
  bool m_needed = false;
  uint32_t m_instanceWords = 1;
  // The segment log's capacity (traceOnlyBaseline at setScene): rays a texel, segments a ray.
  uint32_t m_logRaysPerTexel = 0, m_logSegments = 0;
  uint32_t m_lightsTraced = 0, m_lightsSkipped = 0;
  vk::DescriptorSetLayout m_setLayout;
  vk::DescriptorSetLayout m_photonSetLayout;  // set 1 (photon_passes.h)
  vk::PipelineLayout m_layout;
  vk::DescriptorPool m_pool;
  std::vector<MapArray> m_arrays;
  vk::Buffer m_viewInstances;
  vk::Buffer m_accumulation, m_mixed, m_stats;
  VkBuffer m_boundCamera = VK_NULL_HANDLE;
  VkImageView m_boundPosition = VK_NULL_HANDLE;
};

class LightMapsPass : public Pass {
 public:
  explicit LightMapsPass(std::shared_ptr<CausticState> state) : m_state(std::move(state)) {}
  std::string_view name() const override { return "light_maps"; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  bool enabled(const FrameContext& ctx) const override;
  void execute(FrameContext& ctx) override;
  // Draws recorded by the last execute() (tests: only the views' specular geometries are drawn).
  uint32_t drawsRecorded() const { return m_drawsRecorded; }

 private:
  struct Draw {
    shader::LightMapPush push;
    uint32_t indexCount;
  };
  // One view's layer: its attachments (single-layer views of the arrays) and draws.
  struct LayerRaster {
    uint32_t resolution = 0;
    vk::ImageView position, normal, material;
    std::vector<Draw> draws;
  };
  std::shared_ptr<CausticState> m_state;
  vk::DescriptorSetLayout m_setLayout;
  vk::PipelineLayout m_layout;
  vk::Pipeline m_pipeline;
  vk::DescriptorPool m_pool;
  VkDescriptorSet m_set = VK_NULL_HANDLE;
  vk::Image m_depth;  // D32, the largest array's resolution, cleared per layer
  std::vector<LayerRaster> m_layers;
  uint32_t m_drawsRecorded = 0;
};

}  // namespace caustics::passes
