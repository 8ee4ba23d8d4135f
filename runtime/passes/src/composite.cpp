#include "caustics/passes/render_passes.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#if CAUSTICS_WITH_CAUSTIC_PASSES
#include "shared/caustics.h"
#endif
#include "shared/render_passes.h"

namespace caustics::passes {

PassIo CompositePass::io() const {
  PassIo io;
  io.inputs.push_back({res::kDirect, ResourceKind::Image, vk::state::kComputeRead, false});
  io.inputs.push_back({res::kDirectSampled, ResourceKind::Image, vk::state::kComputeRead, false});
  io.inputs.push_back({res::kObservation, ResourceKind::Image, vk::state::kComputeRead, false});
  io.inputs.push_back(
      {res::kCausticsIllumination, ResourceKind::Buffer, vk::state::kComputeRead, true});
  io.inputs.push_back({res::kCausticsMixed, ResourceKind::Buffer, vk::state::kComputeRead, true});
  for (const char* d : {res::kCausticsIlluminationDenoised, res::kCausticsMixedDenoised,
                        res::kDirectSampledDenoised})
    io.inputs.push_back({d, ResourceKind::Image, vk::state::kComputeRead, true});
  io.outputs.push_back({res::kHdr, ResourceKind::Image, vk::state::kComputeReadWrite, false});
  return io;
}

void CompositePass::setScene(scene::GpuScene& scene, FrameResources& resources,
                             const FrameSettings& settings) {
  using namespace shader;
  vk::Device& device = scene.device();
  m_hdr = makeFrameImage(device, settings.width, settings.height, res::kHdr);
  resources.set(res::kHdr, m_hdr);
  vk::BufferDesc b;
  b.size = 16;
  b.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  b.name = "composite: no caustics";
  m_dummy = vk::Buffer(device, b);
  m_dummyImage = makeFrameImage(device, 1, 1, "composite: no denoised caustics");

  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const VkDescriptorType img = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  const VkDescriptorType buf = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  m_setLayout = vk::DescriptorSetLayout(
      device,
      {{kCompositeBindingDirect, img, 1, cs, false, false, "direct"},
       {kCompositeBindingSampled, img, 1, cs, false, false, "direct_sampled"},
       {kCompositeBindingSampledDenoised, img, 1, cs, false, false, "direct_sampled.denoised"},
       {kCompositeBindingObservation, img, 1, cs, false, false, "observation"},
       {kCompositeBindingIllumination, buf, 1, cs, false, false, "caustics_illumination"},
       {kCompositeBindingMixed, buf, 1, cs, false, false, "caustics_mixed"},
       {kCompositeBindingHdr, img, 1, cs, false, false, "hdr"},
       {kCompositeBindingIlluminationDenoised, img, 1, cs, false, false,
        "caustics_illumination.denoised"},
       {kCompositeBindingMixedDenoised, img, 1, cs, false, false, "caustics_mixed.denoised"}},
      "composite");
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&m_setLayout, 1}};
  m_pool = vk::DescriptorPool(device, sets, "composite");
  m_set = m_pool.allocate(m_setLayout, 0, "composite");
  m_hasIllumination = resources.has(res::kCausticsIllumination);
  m_hasMixed = resources.has(res::kCausticsMixed);
  m_hasIlluminationDenoised = resources.has(res::kCausticsIlluminationDenoised);
  m_hasMixedDenoised = resources.has(res::kCausticsMixedDenoised);
  m_hasSampledDenoised = resources.has(res::kDirectSampledDenoised);
  auto denoised = [&](bool has, const char* name) -> vk::Image& {
    return has ? resources.image(name) : m_dummyImage;
  };
  vk::DescriptorWriter(m_setLayout)
      .image(kCompositeBindingDirect, resources.image(res::kDirect), VK_IMAGE_LAYOUT_GENERAL)
      .image(kCompositeBindingSampled, resources.image(res::kDirectSampled),
             VK_IMAGE_LAYOUT_GENERAL)
      .image(kCompositeBindingSampledDenoised,
             denoised(m_hasSampledDenoised, res::kDirectSampledDenoised), VK_IMAGE_LAYOUT_GENERAL)
      .image(kCompositeBindingObservation, resources.image(res::kObservation),
             VK_IMAGE_LAYOUT_GENERAL)
      .buffer(kCompositeBindingIllumination,
              m_hasIllumination ? resources.buffer(res::kCausticsIllumination) : m_dummy)
      .buffer(kCompositeBindingMixed, m_hasMixed ? resources.buffer(res::kCausticsMixed) : m_dummy)
      .image(kCompositeBindingHdr, m_hdr, VK_IMAGE_LAYOUT_GENERAL)
      .image(kCompositeBindingIlluminationDenoised,
             denoised(m_hasIlluminationDenoised, res::kCausticsIlluminationDenoised),
             VK_IMAGE_LAYOUT_GENERAL)
      .image(kCompositeBindingMixedDenoised,
             denoised(m_hasMixedDenoised, res::kCausticsMixedDenoised), VK_IMAGE_LAYOUT_GENERAL)
      .update(device, m_set);
  const VkDescriptorSetLayout layouts[] = {m_setLayout.handle()};
  const VkPushConstantRange push{cs, 0, sizeof(CompositePush)};
  m_layout = vk::PipelineLayout(device, layouts, std::span(&push, 1), "composite");
  const auto module = vk::ShaderModule::fromFile(device, spirvDir() / "passes/composite.comp.spv");
  vk::SpecializationConstants constants;
#if CAUSTICS_WITH_CAUSTIC_PASSES
  constants.set(kCausticsFixedPointConstantId, m_fixedPoint ? 1u : 0u);
#endif
  m_pipeline = vk::createComputePipeline(device, m_layout, module, "composite",
                                         constants.empty() ? nullptr : &constants);
}

void CompositePass::execute(FrameContext& ctx) {
  using namespace shader;
  auto source = [&](bool hasBuffer, bool hasDenoised) {
    if (!hasBuffer || !m_causticsActive) return kCompositeSourceNone;
    return hasDenoised && m_denoiseActive ? kCompositeSourceDenoised : kCompositeSourceBuffer;
  };
  const CompositePush push{{ctx.settings.width, ctx.settings.height},
                           source(m_hasIllumination, m_hasIlluminationDenoised),
                           source(m_hasMixed, m_hasMixedDenoised),
                           ctx.settings.compositeLayers,
                           m_hasSampledDenoised && m_sampledDenoiseActive ? 1u : 0u};
  // The dummy is bound where a layer has no denoised image: it must be in GENERAL too.
  ctx.cmd.transition(m_dummyImage, vk::state::kComputeRead);
  ctx.cmd.flushBarriers();
  ctx.cmd.bindPipeline(m_pipeline);
  ctx.cmd.bindDescriptorSet(m_pipeline, 0, m_set);
  ctx.cmd.pushConstants(m_layout, VK_SHADER_STAGE_COMPUTE_BIT, push);
  ctx.cmd.dispatch((ctx.settings.width + 7) / 8, (ctx.settings.height + 7) / 8);
}

}  // namespace caustics::passes
