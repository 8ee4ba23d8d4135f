// RangeAllocator: the CPU bookkeeping behind device-memory sub-allocation (no GPU needed).
#include "caustics/vk/range_allocator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <stdexcept>
#include <vector>

namespace caustics::vk {
namespace {

TEST(RangeAllocator, HonoursAlignment) {
  RangeAllocator a(1 << 20);
  ASSERT_EQ(a.allocate(3, 1), 0u);  // leaves the cursor at an odd offset
  for (uint64_t alignment : {2u, 16u, 256u, 4096u, 65536u}) {
    const auto offset = a.allocate(100, alignment);
    ASSERT_TRUE(offset.has_value()) << "alignment " << alignment;
    EXPECT_EQ(*offset % alignment, 0u) << "alignment " << alignment;
  }
  EXPECT_EQ(a.validate(), "");
}

TEST(RangeAllocator, PaddingReturnsToTheFreeList) {
  RangeAllocator a(1024);
  ASSERT_EQ(a.allocate(1, 1), 0u);
  ASSERT_EQ(a.allocate(16, 256), 256u);
  // The padding [1, 256) is free again: a small request fits there.
  const auto small = a.allocate(200, 8);
  ASSERT_TRUE(small.has_value());
  EXPECT_GE(*small, 1u);
  EXPECT_LE(*small + 200, 256u);
  EXPECT_EQ(a.usedBytes(), 1u + 16u + 200u);
  EXPECT_EQ(a.validate(), "");
}

TEST(RangeAllocator, ReusesFreedRangeAndCoalesces) {
  RangeAllocator a(4096);
  const auto x = a.allocate(1024, 16);
  const auto y = a.allocate(1024, 16);
  const auto z = a.allocate(1024, 16);
  ASSERT_TRUE(x && y && z);
  EXPECT_FALSE(a.allocate(2048, 16).has_value());  // only 1024 bytes left
  a.free(*y);
  // Best fit: the 1024-byte hole is reused rather than the tail.
  EXPECT_EQ(a.allocate(1024, 16), *y);
  a.free(*y);
  a.free(*x);                         // coalesces with y's hole
  EXPECT_EQ(a.freeRangeCount(), 2u);  // [0, 2048) and the tail [3072, 4096)
  EXPECT_EQ(a.largestFreeRange(), 2048u);
  EXPECT_EQ(a.allocate(2048, 16), 0u);
  a.free(0);
  a.free(*z);
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.freeRangeCount(), 1u);
  EXPECT_EQ(a.largestFreeRange(), 4096u);
  EXPECT_EQ(a.validate(), "");
}

TEST(RangeAllocator, ExhaustionReturnsNullopt) {
  RangeAllocator a(1000);
  EXPECT_FALSE(a.allocate(1001, 1).has_value());
  ASSERT_TRUE(a.allocate(1000, 1).has_value());
  EXPECT_FALSE(a.allocate(1, 1).has_value());
  EXPECT_EQ(a.freeBytes(), 0u);
}

TEST(RangeAllocator, AlignmentCanMakeAFitImpossible) {
  RangeAllocator a(300);
  ASSERT_EQ(a.allocate(10, 1), 0u);
  // 290 bytes are free but start at 10: a 256-aligned request must start at 256 and has 44 bytes.
  EXPECT_FALSE(a.allocate(100, 256).has_value());
  EXPECT_TRUE(a.allocate(44, 256).has_value());
}

TEST(RangeAllocator, RejectsBadArguments) {
  EXPECT_THROW(RangeAllocator(0), std::invalid_argument);
  RangeAllocator a(1024);
  EXPECT_THROW(a.allocate(0, 16), std::invalid_argument);
  EXPECT_THROW(a.allocate(16, 0), std::invalid_argument);
  EXPECT_THROW(a.allocate(16, 24), std::invalid_argument);
  try {
    a.free(512);
    FAIL() << "freeing an unknown offset must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("512"), std::string::npos) << e.what();
  }
  const auto x = a.allocate(16, 16);
  ASSERT_TRUE(x);
  a.free(*x);
  EXPECT_THROW(a.free(*x), std::invalid_argument);  // double free
}

// Random allocate/free sequences: live allocations never overlap, respect alignment, and the
// bookkeeping invariants hold after every step.
TEST(RangeAllocator, RandomSequencesKeepInvariants) {
  std::mt19937 rng(1234);
  RangeAllocator a(1 << 16);
  struct Live {
    uint64_t offset, size, alignment;
  };
  std::vector<Live> live;
  for (int step = 0; step < 4000; ++step) {
    const bool doFree = !live.empty() && (rng() % 3 == 0);
    if (doFree) {
      const size_t k = rng() % live.size();
      a.free(live[k].offset);
      live.erase(live.begin() + static_cast<std::ptrdiff_t>(k));
    } else {
      const uint64_t size = 1 + rng() % 700;
      const uint64_t alignment = uint64_t(1) << (rng() % 9);
      if (auto offset = a.allocate(size, alignment)) {
        ASSERT_EQ(*offset % alignment, 0u);
        ASSERT_LE(*offset + size, a.capacity());
        live.push_back({*offset, size, alignment});
      }
    }
    if (step % 50 == 0) {
      ASSERT_EQ(a.validate(), "") << "step " << step;
    }
  }
  std::sort(live.begin(), live.end(),
            [](const Live& x, const Live& y) { return x.offset < y.offset; });
  uint64_t used = 0;
  for (size_t i = 0; i < live.size(); ++i) {
    used += live[i].size;
    if (i > 0) {
      ASSERT_LE(live[i - 1].offset + live[i - 1].size, live[i].offset) << "overlap at " << i;
    }
    EXPECT_EQ(a.allocationSize(live[i].offset), live[i].size);
  }
  EXPECT_EQ(a.usedBytes(), used);
  for (const Live& l : live)
    a.free(l.offset);
  EXPECT_TRUE(a.empty());
  EXPECT_EQ(a.freeRangeCount(), 1u);
  EXPECT_EQ(a.validate(), "");
}

}  // namespace
}  // namespace caustics::vk
