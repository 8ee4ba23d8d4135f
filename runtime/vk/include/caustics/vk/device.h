// The logical device: physical-device selection, feature checks, one universal queue, the memory
// allocator, command submission and debug names.
//
// Selection: among the devices that meet every requirement, a discrete GPU first, then integrated,
// virtual, CPU (lavapipe); DeviceDesc::deviceIndex (an index into vkEnumeratePhysicalDevices)
// overrides the choice. A device that misses a requirement is refused with the exact feature or
// extension it lacks (missingRequirements below). Ray tracing means ray-tracing PIPELINES: ray
// queries are never required nor enabled (the target GPU does not support them).
#pragma once

#include <vulkan/vulkan.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "caustics/vk/check.h"
#include "caustics/vk/instance.h"

namespace caustics::vk {

class CommandBuffer;
class MemoryAllocator;
class Submission;

// What a physical device offers, as plain values: missingRequirements() is a pure function of it
// (tested without a GPU).
struct FeatureSupport {
  uint32_t apiVersion = 0;
  std::vector<std::string> extensions;
  bool universalQueue = false;  // a queue family with graphics + compute
  // Required.
  bool shaderInt64 = false;
  bool bufferDeviceAddress = false;
  bool descriptorIndexing = false;
  bool runtimeDescriptorArray = false;
  bool descriptorBindingPartiallyBound = false;
  bool descriptorBindingVariableDescriptorCount = false;
  bool shaderSampledImageArrayNonUniformIndexing = false;
  bool shaderStorageBufferArrayNonUniformIndexing = false;
  bool scalarBlockLayout = false;
  bool timelineSemaphore = false;
  bool synchronization2 = false;
  bool dynamicRendering = false;
  bool maintenance4 = false;  // SPIR-V 1.6 (--target-env vulkan1.3) declares LocalSizeId
  bool accelerationStructure = false;
  bool rayTracingPipeline = false;
  // Optional, with fallbacks.
  bool shaderBufferFloat32AtomicAdd = false;  // else: fixed-point uint atomics
  bool shaderBufferInt64Atomics = false;
  bool samplerAnisotropy = false;
  // rg32f storage images in shaders (the ray-traced G-buffer writes gbuffer.motion).
  bool shaderStorageImageExtendedFormats = false;
  bool rayQuery = false;  // reported only; never enabled or used
};

// Device extensions every device must have.
const std::vector<std::string>& requiredDeviceExtensions();

// Each unmet requirement as "VK_KHR_ray_tracing_pipeline (device extension)" or
// "VkPhysicalDeviceVulkan12Features::scalarBlockLayout"; empty when the device qualifies.
// `extraExtensions` are the caller's additional required extensions.
std::vector<std::string> missingRequirements(const FeatureSupport& support,
                                             const std::vector<std::string>& extraExtensions = {});

// Queried once at creation; what later code needs about the device.
struct DeviceCapabilities {
  std::string name;
  std::string driverName;
  std::string driverInfo;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  uint32_t apiVersion = 0;
  uint32_t vendorId = 0;
  uint32_t deviceId = 0;
  uint32_t physicalDeviceIndex = 0;

  // Optional features actually enabled.
  bool bufferFloat32AtomicAdd = false;  // VK_EXT_shader_atomic_float shaderBufferFloat32AtomicAdd
  bool bufferInt64Atomics = false;
  bool samplerAnisotropy = false;
  bool storageImageExtendedFormats = false;  // shaderStorageImageExtendedFormats
  bool rayQuerySupported = false;            // informational

  // VkPhysicalDeviceRayTracingPipelinePropertiesKHR
  uint32_t shaderGroupHandleSize = 0;
  uint32_t shaderGroupHandleAlignment = 0;
  uint32_t shaderGroupBaseAlignment = 0;
  uint32_t maxShaderGroupStride = 0;
  uint32_t maxRayRecursionDepth = 0;
  uint32_t maxRayDispatchInvocationCount = 0;
  uint32_t maxRayHitAttributeSize = 0;
  // VkPhysicalDeviceAccelerationStructurePropertiesKHR
  uint32_t minAccelerationStructureScratchOffsetAlignment = 0;
  uint64_t maxInstanceCount = 0;
  uint64_t maxPrimitiveCount = 0;
  uint64_t maxGeometryCount = 0;

  // Limits.
  float timestampPeriodNs = 0.0f;   // nanoseconds per timestamp tick
  uint32_t timestampValidBits = 0;  // of the queue family in use; 0: no timestamps
  VkDeviceSize nonCoherentAtomSize = 1;
  VkDeviceSize minStorageBufferOffsetAlignment = 1;
  VkDeviceSize minUniformBufferOffsetAlignment = 1;
  VkDeviceSize bufferImageGranularity = 1;
  uint32_t maxStorageBufferRange = 0;
  uint32_t maxPushConstantsSize = 0;
  uint32_t maxBoundDescriptorSets = 0;
  uint32_t maxMemoryAllocationCount = 0;
  uint32_t maxComputeWorkGroupInvocations = 0;
  float maxSamplerAnisotropy = 1.0f;
  VkPhysicalDeviceMemoryProperties memory{};
};

const char* toString(VkPhysicalDeviceType type);

struct DeviceDesc {
  // Index into vkEnumeratePhysicalDevices; -1 picks automatically (discrete GPU first).
  int deviceIndex = -1;
  // Extra required device extensions (e.g. VK_KHR_swapchain for a viewer).
  std::vector<std::string> extensions;
  // Opt-in (the viewer): the universal queue must also present to this surface; devices whose
  // graphics + compute family cannot are refused, naming it. VK_NULL_HANDLE: no presentation.
  VkSurfaceKHR presentSurface = VK_NULL_HANDLE;
  // Prints "caustics: device 0 'NAME' (discrete GPU), driver ..." to stderr.
  bool printSelection = true;
  // A submission that takes longer is reported as a hang (VulkanError VK_TIMEOUT). Generous by
  // default: lavapipe runs ray tracing on the CPU.
  std::chrono::milliseconds fenceTimeout{std::chrono::minutes(5)};
  // Memory blocks the allocator reserves per memory type (smaller heaps get heap/8).
  VkDeviceSize memoryBlockSize = VkDeviceSize(64) << 20;
};

// Entry points of device extensions (the loader exports only core functions).
struct DeviceFunctions {
  PFN_vkCreateAccelerationStructureKHR createAccelerationStructure = nullptr;
  PFN_vkDestroyAccelerationStructureKHR destroyAccelerationStructure = nullptr;
  PFN_vkGetAccelerationStructureBuildSizesKHR getAccelerationStructureBuildSizes = nullptr;
  PFN_vkGetAccelerationStructureDeviceAddressKHR getAccelerationStructureDeviceAddress = nullptr;
  PFN_vkCmdBuildAccelerationStructuresKHR cmdBuildAccelerationStructures = nullptr;
  PFN_vkCmdCopyAccelerationStructureKHR cmdCopyAccelerationStructure = nullptr;
  PFN_vkCmdWriteAccelerationStructuresPropertiesKHR cmdWriteAccelerationStructuresProperties =
      nullptr;
  PFN_vkCreateRayTracingPipelinesKHR createRayTracingPipelines = nullptr;
  PFN_vkGetRayTracingShaderGroupHandlesKHR getRayTracingShaderGroupHandles = nullptr;
  PFN_vkCmdTraceRaysKHR cmdTraceRays = nullptr;
};

// VkObjectType of a handle type, for debug names.
template <class T>
struct ObjectType;
#define CAUSTICS_OBJECT_TYPE(Handle, Enum)      \
  template <>                                   \
  struct ObjectType<Handle> {                   \
    static constexpr VkObjectType value = Enum; \
  };
CAUSTICS_OBJECT_TYPE(VkBuffer, VK_OBJECT_TYPE_BUFFER)
CAUSTICS_OBJECT_TYPE(VkImage, VK_OBJECT_TYPE_IMAGE)
CAUSTICS_OBJECT_TYPE(VkImageView, VK_OBJECT_TYPE_IMAGE_VIEW)
CAUSTICS_OBJECT_TYPE(VkSampler, VK_OBJECT_TYPE_SAMPLER)
CAUSTICS_OBJECT_TYPE(VkDeviceMemory, VK_OBJECT_TYPE_DEVICE_MEMORY)
CAUSTICS_OBJECT_TYPE(VkCommandBuffer, VK_OBJECT_TYPE_COMMAND_BUFFER)
CAUSTICS_OBJECT_TYPE(VkQueryPool, VK_OBJECT_TYPE_QUERY_POOL)
CAUSTICS_OBJECT_TYPE(VkShaderModule, VK_OBJECT_TYPE_SHADER_MODULE)
CAUSTICS_OBJECT_TYPE(VkPipeline, VK_OBJECT_TYPE_PIPELINE)
CAUSTICS_OBJECT_TYPE(VkPipelineLayout, VK_OBJECT_TYPE_PIPELINE_LAYOUT)
CAUSTICS_OBJECT_TYPE(VkDescriptorSetLayout, VK_OBJECT_TYPE_DESCRIPTOR_SET_LAYOUT)
CAUSTICS_OBJECT_TYPE(VkDescriptorPool, VK_OBJECT_TYPE_DESCRIPTOR_POOL)
CAUSTICS_OBJECT_TYPE(VkDescriptorSet, VK_OBJECT_TYPE_DESCRIPTOR_SET)
CAUSTICS_OBJECT_TYPE(VkFence, VK_OBJECT_TYPE_FENCE)
CAUSTICS_OBJECT_TYPE(VkSemaphore, VK_OBJECT_TYPE_SEMAPHORE)
CAUSTICS_OBJECT_TYPE(VkAccelerationStructureKHR, VK_OBJECT_TYPE_ACCELERATION_STRUCTURE_KHR)
#undef CAUSTICS_OBJECT_TYPE

class Device {
 public:
  Device(Instance& instance, const DeviceDesc& desc = {});
  ~Device();
  Device(const Device&) = delete;
  Device& operator=(const Device&) = delete;

  Instance& instance() const { return m_instance; }
  VkDevice handle() const { return m_device; }
  VkPhysicalDevice physical() const { return m_physical; }
  VkQueue queue() const { return m_queue; }
  uint32_t queueFamily() const { return m_queueFamily; }
  const DeviceCapabilities& caps() const { return m_caps; }
  const FeatureSupport& support() const { return m_support; }
  const DeviceFunctions& fn() const { return m_fn; }
  MemoryAllocator& allocator() const { return *m_allocator; }
  std::chrono::milliseconds fenceTimeout() const { return m_fenceTimeout; }

  // A multi-line human-readable summary: device, driver, features (required and optional),
  // ray-tracing and acceleration-structure properties, memory heaps.
  std::string report() const;

  // Debug names (no-ops without VK_EXT_debug_utils).
  void setObjectName(VkObjectType type, uint64_t handle, std::string_view name) const;
  template <class T>
  void setName(T handle, std::string_view name) const {
    setObjectName(ObjectType<T>::value, reinterpret_cast<uint64_t>(handle), name);
  }

  // Command submission on the device's queue. Recording from several threads needs one pool per
  // thread, which this foundation does not have yet: beginCommands/submit are internally
  // synchronized, recording is not shared.
  CommandBuffer beginCommands(std::string_view name = {});
  Submission submit(CommandBuffer&& commands);
  // Records with `record`, submits, and waits for completion (uploads, AS builds, tests).
  void submitOnce(const std::function<void(CommandBuffer&)>& record, std::string_view name = {});
  void waitIdle() const;
  // vkQueuePresentKHR on the device's queue, serialized with submit() (queue access must be
  // externally synchronized). Returns the result; callers handle OUT_OF_DATE / SUBOPTIMAL.
  VkResult present(const VkPresentInfoKHR& info);

  // Internal (CommandBuffer/Submission).
  void freeCommandBuffer(VkCommandBuffer cmd);

 private:
  Instance& m_instance;
  VkPhysicalDevice m_physical = VK_NULL_HANDLE;
  VkDevice m_device = VK_NULL_HANDLE;
  VkQueue m_queue = VK_NULL_HANDLE;
  uint32_t m_queueFamily = 0;
  DeviceCapabilities m_caps;
  FeatureSupport m_support;
  DeviceFunctions m_fn;
  std::unique_ptr<MemoryAllocator> m_allocator;
  std::chrono::milliseconds m_fenceTimeout;

  std::mutex m_poolMutex;  // guards m_commandPool and m_queue submissions
  VkCommandPool m_commandPool = VK_NULL_HANDLE;
};

}  // namespace caustics::vk
