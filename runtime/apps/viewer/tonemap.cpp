#include "tonemap.h"

#include <algorithm>

#include "caustics/passes/scene_set.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/device.h"
#include "shared/viewer.h"

namespace caustics::viewer {

ToneMapPass::ToneMapPass(vk::Device& device) : m_device(device) {
  using namespace shader;
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const VkDescriptorType img = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  m_setLayout = vk::DescriptorSetLayout(device,
                                        {{kTonemapBindingHdr, img, 1, cs, false, false, "hdr"},
                                         {kTonemapBindingLdr, img, 1, cs, false, false, "ldr"},
                                         {kTonemapBindingAccum, img, 1, cs, false, false, "accum"}},
                                        "viewer tonemap");
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&m_setLayout, 1}};
  m_pool = vk::DescriptorPool(device, sets, "viewer tonemap");
  m_set = m_pool.allocate(m_setLayout, 0, "viewer tonemap");
  const VkDescriptorSetLayout layouts[] = {m_setLayout.handle()};
  const VkPushConstantRange push{cs, 0, sizeof(TonemapPush)};
  m_layout = vk::PipelineLayout(device, layouts, std::span(&push, 1), "viewer tonemap");
  const auto module =
      vk::ShaderModule::fromFile(device, passes::spirvDir() / "passes/viewer_tonemap.comp.spv");
  m_pipeline = vk::createComputePipeline(device, m_layout, module, "viewer tonemap");
}

void ToneMapPass::resize(vk::Image& hdr) {
  if (!m_ldr || m_ldr.desc().width != hdr.desc().width ||
      m_ldr.desc().height != hdr.desc().height) {
    vk::ImageDesc d;
    d.format = VK_FORMAT_R8G8B8A8_UNORM;
    d.width = hdr.desc().width;
    d.height = hdr.desc().height;
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    d.name = "viewer ldr";
    m_ldr = vk::Image(m_device, d);
    d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT;
    d.name = "viewer accumulation";
    m_accum = vk::Image(m_device, d);
    m_boundHdr = nullptr;
  }
  // A rebuilt Renderer has a new hdr image: rewrite the set (the previous frame completed).
  if (m_boundHdr != &hdr || m_boundView != hdr.view()) {
    vk::DescriptorWriter(m_setLayout)
        .image(shader::kTonemapBindingHdr, hdr, VK_IMAGE_LAYOUT_GENERAL)
        .image(shader::kTonemapBindingLdr, m_ldr, VK_IMAGE_LAYOUT_GENERAL)
        .image(shader::kTonemapBindingAccum, m_accum, VK_IMAGE_LAYOUT_GENERAL)
        .update(m_device, m_set);
    m_boundHdr = &hdr;
    m_boundView = hdr.view();
  }
}

void ToneMapPass::cmdRun(vk::CommandBuffer& cmd, vk::Image& hdr, float exposure, bool encodeSrgb,
                         uint32_t sampleCount) {
  const bool fresh =
      !m_ldr || m_ldr.desc().width != hdr.desc().width || m_ldr.desc().height != hdr.desc().height;
  resize(hdr);
  if (fresh) sampleCount = 1;  // a new accumulation image holds no sum yet
  cmd.transition(hdr, vk::state::kComputeRead);
  cmd.transition(m_ldr, vk::state::kComputeReadWrite);
  cmd.transition(m_accum, vk::state::kComputeReadWrite);
  const shader::TonemapPush push{{hdr.desc().width, hdr.desc().height},
                                 exposure,
                                 encodeSrgb ? 1u : 0u,
                                 std::max(sampleCount, 1u),
                                 0u};
  cmd.bindPipeline(m_pipeline);
  cmd.bindDescriptorSet(m_pipeline, 0, m_set);
  cmd.pushConstants(m_layout, VK_SHADER_STAGE_COMPUTE_BIT, push);
  cmd.dispatch((hdr.desc().width + 7) / 8, (hdr.desc().height + 7) / 8);
}

}  // namespace caustics::viewer
