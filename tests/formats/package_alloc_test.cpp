// Forged counts must not make the reader allocate: this binary replaces the global operator new
// to record the largest single request made while decoding.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "caustics/formats/package_io.h"
#include "package_test_util.h"

namespace {
std::atomic<bool> g_tracking{false};
std::atomic<size_t> g_largest{0};

void* allocate(std::size_t n) {
  if (g_tracking.load(std::memory_order_relaxed)) {
    size_t prev = g_largest.load(std::memory_order_relaxed);
    while (n > prev && !g_largest.compare_exchange_weak(prev, n)) {
    }
  }
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) {
  return allocate(n);
}
void* operator new[](std::size_t n) {
  return allocate(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

namespace caustics::formats {
namespace {

using testing::findSection;
using testing::getU32;
using testing::putU32;
using testing::resealChecksums;

// Largest single allocation while decoding `bytes` (which must be rejected).
size_t largestAllocationWhileRejecting(const std::vector<uint8_t>& bytes) {
  g_largest = 0;
  g_tracking = true;
  bool rejected = false;
  try {
    decodePackage(bytes);
  } catch (const PackageError&) {
    rejected = true;
  }
  g_tracking = false;
  EXPECT_TRUE(rejected);
  return g_largest;
}

TEST(PackageAlloc, TheTrackerSeesDecodingAllocations) {
  // Guards the test itself: a valid decode of the sample allocates its vertex vector.
  const Package pkg = testing::makeRichPackage();
  const std::vector<uint8_t> bytes = encodePackage(pkg);
  g_largest = 0;
  g_tracking = true;
  const Package back = decodePackage(bytes);
  g_tracking = false;
  EXPECT_GE(g_largest.load(), pkg.vertices.size() * sizeof(Vertex));
}

TEST(PackageAlloc, ForgedCountsAllocateNothingLarge) {
  const std::vector<uint8_t> good = encodePackage(testing::makeRichPackage());
  // Decoding the valid sample needs well under 4 KiB per allocation; a count honoured blindly
  // would ask for up to 2^32 elements (hundreds of GiB).
  constexpr size_t kLimit = 16 * 1024;
  auto forge = [&](uint64_t at) {
    std::vector<uint8_t> bytes = good;
    putU32(bytes, at, 0xFFFFFFFFu);
    resealChecksums(bytes);
    return bytes;
  };
  for (SectionType type : kSectionTypes) {
    SCOPED_TRACE(toString(type));
    uint64_t at = findSection(good, type).offset;
    if (type == SectionType::SourceIdentity) at += 4 + getU32(good, at);
    if (type == SectionType::Environment) at += 12 + 4;  // no count: the image path's length
    EXPECT_LT(largestAllocationWhileRejecting(forge(at)), kLimit);
  }
  // Nested counts: light view 0's specular instance list, mesh 0's geometry list, and a string.
  const uint64_t views = findSection(good, SectionType::LightViews).offset;
  EXPECT_LT(largestAllocationWhileRejecting(forge(views + 4 + 4 + 1 + 128 + 16)), kLimit);
  const uint64_t meshes = findSection(good, SectionType::Meshes).offset;
  EXPECT_LT(largestAllocationWhileRejecting(forge(meshes + 4 + 4 + 3)), kLimit);
  const uint64_t lights = findSection(good, SectionType::Lights).offset;
  EXPECT_LT(largestAllocationWhileRejecting(forge(lights + 4)), kLimit);
}

}  // namespace
}  // namespace caustics::formats
