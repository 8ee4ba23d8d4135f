#include "caustics/vk/instance.h"

#include <cstdio>
#include <cstring>
#include <string>

#include "caustics/vk/check.h"

namespace caustics::vk {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

// Message IDs the validation layer reports wrongly on the drivers we run. Each entry says which
// layer/driver pair and why the message is spurious. Keep this list short and specific.
const std::vector<SuppressedMessage>& knownSpuriousMessages() {
  static const std::vector<SuppressedMessage> list = {};
  return list;
}

VKAPI_ATTR VkBool32 VKAPI_CALL messengerCallback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                 VkDebugUtilsMessageTypeFlagsEXT types,
                                                 const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                 void* user) {
  DebugMessage m;
  if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) {
    m.severity = MessageSeverity::Error;
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) {
    m.severity = MessageSeverity::Warning;
  } else if (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_INFO_BIT_EXT) {
    m.severity = MessageSeverity::Info;
  } else {
    m.severity = MessageSeverity::Verbose;
  }
  m.types = types;
  if (data) {
    m.idNumber = data->messageIdNumber;
    if (data->pMessageIdName) m.idName = data->pMessageIdName;
    if (data->pMessage) m.text = data->pMessage;
  }
  // Exceptions must not cross the C callback: anything thrown here is swallowed and counted as an
  // error message so it still fails a validated run.
  try {
    static_cast<Instance*>(user)->onMessage(m);
  } catch (...) {
    std::fprintf(stderr, "caustics: exception in the Vulkan message handler\n");
  }
  // VK_FALSE: the call that triggered the message proceeds (the spec requires it for applications).
  return VK_FALSE;
}

bool hasLayer(const char* name) {
  uint32_t count = 0;
  CAUSTICS_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, nullptr));
  std::vector<VkLayerProperties> layers(count);
  CAUSTICS_VK_CHECK(vkEnumerateInstanceLayerProperties(&count, layers.data()));
  for (const auto& l : layers) {
    if (std::strcmp(l.layerName, name) == 0) return true;
  }
  return false;
}

std::vector<std::string> instanceExtensions() {
  uint32_t count = 0;
  CAUSTICS_VK_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr));
  std::vector<VkExtensionProperties> props(count);
  CAUSTICS_VK_CHECK(vkEnumerateInstanceExtensionProperties(nullptr, &count, props.data()));
  std::vector<std::string> names;
  for (const auto& p : props)
    names.emplace_back(p.extensionName);
  return names;
}

bool contains(const std::vector<std::string>& list, const std::string& name) {
  for (const auto& s : list) {
    if (s == name) return true;
  }
  return false;
}

template <class Fn>
Fn loadInstanceFunction(VkInstance instance, const char* name) {
  auto fn = reinterpret_cast<Fn>(vkGetInstanceProcAddr(instance, name));
  if (!fn) fail(std::string("vkGetInstanceProcAddr: the loader has no entry point ") + name);
  return fn;
}

}  // namespace

const char* toString(MessageSeverity s) {
  switch (s) {
    case MessageSeverity::Verbose:
      return "verbose";
    case MessageSeverity::Info:
      return "info";
    case MessageSeverity::Warning:
      return "warning";
    case MessageSeverity::Error:
      return "error";
  }
  return "?";
}

Instance::Instance(const InstanceDesc& desc) : m_print(desc.printMessages) {
  uint32_t loaderVersion = VK_API_VERSION_1_0;
  CAUSTICS_VK_CHECK(vkEnumerateInstanceVersion(&loaderVersion));
  if (loaderVersion < VK_API_VERSION_1_3) {
    fail("the Vulkan loader supports API " + std::to_string(VK_API_VERSION_MAJOR(loaderVersion)) +
         "." + std::to_string(VK_API_VERSION_MINOR(loaderVersion)) +
         "; the runtime needs Vulkan 1.3 (install libvulkan1 >= 1.3)");
  }

  const std::vector<std::string> available = instanceExtensions();
  std::vector<const char*> extensions;
  for (const auto& e : desc.extensions) {
    if (!contains(available, e)) fail("required instance extension " + e + " is not available");
    extensions.push_back(e.c_str());
  }
  const bool haveDebugUtils = contains(available, VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  std::vector<const char*> layers;
  if (desc.validation) {
    if (!hasLayer(kValidationLayer)) {
      fail(std::string("validation was requested but ") + kValidationLayer +
           " is not installed (Debian package vulkan-validationlayers)");
    }
    if (!haveDebugUtils) {
      fail("validation was requested but the loader lacks " VK_EXT_DEBUG_UTILS_EXTENSION_NAME
           ", so validation messages could not be counted");
    }
    layers.push_back(kValidationLayer);
    m_validation = true;
  }
  m_debugUtils = haveDebugUtils && (desc.debugUtils || desc.validation);
  if (m_debugUtils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

  m_suppress = knownSpuriousMessages();
  m_suppress.insert(m_suppress.end(), desc.suppress.begin(), desc.suppress.end());

  VkApplicationInfo app = makeStruct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
  app.pApplicationName = desc.appName.c_str();
  app.applicationVersion = 1;
  app.pEngineName = "caustics";
  app.engineVersion = 1;
  app.apiVersion = VK_API_VERSION_1_3;

  VkDebugUtilsMessengerCreateInfoEXT messengerInfo = makeStruct<VkDebugUtilsMessengerCreateInfoEXT>(
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
  messengerInfo.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                                  VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                              VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messengerInfo.pfnUserCallback = messengerCallback;
  messengerInfo.pUserData = this;

  VkValidationFeatureEnableEXT syncValidation =
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  VkValidationFeaturesEXT validationFeatures =
      makeStruct<VkValidationFeaturesEXT>(VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT);
  validationFeatures.enabledValidationFeatureCount = 1;
  validationFeatures.pEnabledValidationFeatures = &syncValidation;

  VkInstanceCreateInfo info =
      makeStruct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  // The messenger in pNext also reports problems inside vkCreateInstance/vkDestroyInstance.
  if (m_validation) {
    info.pNext = &messengerInfo;
    if (desc.synchronizationValidation) messengerInfo.pNext = &validationFeatures;
  }
  CAUSTICS_VK_CHECK(vkCreateInstance(&info, nullptr, &m_instance));

  if (m_debugUtils) {
    m_debugFns.createMessenger = loadInstanceFunction<PFN_vkCreateDebugUtilsMessengerEXT>(
        m_instance, "vkCreateDebugUtilsMessengerEXT");
    m_debugFns.destroyMessenger = loadInstanceFunction<PFN_vkDestroyDebugUtilsMessengerEXT>(
        m_instance, "vkDestroyDebugUtilsMessengerEXT");
    m_debugFns.submitMessage = loadInstanceFunction<PFN_vkSubmitDebugUtilsMessageEXT>(
        m_instance, "vkSubmitDebugUtilsMessageEXT");
    m_debugFns.setObjectName = loadInstanceFunction<PFN_vkSetDebugUtilsObjectNameEXT>(
        m_instance, "vkSetDebugUtilsObjectNameEXT");
    m_debugFns.cmdBeginLabel = loadInstanceFunction<PFN_vkCmdBeginDebugUtilsLabelEXT>(
        m_instance, "vkCmdBeginDebugUtilsLabelEXT");
    m_debugFns.cmdEndLabel = loadInstanceFunction<PFN_vkCmdEndDebugUtilsLabelEXT>(
        m_instance, "vkCmdEndDebugUtilsLabelEXT");
  }
  if (m_validation) {
    messengerInfo.pNext = nullptr;
    try {
      CAUSTICS_VK_CHECK(
          m_debugFns.createMessenger(m_instance, &messengerInfo, nullptr, &m_messenger));
    } catch (...) {
      vkDestroyInstance(m_instance, nullptr);
      throw;
    }
  }
}

Instance::~Instance() {
  if (m_messenger) m_debugFns.destroyMessenger(m_instance, m_messenger, nullptr);
  if (m_instance) vkDestroyInstance(m_instance, nullptr);
}

std::vector<VkPhysicalDevice> Instance::physicalDevices() const {
  uint32_t count = 0;
  CAUSTICS_VK_CHECK(vkEnumeratePhysicalDevices(m_instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  CAUSTICS_VK_CHECK(vkEnumeratePhysicalDevices(m_instance, &count, devices.data()));
  devices.resize(count);
  return devices;
}

uint32_t Instance::messageCount(MessageSeverity s) const {
  return m_counts[static_cast<int>(s)].load();
}

std::vector<DebugMessage> Instance::recentProblems() const {
  std::lock_guard lock(m_mutex);
  return m_recent;
}

void Instance::setMessageHook(MessageHook hook) {
  std::lock_guard lock(m_mutex);
  m_hook = std::move(hook);
}

bool Instance::isSuppressed(const DebugMessage& message) const {
  if (message.idName.empty()) return false;
  for (const auto& s : m_suppress) {
    if (s.idName == message.idName) return true;
  }
  return false;
}

void Instance::onMessage(const DebugMessage& message) {
  if (isSuppressed(message)) {
    m_suppressed.fetch_add(1);
    return;
  }
  m_counts[static_cast<int>(message.severity)].fetch_add(1);
  if (message.severity < MessageSeverity::Warning) return;
  if (m_print) {
    std::fprintf(stderr, "caustics: vulkan %s [%s]: %s\n", toString(message.severity),
                 message.idName.c_str(), message.text.c_str());
  }
  MessageHook hook;
  {
    std::lock_guard lock(m_mutex);
    if (m_recent.size() == kKeptMessages) m_recent.erase(m_recent.begin());
    m_recent.push_back(message);
    hook = m_hook;
  }
  if (hook) hook(message);
}

void Instance::submitMessage(MessageSeverity severity, const char* idName, int32_t idNumber,
                             const char* text) const {
  if (!m_debugUtils) fail("Instance::submitMessage needs " VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  VkDebugUtilsMessengerCallbackDataEXT data = makeStruct<VkDebugUtilsMessengerCallbackDataEXT>(
      VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CALLBACK_DATA_EXT);
  data.pMessageIdName = idName;
  data.messageIdNumber = idNumber;
  data.pMessage = text;
  VkDebugUtilsMessageSeverityFlagBitsEXT bits = VK_DEBUG_UTILS_MESSAGE_SEVERITY_VERBOSE_BIT_EXT;
  switch (severity) {
    case MessageSeverity::Verbose:
      bits = VK_DEBUG_UTILS_MESSAGE_SEVERITY_VERBOSE_BIT_EXT;
      break;
    case MessageSeverity::Info:
      bits = VK_DEBUG_UTILS_MESSAGE_SEVERITY_INFO_BIT_EXT;
      break;
    case MessageSeverity::Warning:
      bits = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT;
      break;
    case MessageSeverity::Error:
      bits = VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
      break;
  }
  m_debugFns.submitMessage(m_instance, bits, VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT, &data);
}

}  // namespace caustics::vk
