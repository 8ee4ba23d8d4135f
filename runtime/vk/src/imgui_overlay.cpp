#include "caustics/vk/imgui_overlay.h"

#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include "caustics/vk/check.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/device.h"
#include "caustics/vk/swapchain.h"

namespace caustics::vk {

namespace {

// The backend reports every VkResult it gets; failures throw like CAUSTICS_VK_CHECK does.
void checkBackendResult(VkResult r) {
  if (r < 0) checkResult(r, "imgui_impl_vulkan", __FILE__, __LINE__);
}

}  // namespace

ImGuiOverlay::ImGuiOverlay(Device& device, Swapchain& swapchain)
    : m_device(device), m_swapchain(swapchain) {
  VkAttachmentDescription color{};
  color.format = swapchain.format();
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the scene blitted before the pass
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &ref;
  // In: the blit's transfer write before the attachment load (and the layout change).
  // Out: attachment writes before a later copy (Swapchain::cmdCopyTo) or the present.
  VkSubpassDependency deps[2]{};
  deps[0].srcSubpass = VK_SUBPASS_EXTERNAL;
  deps[0].dstSubpass = 0;
  deps[0].srcStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[0].srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  deps[0].dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[0].dstAccessMask =
      VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].srcSubpass = 0;
  deps[1].dstSubpass = VK_SUBPASS_EXTERNAL;
  deps[1].srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  deps[1].srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  deps[1].dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  deps[1].dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo rp =
      makeStruct<VkRenderPassCreateInfo>(VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO);
  rp.attachmentCount = 1;
  rp.pAttachments = &color;
  rp.subpassCount = 1;
  rp.pSubpasses = &subpass;
  rp.dependencyCount = 2;
  rp.pDependencies = deps;
  CAUSTICS_VK_CHECK(vkCreateRenderPass(device.handle(), &rp, nullptr, &m_renderPass));

  // The backend allocates one combined image sampler (the font atlas).
  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 8}};
  VkDescriptorPoolCreateInfo pool =
      makeStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
  pool.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
  pool.maxSets = 8;
  pool.poolSizeCount = 1;
  pool.pPoolSizes = sizes;
  CAUSTICS_VK_CHECK(vkCreateDescriptorPool(device.handle(), &pool, nullptr, &m_pool));

  ImGui_ImplVulkan_InitInfo info{};
  info.Instance = device.instance().handle();
  info.PhysicalDevice = device.physical();
  info.Device = device.handle();
  info.QueueFamily = device.queueFamily();
  info.Queue = device.queue();
  info.DescriptorPool = m_pool;
  info.Subpass = 0;
  info.MinImageCount = 2;
  info.ImageCount = std::max(2u, swapchain.imageCount());
  info.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
  info.CheckVkResultFn = checkBackendResult;
  if (!ImGui_ImplVulkan_Init(&info, m_renderPass)) fail("ImGui_ImplVulkan_Init failed");
  m_backend = true;
  device.submitOnce([](CommandBuffer& cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd.handle()); },
                    "imgui fonts");
  ImGui_ImplVulkan_DestroyFontUploadObjects();
  createFramebuffers();
}

ImGuiOverlay::~ImGuiOverlay() {
  m_device.waitIdle();
  if (m_backend) ImGui_ImplVulkan_Shutdown();
  destroyFramebuffers();
  if (m_pool) vkDestroyDescriptorPool(m_device.handle(), m_pool, nullptr);
  if (m_renderPass) vkDestroyRenderPass(m_device.handle(), m_renderPass, nullptr);
}

void ImGuiOverlay::createFramebuffers() {
  const VkExtent2D e = m_swapchain.extent();
  for (uint32_t i = 0; i < m_swapchain.imageCount(); ++i) {
    const VkImageView view = m_swapchain.view(i);
    VkFramebufferCreateInfo fb =
        makeStruct<VkFramebufferCreateInfo>(VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO);
    fb.renderPass = m_renderPass;
    fb.attachmentCount = 1;
    fb.pAttachments = &view;
    fb.width = e.width;
    fb.height = e.height;
    fb.layers = 1;
    VkFramebuffer f = VK_NULL_HANDLE;
    CAUSTICS_VK_CHECK(vkCreateFramebuffer(m_device.handle(), &fb, nullptr, &f));
    m_framebuffers.push_back(f);
  }
  m_generation = m_swapchain.generation();
}

void ImGuiOverlay::destroyFramebuffers() {
  for (VkFramebuffer f : m_framebuffers)
    vkDestroyFramebuffer(m_device.handle(), f, nullptr);
  m_framebuffers.clear();
}

void ImGuiOverlay::newFrame() {
  ImGui_ImplVulkan_NewFrame();
}

void ImGuiOverlay::cmdRender(CommandBuffer& cmd, ImDrawData* drawData) {
  if (m_generation != m_swapchain.generation()) {
    destroyFramebuffers();  // the previous frame completed (one frame in flight)
    createFramebuffers();
  }
  cmd.flushBarriers();
  VkRenderPassBeginInfo begin =
      makeStruct<VkRenderPassBeginInfo>(VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO);
  begin.renderPass = m_renderPass;
  begin.framebuffer = m_framebuffers.at(m_swapchain.current());
  begin.renderArea.extent = m_swapchain.extent();
  vkCmdBeginRenderPass(cmd.handle(), &begin, VK_SUBPASS_CONTENTS_INLINE);
  if (drawData) ImGui_ImplVulkan_RenderDrawData(drawData, cmd.handle());
  vkCmdEndRenderPass(cmd.handle());
}

}  // namespace caustics::vk
