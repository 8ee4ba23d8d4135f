// Logic of the Vulkan layer that needs no GPU: feature requirements, memory-type ranking,
// timestamp arithmetic, barrier planning, error messages.
#include <gtest/gtest.h>

#include <string>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"
#include "caustics/vk/memory.h"
#include "caustics/vk/resources.h"
#include "caustics/vk/timer.h"

namespace caustics::vk {
namespace {

FeatureSupport fullSupport() {
  FeatureSupport s;
  s.apiVersion = VK_API_VERSION_1_3;
  s.extensions = requiredDeviceExtensions();
  s.universalQueue = true;
  s.shaderInt64 = s.bufferDeviceAddress = s.descriptorIndexing = s.runtimeDescriptorArray = true;
  s.descriptorBindingPartiallyBound = s.descriptorBindingVariableDescriptorCount = true;
  s.shaderSampledImageArrayNonUniformIndexing = s.shaderStorageBufferArrayNonUniformIndexing = true;
  s.scalarBlockLayout = s.timelineSemaphore = s.synchronization2 = s.dynamicRendering = true;
  s.maintenance4 = true;
  s.accelerationStructure = s.rayTracingPipeline = true;
  return s;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v)
    s += x + "; ";
  return s;
}

TEST(FeatureRequirements, CompleteDeviceQualifies) {
  EXPECT_TRUE(missingRequirements(fullSupport()).empty())
      << joined(missingRequirements(fullSupport()));
  // Optional features do not matter.
  FeatureSupport s = fullSupport();
  s.shaderBufferFloat32AtomicAdd = false;
  s.rayQuery = false;
  EXPECT_TRUE(missingRequirements(s).empty());
}

TEST(FeatureRequirements, NamesEachMissingFeature) {
  FeatureSupport s = fullSupport();
  s.scalarBlockLayout = false;
  auto missing = missingRequirements(s);
  ASSERT_EQ(missing.size(), 1u) << joined(missing);
  EXPECT_EQ(missing[0], "VkPhysicalDeviceVulkan12Features::scalarBlockLayout");

  s = fullSupport();
  s.rayTracingPipeline = false;
  s.bufferDeviceAddress = false;
  missing = missingRequirements(s);
  ASSERT_EQ(missing.size(), 2u) << joined(missing);
  EXPECT_EQ(missing[0], "VkPhysicalDeviceVulkan12Features::bufferDeviceAddress");
  EXPECT_EQ(missing[1], "VkPhysicalDeviceRayTracingPipelineFeaturesKHR::rayTracingPipeline");
}

TEST(FeatureRequirements, NamesMissingExtensionsAndVersion) {
  FeatureSupport s = fullSupport();
  s.extensions = {VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME};
  auto missing = missingRequirements(s, {"VK_KHR_swapchain"});
  const std::string all = joined(missing);
  EXPECT_NE(all.find("VK_KHR_ray_tracing_pipeline (device extension)"), std::string::npos) << all;
  EXPECT_NE(all.find("VK_KHR_deferred_host_operations (device extension)"), std::string::npos);
  EXPECT_NE(all.find("VK_KHR_swapchain (device extension)"), std::string::npos);
  EXPECT_EQ(all.find("VK_KHR_acceleration_structure"), std::string::npos);

  s = fullSupport();
  s.apiVersion = VK_MAKE_API_VERSION(0, 1, 2, 198);
  missing = missingRequirements(s);
  ASSERT_FALSE(missing.empty());
  EXPECT_EQ(missing[0], "Vulkan 1.3 (the device reports 1.2.198)");
}

// Memory types of a typical NVIDIA discrete GPU: plain host memory, device-local, host-visible
// coherent, host-visible cached, and the device-local host-visible BAR window.
VkPhysicalDeviceMemoryProperties discreteGpuMemory() {
  VkPhysicalDeviceMemoryProperties p{};
  p.memoryHeapCount = 3;
  p.memoryHeaps[0] = {VkDeviceSize(80) << 30, VK_MEMORY_HEAP_DEVICE_LOCAL_BIT};
  p.memoryHeaps[1] = {VkDeviceSize(64) << 30, 0};
  p.memoryHeaps[2] = {VkDeviceSize(256) << 20, VK_MEMORY_HEAP_DEVICE_LOCAL_BIT};
  p.memoryTypeCount = 5;
  p.memoryTypes[0] = {0, 1};
  p.memoryTypes[1] = {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0};
  p.memoryTypes[2] = {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                      1};
  p.memoryTypes[3] = {VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT |
                          VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                      1};
  p.memoryTypes[4] = {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                          VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                      2};
  return p;
}

TEST(MemoryTypes, DiscreteGpuRanking) {
  const auto p = discreteGpuMemory();
  EXPECT_EQ(rankMemoryTypes(p, 0x1f, MemoryUsage::GpuOnly), (std::vector<uint32_t>{1, 4, 0, 2, 3}));
  EXPECT_EQ(rankMemoryTypes(p, 0x1f, MemoryUsage::Upload), (std::vector<uint32_t>{2, 3, 4}));
  EXPECT_EQ(rankMemoryTypes(p, 0x1f, MemoryUsage::Readback), (std::vector<uint32_t>{3, 2, 4}));
  EXPECT_EQ(rankMemoryTypes(p, 0x1f, MemoryUsage::Dynamic), (std::vector<uint32_t>{4, 2, 3}));
  // memoryTypeBits restricts the choice; no host-visible type allowed -> nothing for Upload.
  EXPECT_EQ(rankMemoryTypes(p, 0x2, MemoryUsage::GpuOnly), (std::vector<uint32_t>{1}));
  EXPECT_TRUE(rankMemoryTypes(p, 0x3, MemoryUsage::Upload).empty());
}

TEST(MemoryTypes, LavapipeHasOneTypeForEverything) {
  VkPhysicalDeviceMemoryProperties p{};
  p.memoryHeapCount = 1;
  p.memoryHeaps[0] = {VkDeviceSize(8) << 30, VK_MEMORY_HEAP_DEVICE_LOCAL_BIT};
  p.memoryTypeCount = 1;
  p.memoryTypes[0] = {VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT |
                          VK_MEMORY_PROPERTY_HOST_COHERENT_BIT | VK_MEMORY_PROPERTY_HOST_CACHED_BIT,
                      0};
  for (MemoryUsage u :
       {MemoryUsage::GpuOnly, MemoryUsage::Upload, MemoryUsage::Readback, MemoryUsage::Dynamic}) {
    EXPECT_EQ(rankMemoryTypes(p, 0x1, u), (std::vector<uint32_t>{0})) << toString(u);
  }
}

TEST(Timestamps, DeltaHandlesValidBitsAndWrap) {
  EXPECT_DOUBLE_EQ(timestampDeltaMs(1000, 3000, 64, 1.0f), 0.002);
  EXPECT_DOUBLE_EQ(timestampDeltaMs(0, 1000000, 64, 2.5f), 2.5);
  // A 36-bit counter that wrapped: begin near 2^36, end small.
  const uint64_t wrap = uint64_t(1) << 36;
  EXPECT_DOUBLE_EQ(timestampDeltaMs(wrap - 500, 1500, 36, 1.0f), 0.002);
  // Bits above validBits are garbage and ignored.
  EXPECT_DOUBLE_EQ(timestampDeltaMs((uint64_t(7) << 40) | 100, (uint64_t(3) << 40) | 600, 36, 1.0f),
                   0.0005);
  EXPECT_THROW(timestampDeltaMs(0, 1, 0, 1.0f), VulkanError);
  EXPECT_THROW(timestampDeltaMs(0, 1, 65, 1.0f), VulkanError);
}

TEST(Barriers, BufferWriteThenReads) {
  TrackedState s;
  // First use: nothing to wait for.
  EXPECT_FALSE(planTransition(s, state::kTransferDst, false).has_value());
  // Transfer write -> ray-tracing read: wait for the transfer, make its write visible.
  auto b = planTransition(s, state::kRayTracingRead, false);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->srcStages, VK_PIPELINE_STAGE_2_TRANSFER_BIT);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  EXPECT_EQ(b->dstStages, VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR);
  // The same read again: covered.
  EXPECT_FALSE(planTransition(s, state::kRayTracingRead, false).has_value());
  // A read in another stage still needs the transfer write made visible to it.
  b = planTransition(s, state::kComputeRead, false);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->srcStages, VK_PIPELINE_STAGE_2_TRANSFER_BIT);
  EXPECT_EQ(b->dstStages, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  // A write waits for the last write and both reads (WAR).
  b = planTransition(s, state::kComputeReadWrite, false);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->srcStages, VK_PIPELINE_STAGE_2_TRANSFER_BIT |
                              VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR |
                              VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  // Write after write in the same stage (two accumulation dispatches) is a barrier too.
  b = planTransition(s, state::kComputeReadWrite, false);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  // Host read after the GPU write.
  b = planTransition(s, state::kHostRead, false);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->dstStages, VK_PIPELINE_STAGE_2_HOST_BIT);
  EXPECT_EQ(b->dstAccess, VK_ACCESS_2_HOST_READ_BIT);
}

TEST(Barriers, ImageLayouts) {
  TrackedState s;
  auto b = planTransition(s, state::kTransferDst, true);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->oldLayout, VK_IMAGE_LAYOUT_UNDEFINED);
  EXPECT_EQ(b->newLayout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  b = planTransition(s, state::kShaderSampled, true);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->oldLayout, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL);
  EXPECT_EQ(b->newLayout, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  EXPECT_EQ(b->srcAccess, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  EXPECT_FALSE(planTransition(s, state::kShaderSampled, true).has_value());
  // A read in GENERAL layout is a layout change: barrier even though both are reads.
  b = planTransition(s, state::kComputeRead, true);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->newLayout, VK_IMAGE_LAYOUT_GENERAL);
  EXPECT_EQ(s.layout, VK_IMAGE_LAYOUT_GENERAL);
}

TEST(Errors, VkResultMessagesNameCallAndResult) {
  try {
    checkResult(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory(device, &info, nullptr, &mem)",
                "/src/runtime/vk/src/memory.cpp", 42);
    FAIL() << "must throw";
  } catch (const VulkanError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.result(), VK_ERROR_OUT_OF_DEVICE_MEMORY);
    EXPECT_NE(what.find("vkAllocateMemory(device, &info, nullptr, &mem) failed: "
                        "VK_ERROR_OUT_OF_DEVICE_MEMORY"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("(runtime/vk/src/memory.cpp:42)"), std::string::npos) << what;
  }
  try {
    checkResult(VK_ERROR_DEVICE_LOST, "vkQueueSubmit2(...)", "x.cpp", 1);
    FAIL() << "must throw";
  } catch (const VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("the GPU stopped executing"), std::string::npos)
        << e.what();
  }
  EXPECT_NO_THROW(checkResult(VK_SUCCESS, "vkFoo()", "x.cpp", 1));
  EXPECT_THROW(checkResult(VK_INCOMPLETE, "vkFoo()", "x.cpp", 1), VulkanError);
  EXPECT_STREQ(toString(VK_ERROR_DEVICE_LOST), "VK_ERROR_DEVICE_LOST");
  EXPECT_STREQ(toString(static_cast<VkResult>(-123456)), "VkResult(-123456)");
}

}  // namespace
}  // namespace caustics::vk
