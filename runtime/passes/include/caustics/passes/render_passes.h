// The non-caustic render passes (docs/runtime.md): gbuffer (raster), shading and observation (ray
// tracing, one raygen per pixel), composite (compute). Each owns its outputs and registers them in
// FrameResources under the passes::res names.
#pragma once

#include <memory>

#include "caustics/passes/pass.h"
#include "caustics/passes/scene_set.h"
#include "caustics/rt/rt_pipeline.h"
#include "caustics/rt/sbt.h"
#include "caustics/vk/descriptors.h"
#include "caustics/vk/pipeline.h"

namespace caustics::passes {

// The camera buffer read by vertex/fragment shaders, and storage images/buffers in RT shaders.
inline constexpr vk::ResourceState kGraphicsRead{
    VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED};

// Rasterizes every instance into depth (D32) + position, normal, albedo, material, motion, coat;
// or (FrameSettings::gbuffer RayTraced) traces one primary ray per pixel into the same images.
class GbufferPass : public Pass {
 public:
  std::string_view name() const override { return "gbuffer"; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  void execute(FrameContext& ctx) override;

 private:
  void setRayTraced(vk::Device& device);

  vk::Image m_depth, m_position, m_normal, m_albedo, m_material, m_motion, m_coat;
  bool m_hasCoat = false;    // the scene has a clear coat: gbuffer.coat is attached and written
  bool m_rayTraced = false;  // FrameSettings::gbuffer == RayTraced: gbuffer.rgen, no depth image
  SceneSet m_sceneSet;
  vk::PipelineLayout m_layout;
  vk::Pipeline m_pipeline;
  vk::Pipeline m_alphaPipeline;  // MASK / BLEND geometries (none: no such material)
  // The ray-traced variant: set 1 = the G-buffer images as storage images.
  vk::DescriptorSetLayout m_rtSetLayout;
  vk::DescriptorPool m_rtPool;
  VkDescriptorSet m_rtSet = VK_NULL_HANDLE;
  rt::RtPipeline m_rtPipeline;
  rt::ShaderBindingTable m_sbt;
};

// A ray-tracing pass with one raygen per G-buffer pixel writing one RGBA32F image (and, where
// `sampledOutput` names one, a second: shading's Monte Carlo part, kPassBindingSampled).
class PixelTracePass : public Pass {
 public:
  PixelTracePass(std::string name, std::string output, std::string raygen, bool observation,
                 std::string sampledOutput = {});
  std::string_view name() const override { return m_name; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  void execute(FrameContext& ctx) override;
  std::map<std::string, double> stats() const override { return m_stats; }

 private:
  std::string m_name, m_output, m_sampledOutput, m_raygen;
  bool m_observation;
  vk::Image m_image, m_sampledImage;
  vk::Buffer m_sampledWords;  // res::kDirectSampledWords (shading only)
  SceneSet m_sceneSet;
  vk::DescriptorSetLayout m_setLayout;
  vk::DescriptorPool m_pool;
  VkDescriptorSet m_set = VK_NULL_HANDLE;
  vk::PipelineLayout m_layout;
  rt::RtPipeline m_pipeline;
  rt::ShaderBindingTable m_sbt;
  std::map<std::string, double> m_stats;
};

// Direct light (Lambert + shadow rays): delta lights, emission, ambient -> `direct`; the Monte
// Carlo lights (area, environment, angular sources) -> `direct_sampled`.
std::unique_ptr<Pass> makeShadingPass();
// Observation caustics through mirrors and glass -> `observation`.
std::unique_ptr<Pass> makeObservationPass();

// hdr = direct + observation (+ the caustic buffers when present and written this frame, or the
// denoiser's images when it ran), each layer only where FrameSettings::compositeLayers says.
class CompositePass : public Pass {
 public:
  // `causticsFixedPoint`: how the caustic buffers encode their words (shared/caustics.h).
  explicit CompositePass(bool causticsFixedPoint) : m_fixedPoint(causticsFixedPoint) {}
  std::string_view name() const override { return "composite"; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  void execute(FrameContext& ctx) override;
  // Whether the caustic passes ran this frame (else their buffers are read as 0).
  void setCausticsActive(bool active) { m_causticsActive = active; }
  // Whether the denoiser ran this frame (its images then replace the raw caustic buffers).
  void setDenoiseActive(bool active) { m_denoiseActive = active; }
  // Whether the denoiser filtered direct_sampled this frame (a Monte Carlo light exists), so
  // its denoised image replaces the raw one.
  void setSampledDenoiseActive(bool active) { m_sampledDenoiseActive = active; }

 private:
  bool m_fixedPoint;
  bool m_causticsActive = false;
  bool m_denoiseActive = false;
  bool m_sampledDenoiseActive = false;
  bool m_hasIllumination = false, m_hasMixed = false;
  bool m_hasIlluminationDenoised = false, m_hasMixedDenoised = false;
  bool m_hasSampledDenoised = false;
  vk::Image m_hdr;
  vk::Buffer m_dummy;
  vk::Image m_dummyImage;
  vk::DescriptorSetLayout m_setLayout;
  vk::DescriptorPool m_pool;
  VkDescriptorSet m_set = VK_NULL_HANDLE;
  vk::PipelineLayout m_layout;
  vk::Pipeline m_pipeline;
};

}  // namespace caustics::passes
