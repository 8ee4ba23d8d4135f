#include "caustics/vk/device.h"

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "caustics/vk/commands.h"
#include "caustics/vk/memory.h"

namespace caustics::vk {

namespace {

std::string versionString(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

bool hasExtension(const std::vector<std::string>& list, const std::string& name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

// The feature structs of one physical device, chained for vkGetPhysicalDeviceFeatures2 (query) and
// reused, with only the wanted bits set, for vkCreateDevice (enable).
struct FeatureChain {
  VkPhysicalDeviceFeatures2 core =
      makeStruct<VkPhysicalDeviceFeatures2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2);
  VkPhysicalDeviceVulkan11Features v11 = makeStruct<VkPhysicalDeviceVulkan11Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES);
  VkPhysicalDeviceVulkan12Features v12 = makeStruct<VkPhysicalDeviceVulkan12Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES);
  VkPhysicalDeviceVulkan13Features v13 = makeStruct<VkPhysicalDeviceVulkan13Features>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES);
  VkPhysicalDeviceAccelerationStructureFeaturesKHR as =
      makeStruct<VkPhysicalDeviceAccelerationStructureFeaturesKHR>(
          VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_FEATURES_KHR);
  VkPhysicalDeviceRayTracingPipelineFeaturesKHR rt =
      makeStruct<VkPhysicalDeviceRayTracingPipelineFeaturesKHR>(
          VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_FEATURES_KHR);
  VkPhysicalDeviceShaderAtomicFloatFeaturesEXT atomicFloat =
      makeStruct<VkPhysicalDeviceShaderAtomicFloatFeaturesEXT>(
          VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SHADER_ATOMIC_FLOAT_FEATURES_EXT);
  VkPhysicalDeviceRayQueryFeaturesKHR rayQuery = makeStruct<VkPhysicalDeviceRayQueryFeaturesKHR>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_QUERY_FEATURES_KHR);

  // Links the structs; extension structs only when the extension exists (chaining the struct of
  // an absent extension into vkCreateDevice is invalid).
  void link(bool withAs, bool withRt, bool withAtomicFloat, bool withRayQuery) {
    void** next = &core.pNext;
    auto append = [&next](auto& s) {
      *next = &s;
      next = &s.pNext;
    };
    append(v11);
    append(v12);
    append(v13);
    if (withAs) append(as);
    if (withRt) append(rt);
    if (withAtomicFloat) append(atomicFloat);
    if (withRayQuery) append(rayQuery);
    *next = nullptr;
  }
};

std::vector<std::string> deviceExtensions(VkPhysicalDevice pd) {
  uint32_t count = 0;
  CAUSTICS_VK_CHECK(vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, nullptr));
  std::vector<VkExtensionProperties> props(count);
  CAUSTICS_VK_CHECK(vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, props.data()));
  std::vector<std::string> names;
  names.reserve(count);
  for (const auto& p : props)
    names.emplace_back(p.extensionName);
  return names;
}

// The first queue family with graphics + compute (always also transfer-capable), or -1.
int findUniversalQueueFamily(VkPhysicalDevice pd, uint32_t* timestampBits) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, families.data());
  for (uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags want = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & want) == want && families[i].queueCount > 0) {
      if (timestampBits) *timestampBits = families[i].timestampValidBits;
      return static_cast<int>(i);
    }
  }
  return -1;
}

FeatureSupport querySupport(VkPhysicalDevice pd) {
  FeatureSupport s;
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(pd, &props);
  s.apiVersion = props.apiVersion;
  s.extensions = deviceExtensions(pd);
  s.universalQueue = findUniversalQueueFamily(pd, nullptr) >= 0;
  if (s.apiVersion < VK_API_VERSION_1_3) return s;  // the 1.2/1.3 structs are not queryable

  const bool hasAs = hasExtension(s.extensions, VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME);
  const bool hasRt = hasExtension(s.extensions, VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME);
  const bool hasAtomicFloat = hasExtension(s.extensions, VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
  const bool hasRayQuery = hasExtension(s.extensions, VK_KHR_RAY_QUERY_EXTENSION_NAME);
  FeatureChain f;
  f.link(hasAs, hasRt, hasAtomicFloat, hasRayQuery);
  vkGetPhysicalDeviceFeatures2(pd, &f.core);

  s.shaderInt64 = f.core.features.shaderInt64;
  s.bufferDeviceAddress = f.v12.bufferDeviceAddress;
  s.descriptorIndexing = f.v12.descriptorIndexing;
  s.runtimeDescriptorArray = f.v12.runtimeDescriptorArray;
  s.descriptorBindingPartiallyBound = f.v12.descriptorBindingPartiallyBound;
  s.descriptorBindingVariableDescriptorCount = f.v12.descriptorBindingVariableDescriptorCount;
  s.shaderSampledImageArrayNonUniformIndexing = f.v12.shaderSampledImageArrayNonUniformIndexing;
  s.shaderStorageBufferArrayNonUniformIndexing = f.v12.shaderStorageBufferArrayNonUniformIndexing;
  s.scalarBlockLayout = f.v12.scalarBlockLayout;
  s.timelineSemaphore = f.v12.timelineSemaphore;
  s.synchronization2 = f.v13.synchronization2;
  s.dynamicRendering = f.v13.dynamicRendering;
  s.maintenance4 = f.v13.maintenance4;
  s.accelerationStructure = hasAs && f.as.accelerationStructure;
  s.rayTracingPipeline = hasRt && f.rt.rayTracingPipeline;
  s.shaderBufferFloat32AtomicAdd = hasAtomicFloat && f.atomicFloat.shaderBufferFloat32AtomicAdd;
  s.shaderBufferInt64Atomics = f.v12.shaderBufferInt64Atomics;
  s.samplerAnisotropy = f.core.features.samplerAnisotropy;
  s.shaderStorageImageExtendedFormats = f.core.features.shaderStorageImageExtendedFormats;
  s.rayQuery = hasRayQuery && f.rayQuery.rayQuery;
  return s;
}

DeviceCapabilities queryCapabilities(VkPhysicalDevice pd, uint32_t index) {
  DeviceCapabilities c;
  VkPhysicalDeviceDriverProperties driver = makeStruct<VkPhysicalDeviceDriverProperties>(
      VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES);
  VkPhysicalDeviceRayTracingPipelinePropertiesKHR rt =
      makeStruct<VkPhysicalDeviceRayTracingPipelinePropertiesKHR>(
          VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_RAY_TRACING_PIPELINE_PROPERTIES_KHR);
  VkPhysicalDeviceAccelerationStructurePropertiesKHR as =
      makeStruct<VkPhysicalDeviceAccelerationStructurePropertiesKHR>(
          VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_ACCELERATION_STRUCTURE_PROPERTIES_KHR);
  VkPhysicalDeviceProperties2 props =
      makeStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
  props.pNext = &driver;
  driver.pNext = &rt;
  rt.pNext = &as;
  vkGetPhysicalDeviceProperties2(pd, &props);
  const VkPhysicalDeviceProperties& p = props.properties;
  c.name = p.deviceName;
  c.driverName = driver.driverName;
  c.driverInfo = driver.driverInfo;
  c.type = p.deviceType;
  c.apiVersion = p.apiVersion;
  c.vendorId = p.vendorID;
  c.deviceId = p.deviceID;
  c.physicalDeviceIndex = index;
  c.shaderGroupHandleSize = rt.shaderGroupHandleSize;
  c.shaderGroupHandleAlignment = rt.shaderGroupHandleAlignment;
  c.shaderGroupBaseAlignment = rt.shaderGroupBaseAlignment;
  c.maxShaderGroupStride = rt.maxShaderGroupStride;
  c.maxRayRecursionDepth = rt.maxRayRecursionDepth;
  c.maxRayDispatchInvocationCount = rt.maxRayDispatchInvocationCount;
  c.maxRayHitAttributeSize = rt.maxRayHitAttributeSize;
  c.minAccelerationStructureScratchOffsetAlignment =
      as.minAccelerationStructureScratchOffsetAlignment;
  c.maxInstanceCount = as.maxInstanceCount;
  c.maxPrimitiveCount = as.maxPrimitiveCount;
  c.maxGeometryCount = as.maxGeometryCount;
  c.timestampPeriodNs = p.limits.timestampPeriod;
  c.nonCoherentAtomSize = p.limits.nonCoherentAtomSize;
  c.minStorageBufferOffsetAlignment = p.limits.minStorageBufferOffsetAlignment;
  c.minUniformBufferOffsetAlignment = p.limits.minUniformBufferOffsetAlignment;
  c.bufferImageGranularity = p.limits.bufferImageGranularity;
  c.maxStorageBufferRange = p.limits.maxStorageBufferRange;
  c.maxPushConstantsSize = p.limits.maxPushConstantsSize;
  c.maxBoundDescriptorSets = p.limits.maxBoundDescriptorSets;
  c.maxMemoryAllocationCount = p.limits.maxMemoryAllocationCount;
  c.maxComputeWorkGroupInvocations = p.limits.maxComputeWorkGroupInvocations;
  c.maxSamplerAnisotropy = p.limits.maxSamplerAnisotropy;
  vkGetPhysicalDeviceMemoryProperties(pd, &c.memory);
  return c;
}

int typeRank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

std::string joined(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

template <class Fn>
Fn loadDeviceFunction(VkDevice device, const char* name) {
  auto fn = reinterpret_cast<Fn>(vkGetDeviceProcAddr(device, name));
  if (!fn) fail(std::string("vkGetDeviceProcAddr: the driver has no entry point ") + name);
  return fn;
}

}  // namespace

const std::vector<std::string>& requiredDeviceExtensions() {
  static const std::vector<std::string> list = {
      VK_KHR_ACCELERATION_STRUCTURE_EXTENSION_NAME, VK_KHR_RAY_TRACING_PIPELINE_EXTENSION_NAME,
      VK_KHR_DEFERRED_HOST_OPERATIONS_EXTENSION_NAME,  // required by VK_KHR_acceleration_structure
  };
  return list;
}

std::vector<std::string> missingRequirements(const FeatureSupport& s,
                                             const std::vector<std::string>& extraExtensions) {
  std::vector<std::string> missing;
  if (s.apiVersion < VK_API_VERSION_1_3) {
    missing.push_back("Vulkan 1.3 (the device reports " + versionString(s.apiVersion) + ")");
    // Without 1.3 the feature structs could not be queried; the extensions are still known.
  }
  if (!s.universalQueue) missing.push_back("a queue family with graphics and compute");
  std::vector<std::string> extensions = requiredDeviceExtensions();
  extensions.insert(extensions.end(), extraExtensions.begin(), extraExtensions.end());
  for (const auto& e : extensions) {
    if (!hasExtension(s.extensions, e)) missing.push_back(e + " (device extension)");
  }
  if (s.apiVersion < VK_API_VERSION_1_3) return missing;
  struct Item {
    bool ok;
    const char* name;
  };
  const Item items[] = {
      {s.shaderInt64, "VkPhysicalDeviceFeatures::shaderInt64"},
      {s.bufferDeviceAddress, "VkPhysicalDeviceVulkan12Features::bufferDeviceAddress"},
      {s.descriptorIndexing, "VkPhysicalDeviceVulkan12Features::descriptorIndexing"},
      {s.runtimeDescriptorArray, "VkPhysicalDeviceVulkan12Features::runtimeDescriptorArray"},
      {s.descriptorBindingPartiallyBound,
       "VkPhysicalDeviceVulkan12Features::descriptorBindingPartiallyBound"},
      {s.descriptorBindingVariableDescriptorCount,
       "VkPhysicalDeviceVulkan12Features::descriptorBindingVariableDescriptorCount"},
      {s.shaderSampledImageArrayNonUniformIndexing,
       "VkPhysicalDeviceVulkan12Features::shaderSampledImageArrayNonUniformIndexing"},
      {s.shaderStorageBufferArrayNonUniformIndexing,
       "VkPhysicalDeviceVulkan12Features::shaderStorageBufferArrayNonUniformIndexing"},
      {s.scalarBlockLayout, "VkPhysicalDeviceVulkan12Features::scalarBlockLayout"},
      {s.timelineSemaphore, "VkPhysicalDeviceVulkan12Features::timelineSemaphore"},
      {s.synchronization2, "VkPhysicalDeviceVulkan13Features::synchronization2"},
      {s.dynamicRendering, "VkPhysicalDeviceVulkan13Features::dynamicRendering"},
      {s.maintenance4, "VkPhysicalDeviceVulkan13Features::maintenance4"},
      {s.accelerationStructure,
       "VkPhysicalDeviceAccelerationStructureFeaturesKHR::accelerationStructure"},
      {s.rayTracingPipeline, "VkPhysicalDeviceRayTracingPipelineFeaturesKHR::rayTracingPipeline"},
  };
  for (const Item& item : items) {
    if (!item.ok) missing.push_back(item.name);
  }
  return missing;
}

const char* toString(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "CPU";
    default:
      return "other";
  }
}

Device::Device(Instance& instance, const DeviceDesc& desc)
    : m_instance(instance), m_fenceTimeout(desc.fenceTimeout) {
  const std::vector<VkPhysicalDevice> devices = instance.physicalDevices();
  if (devices.empty()) {
    fail("no Vulkan physical device found (install a driver: mesa-vulkan-drivers for lavapipe)");
  }
  // Evaluate every device so a refusal can say what each one lacks.
  struct Candidate {
    uint32_t index;
    VkPhysicalDevice pd;
    FeatureSupport support;
    std::vector<std::string> missing;
    std::string name;
    VkPhysicalDeviceType type;
  };
  std::vector<Candidate> candidates;
  for (uint32_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties props;
    vkGetPhysicalDeviceProperties(devices[i], &props);
    Candidate c{i, devices[i], querySupport(devices[i]), {}, props.deviceName, props.deviceType};
    c.missing = missingRequirements(c.support, desc.extensions);
    if (desc.presentSurface != VK_NULL_HANDLE) {
      const int family = findUniversalQueueFamily(devices[i], nullptr);
      VkBool32 canPresent = VK_FALSE;
      if (family >= 0) {
        CAUSTICS_VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(
            devices[i], static_cast<uint32_t>(family), desc.presentSurface, &canPresent));
      }
      if (!canPresent) c.missing.push_back("presentation to the window from the graphics queue");
    }
    candidates.push_back(std::move(c));
  }
  const Candidate* chosen = nullptr;
  if (desc.deviceIndex >= 0) {
    if (static_cast<size_t>(desc.deviceIndex) >= candidates.size()) {
      fail("deviceIndex " + std::to_string(desc.deviceIndex) +
           " is out of range: " + std::to_string(candidates.size()) + " Vulkan device(s) present");
    }
    chosen = &candidates[static_cast<size_t>(desc.deviceIndex)];
    if (!chosen->missing.empty()) {
      fail("device " + std::to_string(chosen->index) + " '" + chosen->name +
           "' cannot run the caustics runtime; missing: " + joined(chosen->missing, ", "));
    }
  } else {
    for (const Candidate& c : candidates) {
      if (!c.missing.empty()) continue;
      if (!chosen || typeRank(c.type) < typeRank(chosen->type)) chosen = &c;
    }
    if (!chosen) {
      std::string what = "no Vulkan device can run the caustics runtime (ray-tracing pipelines):";
      for (const Candidate& c : candidates) {
        what += "\n  device " + std::to_string(c.index) + " '" + c.name + "' (" + toString(c.type) +
                ") misses: " + joined(c.missing, ", ");
      }
      fail(what);
    }
  }
  m_physical = chosen->pd;
  m_support = chosen->support;
  m_caps = queryCapabilities(m_physical, chosen->index);
  m_queueFamily =
      static_cast<uint32_t>(findUniversalQueueFamily(m_physical, &m_caps.timestampValidBits));

  // Enable exactly the required features and the available optional ones.
  const bool enableAtomicFloat = m_support.shaderBufferFloat32AtomicAdd;
  FeatureChain enable;
  enable.link(true, true, enableAtomicFloat, false);
  enable.core.features.shaderInt64 = VK_TRUE;
  enable.core.features.samplerAnisotropy = m_support.samplerAnisotropy ? VK_TRUE : VK_FALSE;
  enable.core.features.shaderStorageImageExtendedFormats =
      m_support.shaderStorageImageExtendedFormats ? VK_TRUE : VK_FALSE;
  enable.v12.bufferDeviceAddress = VK_TRUE;
  enable.v12.descriptorIndexing = VK_TRUE;
  enable.v12.runtimeDescriptorArray = VK_TRUE;
  enable.v12.descriptorBindingPartiallyBound = VK_TRUE;
  enable.v12.descriptorBindingVariableDescriptorCount = VK_TRUE;
  enable.v12.shaderSampledImageArrayNonUniformIndexing = VK_TRUE;
  enable.v12.shaderStorageBufferArrayNonUniformIndexing = VK_TRUE;
  enable.v12.scalarBlockLayout = VK_TRUE;
  enable.v12.timelineSemaphore = VK_TRUE;
  enable.v12.shaderBufferInt64Atomics = m_support.shaderBufferInt64Atomics ? VK_TRUE : VK_FALSE;
  enable.v13.synchronization2 = VK_TRUE;
  enable.v13.dynamicRendering = VK_TRUE;
  enable.v13.maintenance4 = VK_TRUE;
  enable.as.accelerationStructure = VK_TRUE;
  enable.rt.rayTracingPipeline = VK_TRUE;
  enable.atomicFloat.shaderBufferFloat32AtomicAdd = enableAtomicFloat ? VK_TRUE : VK_FALSE;
  m_caps.bufferFloat32AtomicAdd = enableAtomicFloat;
  m_caps.bufferInt64Atomics = m_support.shaderBufferInt64Atomics;
  m_caps.samplerAnisotropy = m_support.samplerAnisotropy;
  m_caps.storageImageExtendedFormats = m_support.shaderStorageImageExtendedFormats;
  m_caps.rayQuerySupported = m_support.rayQuery;

  std::vector<std::string> extensionNames = requiredDeviceExtensions();
  if (enableAtomicFloat) extensionNames.push_back(VK_EXT_SHADER_ATOMIC_FLOAT_EXTENSION_NAME);
  extensionNames.insert(extensionNames.end(), desc.extensions.begin(), desc.extensions.end());
  std::vector<const char*> extensions;
  for (const auto& e : extensionNames)
    extensions.push_back(e.c_str());

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo =
      makeStruct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
  queueInfo.queueFamilyIndex = m_queueFamily;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;

  VkDeviceCreateInfo info = makeStruct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
  info.pNext = &enable.core;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queueInfo;
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  CAUSTICS_VK_CHECK(vkCreateDevice(m_physical, &info, nullptr, &m_device));

  try {
    vkGetDeviceQueue(m_device, m_queueFamily, 0, &m_queue);
    m_fn.createAccelerationStructure = loadDeviceFunction<PFN_vkCreateAccelerationStructureKHR>(
        m_device, "vkCreateAccelerationStructureKHR");
    m_fn.destroyAccelerationStructure = loadDeviceFunction<PFN_vkDestroyAccelerationStructureKHR>(
        m_device, "vkDestroyAccelerationStructureKHR");
    m_fn.getAccelerationStructureBuildSizes =
        loadDeviceFunction<PFN_vkGetAccelerationStructureBuildSizesKHR>(
            m_device, "vkGetAccelerationStructureBuildSizesKHR");
    m_fn.getAccelerationStructureDeviceAddress =
        loadDeviceFunction<PFN_vkGetAccelerationStructureDeviceAddressKHR>(
            m_device, "vkGetAccelerationStructureDeviceAddressKHR");
    m_fn.cmdBuildAccelerationStructures =
        loadDeviceFunction<PFN_vkCmdBuildAccelerationStructuresKHR>(
            m_device, "vkCmdBuildAccelerationStructuresKHR");
    m_fn.cmdCopyAccelerationStructure = loadDeviceFunction<PFN_vkCmdCopyAccelerationStructureKHR>(
        m_device, "vkCmdCopyAccelerationStructureKHR");
    m_fn.cmdWriteAccelerationStructuresProperties =
        loadDeviceFunction<PFN_vkCmdWriteAccelerationStructuresPropertiesKHR>(
            m_device, "vkCmdWriteAccelerationStructuresPropertiesKHR");
    m_fn.createRayTracingPipelines = loadDeviceFunction<PFN_vkCreateRayTracingPipelinesKHR>(
        m_device, "vkCreateRayTracingPipelinesKHR");
    m_fn.getRayTracingShaderGroupHandles =
        loadDeviceFunction<PFN_vkGetRayTracingShaderGroupHandlesKHR>(
            m_device, "vkGetRayTracingShaderGroupHandlesKHR");
    m_fn.cmdTraceRays = loadDeviceFunction<PFN_vkCmdTraceRaysKHR>(m_device, "vkCmdTraceRaysKHR");

    VkCommandPoolCreateInfo poolInfo =
        makeStruct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
    poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    poolInfo.queueFamilyIndex = m_queueFamily;
    CAUSTICS_VK_CHECK(vkCreateCommandPool(m_device, &poolInfo, nullptr, &m_commandPool));

    MemoryConfig memoryConfig;
    memoryConfig.blockSize = desc.memoryBlockSize;
    m_allocator = std::make_unique<MemoryAllocator>(*this, memoryConfig);
  } catch (...) {
    if (m_commandPool) vkDestroyCommandPool(m_device, m_commandPool, nullptr);
    vkDestroyDevice(m_device, nullptr);
    throw;
  }

  if (desc.printSelection) {
    std::fprintf(stderr, "caustics: device %u '%s' (%s), driver %s %s, Vulkan %s%s\n",
                 m_caps.physicalDeviceIndex, m_caps.name.c_str(), toString(m_caps.type),
                 m_caps.driverName.c_str(), m_caps.driverInfo.c_str(),
                 versionString(m_caps.apiVersion).c_str(),
                 instance.validationEnabled() ? ", validation on" : "");
  }
}

Device::~Device() {
  if (!m_device) return;
  // Destruction must not throw; a lost device still lets us free host-side objects.
  vkDeviceWaitIdle(m_device);
  m_allocator.reset();
  if (m_commandPool) vkDestroyCommandPool(m_device, m_commandPool, nullptr);
  vkDestroyDevice(m_device, nullptr);
}

void Device::setObjectName(VkObjectType type, uint64_t handle, std::string_view name) const {
  if (!m_instance.debugUtilsEnabled() || name.empty() || handle == 0) return;
  const std::string copy(name);  // NUL-terminated
  VkDebugUtilsObjectNameInfoEXT info =
      makeStruct<VkDebugUtilsObjectNameInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT);
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = copy.c_str();
  CAUSTICS_VK_CHECK(m_instance.debugUtils().setObjectName(m_device, &info));
}

void Device::waitIdle() const {
  CAUSTICS_VK_CHECK(vkDeviceWaitIdle(m_device));
}

std::string Device::report() const {
  const DeviceCapabilities& c = m_caps;
  const FeatureSupport& s = m_support;
  std::ostringstream o;
  auto yes = [](bool b) { return b ? "yes" : "no"; };
  o << "device " << c.physicalDeviceIndex << ": " << c.name << " (" << toString(c.type) << ")\n";
  o << "  driver: " << c.driverName << " " << c.driverInfo << ", Vulkan "
    << versionString(c.apiVersion) << "\n";
  o << "  required: Vulkan 1.3, " << joined(requiredDeviceExtensions(), ", ")
    << ", bufferDeviceAddress, descriptorIndexing, scalarBlockLayout, shaderInt64, "
       "synchronization2, dynamicRendering, maintenance4, timelineSemaphore: all present\n";
  o << "  optional: shaderBufferFloat32AtomicAdd (VK_EXT_shader_atomic_float): "
    << yes(c.bufferFloat32AtomicAdd)
    << (c.bufferFloat32AtomicAdd ? "" : " -> caustic accumulation uses fixed-point uint atomics")
    << "\n";
  o << "            shaderBufferInt64Atomics: " << yes(c.bufferInt64Atomics) << "\n";
  o << "            rayQuery: " << yes(s.rayQuery) << " (never used: ray-tracing pipelines only)\n";
  o << "  ray tracing: shaderGroupHandleSize " << c.shaderGroupHandleSize << ", handleAlignment "
    << c.shaderGroupHandleAlignment << ", baseAlignment " << c.shaderGroupBaseAlignment
    << ", maxShaderGroupStride " << c.maxShaderGroupStride << ", maxRayRecursionDepth "
    << c.maxRayRecursionDepth << ", maxRayHitAttributeSize " << c.maxRayHitAttributeSize
    << ", maxRayDispatchInvocationCount " << c.maxRayDispatchInvocationCount << "\n";
  o << "  acceleration structures: minScratchOffsetAlignment "
    << c.minAccelerationStructureScratchOffsetAlignment << ", maxInstanceCount "
    << c.maxInstanceCount << ", maxPrimitiveCount " << c.maxPrimitiveCount << ", maxGeometryCount "
    << c.maxGeometryCount << "\n";
  o << "  timestamps: period " << c.timestampPeriodNs << " ns, valid bits " << c.timestampValidBits
    << "\n";
  for (uint32_t h = 0; h < c.memory.memoryHeapCount; ++h) {
    const VkMemoryHeap& heap = c.memory.memoryHeaps[h];
    o << "  heap " << h << ": " << (heap.size >> 20) << " MiB"
      << ((heap.flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) ? " device-local" : "") << "\n";
  }
  for (uint32_t t = 0; t < c.memory.memoryTypeCount; ++t) {
    o << "  memory type " << t << ": heap " << c.memory.memoryTypes[t].heapIndex << ", "
      << memoryPropertyString(c.memory.memoryTypes[t].propertyFlags) << "\n";
  }
  return o.str();
}

}  // namespace caustics::vk
