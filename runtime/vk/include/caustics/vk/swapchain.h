// A window's surface and swapchain (the viewer; target caustics_vk_window, which links GLFW).
//
// Frame protocol, deliberately simple because the renderer already waits for every frame
// (Renderer::renderFrame submits and waits): acquire() waits on the host for a fence (no acquire
// semaphore), the frame's command buffer is submitted and waited for, then present() queues the
// image. No semaphores are needed: the host ordered both the acquire and the rendering before the
// present. One frame in flight.
//
// Recorded work on the current image (raw vk* stays in this module):
//   cmdBlitFrom(src)  tone-mapped RGBA8 image -> swapchain image (left in TRANSFER_DST_OPTIMAL)
//   [ImGuiOverlay::cmdRender: the UI render pass, TRANSFER_DST_OPTIMAL -> PRESENT_SRC_KHR]
//   cmdCopyTo(buffer) the presented pixels (with the UI) for screenshots, back to PRESENT_SRC_KHR
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <string>
#include <vector>

struct GLFWwindow;

namespace caustics::vk {

class Buffer;
class CommandBuffer;
class Device;
class Image;
class Instance;

// The instance extensions GLFW needs for a surface (glfwGetRequiredInstanceExtensions; GLFW must
// be initialised). Throws when GLFW has no Vulkan support.
std::vector<std::string> windowInstanceExtensions();

class Surface {
 public:
  Surface(Instance& instance, GLFWwindow* window);
  ~Surface();
  Surface(const Surface&) = delete;
  Surface& operator=(const Surface&) = delete;
  VkSurfaceKHR handle() const { return m_surface; }

 private:
  Instance& m_instance;
  VkSurfaceKHR m_surface = VK_NULL_HANDLE;
};

// Picks B8G8R8A8/R8G8B8A8 UNORM when offered (the tone map writes sRGB-encoded values itself),
// else the first format; FIFO present mode (always available).
class Swapchain {
 public:
  Swapchain(Device& device, Surface& surface, uint32_t width, uint32_t height);
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // Rebuilds for a new window size (waits for the device to be idle).
  void recreate(uint32_t width, uint32_t height);
  // Acquires the next image and waits for it on the host. False when the swapchain is out of date
  // (the caller recreates it and skips the frame).
  bool acquire();
  // Presents the current image; its rendering must have completed. False when out of date or
  // suboptimal (recreate).
  bool present();

  uint32_t current() const { return m_current; }
  uint32_t imageCount() const { return static_cast<uint32_t>(m_images.size()); }
  VkImageView view(uint32_t i) const { return m_views.at(i); }
  VkFormat format() const { return m_format; }
  VkExtent2D extent() const { return m_extent; }
  // The swapchain stores sRGB-encoded bytes as they are (UNORM), or encodes linear values (SRGB).
  bool srgbFormat() const;
  // Byte order of cmdCopyTo's texels: true for B8G8R8A8.
  bool bgraOrder() const;
  // Changes whenever the images are recreated (dependent framebuffers rebuild).
  uint64_t generation() const { return m_generation; }

  // Blits `src` (whole image, any size: scaled with linear filtering) onto the current image,
  // leaving it in TRANSFER_DST_OPTIMAL for the UI render pass.
  void cmdBlitFrom(CommandBuffer& cmd, Image& src);
  // After the UI pass (image in PRESENT_SRC_KHR): copies the current image into `dst`
  // (width * height * 4 bytes, tightly packed, row 0 at the top) and returns it to PRESENT_SRC_KHR.
  // `dst` is left readable by the host.
  void cmdCopyTo(CommandBuffer& cmd, Buffer& dst);

 private:
  void create(uint32_t width, uint32_t height);
  void destroy();

  Device& m_device;
  Surface& m_surface;
  VkSwapchainKHR m_swapchain = VK_NULL_HANDLE;
  VkFormat m_format = VK_FORMAT_UNDEFINED;
  VkExtent2D m_extent{0, 0};
  std::vector<VkImage> m_images;
  std::vector<VkImageView> m_views;
  VkFence m_acquireFence = VK_NULL_HANDLE;
  uint32_t m_current = 0;
  uint64_t m_generation = 0;
};

}  // namespace caustics::vk
