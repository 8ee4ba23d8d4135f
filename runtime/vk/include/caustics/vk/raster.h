// Rasterization with dynamic rendering (Vulkan 1.3 core, no render passes): graphics pipelines,
// per-layer image views, rendering scopes and draws. Used by the G-buffer and light-map passes.
//
//   Pipeline p = createGraphicsPipeline(device, layout, vert, frag, desc, "gbuffer");
//   cmd.transition(colour, state::kColorAttachment); ...
//   cmdBeginRendering(cmd, colours, &depth, extent);   // flushes pending barriers first
//   cmd.bindPipeline(p); cmdSetViewport(cmd, extent); cmdDraw(cmd, n);
//   cmdEndRendering(cmd);
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "caustics/vk/commands.h"
#include "caustics/vk/pipeline.h"
#include "caustics/vk/resources.h"

namespace caustics::vk {

class Device;

struct GraphicsPipelineDesc {
  std::vector<VkFormat> colorFormats;
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;  // UNDEFINED: no depth attachment
  VkCullModeFlags cullMode = VK_CULL_MODE_NONE;
  VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  bool depthTest = true;
  bool depthWrite = true;
  VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
  const SpecializationConstants* vertexConstants = nullptr;
  const SpecializationConstants* fragmentConstants = nullptr;
};

// A triangle-list pipeline without vertex input (shaders pull vertices from storage buffers);
// viewport and scissor are dynamic. Throws VulkanError naming the pipeline.
Pipeline createGraphicsPipeline(const Device& device, const PipelineLayout& layout,
                                const ShaderModule& vertex, const ShaderModule& fragment,
                                const GraphicsPipelineDesc& desc, std::string name);

// A 2D view of one array layer (mip 0) of an image, e.g. a light-map layer as an attachment.
class ImageView {
 public:
  ImageView() = default;
  ImageView(const Device& device, const Image& image, uint32_t layer, std::string name);
  ~ImageView();
  ImageView(ImageView&& other) noexcept;
  ImageView& operator=(ImageView&& other) noexcept;
  ImageView(const ImageView&) = delete;
  ImageView& operator=(const ImageView&) = delete;
  VkImageView handle() const { return m_view; }

 private:
  const Device* m_device = nullptr;
  VkImageView m_view = VK_NULL_HANDLE;
};

struct RenderingAttachment {
  VkImageView view = VK_NULL_HANDLE;
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;  // COLOR/DEPTH_ATTACHMENT_OPTIMAL
  bool clear = true;                                 // else LOAD
  VkClearValue clearValue{};
};
// The attachment for a whole image in its current (tracked) layout.
RenderingAttachment attachment(const Image& image, VkClearValue clearValue, bool clear = true);

// Flushes pending barriers, then vkCmdBeginRendering over `extent` (STORE for every attachment).
void cmdBeginRendering(CommandBuffer& cmd, std::span<const RenderingAttachment> colors,
                       const RenderingAttachment* depth, VkExtent2D extent);
void cmdEndRendering(CommandBuffer& cmd);
// Viewport (0..1 depth) and scissor covering `extent`.
void cmdSetViewport(CommandBuffer& cmd, VkExtent2D extent);
void cmdDraw(CommandBuffer& cmd, uint32_t vertexCount, uint32_t instanceCount = 1,
             uint32_t firstVertex = 0, uint32_t firstInstance = 0);

}  // namespace caustics::vk
