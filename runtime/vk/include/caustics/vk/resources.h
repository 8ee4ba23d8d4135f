// GPU resources: buffers, images, samplers, and the resource states that barriers move them
// between.
//
// Conventions (docs/runtime-vulkan.md "Resources"):
// - Every buffer gets TRANSFER_SRC | TRANSFER_DST | SHADER_DEVICE_ADDRESS usage in addition to what
//   the caller asks for: staging uploads, readback and device addresses then work on any buffer.
// - A resource remembers what the barriers recorded for it so far (TrackedState, updated by
//   CommandBuffer::transition). Recording order must equal submission order, which holds while
//   everything runs on one queue and command buffers are submitted in the order they were recorded.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "caustics/vk/memory.h"

namespace caustics::vk {

class Device;

// Where and how a resource is used: the synchronization-2 stages and accesses, plus the layout for
// images. Passes declare their inputs and outputs with these (and the named presets below).
struct ResourceState {
  VkPipelineStageFlags2 stages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 access = VK_ACCESS_2_NONE;
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;

  bool writes() const;
  bool operator==(const ResourceState&) const = default;
};

namespace state {
inline constexpr ResourceState kUndefined{};
inline constexpr ResourceState kTransferSrc{VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                                            VK_ACCESS_2_TRANSFER_READ_BIT,
                                            VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL};
inline constexpr ResourceState kTransferDst{VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                                            VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                            VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL};
inline constexpr ResourceState kHostRead{VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT,
                                         VK_IMAGE_LAYOUT_GENERAL};
// Storage reads/writes use VK_IMAGE_LAYOUT_GENERAL (required for storage images); sampled-only
// reads use SHADER_READ_ONLY_OPTIMAL.
inline constexpr ResourceState kComputeRead{
    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
    VK_IMAGE_LAYOUT_GENERAL};
inline constexpr ResourceState kComputeReadWrite{
    VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
    VK_IMAGE_LAYOUT_GENERAL};
inline constexpr ResourceState kRayTracingRead{
    VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR,
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
    VK_IMAGE_LAYOUT_GENERAL};
inline constexpr ResourceState kRayTracingReadWrite{
    VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR,
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
    VK_IMAGE_LAYOUT_GENERAL};
inline constexpr ResourceState kShaderSampled{
    VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT |
        VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR,
    VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
inline constexpr ResourceState kColorAttachment{
    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
    VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT,
    VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
inline constexpr ResourceState kDepthAttachment{
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
    VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
    VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
inline constexpr ResourceState kVertexInput{
    VK_PIPELINE_STAGE_2_VERTEX_INPUT_BIT,
    VK_ACCESS_2_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_2_INDEX_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED};
inline constexpr ResourceState kIndirectArgs{VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                                             VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT,
                                             VK_IMAGE_LAYOUT_UNDEFINED};
// A buffer that holds both a dispatch's indirect arguments and data its compute shaders read.
inline constexpr ResourceState kIndirectComputeRead{
    VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
    VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
    VK_IMAGE_LAYOUT_UNDEFINED};
// Vertex/index/AABB/instance buffers read by an acceleration-structure build.
inline constexpr ResourceState kAsBuildInput{
    VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR, VK_ACCESS_2_SHADER_READ_BIT,
    VK_IMAGE_LAYOUT_UNDEFINED};
// An acceleration structure (or scratch) written by a build.
inline constexpr ResourceState kAsBuildWrite{
    VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR,
    VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR |
        VK_ACCESS_2_ACCELERATION_STRUCTURE_WRITE_BIT_KHR,
    VK_IMAGE_LAYOUT_UNDEFINED};
// An acceleration structure traversed by ray-tracing shaders.
inline constexpr ResourceState kAsTrace{VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR,
                                        VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR,
                                        VK_IMAGE_LAYOUT_UNDEFINED};
// Shader binding tables read by vkCmdTraceRaysKHR.
inline constexpr ResourceState kShaderBindingTable{VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR,
                                                   VK_ACCESS_2_SHADER_BINDING_TABLE_READ_BIT_KHR,
                                                   VK_IMAGE_LAYOUT_UNDEFINED};
}  // namespace state

// What barriers know about a resource (CommandBuffer::transition): the stages its last write (or
// layout transition) was ordered before and the write accesses still to be made available, and the
// reads already synchronized with that write. Read-after-read in a synchronized stage needs no
// barrier; a write waits for the last write and every read since (WAW, WAR).
struct TrackedState {
  VkPipelineStageFlags2 syncStages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 writeAccess = VK_ACCESS_2_NONE;
  VkPipelineStageFlags2 readStages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 readAccess = VK_ACCESS_2_NONE;
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;
};

// One barrier planned by planTransition.
struct BarrierSpec {
  VkPipelineStageFlags2 srcStages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 srcAccess = VK_ACCESS_2_NONE;
  VkPipelineStageFlags2 dstStages = VK_PIPELINE_STAGE_2_NONE;
  VkAccessFlags2 dstAccess = VK_ACCESS_2_NONE;
  VkImageLayout oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VkImageLayout newLayout = VK_IMAGE_LAYOUT_UNDEFINED;
};

// The barrier (if any) that moves a resource in `state` to the use `to`, and the state after it.
// Pure; `image` says whether layouts matter. Tested in tests/runtime/barrier_test.cpp.
std::optional<BarrierSpec> planTransition(TrackedState& state, const ResourceState& to, bool image);

struct BufferDesc {
  VkDeviceSize size = 0;
  VkBufferUsageFlags usage = 0;
  MemoryUsage memory = MemoryUsage::GpuOnly;
  // Extra alignment of the buffer's start (e.g. shaderGroupBaseAlignment for an SBT).
  VkDeviceSize minAlignment = 0;
  std::string name;
};

class Buffer {
 public:
  Buffer() = default;
  Buffer(const Device& device, const BufferDesc& desc);
  ~Buffer();
  Buffer(Buffer&& other) noexcept;
  Buffer& operator=(Buffer&& other) noexcept;
  Buffer(const Buffer&) = delete;
  Buffer& operator=(const Buffer&) = delete;

  explicit operator bool() const { return m_buffer != VK_NULL_HANDLE; }
  VkBuffer handle() const { return m_buffer; }
  VkDeviceSize size() const { return m_size; }
  VkDeviceAddress address() const { return m_address; }
  const std::string& name() const { return m_name; }
  MemoryUsage memoryUsage() const { return m_usage; }
  const Allocation& allocation() const { return m_allocation; }

  // Host access (host-visible memory only; a GpuOnly buffer on a discrete GPU is not).
  bool hostVisible() const { return m_allocation.hostVisible(); }
  std::byte* mapped() const { return m_allocation.mapped(); }
  // memcpy + flush / invalidate + memcpy; throw naming the buffer when it is not host-visible or
  // the range is out of bounds.
  void write(const void* data, VkDeviceSize size, VkDeviceSize offset = 0);
  void read(void* data, VkDeviceSize size, VkDeviceSize offset = 0) const;
  template <class T>
  void write(std::span<const T> items, VkDeviceSize offset = 0) {
    write(items.data(), items.size_bytes(), offset);
  }

  VkDescriptorBufferInfo descriptor(VkDeviceSize offset = 0,
                                    VkDeviceSize range = VK_WHOLE_SIZE) const {
    return {m_buffer, offset, range};
  }

  TrackedState& trackedState() { return m_state; }

 private:
  void destroy();
  const Device* m_device = nullptr;
  VkBuffer m_buffer = VK_NULL_HANDLE;
  VkDeviceSize m_size = 0;
  VkDeviceAddress m_address = 0;
  MemoryUsage m_usage = MemoryUsage::GpuOnly;
  Allocation m_allocation;
  std::string m_name;
  TrackedState m_state;
};

struct ImageDesc {
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 0;
  uint32_t height = 0;
  uint32_t depth = 1;  // > 1: a 3D image
  uint32_t layers = 1;
  uint32_t mipLevels = 1;
  VkImageUsageFlags usage = 0;
  std::string name;
};

// Aspect of a format: depth/stencil formats get their depth (and stencil) aspect, others colour.
VkImageAspectFlags aspectOf(VkFormat format);
// Bytes per texel of uncompressed formats used with staging copies; 0 for unknown formats.
uint32_t texelSize(VkFormat format);

class Image {
 public:
  Image() = default;
  Image(const Device& device, const ImageDesc& desc);
  ~Image();
  Image(Image&& other) noexcept;
  Image& operator=(Image&& other) noexcept;
  Image(const Image&) = delete;
  Image& operator=(const Image&) = delete;

  explicit operator bool() const { return m_image != VK_NULL_HANDLE; }
  VkImage handle() const { return m_image; }
  // All mips and layers: VK_IMAGE_VIEW_TYPE_2D (one layer), 2D_ARRAY (several) or 3D.
  VkImageView view() const { return m_view; }
  const ImageDesc& desc() const { return m_desc; }
  VkFormat format() const { return m_desc.format; }
  VkExtent3D extent() const { return {m_desc.width, m_desc.height, m_desc.depth}; }
  VkImageAspectFlags aspect() const { return aspectOf(m_desc.format); }
  VkImageSubresourceRange fullRange() const {
    return {aspect(), 0, m_desc.mipLevels, 0, m_desc.layers};
  }
  const std::string& name() const { return m_desc.name; }
  TrackedState& trackedState() { return m_state; }
  VkImageLayout layout() const { return m_state.layout; }

  VkDescriptorImageInfo descriptor(VkImageLayout layout, VkSampler sampler = VK_NULL_HANDLE) const {
    return {sampler, m_view, layout};
  }

 private:
  void destroy();
  const Device* m_device = nullptr;
  VkImage m_image = VK_NULL_HANDLE;
  VkImageView m_view = VK_NULL_HANDLE;
  ImageDesc m_desc;
  Allocation m_allocation;
  TrackedState m_state;
};

struct SamplerDesc {
  VkFilter filter = VK_FILTER_LINEAR;
  VkSamplerMipmapMode mipmapMode = VK_SAMPLER_MIPMAP_MODE_LINEAR;
  VkSamplerAddressMode addressMode = VK_SAMPLER_ADDRESS_MODE_REPEAT;
  // v (and w) only, where it differs (an equirectangular map repeats in u, clamps in v);
  // VK_SAMPLER_ADDRESS_MODE_MAX_ENUM: addressMode.
  VkSamplerAddressMode addressModeV = VK_SAMPLER_ADDRESS_MODE_MAX_ENUM;
  float maxAnisotropy = 0.0f;  // 0: off
  std::string name;
};

class Sampler {
 public:
  Sampler() = default;
  Sampler(const Device& device, const SamplerDesc& desc);
  ~Sampler();
  Sampler(Sampler&& other) noexcept;
  Sampler& operator=(Sampler&& other) noexcept;
  Sampler(const Sampler&) = delete;
  Sampler& operator=(const Sampler&) = delete;
  VkSampler handle() const { return m_sampler; }

 private:
  const Device* m_device = nullptr;
  VkSampler m_sampler = VK_NULL_HANDLE;
};

}  // namespace caustics::vk
