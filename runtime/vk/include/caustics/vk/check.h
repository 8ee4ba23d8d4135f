// Vulkan error handling. Every VkResult is checked in every build type (never assert-only): a
// failed call throws VulkanError naming the call, the result and the source location, e.g.
//   "vkCreateBuffer(m_device, &info, nullptr, &buffer) failed: VK_ERROR_OUT_OF_DEVICE_MEMORY
//    (runtime/vk/src/resources.cpp:42)".
// VK_ERROR_DEVICE_LOST gets its own explanation: after it nothing on the device can be trusted.
#pragma once

#include <vulkan/vulkan.h>

#include <stdexcept>
#include <string>

namespace caustics::vk {

class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& what)
      : std::runtime_error(what), m_result(result) {}
  VkResult result() const { return m_result; }

 private:
  VkResult m_result;
};

// "VK_ERROR_OUT_OF_DEVICE_MEMORY", or "VkResult(-1234)" for values this build does not know.
const char* toString(VkResult result);

// Throws VulkanError when `result` is an error or an unexpected non-success code. VK_SUCCESS
// passes; other positive codes (VK_NOT_READY, VK_TIMEOUT, VK_INCOMPLETE, ...) are errors here:
// callers that expect them compare the result themselves before calling this.
void checkResult(VkResult result, const char* call, const char* file, int line);

// Throws VulkanError(VK_ERROR_UNKNOWN) with a message; for failed preconditions of the Vulkan layer
// (a missing feature, an out-of-range binding) that are not a VkResult.
[[noreturn]] void fail(const std::string& what);

// A zero-initialized Vulkan struct with its sType set. (Aggregate initialization with only the
// sType, `VkX info{VK_STRUCTURE_TYPE_X}`, zero-fills the rest too, but trips
// -Wmissing-field-initializers.)
template <class T>
constexpr T makeStruct(VkStructureType type) {
  T s{};
  s.sType = type;
  return s;
}

}  // namespace caustics::vk

#define CAUSTICS_VK_CHECK(call) ::caustics::vk::checkResult((call), #call, __FILE__, __LINE__)
