#include "caustics/vk/swapchain.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <limits>

#include "caustics/vk/check.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/device.h"
#include "caustics/vk/instance.h"
#include "caustics/vk/resources.h"

namespace caustics::vk {

std::vector<std::string> windowInstanceExtensions() {
  if (!glfwVulkanSupported()) {
    fail("GLFW found no Vulkan loader with surface support (glfwVulkanSupported)");
  }
  uint32_t count = 0;
  const char** names = glfwGetRequiredInstanceExtensions(&count);
  if (!names || count == 0) fail("glfwGetRequiredInstanceExtensions returned no extensions");
  return std::vector<std::string>(names, names + count);
}

Surface::Surface(Instance& instance, GLFWwindow* window) : m_instance(instance) {
  if (!window) fail("Surface: no window");
  CAUSTICS_VK_CHECK(glfwCreateWindowSurface(instance.handle(), window, nullptr, &m_surface));
}

Surface::~Surface() {
  if (m_surface) vkDestroySurfaceKHR(m_instance.handle(), m_surface, nullptr);
}

Swapchain::Swapchain(Device& device, Surface& surface, uint32_t width, uint32_t height)
    : m_device(device), m_surface(surface) {
  VkFenceCreateInfo fenceInfo = makeStruct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  CAUSTICS_VK_CHECK(vkCreateFence(device.handle(), &fenceInfo, nullptr, &m_acquireFence));
  create(width, height);
}

Swapchain::~Swapchain() {
  m_device.waitIdle();
  destroy();
  if (m_swapchain) vkDestroySwapchainKHR(m_device.handle(), m_swapchain, nullptr);
  if (m_acquireFence) vkDestroyFence(m_device.handle(), m_acquireFence, nullptr);
}

bool Swapchain::srgbFormat() const {
  return m_format == VK_FORMAT_B8G8R8A8_SRGB || m_format == VK_FORMAT_R8G8B8A8_SRGB;
}

bool Swapchain::bgraOrder() const {
  return m_format == VK_FORMAT_B8G8R8A8_UNORM || m_format == VK_FORMAT_B8G8R8A8_SRGB;
}

void Swapchain::destroy() {
  for (VkImageView v : m_views)
    vkDestroyImageView(m_device.handle(), v, nullptr);
  m_views.clear();
  m_images.clear();
}

void Swapchain::create(uint32_t width, uint32_t height) {
  const VkPhysicalDevice pd = m_device.physical();
  const VkSurfaceKHR surface = m_surface.handle();
  VkSurfaceCapabilitiesKHR caps;
  CAUSTICS_VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(pd, surface, &caps));
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                                  VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  if ((caps.supportedUsageFlags & usage) != usage) {
    fail(
        "swapchain: the surface does not support colour-attachment + transfer src/dst images "
        "(supportedUsageFlags " +
        std::to_string(caps.supportedUsageFlags) + ", need " + std::to_string(usage) + ")");
  }
  uint32_t count = 0;
  CAUSTICS_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  CAUSTICS_VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &count, formats.data()));
  if (formats.empty()) fail("swapchain: the surface offers no formats");
  VkSurfaceFormatKHR chosen = formats.front();
  for (const VkFormat want : {VK_FORMAT_B8G8R8A8_UNORM, VK_FORMAT_R8G8B8A8_UNORM}) {
    const auto it = std::find_if(formats.begin(), formats.end(),
                                 [&](const VkSurfaceFormatKHR& f) { return f.format == want; });
    if (it != formats.end()) {
      chosen = *it;
      break;
    }
  }
  m_format = chosen.format;
  // A current extent of 0xFFFFFFFF means the window takes the swapchain's size.
  if (caps.currentExtent.width != std::numeric_limits<uint32_t>::max()) {
    m_extent = caps.currentExtent;
  } else {
    m_extent = {std::clamp(width, caps.minImageExtent.width, caps.maxImageExtent.width),
                std::clamp(height, caps.minImageExtent.height, caps.maxImageExtent.height)};
  }
  if (m_extent.width == 0 || m_extent.height == 0) {
    fail("swapchain: the window has size " + std::to_string(m_extent.width) + "x" +
         std::to_string(m_extent.height));
  }
  uint32_t images = std::max(caps.minImageCount + 1, 2u);
  if (caps.maxImageCount > 0) images = std::min(images, caps.maxImageCount);

  VkSwapchainCreateInfoKHR info =
      makeStruct<VkSwapchainCreateInfoKHR>(VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR);
  info.surface = surface;
  info.minImageCount = images;
  info.imageFormat = chosen.format;
  info.imageColorSpace = chosen.colorSpace;
  info.imageExtent = m_extent;
  info.imageArrayLayers = 1;
  info.imageUsage = usage;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = caps.currentTransform;
  info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR)
                            ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                            : VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha &
                                                          -caps.supportedCompositeAlpha);
  info.presentMode = VK_PRESENT_MODE_FIFO_KHR;
  info.clipped = VK_TRUE;
  const VkSwapchainKHR old = m_swapchain;
  info.oldSwapchain = old;
  CAUSTICS_VK_CHECK(vkCreateSwapchainKHR(m_device.handle(), &info, nullptr, &m_swapchain));
  if (old) vkDestroySwapchainKHR(m_device.handle(), old, nullptr);

  CAUSTICS_VK_CHECK(vkGetSwapchainImagesKHR(m_device.handle(), m_swapchain, &count, nullptr));
  m_images.resize(count);
  CAUSTICS_VK_CHECK(
      vkGetSwapchainImagesKHR(m_device.handle(), m_swapchain, &count, m_images.data()));
  for (uint32_t i = 0; i < count; ++i) {
    VkImageViewCreateInfo v =
        makeStruct<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
    v.image = m_images[i];
    v.viewType = VK_IMAGE_VIEW_TYPE_2D;
    v.format = m_format;
    v.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    CAUSTICS_VK_CHECK(vkCreateImageView(m_device.handle(), &v, nullptr, &view));
    m_views.push_back(view);
    m_device.setName(m_images[i], "swapchain " + std::to_string(i));
  }
  ++m_generation;
}

void Swapchain::recreate(uint32_t width, uint32_t height) {
  m_device.waitIdle();
  destroy();
  create(width, height);
}

bool Swapchain::acquire() {
  const VkResult r =
      vkAcquireNextImageKHR(m_device.handle(), m_swapchain, std::numeric_limits<uint64_t>::max(),
                            VK_NULL_HANDLE, m_acquireFence, &m_current);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) return false;
  if (r != VK_SUBOPTIMAL_KHR) CAUSTICS_VK_CHECK(r);
  const uint64_t timeoutNs = uint64_t(m_device.fenceTimeout().count()) * 1000000ull;
  CAUSTICS_VK_CHECK(vkWaitForFences(m_device.handle(), 1, &m_acquireFence, VK_TRUE, timeoutNs));
  CAUSTICS_VK_CHECK(vkResetFences(m_device.handle(), 1, &m_acquireFence));
  return true;
}

bool Swapchain::present() {
  VkPresentInfoKHR info = makeStruct<VkPresentInfoKHR>(VK_STRUCTURE_TYPE_PRESENT_INFO_KHR);
  info.swapchainCount = 1;
  info.pSwapchains = &m_swapchain;
  info.pImageIndices = &m_current;
  const VkResult r = m_device.present(info);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR) return false;
  CAUSTICS_VK_CHECK(r);
  return true;
}

namespace {

VkImageMemoryBarrier2 imageBarrier(VkImage image, VkPipelineStageFlags2 srcStage,
                                   VkAccessFlags2 srcAccess, VkPipelineStageFlags2 dstStage,
                                   VkAccessFlags2 dstAccess, VkImageLayout from, VkImageLayout to) {
  VkImageMemoryBarrier2 b =
      makeStruct<VkImageMemoryBarrier2>(VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2);
  b.srcStageMask = srcStage;
  b.srcAccessMask = srcAccess;
  b.dstStageMask = dstStage;
  b.dstAccessMask = dstAccess;
  b.oldLayout = from;
  b.newLayout = to;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  return b;
}

void issue(VkCommandBuffer cmd, const VkImageMemoryBarrier2& barrier) {
  VkDependencyInfo dep = makeStruct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  dep.imageMemoryBarrierCount = 1;
  dep.pImageMemoryBarriers = &barrier;
  vkCmdPipelineBarrier2(cmd, &dep);
}

}  // namespace

void Swapchain::cmdBlitFrom(CommandBuffer& cmd, Image& src) {
  cmd.transition(src, state::kTransferSrc);
  cmd.flushBarriers();
  const VkImage dst = m_images.at(m_current);
  // The host waited for the acquire fence, so the presentation engine is done with the image;
  // its old contents are discarded (UNDEFINED).
  issue(cmd.handle(),
        imageBarrier(dst, VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_BLIT_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                     VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL));
  VkImageBlit region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.srcOffsets[1] = {int32_t(src.desc().width), int32_t(src.desc().height), 1};
  region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.dstOffsets[1] = {int32_t(m_extent.width), int32_t(m_extent.height), 1};
  vkCmdBlitImage(cmd.handle(), src.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region, VK_FILTER_LINEAR);
}

void Swapchain::cmdCopyTo(CommandBuffer& cmd, Buffer& dst) {
  const VkDeviceSize bytes = VkDeviceSize(m_extent.width) * m_extent.height * 4;
  if (dst.size() < bytes) {
    fail("swapchain copy: buffer '" + dst.name() + "' has " + std::to_string(dst.size()) +
         " bytes, the image needs " + std::to_string(bytes));
  }
  cmd.transition(dst, state::kTransferDst);
  cmd.flushBarriers();
  const VkImage image = m_images.at(m_current);
  // The UI render pass wrote the image and moved it to PRESENT_SRC (its external dependency
  // covers colour-attachment writes).
  issue(cmd.handle(),
        imageBarrier(image, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                     VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                     VK_ACCESS_2_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL));
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {m_extent.width, m_extent.height, 1};
  vkCmdCopyImageToBuffer(cmd.handle(), image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(), 1,
                         &region);
  issue(cmd.handle(),
        imageBarrier(image, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_NONE,
                     VK_PIPELINE_STAGE_2_NONE, VK_ACCESS_2_NONE,
                     VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR));
  cmd.transition(dst, state::kHostRead);
  cmd.flushBarriers();
}

}  // namespace caustics::vk
