// The sub-allocating memory manager and staging transfers on a real device.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "caustics/vk/check.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/device.h"
#include "caustics/vk/memory.h"
#include "caustics/vk/resources.h"
#include "caustics/vk/transfer.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

using MemoryTest = VulkanTest;

std::vector<std::byte> randomBytes(size_t n, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<std::byte> v(n);
  for (auto& b : v)
    b = std::byte(rng() & 0xff);
  return v;
}

// Many buffers in 1 MiB blocks: sub-allocations of one VkDeviceMemory never overlap, offsets and
// device addresses honour the requested alignment, freed space is reused, large requests get
// their own memory.
TEST_F(MemoryTest, SubAllocationsAreAlignedDisjointAndReused) {
  vk::DeviceDesc desc;
  desc.printSelection = false;
  desc.memoryBlockSize = VkDeviceSize(1) << 20;
  vk::Device small(instance(), desc);
  std::mt19937 rng(99);
  std::vector<vk::Buffer> buffers;
  for (int i = 0; i < 48; ++i) {
    vk::BufferDesc b;
    b.size = 1 + rng() % (96 << 10);
    b.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    b.minAlignment = VkDeviceSize(1) << (8 + rng() % 5);  // 256 .. 4096
    b.name = "buffer " + std::to_string(i);
    buffers.emplace_back(small, b);
    ASSERT_EQ(buffers.back().allocation().offset() % b.minAlignment, 0u) << b.name;
    ASSERT_EQ(buffers.back().address() % b.minAlignment, 0u) << b.name;
  }
  auto checkDisjoint = [&buffers]() -> size_t {
    std::map<VkDeviceMemory, std::vector<std::pair<VkDeviceSize, VkDeviceSize>>> ranges;
    for (const auto& b : buffers) {
      if (!b) continue;
      ranges[b.allocation().memory()].push_back(
          {b.allocation().offset(), b.allocation().offset() + b.allocation().size()});
    }
    for (auto& [memory, list] : ranges) {
      std::sort(list.begin(), list.end());
      for (size_t i = 1; i < list.size(); ++i) {
        EXPECT_LE(list[i - 1].second, list[i].first) << "overlapping sub-allocations";
      }
    }
    return ranges.size();
  };
  const size_t memories = checkDisjoint();
  EXPECT_GT(memories, 1u) << "48 buffers of up to 96 KiB should not fit one 1 MiB block";

  auto reserved = [&small]() {
    VkDeviceSize r = 0;
    for (const auto& h : small.allocator().heapStats())
      r += h.reservedBytes;
    return r;
  };
  const VkDeviceSize reservedBefore = reserved();
  // Free every other buffer, allocate the same sizes again: no new memory is needed.
  std::vector<VkDeviceSize> sizes;
  for (size_t i = 0; i < buffers.size(); i += 2) {
    sizes.push_back(buffers[i].size());
    buffers[i] = vk::Buffer();
  }
  for (size_t i = 0; i < sizes.size(); ++i) {
    vk::BufferDesc b;
    b.size = sizes[i];
    b.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    b.name = "again " + std::to_string(i);
    buffers[2 * i] = vk::Buffer(small, b);
  }
  checkDisjoint();
  EXPECT_LE(reserved(), reservedBefore);

  // Larger than half a block: a dedicated VkDeviceMemory, released with the buffer.
  vk::BufferDesc big;
  big.size = 800 << 10;
  big.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  big.name = "big";
  {
    vk::Buffer b(small, big);
    EXPECT_TRUE(b.allocation().dedicated());
    EXPECT_EQ(b.allocation().offset(), 0u);
  }
  EXPECT_LE(reserved(), reservedBefore);
  buffers.clear();
}

TEST_F(MemoryTest, OutOfMemoryNamesTheRequestAndTheHeap) {
  const auto& props = device().caps().memory;
  VkDeviceSize largestHeap = 0;
  for (uint32_t h = 0; h < props.memoryHeapCount; ++h) {
    largestHeap = std::max(largestHeap, props.memoryHeaps[h].size);
  }
  vk::MemoryRequest request;
  request.requirements.size = largestHeap * 2;
  request.requirements.alignment = 256;
  request.requirements.memoryTypeBits = (1u << props.memoryTypeCount) - 1;
  request.name = "absurd request";
  try {
    (void)device().allocator().allocate(request);
    FAIL() << "a request twice the largest heap must fail";
  } catch (const vk::VulkanError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
    EXPECT_NE(what.find("out of memory: 'absurd request' requests " +
                        std::to_string(largestHeap * 2) + " bytes"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("heap 0"), std::string::npos) << what;
  }
}

TEST_F(MemoryTest, UploadAndReadbackRoundTrip) {
  const std::vector<std::byte> data = randomBytes(70000, 1);
  vk::BufferDesc desc;
  desc.size = data.size();
  desc.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  desc.name = "round trip";
  vk::Buffer buffer(device(), desc);
  // The convenience path (memcpy when host-visible, staging otherwise).
  vk::uploadBuffer(device(), buffer, std::span<const std::byte>(data));
  EXPECT_EQ(vk::readBuffer(device(), buffer), data);

  // The staging path explicitly, upload and readback of the same buffer in one batch, at an
  // offset.
  const std::vector<std::byte> patch = randomBytes(1000, 2);
  vk::StagingBatch batch(device());
  batch.upload(buffer, patch, 4096);
  const size_t whole = batch.download(buffer);
  const size_t part = batch.download(buffer, 4000, 2000);
  batch.submitAndWait();
  std::vector<std::byte> expected = data;
  std::copy(patch.begin(), patch.end(), expected.begin() + 4096);
  EXPECT_EQ(batch.readback(whole), expected);
  const std::vector<std::byte> partBytes = batch.readback(part);
  EXPECT_TRUE(std::equal(partBytes.begin(), partBytes.end(), expected.begin() + 4000));
}

TEST_F(MemoryTest, ImageUploadAndReadback) {
  vk::ImageDesc desc;
  desc.format = VK_FORMAT_R32_UINT;
  desc.width = 16;
  desc.height = 8;
  desc.layers = 2;
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
               VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  desc.name = "layered texture";
  vk::Image image(device(), desc);
  std::vector<uint32_t> texels(16 * 8 * 2);
  for (size_t i = 0; i < texels.size(); ++i)
    texels[i] = uint32_t(i * 2654435761u);
  vk::StagingBatch up(device());
  up.upload(image, std::as_bytes(std::span(texels)), vk::state::kShaderSampled);
  up.submitAndWait();
  EXPECT_EQ(image.layout(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  vk::StagingBatch down(device());
  const size_t index = down.download(image);
  down.submitAndWait();
  const std::vector<std::byte> bytes = down.readback(index);
  ASSERT_EQ(bytes.size(), texels.size() * 4);
  EXPECT_EQ(std::memcmp(bytes.data(), texels.data(), bytes.size()), 0);
  // Wrong size is refused, naming the image.
  vk::StagingBatch bad(device());
  std::vector<std::byte> tooSmall(10);
  try {
    bad.upload(image, tooSmall, vk::state::kShaderSampled);
    FAIL();
  } catch (const vk::VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("'layered texture': 10 bytes given, 1024 expected"),
              std::string::npos)
        << e.what();
  }
}

// A host read of GPU-written memory needs a barrier to the host stage; forgetting it is an error
// that names the buffer, not a silent stale read.
TEST_F(MemoryTest, HostReadOfGpuWritesNeedsTheHostBarrier) {
  vk::BufferDesc desc;
  desc.size = 256;
  desc.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  desc.memory = vk::MemoryUsage::Readback;
  desc.name = "filled on the GPU";
  vk::Buffer buffer(device(), desc);
  device().submitOnce([&](vk::CommandBuffer& cmd) {
    cmd.transition(buffer, vk::state::kTransferDst);
    cmd.fillBuffer(buffer, 0xabcd1234u);
  });
  std::vector<uint32_t> values(64);
  try {
    buffer.read(values.data(), 256);
    FAIL() << "reading without the host barrier must be refused";
  } catch (const vk::VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("'filled on the GPU'"), std::string::npos) << e.what();
  }
  device().submitOnce(
      [&](vk::CommandBuffer& cmd) { cmd.transition(buffer, vk::state::kHostRead); });
  buffer.read(values.data(), 256);
  for (uint32_t v : values)
    ASSERT_EQ(v, 0xabcd1234u);
}

}  // namespace
}  // namespace caustics::test
