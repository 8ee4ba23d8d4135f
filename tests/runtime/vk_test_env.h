// A validated Vulkan device per test (tests/runtime).
//
// - The Khronos validation layer is on; every warning or error it reports fails the current test
//   (ADD_FAILURE with the message ID and text), including messages from device destruction.
//   Synchronization validation is on too (CAUSTICS_SYNC_VALIDATION=0 turns it off).
// - No device that meets the runtime's requirements: the test is skipped with the reason (the
//   missing features, named). Set CAUSTICS_REQUIRE_VULKAN=1 to make that a failure instead (CI
//   with lavapipe installed should, so a broken device path cannot hide as a skip).
// - CAUSTICS_DEVICE_INDEX=<n> selects a physical device, as DeviceDesc::deviceIndex.
#pragma once

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "caustics/vk/device.h"
#include "caustics/vk/instance.h"

namespace caustics::test {

class VulkanTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  vk::Instance& instance() { return *m_instance; }
  vk::Device& device() { return *m_device; }
  // Path of a compiled shader under the build's SPIR-V folder, e.g. "tests/trace.rgen.spv".
  static std::string spirvPath(const std::string& relative);

  // Installs the hook that fails the test on validation warnings/errors (SetUp does this).
  void installFailingHook();

 private:
  std::unique_ptr<vk::Instance> m_instance;
  std::unique_ptr<vk::Device> m_device;
};

}  // namespace caustics::test
