// Device-memory sub-allocation.
//
// vkAllocateMemory is slow and limited (maxMemoryAllocationCount is often 4096), so memory is
// reserved in large blocks per memory type and handed out by a RangeAllocator (best fit, coalescing
// free). Design points (docs/runtime-vulkan.md "Memory"):
// - Pools are keyed by (memory type, linear | optimal). Buffers and images never share a block, so
//   bufferImageGranularity never applies.
// - Linear (buffer) blocks are allocated with VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT: every buffer
//   may have a device address.
// - Host-visible blocks are mapped once, persistently; an allocation's pointer is block + offset.
//   On non-coherent types offsets and sizes are rounded to nonCoherentAtomSize so flush/invalidate
//   of one allocation never touches a neighbour's bytes.
// - Requests the driver wants dedicated, and requests larger than half a block, get their own
//   VkDeviceMemory, freed with the allocation.
// - Empty blocks are released, except the last block of a pool (avoids allocate/free churn).
// - Out of memory falls back to the next acceptable memory type, then throws VulkanError naming the
//   request, its size and every heap tried.
#pragma once

#include <vulkan/vulkan.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "caustics/vk/range_allocator.h"

namespace caustics::vk {

class Device;

enum class MemoryUsage : uint8_t {
  GpuOnly,   // device-local; filled by transfers (may be host-visible on UMA/CPU devices)
  Upload,    // host-visible staging, CPU writes once, GPU reads (prefers non-device-local)
  Readback,  // host-visible, GPU writes, CPU reads (prefers host-cached)
  Dynamic,   // host-visible, CPU writes per frame, GPU reads (prefers device-local: ReBAR)
};
const char* toString(MemoryUsage usage);
std::string memoryPropertyString(VkMemoryPropertyFlags flags);

// Memory types allowed by `typeBits` that can serve `usage`, best first. Pure (tested on the
// memory properties of a discrete GPU and of lavapipe).
std::vector<uint32_t> rankMemoryTypes(const VkPhysicalDeviceMemoryProperties& props,
                                      uint32_t typeBits, MemoryUsage usage);

struct MemoryConfig {
  VkDeviceSize blockSize = VkDeviceSize(64) << 20;
};

struct MemoryRequest {
  VkMemoryRequirements requirements{};
  MemoryUsage usage = MemoryUsage::GpuOnly;
  bool linear = true;  // buffers (and linear images) vs optimal-tiling images
  // The driver prefers or requires its own allocation (VkMemoryDedicatedRequirements).
  bool dedicated = false;
  VkBuffer dedicatedBuffer = VK_NULL_HANDLE;
  VkImage dedicatedImage = VK_NULL_HANDLE;
  std::string_view name;  // for errors
};

class MemoryAllocator;

class Allocation {
 public:
  Allocation() = default;
  ~Allocation() { release(); }
  Allocation(Allocation&& other) noexcept { *this = std::move(other); }
  Allocation& operator=(Allocation&& other) noexcept;
  Allocation(const Allocation&) = delete;
  Allocation& operator=(const Allocation&) = delete;

  explicit operator bool() const { return m_memory != VK_NULL_HANDLE; }
  VkDeviceMemory memory() const { return m_memory; }
  VkDeviceSize offset() const { return m_offset; }
  VkDeviceSize size() const { return m_size; }
  uint32_t memoryType() const { return m_type; }
  bool dedicated() const { return m_dedicated; }
  // Host pointer to the allocation's first byte; nullptr when not host-visible.
  std::byte* mapped() const { return m_mapped; }
  bool hostVisible() const { return m_mapped != nullptr; }
  // Make host writes visible to the device / device writes visible to the host. No-ops on coherent
  // memory. Offsets are relative to the allocation.
  void flush(VkDeviceSize offset = 0, VkDeviceSize size = VK_WHOLE_SIZE) const;
  void invalidate(VkDeviceSize offset = 0, VkDeviceSize size = VK_WHOLE_SIZE) const;

  void release();

 private:
  friend class MemoryAllocator;
  MemoryAllocator* m_owner = nullptr;
  void* m_block = nullptr;  // MemoryAllocator::Block
  VkDeviceMemory m_memory = VK_NULL_HANDLE;
  VkDeviceSize m_offset = 0;
  VkDeviceSize m_size = 0;
  uint32_t m_type = 0;
  bool m_dedicated = false;
  bool m_coherent = true;
  std::byte* m_mapped = nullptr;
};

struct HeapStats {
  VkDeviceSize heapSize = 0;
  VkDeviceSize reservedBytes = 0;  // VkDeviceMemory held by the allocator
  VkDeviceSize usedBytes = 0;      // handed out to allocations
  uint32_t blocks = 0;             // VkDeviceMemory objects (dedicated ones included)
  uint32_t allocations = 0;
};

class MemoryAllocator {
 public:
  MemoryAllocator(const Device& device, const MemoryConfig& config);
  ~MemoryAllocator();
  MemoryAllocator(const MemoryAllocator&) = delete;
  MemoryAllocator& operator=(const MemoryAllocator&) = delete;

  Allocation allocate(const MemoryRequest& request);
  std::vector<HeapStats> heapStats() const;
  // The block size used for pools in `heap` (config.blockSize, at most heap size / 8).
  VkDeviceSize blockSizeForHeap(uint32_t heap) const;

 private:
  friend class Allocation;
  struct Block;
  struct Pool;
  void free(Allocation& allocation);
  void flush(const Allocation& a, VkDeviceSize offset, VkDeviceSize size, bool invalidate) const;
  // nullptr on VK_ERROR_OUT_OF_*_MEMORY (so the caller can fall back), throws on other errors.
  std::unique_ptr<Block> createBlock(uint32_t type, VkDeviceSize size, bool linear,
                                     const MemoryRequest* dedicated, VkResult* result);
  void destroyBlock(Block& block);

  const Device& m_device;
  MemoryConfig m_config;
  VkPhysicalDeviceMemoryProperties m_props{};
  VkDeviceSize m_atomSize = 1;
  mutable std::mutex m_mutex;
  std::vector<std::unique_ptr<Pool>> m_pools;
  std::vector<std::unique_ptr<Block>> m_dedicatedBlocks;
};

}  // namespace caustics::vk
