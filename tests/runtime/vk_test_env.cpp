#include "vk_test_env.h"

#include <cstdlib>
#include <string>

#include "caustics/vk/check.h"

namespace caustics::test {

namespace {
bool envFlag(const char* name) {
  const char* v = std::getenv(name);
  return v && std::string(v) == "1";
}
}  // namespace

void VulkanTest::installFailingHook() {
  m_instance->setMessageHook([](const vk::DebugMessage& m) {
    ADD_FAILURE() << "Vulkan validation " << vk::toString(m.severity) << " [" << m.idName
                  << "]: " << m.text;
  });
}

void VulkanTest::SetUp() {
  vk::InstanceDesc instanceDesc;
  instanceDesc.appName = "caustics tests";
  instanceDesc.validation = true;
  // Synchronization validation catches missing barriers (hazards name the resource); on by
  // default, CAUSTICS_SYNC_VALIDATION=0 turns it off.
  const char* sync = std::getenv("CAUSTICS_SYNC_VALIDATION");
  instanceDesc.synchronizationValidation = !(sync && std::string(sync) == "0");
  m_instance = std::make_unique<vk::Instance>(instanceDesc);
  installFailingHook();
  vk::DeviceDesc deviceDesc;
  if (const char* index = std::getenv("CAUSTICS_DEVICE_INDEX")) {
    deviceDesc.deviceIndex = std::atoi(index);
  }
  deviceDesc.printSelection = false;
  try {
    m_device = std::make_unique<vk::Device>(*m_instance, deviceDesc);
  } catch (const vk::VulkanError& e) {
    const std::string what = e.what();
    if (what.find("no Vulkan device can run") != std::string::npos &&
        !envFlag("CAUSTICS_REQUIRE_VULKAN")) {
      GTEST_SKIP() << "no ray-tracing capable Vulkan device: " << what;
    }
    FAIL() << what;
  }
}

void VulkanTest::TearDown() {
  // Destroy in order; validation messages from destruction still reach the hook.
  m_device.reset();
  m_instance.reset();
}

std::string VulkanTest::spirvPath(const std::string& relative) {
  return std::string(CAUSTICS_SPIRV_DIR) + "/" + relative;
}

}  // namespace caustics::test
