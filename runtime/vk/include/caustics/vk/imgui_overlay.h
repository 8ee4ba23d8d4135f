// The Dear ImGui Vulkan backend glue (target caustics_vk_window): the UI render pass and the
// swapchain framebuffers, a descriptor pool for the backend, the font upload, and recording of
// the draw data. Debian's imgui 1.86 backend needs a classic VkRenderPass, so this is the one
// render pass of the runtime (everything else uses dynamic rendering).
//
// The render pass loads the blitted scene (TRANSFER_DST_OPTIMAL, Swapchain::cmdBlitFrom), draws
// the UI over it and leaves the image in PRESENT_SRC_KHR.
//
// The caller owns the ImGui context and the GLFW platform backend (ImGui_ImplGlfw_*, no Vulkan);
// this class owns only the Vulkan side (ImGui_ImplVulkan_Init/Shutdown).
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <vector>

struct ImDrawData;

namespace caustics::vk {

class CommandBuffer;
class Device;
class Swapchain;

class ImGuiOverlay {
 public:
  // Initialises the backend and uploads the font atlas (ImGui::CreateContext must have run).
  ImGuiOverlay(Device& device, Swapchain& swapchain);
  ~ImGuiOverlay();
  ImGuiOverlay(const ImGuiOverlay&) = delete;
  ImGuiOverlay& operator=(const ImGuiOverlay&) = delete;

  // ImGui_ImplVulkan_NewFrame (call before ImGui::NewFrame).
  void newFrame();
  // The UI pass on the swapchain's current image (rebuilds framebuffers after a recreate).
  // `drawData` may be null: the pass still runs (it moves the image to PRESENT_SRC_KHR).
  void cmdRender(CommandBuffer& cmd, ImDrawData* drawData);

 private:
  void createFramebuffers();
  void destroyFramebuffers();

  Device& m_device;
  Swapchain& m_swapchain;
  VkRenderPass m_renderPass = VK_NULL_HANDLE;
  VkDescriptorPool m_pool = VK_NULL_HANDLE;
  std::vector<VkFramebuffer> m_framebuffers;
  uint64_t m_generation = 0;
  bool m_backend = false;
};

}  // namespace caustics::vk
