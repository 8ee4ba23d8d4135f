// The Vulkan instance: API version check, the Khronos validation layer and the VK_EXT_debug_utils
// messenger. Validation messages are counted by severity; warnings and errors are printed and
// passed to an optional hook (tests install one that fails the test, see
// tests/runtime/vk_test_env.h).
//
// Suppression policy: only messages that are known to be spurious (the validation layer is older
// than the driver and misreads a newer extension) are dropped, one message ID at a time, each with
// the reason beside it (kKnownSpuriousMessages in instance.cpp, docs/runtime-vulkan.md). Never by
// severity or by substring.
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace caustics::vk {

enum class MessageSeverity : uint8_t { Verbose = 0, Info = 1, Warning = 2, Error = 3 };
const char* toString(MessageSeverity s);

struct DebugMessage {
  MessageSeverity severity = MessageSeverity::Info;
  VkDebugUtilsMessageTypeFlagsEXT types = 0;
  int32_t idNumber = 0;
  std::string idName;  // "VUID-vkCmdDraw-None-02699", "UNASSIGNED-...", or empty
  std::string text;
};

// One message ID that is dropped, with the reason it is spurious.
struct SuppressedMessage {
  std::string idName;
  std::string reason;
};

struct InstanceDesc {
  std::string appName = "caustics";
  // VK_LAYER_KHRONOS_validation + a debug messenger. Fails (naming the Debian package) when the
  // layer is not installed, rather than running unvalidated without saying so.
  bool validation = false;
  // Synchronization validation (missing barriers, hazards); slower, only with validation.
  bool synchronizationValidation = false;
  // VK_EXT_debug_utils for object names and command labels, when the loader offers it.
  bool debugUtils = true;
  // Warnings and errors go to stderr.
  bool printMessages = true;
  // Extra instance extensions, all required (e.g. surface extensions for a window).
  std::vector<std::string> extensions;
  // Extra known-spurious message IDs (in addition to the built-in list).
  std::vector<SuppressedMessage> suppress;
};

// Debug-utils entry points (instance-level, loaded by name; the loader does not export them).
struct DebugUtilsFunctions {
  PFN_vkCreateDebugUtilsMessengerEXT createMessenger = nullptr;
  PFN_vkDestroyDebugUtilsMessengerEXT destroyMessenger = nullptr;
  PFN_vkSubmitDebugUtilsMessageEXT submitMessage = nullptr;
  PFN_vkSetDebugUtilsObjectNameEXT setObjectName = nullptr;
  PFN_vkCmdBeginDebugUtilsLabelEXT cmdBeginLabel = nullptr;
  PFN_vkCmdEndDebugUtilsLabelEXT cmdEndLabel = nullptr;
};

class Instance {
 public:
  explicit Instance(const InstanceDesc& desc = {});
  ~Instance();
  Instance(const Instance&) = delete;
  Instance& operator=(const Instance&) = delete;

  VkInstance handle() const { return m_instance; }
  bool validationEnabled() const { return m_validation; }
  bool debugUtilsEnabled() const { return m_debugUtils; }
  const DebugUtilsFunctions& debugUtils() const { return m_debugFns; }

  std::vector<VkPhysicalDevice> physicalDevices() const;

  // Counts after suppression; thread-safe (the messenger runs on any thread). The messenger
  // subscribes to warnings and errors only, so Verbose/Info stay 0.
  uint32_t messageCount(MessageSeverity s) const;
  // Warnings + errors: what a clean run must keep at zero.
  uint32_t problemCount() const {
    return messageCount(MessageSeverity::Warning) + messageCount(MessageSeverity::Error);
  }
  uint32_t suppressedCount() const { return m_suppressed.load(); }
  // The last warnings and errors (at most kKeptMessages), oldest first.
  std::vector<DebugMessage> recentProblems() const;
  static constexpr size_t kKeptMessages = 64;

  // Called for every warning and error that is not suppressed, from whichever thread the driver
  // reports on. Must not throw (it runs inside a Vulkan callback).
  using MessageHook = std::function<void(const DebugMessage&)>;
  void setMessageHook(MessageHook hook);

  // Sends a message through the messenger as the validation layer would (tests of the hook and the
  // suppression list). Requires debug utils.
  void submitMessage(MessageSeverity severity, const char* idName, int32_t idNumber,
                     const char* text) const;

  // Internal: the messenger callback's entry.
  void onMessage(const DebugMessage& message);

 private:
  bool isSuppressed(const DebugMessage& message) const;

  VkInstance m_instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT m_messenger = VK_NULL_HANDLE;
  bool m_validation = false;
  bool m_debugUtils = false;
  bool m_print = true;
  DebugUtilsFunctions m_debugFns;
  std::vector<SuppressedMessage> m_suppress;

  std::atomic<uint32_t> m_counts[4] = {0, 0, 0, 0};
  std::atomic<uint32_t> m_suppressed = 0;
  mutable std::mutex m_mutex;  // guards m_recent and m_hook
  std::vector<DebugMessage> m_recent;
  MessageHook m_hook;
};

}  // namespace caustics::vk
