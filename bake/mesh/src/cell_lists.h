// A fixed-capacity hash from 64-bit cell keys to linked lists of items, for tolerance welding.
// Keys are hashes of grid cells; two cells that collide merely share a list, which is harmless
// because the caller checks every candidate against the exact tolerance.
#pragma once

#include <algorithm>
#include <bit>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace caustics::bake::detail {

inline constexpr uint32_t kNoItem = std::numeric_limits<uint32_t>::max();

// splitmix64's finalizer (Steele et al. 2014): a cheap, well-mixed 64-bit hash.
constexpr uint64_t mix64(uint64_t x) {
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ull;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebull;
  x ^= x >> 31;
  return x;
}

constexpr uint64_t cellKey(int64_t x, int64_t y, int64_t z) {
  uint64_t h = mix64(static_cast<uint64_t>(x));
  h = mix64(h ^ static_cast<uint64_t>(y));
  return mix64(h ^ static_cast<uint64_t>(z));
}

class CellLists {
 public:
  // Items are pushed with ids 0, 1, 2, ... and there are at most maxItems of them. Load factor
  // <= 2/3: linear probing then stays within a cache line or two, and the table stays small.
  explicit CellLists(size_t maxItems)
      : m_mask(std::bit_ceil(std::max<size_t>(maxItems + maxItems / 2, 16)) - 1),
        m_slots(m_mask + 1) {
    m_next.reserve(maxItems);
  }

  // First item in the cell with this key, or kNoItem.
  uint32_t head(uint64_t key) const {
    const uint64_t h = mix64(key);
    const auto tag = static_cast<uint32_t>(h >> 32);
    for (size_t i = h & m_mask;; i = (i + 1) & m_mask) {
      const Slot& slot = m_slots[i];
      if (slot.head == kNoItem) return kNoItem;
      if (slot.tag == tag) return slot.head;
    }
  }
  uint32_t next(uint32_t item) const { return m_next[item]; }

  // Adds the next item id (= number of items so far) to the cell with this key.
  uint32_t push(uint64_t key) {
    const auto item = static_cast<uint32_t>(m_next.size());
    if (m_next.size() == m_next.capacity()) {
      throw std::logic_error("CellLists: more than " + std::to_string(m_next.capacity()) +
                             " items pushed");
    }
    const uint64_t h = mix64(key);
    const auto tag = static_cast<uint32_t>(h >> 32);
    for (size_t i = h & m_mask;; i = (i + 1) & m_mask) {
      Slot& slot = m_slots[i];
      if (slot.head == kNoItem) {
        slot = {tag, item};
        m_next.push_back(kNoItem);
        return item;
      }
      if (slot.tag == tag) {
        m_next.push_back(slot.head);
        slot.head = item;
        return item;
      }
    }
  }

 private:
  // A slot keeps 32 bits of the key's hash, not the key: cells whose hashes agree in those bits
  // and in the probe sequence share a list, which the caller's exact checks make harmless.
  // 8-byte slots halve the table; at a million vertices the memory is what costs.
  struct Slot {
    uint32_t tag = 0;
    uint32_t head = kNoItem;
  };
  size_t m_mask;
  std::vector<Slot> m_slots;
  std::vector<uint32_t> m_next;
};

}  // namespace caustics::bake::detail
