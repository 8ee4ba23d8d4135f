#include "caustics/vk/range_allocator.h"

#include <stdexcept>
#include <string>

namespace caustics::vk {

RangeAllocator::RangeAllocator(uint64_t capacity) : m_capacity(capacity) {
  if (capacity == 0) throw std::invalid_argument("RangeAllocator: capacity must be > 0");
  insertFree(0, capacity);
}

void RangeAllocator::insertFree(uint64_t offset, uint64_t size) {
  m_freeByOffset.emplace(offset, size);
  m_freeBySize.emplace(size, offset);
}

void RangeAllocator::eraseFree(std::map<uint64_t, uint64_t>::iterator it) {
  m_freeBySize.erase({it->second, it->first});
  m_freeByOffset.erase(it);
}

std::optional<uint64_t> RangeAllocator::allocate(uint64_t size, uint64_t alignment) {
  if (size == 0) throw std::invalid_argument("RangeAllocator::allocate: size must be > 0");
  if (alignment == 0 || (alignment & (alignment - 1)) != 0) {
    throw std::invalid_argument("RangeAllocator::allocate: alignment " + std::to_string(alignment) +
                                " is not a power of two");
  }
  if (size > m_capacity) return std::nullopt;
  // Best fit: the smallest free range of at least `size` whose aligned start still leaves room.
  // Ranges are scanned in increasing size; the first one that fits wins.
  for (auto it = m_freeBySize.lower_bound({size, 0}); it != m_freeBySize.end(); ++it) {
    const uint64_t rangeSize = it->first;
    const uint64_t rangeOffset = it->second;
    const uint64_t aligned = (rangeOffset + alignment - 1) & ~(alignment - 1);
    const uint64_t padding = aligned - rangeOffset;
    if (padding > rangeSize || rangeSize - padding < size) continue;
    eraseFree(m_freeByOffset.find(rangeOffset));
    if (padding > 0) insertFree(rangeOffset, padding);
    const uint64_t tail = rangeSize - padding - size;
    if (tail > 0) insertFree(aligned + size, tail);
    m_allocations.emplace(aligned, size);
    m_used += size;
    return aligned;
  }
  return std::nullopt;
}

void RangeAllocator::free(uint64_t offset) {
  auto alloc = m_allocations.find(offset);
  if (alloc == m_allocations.end()) {
    throw std::invalid_argument("RangeAllocator::free: offset " + std::to_string(offset) +
                                " is not a live allocation");
  }
  uint64_t start = offset;
  uint64_t size = alloc->second;
  m_used -= size;
  m_allocations.erase(alloc);
  // Coalesce with the free neighbour after, then the one before.
  auto next = m_freeByOffset.lower_bound(start);
  if (next != m_freeByOffset.end() && next->first == start + size) {
    size += next->second;
    eraseFree(next);
  }
  auto after = m_freeByOffset.lower_bound(start);
  if (after != m_freeByOffset.begin()) {
    auto prev = std::prev(after);
    if (prev->first + prev->second == start) {
      start = prev->first;
      size += prev->second;
      eraseFree(prev);
    }
  }
  insertFree(start, size);
}

uint64_t RangeAllocator::largestFreeRange() const {
  return m_freeBySize.empty() ? 0 : m_freeBySize.rbegin()->first;
}

uint64_t RangeAllocator::allocationSize(uint64_t offset) const {
  auto it = m_allocations.find(offset);
  return it == m_allocations.end() ? 0 : it->second;
}

std::string RangeAllocator::validate() const {
  if (m_freeByOffset.size() != m_freeBySize.size()) {
    return "free indexes disagree: " + std::to_string(m_freeByOffset.size()) + " by offset vs " +
           std::to_string(m_freeBySize.size()) + " by size";
  }
  for (const auto& [size, offset] : m_freeBySize) {
    auto it = m_freeByOffset.find(offset);
    if (it == m_freeByOffset.end() || it->second != size) {
      return "free range at " + std::to_string(offset) + " is missing from the offset index";
    }
  }
  // Merge both maps in offset order; they must tile [0, capacity) exactly.
  uint64_t cursor = 0;
  uint64_t used = 0;
  bool lastWasFree = false;
  auto f = m_freeByOffset.begin();
  auto a = m_allocations.begin();
  while (f != m_freeByOffset.end() || a != m_allocations.end()) {
    const bool takeFree =
        a == m_allocations.end() || (f != m_freeByOffset.end() && f->first < a->first);
    const uint64_t offset = takeFree ? f->first : a->first;
    const uint64_t size = takeFree ? f->second : a->second;
    if (size == 0) return "zero-sized range at " + std::to_string(offset);
    if (offset != cursor) {
      return std::string(offset < cursor ? "overlap" : "gap") + " at " + std::to_string(cursor) +
             " (next range starts at " + std::to_string(offset) + ")";
    }
    if (takeFree && lastWasFree) {
      return "adjacent free ranges not coalesced at " + std::to_string(offset);
    }
    lastWasFree = takeFree;
    if (!takeFree) used += size;
    cursor = offset + size;
    if (takeFree) {
      ++f;
    } else {
      ++a;
    }
  }
  if (cursor != m_capacity) {
    return "ranges end at " + std::to_string(cursor) + ", capacity is " +
           std::to_string(m_capacity);
  }
  if (used != m_used) {
    return "used bytes " + std::to_string(used) + " != counter " + std::to_string(m_used);
  }
  return {};
}

}  // namespace caustics::vk
