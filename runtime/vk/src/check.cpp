#include "caustics/vk/check.h"

#include <cstdio>
#include <cstring>
#include <string>

namespace caustics::vk {

const char* toString(VkResult result) {
  switch (result) {
#define CAUSTICS_RESULT_CASE(r) \
  case r:                       \
    return #r;
    CAUSTICS_RESULT_CASE(VK_SUCCESS)
    CAUSTICS_RESULT_CASE(VK_NOT_READY)
    CAUSTICS_RESULT_CASE(VK_TIMEOUT)
    CAUSTICS_RESULT_CASE(VK_EVENT_SET)
    CAUSTICS_RESULT_CASE(VK_EVENT_RESET)
    CAUSTICS_RESULT_CASE(VK_INCOMPLETE)
    CAUSTICS_RESULT_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    CAUSTICS_RESULT_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    CAUSTICS_RESULT_CASE(VK_ERROR_INITIALIZATION_FAILED)
    CAUSTICS_RESULT_CASE(VK_ERROR_DEVICE_LOST)
    CAUSTICS_RESULT_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    CAUSTICS_RESULT_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    CAUSTICS_RESULT_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    CAUSTICS_RESULT_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    CAUSTICS_RESULT_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    CAUSTICS_RESULT_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    CAUSTICS_RESULT_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    CAUSTICS_RESULT_CASE(VK_ERROR_FRAGMENTED_POOL)
    CAUSTICS_RESULT_CASE(VK_ERROR_UNKNOWN)
    CAUSTICS_RESULT_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    CAUSTICS_RESULT_CASE(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    CAUSTICS_RESULT_CASE(VK_ERROR_FRAGMENTATION)
    CAUSTICS_RESULT_CASE(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    CAUSTICS_RESULT_CASE(VK_PIPELINE_COMPILE_REQUIRED)
    CAUSTICS_RESULT_CASE(VK_ERROR_SURFACE_LOST_KHR)
    CAUSTICS_RESULT_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    CAUSTICS_RESULT_CASE(VK_SUBOPTIMAL_KHR)
    CAUSTICS_RESULT_CASE(VK_ERROR_OUT_OF_DATE_KHR)
    CAUSTICS_RESULT_CASE(VK_ERROR_VALIDATION_FAILED_EXT)
    CAUSTICS_RESULT_CASE(VK_ERROR_INVALID_SHADER_NV)
    CAUSTICS_RESULT_CASE(VK_ERROR_NOT_PERMITTED_KHR)
    CAUSTICS_RESULT_CASE(VK_THREAD_IDLE_KHR)
    CAUSTICS_RESULT_CASE(VK_THREAD_DONE_KHR)
    CAUSTICS_RESULT_CASE(VK_OPERATION_DEFERRED_KHR)
    CAUSTICS_RESULT_CASE(VK_OPERATION_NOT_DEFERRED_KHR)
    CAUSTICS_RESULT_CASE(VK_ERROR_COMPRESSION_EXHAUSTED_EXT)
#undef CAUSTICS_RESULT_CASE
    default:
      break;
  }
  // Unknown codes (a newer driver): keep the number. A thread-local buffer keeps the pointer valid.
  thread_local char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "VkResult(%d)", static_cast<int>(result));
  return buffer;
}

void checkResult(VkResult result, const char* call, const char* file, int line) {
  if (result == VK_SUCCESS) return;
  // Keep messages short and machine-independent: "runtime/vk/src/x.cpp", not the absolute path.
  if (const char* rel = std::strstr(file, "/runtime/")) file = rel + 1;
  std::string what = std::string(call) + " failed: " + toString(result);
  if (result == VK_ERROR_DEVICE_LOST) {
    what +=
        " (the GPU stopped executing this device's work: a hang, a fault such as an out-of-bounds "
        "device address or an invalid acceleration structure, or a driver reset; every later call "
        "on this device fails too, so the process must recreate the device)";
  } else if (result == VK_ERROR_OUT_OF_DEVICE_MEMORY || result == VK_ERROR_OUT_OF_HOST_MEMORY) {
    what += " (the driver ran out of memory for this object)";
  }
  what += std::string(" (") + file + ":" + std::to_string(line) + ")";
  throw VulkanError(result, what);
}

void fail(const std::string& what) {
  throw VulkanError(VK_ERROR_UNKNOWN, what);
}

}  // namespace caustics::vk
