// Command recording and submission.
//
// CommandBuffer wraps one primary VkCommandBuffer from the device's pool and records every command
// the runtime uses. Barriers are batched: transition()/memoryBarrier() queue synchronization-2
// barriers, and the next command that could depend on them (or flushBarriers()) issues them in one
// vkCmdPipelineBarrier2. Resources remember their last state (see resources.h), so a pass states
// only the state it needs next.
//
// Submission owns a submitted command buffer and its fence; wait() blocks until the GPU finished
// (VulkanError VK_TIMEOUT after DeviceDesc::fenceTimeout, VK_ERROR_DEVICE_LOST with its own
// message). A Submission destroyed before wait() waits in its destructor: the command buffer and
// what it references must outlive the GPU's use of them.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "caustics/vk/resources.h"

namespace caustics::vk {

class Device;
class Pipeline;
class PipelineLayout;

class QueryPool {
 public:
  QueryPool() = default;
  QueryPool(const Device& device, VkQueryType type, uint32_t count, std::string_view name);
  ~QueryPool();
  QueryPool(QueryPool&& other) noexcept;
  QueryPool& operator=(QueryPool&& other) noexcept;
  QueryPool(const QueryPool&) = delete;
  QueryPool& operator=(const QueryPool&) = delete;

  VkQueryPool handle() const { return m_pool; }
  uint32_t count() const { return m_count; }
  // 64-bit results of queries [first, first + count). `wait`: block until available; otherwise
  // returns false when any result is not yet available (VK_NOT_READY).
  bool results(uint32_t first, uint32_t count, std::span<uint64_t> out, bool wait) const;

 private:
  const Device* m_device = nullptr;
  VkQueryPool m_pool = VK_NULL_HANDLE;
  uint32_t m_count = 0;
};

class CommandBuffer {
 public:
  CommandBuffer() = default;
  CommandBuffer(Device& device, VkCommandBuffer cmd);
  ~CommandBuffer();
  CommandBuffer(CommandBuffer&& other) noexcept;
  CommandBuffer& operator=(CommandBuffer&& other) noexcept;
  CommandBuffer(const CommandBuffer&) = delete;
  CommandBuffer& operator=(const CommandBuffer&) = delete;

  VkCommandBuffer handle() const { return m_cmd; }
  Device& device() const { return *m_device; }

  // --- barriers (batched) ---
  // Moves a resource from its tracked state to `to`. Read-to-read transitions without a layout
  // change add no barrier (the read stages accumulate so a later write waits for all of them).
  void transition(Buffer& buffer, const ResourceState& to);
  void transition(Image& image, const ResourceState& to);
  // A global memory barrier between two uses (e.g. AS build -> trace, which has no buffer object).
  void memoryBarrier(const ResourceState& from, const ResourceState& to);
  void flushBarriers();

  // --- transfers ---
  void copyBuffer(const Buffer& src, Buffer& dst, VkDeviceSize srcOffset, VkDeviceSize dstOffset,
                  VkDeviceSize size);
  void fillBuffer(Buffer& dst, uint32_t value, VkDeviceSize offset = 0,
                  VkDeviceSize size = VK_WHOLE_SIZE);
  // Whole image (all layers of mip `mip`) from/to tightly packed texels at `bufferOffset`. The
  // image must be in TRANSFER_DST (resp. TRANSFER_SRC) layout.
  void copyBufferToImage(const Buffer& src, Image& dst, VkDeviceSize bufferOffset = 0,
                         uint32_t mip = 0);
  void copyImageToBuffer(const Image& src, Buffer& dst, VkDeviceSize bufferOffset = 0,
                         uint32_t mip = 0);

  // --- pipelines ---
  void bindPipeline(const Pipeline& pipeline);
  void bindDescriptorSet(const Pipeline& pipeline, uint32_t setIndex, VkDescriptorSet set);
  void pushConstants(const PipelineLayout& layout, VkShaderStageFlags stages, uint32_t offset,
                     uint32_t size, const void* data);
  template <class T>
  void pushConstants(const PipelineLayout& layout, VkShaderStageFlags stages, const T& value) {
    pushConstants(layout, stages, 0, sizeof(T), &value);
  }
  void dispatch(uint32_t x, uint32_t y = 1, uint32_t z = 1);
  // The workgroup counts from a VkDispatchIndirectCommand in `args` at `offset` (a GPU-built
  // count; the buffer in an indirect-read state, e.g. state::kIndirectComputeRead).
  void dispatchIndirect(const Buffer& args, VkDeviceSize offset);
  void traceRays(const VkStridedDeviceAddressRegionKHR& raygen,
                 const VkStridedDeviceAddressRegionKHR& miss,
                 const VkStridedDeviceAddressRegionKHR& hit,
                 const VkStridedDeviceAddressRegionKHR& callable, uint32_t width, uint32_t height,
                 uint32_t depth = 1);

  // --- acceleration structures ---
  void buildAccelerationStructures(
      std::span<const VkAccelerationStructureBuildGeometryInfoKHR> infos,
      std::span<const VkAccelerationStructureBuildRangeInfoKHR* const> ranges);
  void copyAccelerationStructure(VkAccelerationStructureKHR src, VkAccelerationStructureKHR dst,
                                 VkCopyAccelerationStructureModeKHR mode);
  void writeAccelerationStructureProperties(std::span<const VkAccelerationStructureKHR> structures,
                                            VkQueryType type, const QueryPool& pool,
                                            uint32_t firstQuery);

  // --- queries and labels ---
  void resetQueries(const QueryPool& pool, uint32_t first, uint32_t count);
  void writeTimestamp(const QueryPool& pool, uint32_t query,
                      VkPipelineStageFlags2 stage = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  // Debug-utils labels (RenderDoc/Nsight regions); no-ops without the extension.
  void beginLabel(std::string_view name);
  void endLabel();

  // Internal: end recording (Device::submit).
  void end();
  VkCommandBuffer release();

 private:
  void destroy();
  Device* m_device = nullptr;
  VkCommandBuffer m_cmd = VK_NULL_HANDLE;
  std::vector<VkMemoryBarrier2> m_memoryBarriers;
  std::vector<VkBufferMemoryBarrier2> m_bufferBarriers;
  std::vector<VkImageMemoryBarrier2> m_imageBarriers;
};

class Submission {
 public:
  Submission() = default;
  Submission(Device& device, VkCommandBuffer cmd, VkFence fence);
  ~Submission();
  Submission(Submission&& other) noexcept;
  Submission& operator=(Submission&& other) noexcept;
  Submission(const Submission&) = delete;
  Submission& operator=(const Submission&) = delete;

  // Blocks until the GPU has finished; idempotent.
  void wait();
  bool done() const;

 private:
  void finish(bool rethrow);
  Device* m_device = nullptr;
  VkCommandBuffer m_cmd = VK_NULL_HANDLE;
  VkFence m_fence = VK_NULL_HANDLE;
};

}  // namespace caustics::vk
