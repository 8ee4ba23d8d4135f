#include "caustics/vk/resources.h"

#include <algorithm>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::vk {

namespace {
constexpr VkAccessFlags2 kWriteAccess =
    VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT |
    VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
    VK_ACCESS_2_TRANSFER_WRITE_BIT | VK_ACCESS_2_HOST_WRITE_BIT | VK_ACCESS_2_MEMORY_WRITE_BIT |
    VK_ACCESS_2_ACCELERATION_STRUCTURE_WRITE_BIT_KHR;

// The allocation request of a buffer or an image: its requirements, and whether the driver
// prefers or requires a dedicated allocation (VK_KHR_dedicated_allocation, core in 1.1).
template <typename Handle>
MemoryRequest memoryRequest(const Device& device, Handle handle, MemoryUsage usage,
                            std::string_view name) {
  constexpr bool kBuffer = std::is_same_v<Handle, VkBuffer>;
  VkMemoryDedicatedRequirements dedicated =
      makeStruct<VkMemoryDedicatedRequirements>(VK_STRUCTURE_TYPE_MEMORY_DEDICATED_REQUIREMENTS);
  VkMemoryRequirements2 req =
      makeStruct<VkMemoryRequirements2>(VK_STRUCTURE_TYPE_MEMORY_REQUIREMENTS_2);
  req.pNext = &dedicated;
  MemoryRequest r;
  if constexpr (kBuffer) {
    auto info = makeStruct<VkBufferMemoryRequirementsInfo2>(
        VK_STRUCTURE_TYPE_BUFFER_MEMORY_REQUIREMENTS_INFO_2);
    info.buffer = handle;
    vkGetBufferMemoryRequirements2(device.handle(), &info, &req);
    r.dedicatedBuffer = handle;
  } else {
    auto info = makeStruct<VkImageMemoryRequirementsInfo2>(
        VK_STRUCTURE_TYPE_IMAGE_MEMORY_REQUIREMENTS_INFO_2);
    info.image = handle;
    vkGetImageMemoryRequirements2(device.handle(), &info, &req);
    r.dedicatedImage = handle;
  }
  r.requirements = req.memoryRequirements;
  r.usage = usage;
  r.linear = kBuffer;  // images are optimal tiling
  r.dedicated = dedicated.prefersDedicatedAllocation || dedicated.requiresDedicatedAllocation;
  r.name = name;
  return r;
}
}  // namespace

std::optional<BarrierSpec> planTransition(TrackedState& state, const ResourceState& to,
                                          bool image) {
  const bool layoutChange = image && to.layout != state.layout;
  if (to.writes() || layoutChange) {
    // WAW and WAR: wait for the last write and every read since; make the write available. A
    // layout transition is a write too.
    BarrierSpec b{state.syncStages | state.readStages,
                  state.writeAccess,
                  to.stages,
                  to.access,
                  image ? state.layout : VK_IMAGE_LAYOUT_UNDEFINED,
                  image ? to.layout : VK_IMAGE_LAYOUT_UNDEFINED};
    state.syncStages = to.stages;
    state.writeAccess = to.access & kWriteAccess;
    state.readStages = to.writes() ? VK_PIPELINE_STAGE_2_NONE : to.stages;
    state.readAccess = to.writes() ? VK_ACCESS_2_NONE : to.access;
    if (image) state.layout = to.layout;
    // A buffer's first use needs no barrier: nothing earlier on the GPU touched it.
    if (!image && b.srcStages == VK_PIPELINE_STAGE_2_NONE) return std::nullopt;
    return b;
  }
  // A read in the same layout: nothing to do when these stages and accesses already see the last
  // write, or when the GPU never wrote the resource (host writes before a submission are visible
  // to it by the submission's own guarantee).
  const bool covered = (to.stages & ~state.readStages) == 0 && (to.access & ~state.readAccess) == 0;
  const bool neverWritten = state.syncStages == VK_PIPELINE_STAGE_2_NONE;
  state.readStages |= to.stages;
  state.readAccess |= to.access;
  if (covered || neverWritten) return std::nullopt;
  return BarrierSpec{state.syncStages,
                     state.writeAccess,
                     to.stages,
                     to.access,
                     image ? state.layout : VK_IMAGE_LAYOUT_UNDEFINED,
                     image ? state.layout : VK_IMAGE_LAYOUT_UNDEFINED};
}

bool ResourceState::writes() const {
  return (access & kWriteAccess) != 0;
}

// --- Buffer ------------------------------------------------------------------------------------

Buffer::Buffer(const Device& device, const BufferDesc& desc)
    : m_device(&device), m_size(desc.size), m_usage(desc.memory), m_name(desc.name) {
  if (desc.size == 0) fail("buffer '" + desc.name + "': size is 0");
  if (desc.minAlignment & (desc.minAlignment - 1)) {
    fail("buffer '" + desc.name + "': minAlignment " + std::to_string(desc.minAlignment) +
         " is not a power of two");
  }
  VkBufferCreateInfo info = makeStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
  info.size = desc.size;
  info.usage = desc.usage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
               VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  CAUSTICS_VK_CHECK(vkCreateBuffer(device.handle(), &info, nullptr, &m_buffer));
  try {
    MemoryRequest request = memoryRequest(device, m_buffer, desc.memory, m_name);
    if (desc.minAlignment > request.requirements.alignment) {
      request.requirements.alignment = desc.minAlignment;
    }
    m_allocation = device.allocator().allocate(request);
    CAUSTICS_VK_CHECK(vkBindBufferMemory(device.handle(), m_buffer, m_allocation.memory(),
                                         m_allocation.offset()));
    VkBufferDeviceAddressInfo addressInfo =
        makeStruct<VkBufferDeviceAddressInfo>(VK_STRUCTURE_TYPE_BUFFER_DEVICE_ADDRESS_INFO);
    addressInfo.buffer = m_buffer;
    m_address = vkGetBufferDeviceAddress(device.handle(), &addressInfo);
    if (desc.minAlignment && (m_address % desc.minAlignment) != 0) {
      fail("buffer '" + m_name + "': device address " + std::to_string(m_address) +
           " is not aligned to " + std::to_string(desc.minAlignment));
    }
    device.setName(m_buffer, m_name);
  } catch (...) {
    destroy();
    throw;
  }
}

Buffer::~Buffer() {
  destroy();
}

void Buffer::destroy() {
  if (m_buffer) vkDestroyBuffer(m_device->handle(), m_buffer, nullptr);
  m_buffer = VK_NULL_HANDLE;
  m_allocation.release();
}

Buffer::Buffer(Buffer&& other) noexcept {
  *this = std::move(other);
}

Buffer& Buffer::operator=(Buffer&& other) noexcept {
  if (this == &other) return *this;
  destroy();
  m_device = other.m_device;
  m_buffer = std::exchange(other.m_buffer, VK_NULL_HANDLE);
  m_size = std::exchange(other.m_size, 0);
  m_address = std::exchange(other.m_address, 0);
  m_usage = other.m_usage;
  m_allocation = std::move(other.m_allocation);
  m_name = std::move(other.m_name);
  m_state = std::exchange(other.m_state, TrackedState{});
  return *this;
}

void Buffer::write(const void* data, VkDeviceSize size, VkDeviceSize offset) {
  if (!hostVisible()) {
    fail("buffer '" + m_name + "' (" + toString(m_usage) +
         ") is not host-visible; upload through a staging buffer (vk::uploadBuffer)");
  }
  if (offset > m_size || size > m_size - offset) {
    fail("buffer '" + m_name + "': write of " + std::to_string(size) + " bytes at offset " +
         std::to_string(offset) + " exceeds its size " + std::to_string(m_size));
  }
  if (size == 0) return;
  std::memcpy(mapped() + offset, data, size);
  m_allocation.flush(offset, size);
}

void Buffer::read(void* data, VkDeviceSize size, VkDeviceSize offset) const {
  if (!hostVisible()) {
    fail("buffer '" + m_name + "' (" + toString(m_usage) +
         ") is not host-visible; read it back through a staging buffer (vk::readBuffer)");
  }
  if (offset > m_size || size > m_size - offset) {
    fail("buffer '" + m_name + "': read of " + std::to_string(size) + " bytes at offset " +
         std::to_string(offset) + " exceeds its size " + std::to_string(m_size));
  }
  // Device writes reach the host only through a barrier to the host stage (a fence alone makes
  // them available to the device, not visible to the host): demand it when the GPU wrote here.
  if (m_state.syncStages != VK_PIPELINE_STAGE_2_NONE &&
      !(m_state.readStages & VK_PIPELINE_STAGE_2_HOST_BIT) && m_state.writeAccess != 0) {
    fail("buffer '" + m_name +
         "' was written on the GPU without a transition to state::kHostRead; the host may not "
         "see the writes");
  }
  if (size == 0) return;
  m_allocation.invalidate(offset, size);
  std::memcpy(data, mapped() + offset, size);
}

// --- Image -------------------------------------------------------------------------------------

VkImageAspectFlags aspectOf(VkFormat format) {
  switch (format) {
    case VK_FORMAT_D16_UNORM:
    case VK_FORMAT_X8_D24_UNORM_PACK32:
    case VK_FORMAT_D32_SFLOAT:
      return VK_IMAGE_ASPECT_DEPTH_BIT;
    case VK_FORMAT_S8_UINT:
      return VK_IMAGE_ASPECT_STENCIL_BIT;
    case VK_FORMAT_D16_UNORM_S8_UINT:
    case VK_FORMAT_D24_UNORM_S8_UINT:
    case VK_FORMAT_D32_SFLOAT_S8_UINT:
      return VK_IMAGE_ASPECT_DEPTH_BIT | VK_IMAGE_ASPECT_STENCIL_BIT;
    default:
      return VK_IMAGE_ASPECT_COLOR_BIT;
  }
}

uint32_t texelSize(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R8_UNORM:
    case VK_FORMAT_R8_UINT:
      return 1;
    case VK_FORMAT_R8G8_UNORM:
    case VK_FORMAT_R16_SFLOAT:
    case VK_FORMAT_R16_UINT:
    case VK_FORMAT_D16_UNORM:
      return 2;
    case VK_FORMAT_R8G8B8A8_UNORM:
    case VK_FORMAT_R8G8B8A8_SRGB:
    case VK_FORMAT_B8G8R8A8_UNORM:
    case VK_FORMAT_B8G8R8A8_SRGB:
    case VK_FORMAT_A2B10G10R10_UNORM_PACK32:
    case VK_FORMAT_B10G11R11_UFLOAT_PACK32:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R32_SFLOAT:
    case VK_FORMAT_R32_UINT:
    case VK_FORMAT_R32_SINT:
    case VK_FORMAT_D32_SFLOAT:
      return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
    case VK_FORMAT_R32G32_UINT:
      return 8;
    case VK_FORMAT_R32G32B32A32_SFLOAT:
    case VK_FORMAT_R32G32B32A32_UINT:
      return 16;
    default:
      return 0;
  }
}

Image::Image(const Device& device, const ImageDesc& desc) : m_device(&device), m_desc(desc) {
  if (desc.width == 0 || desc.height == 0 || desc.depth == 0 || desc.layers == 0 ||
      desc.mipLevels == 0) {
    fail("image '" + desc.name + "': extent " + std::to_string(desc.width) + "x" +
         std::to_string(desc.height) + "x" + std::to_string(desc.depth) + ", " +
         std::to_string(desc.layers) + " layer(s), " + std::to_string(desc.mipLevels) +
         " mip(s): every count must be > 0");
  }
  if (desc.depth > 1 && desc.layers > 1) {
    fail("image '" + desc.name + "': a 3D image cannot have array layers");
  }
  VkImageCreateInfo info = makeStruct<VkImageCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO);
  info.imageType = desc.depth > 1 ? VK_IMAGE_TYPE_3D : VK_IMAGE_TYPE_2D;
  info.format = desc.format;
  info.extent = {desc.width, desc.height, desc.depth};
  info.mipLevels = desc.mipLevels;
  info.arrayLayers = desc.layers;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = desc.usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  CAUSTICS_VK_CHECK(vkCreateImage(device.handle(), &info, nullptr, &m_image));
  try {
    MemoryRequest request = memoryRequest(device, m_image, MemoryUsage::GpuOnly, m_desc.name);
    m_allocation = device.allocator().allocate(request);
    CAUSTICS_VK_CHECK(
        vkBindImageMemory(device.handle(), m_image, m_allocation.memory(), m_allocation.offset()));
    VkImageViewCreateInfo viewInfo =
        makeStruct<VkImageViewCreateInfo>(VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO);
    viewInfo.image = m_image;
    viewInfo.viewType = desc.depth > 1    ? VK_IMAGE_VIEW_TYPE_3D
                        : desc.layers > 1 ? VK_IMAGE_VIEW_TYPE_2D_ARRAY
                                          : VK_IMAGE_VIEW_TYPE_2D;
    viewInfo.format = desc.format;
    viewInfo.subresourceRange = fullRange();
    CAUSTICS_VK_CHECK(vkCreateImageView(device.handle(), &viewInfo, nullptr, &m_view));
    device.setName(m_image, m_desc.name);
    device.setName(m_view, m_desc.name);
  } catch (...) {
    destroy();
    throw;
  }
}

Image::~Image() {
  destroy();
}

void Image::destroy() {
  if (m_view) vkDestroyImageView(m_device->handle(), m_view, nullptr);
  if (m_image) vkDestroyImage(m_device->handle(), m_image, nullptr);
  m_view = VK_NULL_HANDLE;
  m_image = VK_NULL_HANDLE;
  m_allocation.release();
}

Image::Image(Image&& other) noexcept {
  *this = std::move(other);
}

Image& Image::operator=(Image&& other) noexcept {
  if (this == &other) return *this;
  destroy();
  m_device = other.m_device;
  m_image = std::exchange(other.m_image, VK_NULL_HANDLE);
  m_view = std::exchange(other.m_view, VK_NULL_HANDLE);
  m_desc = std::move(other.m_desc);
  m_allocation = std::move(other.m_allocation);
  m_state = std::exchange(other.m_state, TrackedState{});
  return *this;
}

// --- Sampler -----------------------------------------------------------------------------------

Sampler::Sampler(const Device& device, const SamplerDesc& desc) : m_device(&device) {
  VkSamplerCreateInfo info = makeStruct<VkSamplerCreateInfo>(VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO);
  info.magFilter = desc.filter;
  info.minFilter = desc.filter;
  info.mipmapMode = desc.mipmapMode;
  info.addressModeU = info.addressModeV = info.addressModeW = desc.addressMode;
  if (desc.addressModeV != VK_SAMPLER_ADDRESS_MODE_MAX_ENUM)
    info.addressModeV = info.addressModeW = desc.addressModeV;
  // Anisotropy is a quality hint, not a correctness requirement: without the feature it is off,
  // and it never exceeds the device limit.
  const bool anisotropy = desc.maxAnisotropy > 0.0f && device.caps().samplerAnisotropy;
  info.anisotropyEnable = anisotropy ? VK_TRUE : VK_FALSE;
  info.maxAnisotropy =
      anisotropy ? std::min(desc.maxAnisotropy, device.caps().maxSamplerAnisotropy) : 1.0f;
  info.maxLod = VK_LOD_CLAMP_NONE;
  CAUSTICS_VK_CHECK(vkCreateSampler(device.handle(), &info, nullptr, &m_sampler));
  device.setName(m_sampler, desc.name);
}

Sampler::~Sampler() {
  if (m_sampler) vkDestroySampler(m_device->handle(), m_sampler, nullptr);
}

Sampler::Sampler(Sampler&& other) noexcept {
  *this = std::move(other);
}

Sampler& Sampler::operator=(Sampler&& other) noexcept {
  if (this == &other) return *this;
  if (m_sampler) vkDestroySampler(m_device->handle(), m_sampler, nullptr);
  m_device = other.m_device;
  m_sampler = std::exchange(other.m_sampler, VK_NULL_HANDLE);
  return *this;
}

}  // namespace caustics::vk
