#include "caustics/vk/commands.h"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"
#include "caustics/vk/pipeline.h"

namespace caustics::vk {

// --- QueryPool ---------------------------------------------------------------------------------

QueryPool::QueryPool(const Device& device, VkQueryType type, uint32_t count, std::string_view name)
    : m_device(&device), m_count(count) {
  if (count == 0) fail("query pool '" + std::string(name) + "': count is 0");
  VkQueryPoolCreateInfo info =
      makeStruct<VkQueryPoolCreateInfo>(VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO);
  info.queryType = type;
  info.queryCount = count;
  CAUSTICS_VK_CHECK(vkCreateQueryPool(device.handle(), &info, nullptr, &m_pool));
  device.setName(m_pool, name);
}

QueryPool::~QueryPool() {
  if (m_pool) vkDestroyQueryPool(m_device->handle(), m_pool, nullptr);
}

QueryPool::QueryPool(QueryPool&& other) noexcept {
  *this = std::move(other);
}

QueryPool& QueryPool::operator=(QueryPool&& other) noexcept {
  if (this == &other) return *this;
  if (m_pool) vkDestroyQueryPool(m_device->handle(), m_pool, nullptr);
  m_device = other.m_device;
  m_pool = std::exchange(other.m_pool, VK_NULL_HANDLE);
  m_count = std::exchange(other.m_count, 0);
  return *this;
}

bool QueryPool::results(uint32_t first, uint32_t count, std::span<uint64_t> out, bool wait) const {
  if (first + count > m_count || out.size() < count) {
    fail("query pool: results [" + std::to_string(first) + ", " + std::to_string(first + count) +
         ") out of range (pool has " + std::to_string(m_count) + ", output " +
         std::to_string(out.size()) + ")");
  }
  VkQueryResultFlags flags = VK_QUERY_RESULT_64_BIT;
  if (wait) flags |= VK_QUERY_RESULT_WAIT_BIT;
  const VkResult r =
      vkGetQueryPoolResults(m_device->handle(), m_pool, first, count, count * sizeof(uint64_t),
                            out.data(), sizeof(uint64_t), flags);
  if (r == VK_NOT_READY && !wait) return false;
  CAUSTICS_VK_CHECK(r);
  return true;
}

// --- CommandBuffer -----------------------------------------------------------------------------

CommandBuffer::CommandBuffer(Device& device, VkCommandBuffer cmd) : m_device(&device), m_cmd(cmd) {}

CommandBuffer::~CommandBuffer() {
  destroy();
}

void CommandBuffer::destroy() {
  if (m_cmd) m_device->freeCommandBuffer(m_cmd);
  m_cmd = VK_NULL_HANDLE;
}

CommandBuffer::CommandBuffer(CommandBuffer&& other) noexcept {
  *this = std::move(other);
}

CommandBuffer& CommandBuffer::operator=(CommandBuffer&& other) noexcept {
  if (this == &other) return *this;
  destroy();
  m_device = other.m_device;
  m_cmd = std::exchange(other.m_cmd, VK_NULL_HANDLE);
  m_memoryBarriers = std::move(other.m_memoryBarriers);
  m_bufferBarriers = std::move(other.m_bufferBarriers);
  m_imageBarriers = std::move(other.m_imageBarriers);
  return *this;
}

void CommandBuffer::transition(Buffer& buffer, const ResourceState& to) {
  const auto b = planTransition(buffer.trackedState(), to, false);
  if (!b) return;
  VkBufferMemoryBarrier2 barrier =
      makeStruct<VkBufferMemoryBarrier2>(VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER_2);
  barrier.srcStageMask = b->srcStages;
  barrier.srcAccessMask = b->srcAccess;
  barrier.dstStageMask = b->dstStages;
  barrier.dstAccessMask = b->dstAccess;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.buffer = buffer.handle();
  barrier.offset = 0;
  barrier.size = VK_WHOLE_SIZE;
  m_bufferBarriers.push_back(barrier);
}

void CommandBuffer::transition(Image& image, const ResourceState& to) {
  const auto b = planTransition(image.trackedState(), to, true);
  if (!b) return;
  VkImageMemoryBarrier2 barrier =
      makeStruct<VkImageMemoryBarrier2>(VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2);
  barrier.srcStageMask = b->srcStages;
  barrier.srcAccessMask = b->srcAccess;
  barrier.dstStageMask = b->dstStages;
  barrier.dstAccessMask = b->dstAccess;
  barrier.oldLayout = b->oldLayout;
  barrier.newLayout = b->newLayout;
  barrier.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  barrier.image = image.handle();
  barrier.subresourceRange = image.fullRange();
  m_imageBarriers.push_back(barrier);
}

void CommandBuffer::memoryBarrier(const ResourceState& from, const ResourceState& to) {
  VkMemoryBarrier2 barrier = makeStruct<VkMemoryBarrier2>(VK_STRUCTURE_TYPE_MEMORY_BARRIER_2);
  barrier.srcStageMask = from.stages;
  barrier.srcAccessMask = from.access;
  barrier.dstStageMask = to.stages;
  barrier.dstAccessMask = to.access;
  m_memoryBarriers.push_back(barrier);
}

void CommandBuffer::flushBarriers() {
  if (m_memoryBarriers.empty() && m_bufferBarriers.empty() && m_imageBarriers.empty()) return;
  VkDependencyInfo dep = makeStruct<VkDependencyInfo>(VK_STRUCTURE_TYPE_DEPENDENCY_INFO);
  dep.memoryBarrierCount = static_cast<uint32_t>(m_memoryBarriers.size());
  dep.pMemoryBarriers = m_memoryBarriers.data();
  dep.bufferMemoryBarrierCount = static_cast<uint32_t>(m_bufferBarriers.size());
  dep.pBufferMemoryBarriers = m_bufferBarriers.data();
  dep.imageMemoryBarrierCount = static_cast<uint32_t>(m_imageBarriers.size());
  dep.pImageMemoryBarriers = m_imageBarriers.data();
  vkCmdPipelineBarrier2(m_cmd, &dep);
  m_memoryBarriers.clear();
  m_bufferBarriers.clear();
  m_imageBarriers.clear();
}

void CommandBuffer::copyBuffer(const Buffer& src, Buffer& dst, VkDeviceSize srcOffset,
                               VkDeviceSize dstOffset, VkDeviceSize size) {
  if (srcOffset > src.size() || size > src.size() - srcOffset || dstOffset > dst.size() ||
      size > dst.size() - dstOffset) {
    fail("copyBuffer '" + src.name() + "' -> '" + dst.name() + "': " + std::to_string(size) +
         " bytes from offset " + std::to_string(srcOffset) + " (size " +
         std::to_string(src.size()) + ") to offset " + std::to_string(dstOffset) + " (size " +
         std::to_string(dst.size()) + ") is out of bounds");
  }
  flushBarriers();
  const VkBufferCopy region{srcOffset, dstOffset, size};
  vkCmdCopyBuffer(m_cmd, src.handle(), dst.handle(), 1, &region);
}

void CommandBuffer::fillBuffer(Buffer& dst, uint32_t value, VkDeviceSize offset,
                               VkDeviceSize size) {
  flushBarriers();
  vkCmdFillBuffer(m_cmd, dst.handle(), offset, size, value);
}

namespace {
VkBufferImageCopy wholeImageCopy(const Image& image, VkDeviceSize bufferOffset, uint32_t mip) {
  if (mip >= image.desc().mipLevels) {
    fail("image '" + image.name() + "': mip " + std::to_string(mip) + " of " +
         std::to_string(image.desc().mipLevels));
  }
  VkBufferImageCopy region{};
  region.bufferOffset = bufferOffset;
  region.imageSubresource = {image.aspect(), mip, 0, image.desc().layers};
  region.imageExtent = {std::max(1u, image.desc().width >> mip),
                        std::max(1u, image.desc().height >> mip),
                        std::max(1u, image.desc().depth >> mip)};
  return region;
}
}  // namespace

void CommandBuffer::copyBufferToImage(const Buffer& src, Image& dst, VkDeviceSize bufferOffset,
                                      uint32_t mip) {
  flushBarriers();
  const VkBufferImageCopy region = wholeImageCopy(dst, bufferOffset, mip);
  vkCmdCopyBufferToImage(m_cmd, src.handle(), dst.handle(), VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1,
                         &region);
}

void CommandBuffer::copyImageToBuffer(const Image& src, Buffer& dst, VkDeviceSize bufferOffset,
                                      uint32_t mip) {
  flushBarriers();
  const VkBufferImageCopy region = wholeImageCopy(src, bufferOffset, mip);
  vkCmdCopyImageToBuffer(m_cmd, src.handle(), VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, dst.handle(), 1,
                         &region);
}

void CommandBuffer::bindPipeline(const Pipeline& pipeline) {
  vkCmdBindPipeline(m_cmd, pipeline.bindPoint(), pipeline.handle());
}

void CommandBuffer::bindDescriptorSet(const Pipeline& pipeline, uint32_t setIndex,
                                      VkDescriptorSet set) {
  vkCmdBindDescriptorSets(m_cmd, pipeline.bindPoint(), pipeline.layout(), setIndex, 1, &set, 0,
                          nullptr);
}

void CommandBuffer::pushConstants(const PipelineLayout& layout, VkShaderStageFlags stages,
                                  uint32_t offset, uint32_t size, const void* data) {
  vkCmdPushConstants(m_cmd, layout.handle(), stages, offset, size, data);
}

void CommandBuffer::dispatch(uint32_t x, uint32_t y, uint32_t z) {
  flushBarriers();
  vkCmdDispatch(m_cmd, x, y, z);
}

void CommandBuffer::dispatchIndirect(const Buffer& args, VkDeviceSize offset) {
  flushBarriers();
  vkCmdDispatchIndirect(m_cmd, args.handle(), offset);
}

void CommandBuffer::traceRays(const VkStridedDeviceAddressRegionKHR& raygen,
                              const VkStridedDeviceAddressRegionKHR& miss,
                              const VkStridedDeviceAddressRegionKHR& hit,
                              const VkStridedDeviceAddressRegionKHR& callable, uint32_t width,
                              uint32_t height, uint32_t depth) {
  const uint64_t invocations = uint64_t(width) * height * depth;
  if (invocations > m_device->caps().maxRayDispatchInvocationCount) {
    fail("traceRays " + std::to_string(width) + "x" + std::to_string(height) + "x" +
         std::to_string(depth) + " exceeds maxRayDispatchInvocationCount " +
         std::to_string(m_device->caps().maxRayDispatchInvocationCount));
  }
  flushBarriers();
  m_device->fn().cmdTraceRays(m_cmd, &raygen, &miss, &hit, &callable, width, height, depth);
}

void CommandBuffer::buildAccelerationStructures(
    std::span<const VkAccelerationStructureBuildGeometryInfoKHR> infos,
    std::span<const VkAccelerationStructureBuildRangeInfoKHR* const> ranges) {
  if (infos.size() != ranges.size()) {
    fail("buildAccelerationStructures: " + std::to_string(infos.size()) + " build infos but " +
         std::to_string(ranges.size()) + " range arrays");
  }
  if (infos.empty()) return;
  flushBarriers();
  m_device->fn().cmdBuildAccelerationStructures(m_cmd, static_cast<uint32_t>(infos.size()),
                                                infos.data(), ranges.data());
}

void CommandBuffer::copyAccelerationStructure(VkAccelerationStructureKHR src,
                                              VkAccelerationStructureKHR dst,
                                              VkCopyAccelerationStructureModeKHR mode) {
  flushBarriers();
  VkCopyAccelerationStructureInfoKHR info = makeStruct<VkCopyAccelerationStructureInfoKHR>(
      VK_STRUCTURE_TYPE_COPY_ACCELERATION_STRUCTURE_INFO_KHR);
  info.src = src;
  info.dst = dst;
  info.mode = mode;
  m_device->fn().cmdCopyAccelerationStructure(m_cmd, &info);
}

void CommandBuffer::writeAccelerationStructureProperties(
    std::span<const VkAccelerationStructureKHR> structures, VkQueryType type, const QueryPool& pool,
    uint32_t firstQuery) {
  flushBarriers();
  m_device->fn().cmdWriteAccelerationStructuresProperties(
      m_cmd, static_cast<uint32_t>(structures.size()), structures.data(), type, pool.handle(),
      firstQuery);
}

void CommandBuffer::resetQueries(const QueryPool& pool, uint32_t first, uint32_t count) {
  vkCmdResetQueryPool(m_cmd, pool.handle(), first, count);
}

void CommandBuffer::writeTimestamp(const QueryPool& pool, uint32_t query,
                                   VkPipelineStageFlags2 stage) {
  flushBarriers();
  vkCmdWriteTimestamp2(m_cmd, stage, pool.handle(), query);
}

void CommandBuffer::beginLabel(std::string_view name) {
  const Instance& instance = m_device->instance();
  if (!instance.debugUtilsEnabled()) return;
  const std::string copy(name);
  VkDebugUtilsLabelEXT label =
      makeStruct<VkDebugUtilsLabelEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_LABEL_EXT);
  label.pLabelName = copy.c_str();
  instance.debugUtils().cmdBeginLabel(m_cmd, &label);
}

void CommandBuffer::endLabel() {
  const Instance& instance = m_device->instance();
  if (!instance.debugUtilsEnabled()) return;
  instance.debugUtils().cmdEndLabel(m_cmd);
}

void CommandBuffer::end() {
  flushBarriers();
  CAUSTICS_VK_CHECK(vkEndCommandBuffer(m_cmd));
}

VkCommandBuffer CommandBuffer::release() {
  return std::exchange(m_cmd, VK_NULL_HANDLE);
}

// --- Submission --------------------------------------------------------------------------------

Submission::Submission(Device& device, VkCommandBuffer cmd, VkFence fence)
    : m_device(&device), m_cmd(cmd), m_fence(fence) {}

Submission::~Submission() {
  finish(false);
}

Submission::Submission(Submission&& other) noexcept {
  *this = std::move(other);
}

Submission& Submission::operator=(Submission&& other) noexcept {
  if (this == &other) return *this;
  finish(false);
  m_device = other.m_device;
  m_cmd = std::exchange(other.m_cmd, VK_NULL_HANDLE);
  m_fence = std::exchange(other.m_fence, VK_NULL_HANDLE);
  return *this;
}

void Submission::wait() {
  finish(true);
}

bool Submission::done() const {
  if (!m_fence) return true;
  const VkResult r = vkGetFenceStatus(m_device->handle(), m_fence);
  if (r == VK_NOT_READY) return false;
  CAUSTICS_VK_CHECK(r);
  return true;
}

void Submission::finish(bool rethrow) {
  if (!m_fence) return;
  const uint64_t timeoutNs = static_cast<uint64_t>(m_device->fenceTimeout().count()) * 1000000ull;
  const VkResult r = vkWaitForFences(m_device->handle(), 1, &m_fence, VK_TRUE, timeoutNs);
  if (r == VK_TIMEOUT || r == VK_ERROR_DEVICE_LOST) {
    // The GPU still owns (or lost) the command buffer: leak it and the fence rather than free
    // objects in use; the device is unusable either way.
    m_fence = VK_NULL_HANDLE;
    m_cmd = VK_NULL_HANDLE;
    const std::string what =
        r == VK_TIMEOUT ? "vkWaitForFences: a submission did not finish within " +
                              std::to_string(m_device->fenceTimeout().count()) +
                              " ms (GPU hang or an endless shader loop)"
                        : "vkWaitForFences failed: VK_ERROR_DEVICE_LOST (the GPU stopped executing "
                          "this device's work: a hang, a fault such as an out-of-bounds device "
                          "address or an invalid acceleration structure, or a driver reset; every "
                          "later call on this device fails too)";
    if (rethrow) throw VulkanError(r, what);
    std::fprintf(stderr, "caustics: %s\n", what.c_str());
    return;
  }
  vkDestroyFence(m_device->handle(), m_fence, nullptr);
  m_fence = VK_NULL_HANDLE;
  if (m_cmd) m_device->freeCommandBuffer(m_cmd);
  m_cmd = VK_NULL_HANDLE;
  if (rethrow) {
    CAUSTICS_VK_CHECK(r);
  } else if (r != VK_SUCCESS) {
    std::fprintf(stderr, "caustics: vkWaitForFences failed: %s\n", toString(r));
  }
}

// --- Device: command submission ----------------------------------------------------------------

CommandBuffer Device::beginCommands(std::string_view name) {
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  {
    std::lock_guard lock(m_poolMutex);
    VkCommandBufferAllocateInfo info =
        makeStruct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
    info.commandPool = m_commandPool;
    info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    info.commandBufferCount = 1;
    CAUSTICS_VK_CHECK(vkAllocateCommandBuffers(m_device, &info, &cmd));
  }
  CommandBuffer commands(*this, cmd);
  setName(cmd, name);
  VkCommandBufferBeginInfo begin =
      makeStruct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  CAUSTICS_VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
  return commands;
}

void Device::freeCommandBuffer(VkCommandBuffer cmd) {
  std::lock_guard lock(m_poolMutex);
  vkFreeCommandBuffers(m_device, m_commandPool, 1, &cmd);
}

Submission Device::submit(CommandBuffer&& commands) {
  if (!commands.handle()) fail("Device::submit: empty command buffer");
  commands.end();
  VkFenceCreateInfo fenceInfo = makeStruct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
  VkFence fence = VK_NULL_HANDLE;
  CAUSTICS_VK_CHECK(vkCreateFence(m_device, &fenceInfo, nullptr, &fence));
  VkCommandBufferSubmitInfo cmdInfo =
      makeStruct<VkCommandBufferSubmitInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO);
  cmdInfo.commandBuffer = commands.handle();
  VkSubmitInfo2 submit = makeStruct<VkSubmitInfo2>(VK_STRUCTURE_TYPE_SUBMIT_INFO_2);
  submit.commandBufferInfoCount = 1;
  submit.pCommandBufferInfos = &cmdInfo;
  VkResult r;
  {
    std::lock_guard lock(m_poolMutex);  // queue access must be externally synchronized
    r = vkQueueSubmit2(m_queue, 1, &submit, fence);
  }
  if (r != VK_SUCCESS) {
    vkDestroyFence(m_device, fence, nullptr);
    CAUSTICS_VK_CHECK(r);
  }
  return Submission(*this, commands.release(), fence);
}

VkResult Device::present(const VkPresentInfoKHR& info) {
  std::lock_guard lock(m_poolMutex);  // the same queue as submit()
  return vkQueuePresentKHR(m_queue, &info);
}

void Device::submitOnce(const std::function<void(CommandBuffer&)>& record, std::string_view name) {
  CommandBuffer commands = beginCommands(name);
  record(commands);
  submit(std::move(commands)).wait();
}

}  // namespace caustics::vk
