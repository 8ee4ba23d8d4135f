// AsInstanceRecord is uploaded as-is as a VkAccelerationStructureInstanceKHR, and is meant to be
// the same bytes as a D3D12_RAYTRACING_INSTANCE_DESC. Sizes and the offsets of the non-bitfield
// members are checked at compile time; the bitfields (which offsetof cannot name) by writing
// through one struct and reading through the other. Headers only: nothing links Vulkan or D3D12.
#include <gtest/gtest.h>

#include <bit>
#include <cstddef>
#include <cstring>
#include <type_traits>

// DirectX-Headers on Linux: winadapter.h supplies the Windows types d3d12.h needs, so it comes
// first (its own include block keeps clang-format from sorting it after d3d12.h).
#include <wsl/winadapter.h>

#include <directx/d3d12.h>
#include <vulkan/vulkan_core.h>

#include "caustics/formats/package_io.h"
#include "package_test_util.h"

namespace caustics::formats {
namespace {

static_assert(std::is_trivially_copyable_v<AsInstanceRecord>);
static_assert(std::is_standard_layout_v<AsInstanceRecord>);
static_assert(sizeof(AsInstanceRecord) == sizeof(VkAccelerationStructureInstanceKHR));
static_assert(sizeof(AsInstanceRecord) == sizeof(D3D12_RAYTRACING_INSTANCE_DESC));
static_assert(alignof(AsInstanceRecord) == alignof(VkAccelerationStructureInstanceKHR));
static_assert(offsetof(AsInstanceRecord, transform) ==
              offsetof(VkAccelerationStructureInstanceKHR, transform));
static_assert(offsetof(AsInstanceRecord, transform) ==
              offsetof(D3D12_RAYTRACING_INSTANCE_DESC, Transform));
static_assert(sizeof(AsInstanceRecord::transform) == sizeof(VkTransformMatrixKHR));
static_assert(sizeof(AsInstanceRecord::transform) ==
              sizeof(D3D12_RAYTRACING_INSTANCE_DESC::Transform));
static_assert(offsetof(AsInstanceRecord, accelerationStructureReference) ==
              offsetof(VkAccelerationStructureInstanceKHR, accelerationStructureReference));
static_assert(offsetof(AsInstanceRecord, accelerationStructureReference) ==
              offsetof(D3D12_RAYTRACING_INSTANCE_DESC, AccelerationStructure));
static_assert(offsetof(AsInstanceRecord, accelerationStructureReference) == 56);
static_assert(sizeof(AsInstanceRecord::accelerationStructureReference) == sizeof(VkDeviceAddress));
static_assert(sizeof(AsInstanceRecord::accelerationStructureReference) ==
              sizeof(D3D12_GPU_VIRTUAL_ADDRESS));
// The reader accepts the instance flags whose values Vulkan and D3D12 share.
static_assert(int(VK_GEOMETRY_INSTANCE_TRIANGLE_FACING_CULL_DISABLE_BIT_KHR) ==
              int(D3D12_RAYTRACING_INSTANCE_FLAG_TRIANGLE_CULL_DISABLE));
static_assert(int(VK_GEOMETRY_INSTANCE_TRIANGLE_FLIP_FACING_BIT_KHR) ==
              int(D3D12_RAYTRACING_INSTANCE_FLAG_TRIANGLE_FRONT_COUNTERCLOCKWISE));
static_assert(int(VK_GEOMETRY_INSTANCE_FORCE_OPAQUE_BIT_KHR) ==
              int(D3D12_RAYTRACING_INSTANCE_FLAG_FORCE_OPAQUE));
static_assert(int(VK_GEOMETRY_INSTANCE_FORCE_NO_OPAQUE_BIT_KHR) ==
              int(D3D12_RAYTRACING_INSTANCE_FLAG_FORCE_NON_OPAQUE));

// Distinct values in every field, each using its full width (24 and 8 bits).
AsInstanceRecord sampleRecord() {
  AsInstanceRecord a{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      a.transform[r][c] = float(r * 4 + c) + 0.5f;
  a.instanceCustomIndex = 0xABCDEF;
  a.mask = 0xA5;
  a.instanceShaderBindingTableRecordOffset = 0x123456;
  a.flags = 0xC3;
  a.accelerationStructureReference = 0x1122334455667788ull;
  return a;
}

TEST(AsInstanceLayout, OursReadsBackAsVulkans) {
  const AsInstanceRecord a = sampleRecord();
  VkAccelerationStructureInstanceKHR v;
  std::memcpy(&v, &a, sizeof v);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(v.transform.matrix[r][c], a.transform[r][c]);
  EXPECT_EQ(v.instanceCustomIndex, 0xABCDEFu);
  EXPECT_EQ(v.mask, 0xA5u);
  EXPECT_EQ(v.instanceShaderBindingTableRecordOffset, 0x123456u);
  EXPECT_EQ(v.flags, 0xC3u);
  EXPECT_EQ(v.accelerationStructureReference, 0x1122334455667788ull);
}

TEST(AsInstanceLayout, VulkansReadsBackAsOurs) {
  VkAccelerationStructureInstanceKHR v{};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      v.transform.matrix[r][c] = -float(r * 4 + c);
  v.instanceCustomIndex = 0x0F1E2D;
  v.mask = 0x5A;
  v.instanceShaderBindingTableRecordOffset = 0xFEDCBA;
  v.flags = 0x3C;
  v.accelerationStructureReference = 0x8877665544332211ull;
  AsInstanceRecord a;
  std::memcpy(&a, &v, sizeof a);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(a.transform[r][c], v.transform.matrix[r][c]);
  EXPECT_EQ(a.instanceCustomIndex, 0x0F1E2Du);
  EXPECT_EQ(a.mask, 0x5Au);
  EXPECT_EQ(a.instanceShaderBindingTableRecordOffset, 0xFEDCBAu);
  EXPECT_EQ(a.flags, 0x3Cu);
  EXPECT_EQ(a.accelerationStructureReference, 0x8877665544332211ull);
}

TEST(AsInstanceLayout, OursReadsBackAsD3D12s) {
  const AsInstanceRecord a = sampleRecord();
  D3D12_RAYTRACING_INSTANCE_DESC d;
  std::memcpy(&d, &a, sizeof d);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      EXPECT_EQ(d.Transform[r][c], a.transform[r][c]);
  EXPECT_EQ(d.InstanceID, 0xABCDEFu);
  EXPECT_EQ(d.InstanceMask, 0xA5u);
  EXPECT_EQ(d.InstanceContributionToHitGroupIndex, 0x123456u);
  EXPECT_EQ(d.Flags, 0xC3u);
  EXPECT_EQ(d.AccelerationStructure, 0x1122334455667788ull);

  D3D12_RAYTRACING_INSTANCE_DESC back{};
  back.InstanceID = 0x000001;
  back.InstanceMask = 0x80;
  back.InstanceContributionToHitGroupIndex = 0x800000;
  back.Flags = 0x01;
  AsInstanceRecord b;
  std::memcpy(&b, &back, sizeof b);
  EXPECT_EQ(b.instanceCustomIndex, 1u);
  EXPECT_EQ(b.mask, 0x80u);
  EXPECT_EQ(b.instanceShaderBindingTableRecordOffset, 0x800000u);
  EXPECT_EQ(b.flags, 0x01u);
}

TEST(AsInstanceLayout, DiskBytesAreTheVulkanStructOnLittleEndianHosts) {
  // The as_instances section is count + records; each record must be the exact bytes of the
  // Vulkan struct the runtime uploads (after patching the reference to a BLAS address).
  if constexpr (std::endian::native != std::endian::little) GTEST_SKIP() << "big-endian host";
  Package pkg = testing::makeRichPackage();
  const std::vector<uint8_t> bytes = encodePackage(pkg);
  const testing::SectionSpan s = testing::findSection(bytes, SectionType::AsInstances);
  ASSERT_EQ(s.size, 4 + 64 * pkg.asInstances.size());
  for (size_t i = 0; i < pkg.asInstances.size(); ++i) {
    const AsInstanceRecord& a = pkg.asInstances[i];
    VkAccelerationStructureInstanceKHR v{};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        v.transform.matrix[r][c] = a.transform[r][c];
    v.instanceCustomIndex = a.instanceCustomIndex;
    v.mask = a.mask;
    v.instanceShaderBindingTableRecordOffset = a.instanceShaderBindingTableRecordOffset;
    v.flags = a.flags;
    v.accelerationStructureReference = a.accelerationStructureReference;
    EXPECT_EQ(0, std::memcmp(bytes.data() + s.offset + 4 + 64 * i, &v, sizeof v))
        << "AS instance " << i;
  }
}

}  // namespace
}  // namespace caustics::formats
