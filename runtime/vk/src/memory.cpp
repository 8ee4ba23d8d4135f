#include "caustics/vk/memory.h"

#include <algorithm>
#include <cstdio>
#include <string>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::vk {

struct MemoryAllocator::Block {
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkDeviceSize size = 0;
  uint32_t type = 0;
  bool linear = true;
  bool dedicated = false;
  std::byte* mapped = nullptr;
  RangeAllocator ranges;
  Block(VkDeviceSize capacity) : size(capacity), ranges(capacity) {}
};

struct MemoryAllocator::Pool {
  uint32_t type = 0;
  bool linear = true;
  std::vector<std::unique_ptr<Block>> blocks;
};

namespace {

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) {
  return (v + a - 1) / a * a;
}

std::string mib(VkDeviceSize bytes) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

}  // namespace

const char* toString(MemoryUsage usage) {
  switch (usage) {
    case MemoryUsage::GpuOnly:
      return "GpuOnly";
    case MemoryUsage::Upload:
      return "Upload";
    case MemoryUsage::Readback:
      return "Readback";
    case MemoryUsage::Dynamic:
      return "Dynamic";
  }
  return "?";
}

std::string memoryPropertyString(VkMemoryPropertyFlags flags) {
  std::string s;
  auto add = [&](VkMemoryPropertyFlags bit, const char* name) {
    if (!(flags & bit)) return;
    if (!s.empty()) s += "|";
    s += name;
  };
  add(VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, "device-local");
  add(VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT, "host-visible");
  add(VK_MEMORY_PROPERTY_HOST_COHERENT_BIT, "host-coherent");
  add(VK_MEMORY_PROPERTY_HOST_CACHED_BIT, "host-cached");
  add(VK_MEMORY_PROPERTY_LAZILY_ALLOCATED_BIT, "lazily-allocated");
  add(VK_MEMORY_PROPERTY_PROTECTED_BIT, "protected");
  return s.empty() ? "none" : s;
}

std::vector<uint32_t> rankMemoryTypes(const VkPhysicalDeviceMemoryProperties& props,
                                      uint32_t typeBits, MemoryUsage usage) {
  // Required bits must be present; each preferred bit adds to the score, each avoided bit costs.
  VkMemoryPropertyFlags required = 0, preferred = 0, avoided = 0;
  switch (usage) {
    case MemoryUsage::GpuOnly:
      preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      avoided = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;  // keep the small BAR heap for Dynamic
      break;
    case MemoryUsage::Upload:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
      preferred = VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      avoided = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT;
      break;
    case MemoryUsage::Readback:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
      preferred = VK_MEMORY_PROPERTY_HOST_CACHED_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      avoided = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
      break;
    case MemoryUsage::Dynamic:
      required = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT;
      preferred = VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
      break;
  }
  const VkMemoryPropertyFlags never =
      VK_MEMORY_PROPERTY_PROTECTED_BIT | VK_MEMORY_PROPERTY_LAZILY_ALLOCATED_BIT;
  std::vector<std::pair<int, uint32_t>> scored;
  for (uint32_t t = 0; t < props.memoryTypeCount; ++t) {
    if (!(typeBits & (1u << t))) continue;
    const VkMemoryPropertyFlags f = props.memoryTypes[t].propertyFlags;
    if ((f & required) != required || (f & never)) continue;
    int score = 0;
    for (uint32_t bit = 1; bit != 0 && bit <= 0x80; bit <<= 1) {
      if (preferred & bit) score += (f & bit) ? 4 : 0;
      if (avoided & bit) score -= (f & bit) ? 2 : 0;
    }
    scored.emplace_back(score, t);
  }
  // Highest score first; the lower type index wins ties (drivers list faster types first).
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<uint32_t> order;
  for (const auto& s : scored)
    order.push_back(s.second);
  return order;
}

// --- Allocation -------------------------------------------------------------------------------

Allocation& Allocation::operator=(Allocation&& other) noexcept {
  if (this == &other) return *this;
  release();
  m_owner = std::exchange(other.m_owner, nullptr);
  m_block = std::exchange(other.m_block, nullptr);
  m_memory = std::exchange(other.m_memory, VK_NULL_HANDLE);
  m_offset = std::exchange(other.m_offset, 0);
  m_size = std::exchange(other.m_size, 0);
  m_type = std::exchange(other.m_type, 0);
  m_dedicated = std::exchange(other.m_dedicated, false);
  m_coherent = std::exchange(other.m_coherent, true);
  m_mapped = std::exchange(other.m_mapped, nullptr);
  return *this;
}

void Allocation::release() {
  if (m_owner) m_owner->free(*this);
  m_owner = nullptr;
  m_block = nullptr;
  m_memory = VK_NULL_HANDLE;
  m_mapped = nullptr;
}

void Allocation::flush(VkDeviceSize offset, VkDeviceSize size) const {
  if (!m_coherent && m_owner) m_owner->flush(*this, offset, size, false);
}

void Allocation::invalidate(VkDeviceSize offset, VkDeviceSize size) const {
  if (!m_coherent && m_owner) m_owner->flush(*this, offset, size, true);
}

// --- MemoryAllocator ---------------------------------------------------------------------------

MemoryAllocator::MemoryAllocator(const Device& device, const MemoryConfig& config)
    : m_device(device), m_config(config) {
  vkGetPhysicalDeviceMemoryProperties(device.physical(), &m_props);
  m_atomSize = std::max<VkDeviceSize>(1, device.caps().nonCoherentAtomSize);
  if (m_config.blockSize < (VkDeviceSize(1) << 20)) {
    fail("MemoryConfig::blockSize " + std::to_string(m_config.blockSize) +
         " is below the 1 MiB minimum");
  }
}

MemoryAllocator::~MemoryAllocator() {
  // Every Buffer/Image must be gone before the device; report leaks rather than free memory that
  // a live object still uses.
  size_t leaked = 0;
  for (auto& pool : m_pools) {
    for (auto& block : pool->blocks) {
      leaked += block->ranges.allocationCount();
      destroyBlock(*block);
    }
  }
  leaked += m_dedicatedBlocks.size();
  for (auto& block : m_dedicatedBlocks)
    destroyBlock(*block);
  if (leaked) {
    std::fprintf(stderr,
                 "caustics: MemoryAllocator destroyed with %zu live allocation(s): a buffer or "
                 "image outlived its Device\n",
                 leaked);
  }
}

VkDeviceSize MemoryAllocator::blockSizeForHeap(uint32_t heap) const {
  const VkDeviceSize heapSize = m_props.memoryHeaps[heap].size;
  return std::max<VkDeviceSize>(VkDeviceSize(1) << 20, std::min(m_config.blockSize, heapSize / 8));
}

std::unique_ptr<MemoryAllocator::Block> MemoryAllocator::createBlock(uint32_t type,
                                                                     VkDeviceSize size, bool linear,
                                                                     const MemoryRequest* dedicated,
                                                                     VkResult* result) {
  VkMemoryAllocateInfo info =
      makeStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
  info.allocationSize = size;
  info.memoryTypeIndex = type;
  VkMemoryAllocateFlagsInfo flags =
      makeStruct<VkMemoryAllocateFlagsInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_FLAGS_INFO);
  flags.flags = VK_MEMORY_ALLOCATE_DEVICE_ADDRESS_BIT;
  VkMemoryDedicatedAllocateInfo dedicatedInfo =
      makeStruct<VkMemoryDedicatedAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_DEDICATED_ALLOCATE_INFO);
  const void** next = &info.pNext;
  if (linear) {
    *next = &flags;
    next = &flags.pNext;
  }
  if (dedicated && dedicated->dedicated) {
    dedicatedInfo.buffer = dedicated->dedicatedBuffer;
    dedicatedInfo.image = dedicated->dedicatedImage;
    *next = &dedicatedInfo;
  }
  VkDeviceMemory memory = VK_NULL_HANDLE;
  *result = vkAllocateMemory(m_device.handle(), &info, nullptr, &memory);
  if (*result == VK_ERROR_OUT_OF_DEVICE_MEMORY || *result == VK_ERROR_OUT_OF_HOST_MEMORY) {
    return nullptr;
  }
  CAUSTICS_VK_CHECK(*result);
  auto block = std::make_unique<Block>(size);
  block->memory = memory;
  block->type = type;
  block->linear = linear;
  block->dedicated = dedicated != nullptr;
  if (m_props.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    void* ptr = nullptr;
    const VkResult mapResult = vkMapMemory(m_device.handle(), memory, 0, VK_WHOLE_SIZE, 0, &ptr);
    if (mapResult != VK_SUCCESS) {
      vkFreeMemory(m_device.handle(), memory, nullptr);
      CAUSTICS_VK_CHECK(mapResult);
    }
    block->mapped = static_cast<std::byte*>(ptr);
  }
  return block;
}

void MemoryAllocator::destroyBlock(Block& block) {
  if (block.memory == VK_NULL_HANDLE) return;
  if (block.mapped) vkUnmapMemory(m_device.handle(), block.memory);
  vkFreeMemory(m_device.handle(), block.memory, nullptr);
  block.memory = VK_NULL_HANDLE;
}

Allocation MemoryAllocator::allocate(const MemoryRequest& request) {
  const VkMemoryRequirements& req = request.requirements;
  const std::string name =
      request.name.empty() ? std::string("<unnamed>") : std::string(request.name);
  if (req.size == 0) fail("memory request for '" + name + "' has size 0");
  const std::vector<uint32_t> types = rankMemoryTypes(m_props, req.memoryTypeBits, request.usage);
  if (types.empty()) {
    fail("no memory type can hold '" + name + "' (" + toString(request.usage) +
         ", memoryTypeBits 0x" +
         [&] {
           char b[16];
           std::snprintf(b, sizeof(b), "%x", req.memoryTypeBits);
           return std::string(b);
         }() +
         ")");
  }
  std::lock_guard lock(m_mutex);
  std::string tried;
  for (uint32_t type : types) {
    const VkMemoryPropertyFlags flags = m_props.memoryTypes[type].propertyFlags;
    const uint32_t heap = m_props.memoryTypes[type].heapIndex;
    const bool coherent = (flags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) ||
                          !(flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
    VkDeviceSize alignment = std::max<VkDeviceSize>(1, req.alignment);
    VkDeviceSize size = req.size;
    if (!coherent) {
      alignment = std::max(alignment, m_atomSize);
      size = alignUp(size, m_atomSize);
    }
    const VkDeviceSize blockSize = blockSizeForHeap(heap);
    auto note = [&](VkResult r) {
      if (!tried.empty()) tried += "; ";
      tried += "memory type " + std::to_string(type) + " (" + memoryPropertyString(flags) +
               ", heap " + std::to_string(heap) + " of " + mib(m_props.memoryHeaps[heap].size) +
               "): " + toString(r);
    };
    if (size > m_props.memoryHeaps[heap].size) {
      note(VK_ERROR_OUT_OF_DEVICE_MEMORY);
      continue;
    }

    Allocation a;
    a.m_owner = this;
    a.m_type = type;
    a.m_size = size;
    a.m_coherent = coherent;
    if (request.dedicated || size > blockSize / 2) {
      VkResult r = VK_SUCCESS;
      auto block =
          createBlock(type, size, request.linear, request.dedicated ? &request : nullptr, &r);
      if (!block) {
        note(r);
        continue;
      }
      block->dedicated = true;
      (void)block->ranges.allocate(size, 1);
      a.m_block = block.get();
      a.m_memory = block->memory;
      a.m_offset = 0;
      a.m_dedicated = true;
      a.m_mapped = block->mapped;
      m_dedicatedBlocks.push_back(std::move(block));
      return a;
    }

    Pool* pool = nullptr;
    for (auto& p : m_pools) {
      if (p->type == type && p->linear == request.linear) pool = p.get();
    }
    if (!pool) {
      m_pools.push_back(std::make_unique<Pool>());
      pool = m_pools.back().get();
      pool->type = type;
      pool->linear = request.linear;
    }
    for (auto& block : pool->blocks) {
      if (auto offset = block->ranges.allocate(size, alignment)) {
        a.m_block = block.get();
        a.m_memory = block->memory;
        a.m_offset = *offset;
        a.m_mapped = block->mapped ? block->mapped + *offset : nullptr;
        return a;
      }
    }
    VkResult r = VK_SUCCESS;
    auto block = createBlock(type, blockSize, request.linear, nullptr, &r);
    if (!block) {
      note(r);
      continue;
    }
    auto offset = block->ranges.allocate(size, alignment);
    if (!offset) {
      // Cannot happen (size <= blockSize / 2 and the block is empty), but never hand out garbage.
      destroyBlock(*block);
      fail("memory block of " + mib(blockSize) + " cannot hold '" + name + "' (" +
           std::to_string(size) + " bytes, alignment " + std::to_string(alignment) + ")");
    }
    a.m_block = block.get();
    a.m_memory = block->memory;
    a.m_offset = *offset;
    a.m_mapped = block->mapped ? block->mapped + *offset : nullptr;
    pool->blocks.push_back(std::move(block));
    return a;
  }
  throw VulkanError(VK_ERROR_OUT_OF_DEVICE_MEMORY,
                    "out of memory: '" + name + "' requests " + std::to_string(req.size) +
                        " bytes (" + mib(req.size) + ", alignment " +
                        std::to_string(req.alignment) + ", " + toString(request.usage) +
                        "); tried " + tried);
}

void MemoryAllocator::free(Allocation& a) {
  std::lock_guard lock(m_mutex);
  Block* block = static_cast<Block*>(a.m_block);
  if (a.m_dedicated) {
    for (auto it = m_dedicatedBlocks.begin(); it != m_dedicatedBlocks.end(); ++it) {
      if (it->get() == block) {
        destroyBlock(*block);
        m_dedicatedBlocks.erase(it);
        return;
      }
    }
    return;
  }
  block->ranges.free(a.m_offset);
  if (!block->ranges.empty()) return;
  for (auto& pool : m_pools) {
    if (pool->type != block->type || pool->linear != block->linear) continue;
    if (pool->blocks.size() <= 1) return;  // keep the pool's last block
    for (auto it = pool->blocks.begin(); it != pool->blocks.end(); ++it) {
      if (it->get() == block) {
        destroyBlock(*block);
        pool->blocks.erase(it);
        return;
      }
    }
  }
}

void MemoryAllocator::flush(const Allocation& a, VkDeviceSize offset, VkDeviceSize size,
                            bool invalidate) const {
  if (size == VK_WHOLE_SIZE) size = a.m_size - std::min(offset, a.m_size);
  // Allocation offsets and sizes are atom-aligned on non-coherent types; round the range outward
  // and clamp to the allocation.
  VkDeviceSize begin = a.m_offset + offset / m_atomSize * m_atomSize;
  VkDeviceSize end =
      std::min(a.m_offset + a.m_size, alignUp(a.m_offset + offset + size, m_atomSize));
  if (end <= begin) return;
  VkMappedMemoryRange range =
      makeStruct<VkMappedMemoryRange>(VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE);
  range.memory = a.m_memory;
  range.offset = begin;
  range.size = end - begin;
  if (invalidate) {
    CAUSTICS_VK_CHECK(vkInvalidateMappedMemoryRanges(m_device.handle(), 1, &range));
  } else {
    CAUSTICS_VK_CHECK(vkFlushMappedMemoryRanges(m_device.handle(), 1, &range));
  }
}

std::vector<HeapStats> MemoryAllocator::heapStats() const {
  std::lock_guard lock(m_mutex);
  std::vector<HeapStats> stats(m_props.memoryHeapCount);
  for (uint32_t h = 0; h < m_props.memoryHeapCount; ++h)
    stats[h].heapSize = m_props.memoryHeaps[h].size;
  auto add = [&](const Block& b) {
    HeapStats& s = stats[m_props.memoryTypes[b.type].heapIndex];
    s.reservedBytes += b.size;
    s.usedBytes += b.ranges.usedBytes();
    s.blocks += 1;
    s.allocations += static_cast<uint32_t>(b.ranges.allocationCount());
  };
  for (const auto& pool : m_pools) {
    for (const auto& b : pool->blocks)
      add(*b);
  }
  for (const auto& b : m_dedicatedBlocks)
    add(*b);
  return stats;
}

}  // namespace caustics::vk
