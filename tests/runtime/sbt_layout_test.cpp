// computeSbtLayout: the shader-binding-table alignment arithmetic, for the properties of an
// NVIDIA H100 (handle 32, handle alignment 32, base alignment 64, max stride 4096) and of lavapipe
// (32, 16, 32, 16384). Pure: no GPU.
#include "caustics/rt/sbt.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace caustics::rt {
namespace {

constexpr SbtProperties kH100{32, 32, 64, 4096};
constexpr SbtProperties kLavapipe{32, 16, 32, 16384};

void expectRegion(const SbtRegionLayout& r, uint64_t offset, uint64_t stride, uint64_t size,
                  const char* what) {
  EXPECT_EQ(r.offset, offset) << what;
  EXPECT_EQ(r.stride, stride) << what;
  EXPECT_EQ(r.size, size) << what;
}

TEST(SbtLayout, H100LikeProperties) {
  // 1 raygen (no data), 2 miss records and 3 hit records with 4 bytes of inline data, no callables.
  const SbtLayout l = computeSbtLayout(kH100, {1, 2, 3, 0}, {0, 4, 4, 0});
  expectRegion(l.region(SbtKind::Raygen), 0, 64, 64, "raygen: 32 -> base-aligned 64");
  expectRegion(l.region(SbtKind::Miss), 64, 64, 128, "miss: 32 + 4 -> 64");
  expectRegion(l.region(SbtKind::Hit), 192, 64, 192, "hit");
  expectRegion(l.region(SbtKind::Callable), 0, 0, 0, "callable: empty");
  EXPECT_EQ(l.totalSize, 384u);
}

TEST(SbtLayout, LavapipeLikeProperties) {
  const SbtLayout l = computeSbtLayout(kLavapipe, {1, 2, 3, 0}, {0, 4, 4, 0});
  expectRegion(l.region(SbtKind::Raygen), 0, 32, 32, "raygen");
  expectRegion(l.region(SbtKind::Miss), 32, 48, 96, "miss: 32 + 4 -> 48");
  expectRegion(l.region(SbtKind::Hit), 128, 48, 144, "hit: starts base-aligned after 128");
  EXPECT_EQ(l.totalSize, 288u);  // 272 rounded to the base alignment
}

TEST(SbtLayout, RaygenRecordsWithDataAreBaseAligned) {
  // 32 + 8 = 40 -> 48 (handle alignment 16) -> 64 (base alignment 32 on lavapipe).
  EXPECT_EQ(computeSbtLayout(kLavapipe, {3, 1, 1, 0}, {8, 0, 0, 0}).region(SbtKind::Raygen).stride,
            64u);
  EXPECT_EQ(computeSbtLayout(kH100, {3, 1, 1, 0}, {8, 0, 0, 0}).region(SbtKind::Raygen).stride,
            64u);
  const SbtLayout l = computeSbtLayout(kH100, {3, 1, 1, 1}, {8, 0, 0, 16});
  EXPECT_EQ(l.region(SbtKind::Raygen).size, 3u * 64u);
  expectRegion(l.region(SbtKind::Callable), 320, 64, 64, "callable after raygen/miss/hit");
}

// Invariants over a grid of property sets and record shapes.
TEST(SbtLayout, InvariantsHoldForManyProperties) {
  for (uint32_t handleAlign : {8u, 16u, 32u, 64u}) {
    for (uint32_t baseAlign : {32u, 64u, 128u, 256u}) {
      if (baseAlign < handleAlign) continue;
      const SbtProperties p{32, handleAlign, baseAlign, 1u << 14};
      for (uint32_t data : {0u, 1u, 4u, 12u, 33u, 100u}) {
        const SbtLayout l = computeSbtLayout(p, {2, 3, 5, 1}, {data, data, data, data});
        uint64_t end = 0;
        for (int k = 0; k < 4; ++k) {
          const SbtRegionLayout& r = l.regions[k];
          SCOPED_TRACE(std::string(toString(static_cast<SbtKind>(k))) + " handleAlign " +
                       std::to_string(handleAlign) + " base " + std::to_string(baseAlign) +
                       " data " + std::to_string(data));
          EXPECT_EQ(r.offset % baseAlign, 0u);
          EXPECT_EQ(r.stride % handleAlign, 0u);
          EXPECT_GE(r.stride, 32u + data);
          EXPECT_LT(r.stride, 32u + data + handleAlign + (k == 0 ? baseAlign : 0));
          EXPECT_EQ(r.size, r.stride * r.count);
          EXPECT_GE(r.offset, end) << "regions overlap";
          end = r.offset + r.size;
        }
        EXPECT_EQ(l.region(SbtKind::Raygen).stride % baseAlign, 0u);
        EXPECT_GE(l.totalSize, end);
        EXPECT_EQ(l.totalSize % baseAlign, 0u);
      }
    }
  }
}

TEST(SbtLayout, RejectsImpossibleLayouts) {
  auto message = [](const SbtProperties& p, std::array<uint32_t, 4> counts,
                    std::array<uint32_t, 4> data) -> std::string {
    try {
      computeSbtLayout(p, counts, data);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  const std::string tooLarge = message(kH100, {1, 1, 1, 0}, {0, 0, 5000, 0});
  EXPECT_NE(tooLarge.find("hit record stride 5056"), std::string::npos) << tooLarge;
  EXPECT_NE(tooLarge.find("4096"), std::string::npos) << tooLarge;
  EXPECT_NE(message(kH100, {0, 1, 1, 0}, {0, 0, 0, 0}).find("raygen"), std::string::npos);
  EXPECT_NE(message({32, 24, 64, 4096}, {1, 0, 0, 0}, {0, 0, 0, 0}).find("HandleAlignment 24"),
            std::string::npos);
  EXPECT_NE(message({32, 32, 96, 4096}, {1, 0, 0, 0}, {0, 0, 0, 0}).find("BaseAlignment 96"),
            std::string::npos);
  EXPECT_NE(message({0, 32, 64, 4096}, {1, 0, 0, 0}, {0, 0, 0, 0}).find("HandleSize"),
            std::string::npos);
}

}  // namespace
}  // namespace caustics::rt
