// Device creation, the feature report, and the validation-message plumbing.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"
#include "caustics/vk/pipeline.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

using DeviceTest = VulkanTest;

bool isPowerOfTwo(uint64_t v) {
  return v && !(v & (v - 1));
}

TEST_F(DeviceTest, ReportsRequiredAndOptionalFeatures) {
  const vk::DeviceCapabilities& c = device().caps();
  EXPECT_FALSE(c.name.empty());
  EXPECT_FALSE(c.driverName.empty());
  EXPECT_GE(c.apiVersion, VK_API_VERSION_1_3);
  // Ray-tracing properties the SBT and AS code divide by must be sane.
  EXPECT_GT(c.shaderGroupHandleSize, 0u);
  EXPECT_TRUE(isPowerOfTwo(c.shaderGroupHandleAlignment)) << c.shaderGroupHandleAlignment;
  EXPECT_TRUE(isPowerOfTwo(c.shaderGroupBaseAlignment)) << c.shaderGroupBaseAlignment;
  EXPECT_GE(c.maxShaderGroupStride, c.shaderGroupHandleSize);
  EXPECT_GE(c.maxRayRecursionDepth, 1u);
  EXPECT_TRUE(isPowerOfTwo(c.minAccelerationStructureScratchOffsetAlignment));
  EXPECT_GT(c.maxInstanceCount, 0u);
  EXPECT_GT(c.memory.memoryTypeCount, 0u);
  // The report names the device and every optional feature with its fallback.
  const std::string report = device().report();
  EXPECT_NE(report.find(c.name), std::string::npos) << report;
  EXPECT_NE(report.find("shaderBufferFloat32AtomicAdd"), std::string::npos) << report;
  EXPECT_NE(report.find("shaderGroupHandleSize " + std::to_string(c.shaderGroupHandleSize)),
            std::string::npos);
  std::printf("%s", report.c_str());
  // The optional flag mirrors what the device offers.
  EXPECT_EQ(c.bufferFloat32AtomicAdd, device().support().shaderBufferFloat32AtomicAdd);
}

TEST_F(DeviceTest, OutOfRangeDeviceIndexNamesTheCount) {
  vk::DeviceDesc desc;
  desc.deviceIndex = 99;
  desc.printSelection = false;
  try {
    vk::Device second(instance(), desc);
    FAIL() << "deviceIndex 99 must be refused";
  } catch (const vk::VulkanError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("deviceIndex 99 is out of range"), std::string::npos) << what;
    EXPECT_NE(what.find("device(s) present"), std::string::npos) << what;
  }
}

TEST_F(DeviceTest, ExplicitIndexSelectsThatDevice) {
  vk::DeviceDesc desc;
  desc.deviceIndex = static_cast<int>(device().caps().physicalDeviceIndex);
  desc.printSelection = false;
  vk::Device second(instance(), desc);
  EXPECT_EQ(second.caps().name, device().caps().name);
  EXPECT_EQ(second.physical(), device().physical());
}

// The messenger counts and forwards warnings/errors, and the suppression list drops exactly the
// listed message ID. Messages are injected with vkSubmitDebugUtilsMessageEXT, which goes through
// the same callback as the validation layer's.
TEST_F(DeviceTest, MessageHookCountsAndSuppresses) {
  std::vector<vk::DebugMessage> seen;
  instance().setMessageHook([&seen](const vk::DebugMessage& m) { seen.push_back(m); });
  const uint32_t errorsBefore = instance().messageCount(vk::MessageSeverity::Error);
  instance().submitMessage(vk::MessageSeverity::Error, "VUID-caustics-test-error", 17,
                           "an injected error");
  instance().submitMessage(vk::MessageSeverity::Warning, "VUID-caustics-test-warning", 18,
                           "an injected warning");
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].severity, vk::MessageSeverity::Error);
  EXPECT_EQ(seen[0].idName, "VUID-caustics-test-error");
  EXPECT_EQ(seen[0].idNumber, 17);
  EXPECT_EQ(seen[0].text, "an injected error");
  EXPECT_EQ(instance().messageCount(vk::MessageSeverity::Error), errorsBefore + 1);
  EXPECT_GE(instance().problemCount(), 2u);
  EXPECT_EQ(instance().recentProblems().back().idName, "VUID-caustics-test-warning");
  installFailingHook();

  // A second instance with a suppression entry: the listed ID is dropped and counted as such,
  // a different ID still arrives.
  vk::InstanceDesc desc;
  desc.validation = true;
  desc.printMessages = false;
  desc.suppress = {{"VUID-caustics-test-spurious", "test entry"}};
  vk::Instance other(desc);
  std::vector<std::string> ids;
  other.setMessageHook([&ids](const vk::DebugMessage& m) { ids.push_back(m.idName); });
  other.submitMessage(vk::MessageSeverity::Error, "VUID-caustics-test-spurious", 1, "dropped");
  other.submitMessage(vk::MessageSeverity::Error, "VUID-caustics-test-real", 2, "kept");
  EXPECT_EQ(other.suppressedCount(), 1u);
  EXPECT_EQ(other.messageCount(vk::MessageSeverity::Error), 1u);
  ASSERT_EQ(ids.size(), 1u);
  EXPECT_EQ(ids[0], "VUID-caustics-test-real");
}

// A real validation error reaches the hook. A push-constant range whose size is not a multiple
// of 4 breaks a stateless rule (VUID-VkPushConstantRange-size-00297) that no driver needs to
// act on: the layer reports it; whether the call then fails (VK_ERROR_VALIDATION_FAILED_EXT) or
// reaches the driver, which creates a layout with 6 bytes of push constants, does not matter.
TEST_F(DeviceTest, ValidationLayerReportsRealErrors) {
  std::vector<std::string> ids;
  instance().setMessageHook([&ids](const vk::DebugMessage& m) { ids.push_back(m.idName); });
  const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, 6};
  try {
    vk::PipelineLayout layout(device(), {}, std::span(&range, 1), "invalid on purpose");
  } catch (const vk::VulkanError& e) {
    EXPECT_EQ(e.result(), VK_ERROR_VALIDATION_FAILED_EXT) << e.what();
  }
  installFailingHook();
  bool reported = false;
  for (const auto& id : ids)
    reported = reported || id == "VUID-VkPushConstantRange-size-00297";
  EXPECT_TRUE(reported) << "validation messages seen: " << ids.size();
}

}  // namespace
}  // namespace caustics::test
