// Shader modules, pipeline layouts and pipelines (compute and ray tracing). The ray-tracing
// pipeline here is the raw creation call; rt/rt_pipeline.h assembles stages and groups and builds
// the shader binding table.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace caustics::vk {

class Device;

// Reads a SPIR-V file; throws VulkanError naming the file when it cannot be read, is empty, is not
// a multiple of 4 bytes or lacks the SPIR-V magic number.
std::vector<uint32_t> loadSpirv(const std::filesystem::path& path);

class ShaderModule {
 public:
  ShaderModule() = default;
  ShaderModule(const Device& device, std::span<const uint32_t> code, std::string name);
  static ShaderModule fromFile(const Device& device, const std::filesystem::path& path);
  ~ShaderModule();
  ShaderModule(ShaderModule&& other) noexcept;
  ShaderModule& operator=(ShaderModule&& other) noexcept;
  ShaderModule(const ShaderModule&) = delete;
  ShaderModule& operator=(const ShaderModule&) = delete;

  VkShaderModule handle() const { return m_module; }
  const std::string& name() const { return m_name; }

 private:
  const Device* m_device = nullptr;
  VkShaderModule m_module = VK_NULL_HANDLE;
  std::string m_name;
};

// Specialization constants by constant_id (the shader's header comment lists them).
class SpecializationConstants {
 public:
  SpecializationConstants& set(uint32_t id, uint32_t value);
  SpecializationConstants& set(uint32_t id, int32_t value);
  SpecializationConstants& set(uint32_t id, float value);
  // Valid while this object lives and is not modified.
  const VkSpecializationInfo* info() const;
  bool empty() const { return m_entries.empty(); }

 private:
  void setBytes(uint32_t id, const void* value);
  std::vector<VkSpecializationMapEntry> m_entries;
  std::vector<uint32_t> m_data;
  mutable VkSpecializationInfo m_info{};
};

class PipelineLayout {
 public:
  PipelineLayout() = default;
  PipelineLayout(const Device& device, std::span<const VkDescriptorSetLayout> setLayouts,
                 std::span<const VkPushConstantRange> pushConstants, std::string name);
  ~PipelineLayout();
  PipelineLayout(PipelineLayout&& other) noexcept;
  PipelineLayout& operator=(PipelineLayout&& other) noexcept;
  PipelineLayout(const PipelineLayout&) = delete;
  PipelineLayout& operator=(const PipelineLayout&) = delete;

  VkPipelineLayout handle() const { return m_layout; }
  const std::string& name() const { return m_name; }

 private:
  const Device* m_device = nullptr;
  VkPipelineLayout m_layout = VK_NULL_HANDLE;
  std::string m_name;
};

class Pipeline {
 public:
  Pipeline() = default;
  // Takes ownership of `pipeline`.
  Pipeline(const Device& device, VkPipeline pipeline, VkPipelineBindPoint bindPoint,
           const PipelineLayout& layout, std::string name);
  ~Pipeline();
  Pipeline(Pipeline&& other) noexcept;
  Pipeline& operator=(Pipeline&& other) noexcept;
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  VkPipeline handle() const { return m_pipeline; }
  VkPipelineBindPoint bindPoint() const { return m_bindPoint; }
  VkPipelineLayout layout() const { return m_layout; }
  const std::string& name() const { return m_name; }

 private:
  const Device* m_device = nullptr;
  VkPipeline m_pipeline = VK_NULL_HANDLE;
  VkPipelineBindPoint m_bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
  VkPipelineLayout m_layout = VK_NULL_HANDLE;
  std::string m_name;
};

Pipeline createComputePipeline(const Device& device, const PipelineLayout& layout,
                               const ShaderModule& module, std::string name,
                               const SpecializationConstants* constants = nullptr);

struct RayTracingPipelineDesc {
  std::vector<VkPipelineShaderStageCreateInfo> stages;
  std::vector<VkRayTracingShaderGroupCreateInfoKHR> groups;
  uint32_t maxRecursionDepth = 1;
};
// Checks maxRecursionDepth against the device limit (maxRayRecursionDepth).
Pipeline createRayTracingPipeline(const Device& device, const PipelineLayout& layout,
                                  const RayTracingPipelineDesc& desc, std::string name);
// shaderGroupHandleSize bytes per group, groups [first, first + count) in order.
std::vector<uint8_t> getShaderGroupHandles(const Device& device, const Pipeline& pipeline,
                                           uint32_t firstGroup, uint32_t groupCount);

}  // namespace caustics::vk
