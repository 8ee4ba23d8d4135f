// The display transform of the viewer: hdr (the composite, RGBA32F) -> an RGBA8 image that
// vk::Swapchain blits to the window. Records through caustics::vk only (no raw vk*).
#pragma once

#include <cstdint>

#include "caustics/vk/descriptors.h"
#include "caustics/vk/pipeline.h"
#include "caustics/vk/resources.h"

namespace caustics::vk {
class CommandBuffer;
class Device;
}  // namespace caustics::vk

namespace caustics::viewer {

class ToneMapPass {
 public:
  explicit ToneMapPass(vk::Device& device);
  // Tone-maps the mean of the last `sampleCount` hdr frames (1: this one only, restarting the
  // sum) into output(), same size as `hdr`. encodeSrgb: the swapchain is UNORM, so the shader
  // applies the sRGB transfer function itself.
  void cmdRun(vk::CommandBuffer& cmd, vk::Image& hdr, float exposure, bool encodeSrgb,
              uint32_t sampleCount);
  vk::Image& output() { return m_ldr; }

 private:
  void resize(vk::Image& hdr);

  vk::Device& m_device;
  vk::DescriptorSetLayout m_setLayout;
  vk::DescriptorPool m_pool;
  VkDescriptorSet m_set = VK_NULL_HANDLE;
  vk::PipelineLayout m_layout;
  vk::Pipeline m_pipeline;
  vk::Image m_ldr;
  vk::Image m_accum;
  const vk::Image* m_boundHdr = nullptr;
  VkImageView m_boundView = VK_NULL_HANDLE;
};

}  // namespace caustics::viewer
