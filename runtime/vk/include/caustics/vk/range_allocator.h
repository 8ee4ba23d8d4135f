// Sub-allocation of one linear range [0, capacity): the CPU-side bookkeeping of a memory block.
// Pure logic (no Vulkan), unit-tested in tests/runtime/range_allocator_test.cpp.
//
// Design: free ranges are kept twice, by offset (for O(log n) coalescing with both neighbours on
// free) and by (size, offset) (for best-fit search). An allocation takes the smallest free range
// that fits size + the padding its alignment needs; the padding in front and the tail behind go
// back to the free lists, so no bytes are lost to alignment beyond what a later coalesce recovers.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>

namespace caustics::vk {

class RangeAllocator {
 public:
  explicit RangeAllocator(uint64_t capacity);

  // The aligned offset of `size` bytes, or nullopt when no free range fits. `alignment` must be a
  // power of two; size must be > 0 (both checked, std::invalid_argument naming the value).
  std::optional<uint64_t> allocate(uint64_t size, uint64_t alignment);
  // Frees the allocation that starts at `offset` (an offset allocate() returned). Throws
  // std::invalid_argument naming the offset when it is not a live allocation.
  void free(uint64_t offset);

  uint64_t capacity() const { return m_capacity; }
  uint64_t usedBytes() const { return m_used; }
  uint64_t freeBytes() const { return m_capacity - m_used; }
  size_t allocationCount() const { return m_allocations.size(); }
  size_t freeRangeCount() const { return m_freeByOffset.size(); }
  uint64_t largestFreeRange() const;
  bool empty() const { return m_allocations.empty(); }
  // Size of the live allocation at `offset`, or 0.
  uint64_t allocationSize(uint64_t offset) const;

  // Checks every invariant (free and used ranges tile [0, capacity) without overlap, no two free
  // ranges adjacent, both free indexes agree, byte counts add up). Returns an empty string when
  // they hold, else the first violation. For tests and debugging; O(n log n).
  std::string validate() const;

 private:
  void insertFree(uint64_t offset, uint64_t size);
  void eraseFree(std::map<uint64_t, uint64_t>::iterator it);

  uint64_t m_capacity;
  uint64_t m_used = 0;
  std::map<uint64_t, uint64_t> m_freeByOffset;           // offset -> size
  std::set<std::pair<uint64_t, uint64_t>> m_freeBySize;  // (size, offset)
  std::map<uint64_t, uint64_t> m_allocations;            // offset -> size
};

}  // namespace caustics::vk
