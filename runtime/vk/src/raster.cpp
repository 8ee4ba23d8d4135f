#include "caustics/vk/raster.h"

#include <utility>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::vk {

Pipeline createGraphicsPipeline(const Device& device, const PipelineLayout& layout,
                                const ShaderModule& vertex, const ShaderModule& fragment,
                                const GraphicsPipelineDesc& desc, std::string name) {
  if (desc.colorFormats.empty() && desc.depthFormat == VK_FORMAT_UNDEFINED) {
    fail("graphics pipeline '" + name + "' has neither colour nor depth attachments");
  }
  VkPipelineShaderStageCreateInfo stages[2];
  for (int i = 0; i < 2; ++i) {
    stages[i] = makeStruct<VkPipelineShaderStageCreateInfo>(
        VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
    stages[i].pName = "main";
  }
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vertex.handle();
  stages[0].pSpecializationInfo = desc.vertexConstants ? desc.vertexConstants->info() : nullptr;
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fragment.handle();
  stages[1].pSpecializationInfo = desc.fragmentConstants ? desc.fragmentConstants->info() : nullptr;

  auto vertexInput = makeStruct<VkPipelineVertexInputStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO);
  auto assembly = makeStruct<VkPipelineInputAssemblyStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO);
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  auto viewport = makeStruct<VkPipelineViewportStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO);
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  auto raster = makeStruct<VkPipelineRasterizationStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO);
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = desc.cullMode;
  raster.frontFace = desc.frontFace;
  raster.lineWidth = 1.0f;
  auto multisample = makeStruct<VkPipelineMultisampleStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO);
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  auto depth = makeStruct<VkPipelineDepthStencilStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO);
  const bool hasDepth = desc.depthFormat != VK_FORMAT_UNDEFINED;
  depth.depthTestEnable = hasDepth && desc.depthTest ? VK_TRUE : VK_FALSE;
  depth.depthWriteEnable = hasDepth && desc.depthWrite ? VK_TRUE : VK_FALSE;
  depth.depthCompareOp = desc.depthCompare;
  std::vector<VkPipelineColorBlendAttachmentState> blends(desc.colorFormats.size());
  for (auto& b : blends) {
    b = {};
    b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                       VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  }
  auto blend = makeStruct<VkPipelineColorBlendStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO);
  blend.attachmentCount = static_cast<uint32_t>(blends.size());
  blend.pAttachments = blends.data();
  const VkDynamicState dynamicStates[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  auto dynamic = makeStruct<VkPipelineDynamicStateCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO);
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamicStates;
  auto rendering =
      makeStruct<VkPipelineRenderingCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO);
  rendering.colorAttachmentCount = static_cast<uint32_t>(desc.colorFormats.size());
  rendering.pColorAttachmentFormats = desc.colorFormats.data();
  rendering.depthAttachmentFormat = desc.depthFormat;

  auto info =
      makeStruct<VkGraphicsPipelineCreateInfo>(VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO);
  info.pNext = &rendering;
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vertexInput;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = layout.handle();
  VkPipeline pipeline = VK_NULL_HANDLE;
  CAUSTICS_VK_CHECK(
      vkCreateGraphicsPipelines(device.handle(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  return Pipeline(device, pipeline, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, std::move(name));
}

ImageView::ImageView(const Device& device, const Image& image, uint32_t layer, std::string name)
    : m_device(&device) {
  if (layer >= image.desc().layers) {
    fail("image view '" + name + "': layer " + std::to_string(layer) + " of image '" +
         image.name() + "' with " + std::to_string(image.desc().layers) + " layers");
  }
  auto info = makeStruct<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
  info.image = image.handle();
  info.viewType = VK_IMAGE_VIEW_TYPE_2D;
  info.format = image.format();
  info.subresourceRange = {image.aspect(), 0, 1, layer, 1};
  CAUSTICS_VK_CHECK(vkCreateImageView(device.handle(), &info, nullptr, &m_view));
  device.setName(m_view, name);
}

ImageView::~ImageView() {
  if (m_view) vkDestroyImageView(m_device->handle(), m_view, nullptr);
}

ImageView::ImageView(ImageView&& other) noexcept
    : m_device(other.m_device), m_view(std::exchange(other.m_view, VK_NULL_HANDLE)) {}

ImageView& ImageView::operator=(ImageView&& other) noexcept {
  if (this != &other) {
    if (m_view) vkDestroyImageView(m_device->handle(), m_view, nullptr);
    m_device = other.m_device;
    m_view = std::exchange(other.m_view, VK_NULL_HANDLE);
  }
  return *this;
}

RenderingAttachment attachment(const Image& image, VkClearValue clearValue, bool clear) {
  return {image.view(), image.layout(), clear, clearValue};
}

void cmdBeginRendering(CommandBuffer& cmd, std::span<const RenderingAttachment> colors,
                       const RenderingAttachment* depth, VkExtent2D extent) {
  cmd.flushBarriers();
  auto toInfo = [](const RenderingAttachment& a) {
    auto i = makeStruct<VkRenderingAttachmentInfo>(VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO);
    i.imageView = a.view;
    i.imageLayout = a.layout;
    i.loadOp = a.clear ? VK_ATTACHMENT_LOAD_OP_CLEAR : VK_ATTACHMENT_LOAD_OP_LOAD;
    i.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    i.clearValue = a.clearValue;
    return i;
  };
  std::vector<VkRenderingAttachmentInfo> colorInfos;
  for (const auto& c : colors)
    colorInfos.push_back(toInfo(c));
  VkRenderingAttachmentInfo depthInfo{};
  if (depth) depthInfo = toInfo(*depth);
  auto info = makeStruct<VkRenderingInfo>(VK_STRUCTURE_TYPE_RENDERING_INFO);
  info.renderArea = {{0, 0}, extent};
  info.layerCount = 1;
  info.colorAttachmentCount = static_cast<uint32_t>(colorInfos.size());
  info.pColorAttachments = colorInfos.data();
  info.pDepthAttachment = depth ? &depthInfo : nullptr;
  vkCmdBeginRendering(cmd.handle(), &info);
}

void cmdEndRendering(CommandBuffer& cmd) {
  vkCmdEndRendering(cmd.handle());
}

void cmdSetViewport(CommandBuffer& cmd, VkExtent2D extent) {
  const VkViewport viewport{0.0f, 0.0f, float(extent.width), float(extent.height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, extent};
  vkCmdSetViewport(cmd.handle(), 0, 1, &viewport);
  vkCmdSetScissor(cmd.handle(), 0, 1, &scissor);
}

void cmdDraw(CommandBuffer& cmd, uint32_t vertexCount, uint32_t instanceCount, uint32_t firstVertex,
             uint32_t firstInstance) {
  vkCmdDraw(cmd.handle(), vertexCount, instanceCount, firstVertex, firstInstance);
}

}  // namespace caustics::vk
