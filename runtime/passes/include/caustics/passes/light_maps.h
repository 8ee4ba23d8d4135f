// light_maps: the caustic visibility maps of every light view (method.md, "Illumination
// caustics"; docs/runtime.md, "Caustic tracing"), and the state it shares with caustic_trace.
//
// Per package texture array (views grouped by resolution), three 2D-array images, one layer per
// view: `lm_position.<a>` (RGBA32F world position, w = 1 where a specular/mixed surface of the
// view's instances is the first surface the light sees, 0 elsewhere), `lm_normal.<a>` (RGBA16F
// world shading normal), `lm_material.<a>` (R32UI material index + 1, 0 = none).
//
// DEVIATION: the maps are ray traced from the light through each texel centre (first hit kept
// only if it is one of the view's specular instances), not rasterized: same texels, plus occlusion
// by diffuse geometry in front of the specular surfaces.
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
#include "shared/caustics.h"

namespace caustics::passes {

// Tunables of the caustic passes (documented in docs/runtime.md, "Caustic tracing").
struct CausticOptions {
  std::filesystem::path spirvDir;   // empty: defaultSpirvDir()
  float specularRoughness = 0.1f;   // the baker's specular threshold (ClassifyThresholds)
  float depthRelTolerance = 0.01f;  // camera depth test: 1 % of the depth...
  float depthAbsTolerance = 2e-3f;  // ... plus 2 mm
  bool forceFixedPoint = false;     // tests: the uint fallback even with float atomics
};

// $CAUSTICS_SPIRV_DIR if set, else the build tree's spirv/ folder.
std::filesystem::path defaultSpirvDir();

// Whether the accumulation buffers are fixed point on this device (composite: set the
// specialization constant kCausticsFixedPointConstantId to this).
bool causticsFixedPoint(const vk::Device& device, const CausticOptions& options = {});

// Names of the light-map images of texture array `a`.
std::string lightMapName(const char* kind, uint32_t array);  // kind: "lm_position", ...
inline constexpr const char* kCausticStatsBuffer = "caustics.stats";

// Resources and pipelines shared by light_maps and caustic_trace (one per frame graph).
class CausticState {
 public:
  explicit CausticState(CausticOptions options) : m_options(std::move(options)) {}
  void setScene(scene::GpuScene& scene, FrameResources& resources, const FrameSettings& settings);

  struct MapArray {
    uint32_t resolution = 0;
    uint32_t layers = 0;     // views (image layers: at least 2, so the view is a 2D array)
    bool anyBudget = false;  // some view of it has a non-zero ray budget
    vk::Image position, normal, material;
    vk::Buffer layerViews;  // uint per image layer: light view index, kCausticNoView
    VkDescriptorSet set = VK_NULL_HANDLE;
  };

  const CausticOptions& options() const { return m_options; }
  bool fixedPoint() const { return m_fixedPoint; }
  bool needed() const { return m_needed; }
  std::vector<MapArray>& arrays() { return m_arrays; }
  vk::Buffer& accumulation() { return m_accumulation; }
  vk::Buffer& stats() { return m_stats; }
  uint32_t lightsTraced() const { return m_lightsTraced; }
  uint32_t lightsSkipped() const { return m_lightsSkipped; }
  const vk::DescriptorSetLayout& setLayout() const { return m_setLayout; }
  const vk::PipelineLayout& layout() const { return m_layout; }
  shader::CausticPush push(const MapArray& a, const FrameSettings& s) const;
  // (Re)writes every set with the camera and G-buffer position (at setScene: never while a
  // command buffer may use the sets).
  void bindFrame(vk::Buffer& camera, vk::Image& gbufferPosition);
  bool boundTo(const vk::Buffer& camera, const vk::Image& gbufferPosition) const {
    return camera.handle() == m_boundCamera && gbufferPosition.view() == m_boundPosition;
  }

  rt::RtPipeline mapPipeline, tracePipeline;
  rt::ShaderBindingTable mapSbt, traceSbt;

 private:
  void writeSet(MapArray& m, vk::Buffer* camera, vk::Image* gbufferPosition);
  CausticOptions m_options;
  scene::GpuScene* m_scene = nullptr;
  bool m_fixedPoint = false;
  bool m_needed = false;
  uint32_t m_instanceWords = 1;
  uint32_t m_lightsTraced = 0, m_lightsSkipped = 0;
  vk::DescriptorSetLayout m_setLayout;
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

 private:
  std::shared_ptr<CausticState> m_state;
};

}  // namespace caustics::passes
