#include "caustics/vk/pipeline.h"

#include <cstring>
#include <fstream>
#include <utility>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::vk {

namespace {
constexpr uint32_t kSpirvMagic = 0x07230203;
}

std::vector<uint32_t> loadSpirv(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) fail(path.string() + ": cannot open SPIR-V file (was the shader target built?)");
  const std::streamoff size = in.tellg();
  if (size <= 0) fail(path.string() + ": SPIR-V file is empty");
  if (size % 4 != 0) {
    fail(path.string() + ": SPIR-V size " + std::to_string(size) + " is not a multiple of 4");
  }
  std::vector<uint32_t> code(static_cast<size_t>(size) / 4);
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(code.data()), size)) {
    fail(path.string() + ": cannot read SPIR-V file");
  }
  if (code[0] != kSpirvMagic) {
    char buf[16];
    std::snprintf(buf, sizeof(buf), "0x%08x", code[0]);
    fail(path.string() + ": not SPIR-V (first word " + buf + ", expected 0x07230203)");
  }
  return code;
}

// --- ShaderModule ------------------------------------------------------------------------------

ShaderModule::ShaderModule(const Device& device, std::span<const uint32_t> code, std::string name)
    : m_device(&device), m_name(std::move(name)) {
  if (code.empty() || code[0] != kSpirvMagic) fail("shader '" + m_name + "': not SPIR-V");
  VkShaderModuleCreateInfo info =
      makeStruct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
  info.codeSize = code.size_bytes();
  info.pCode = code.data();
  CAUSTICS_VK_CHECK(vkCreateShaderModule(device.handle(), &info, nullptr, &m_module));
  device.setName(m_module, m_name);
}

ShaderModule ShaderModule::fromFile(const Device& device, const std::filesystem::path& path) {
  const std::vector<uint32_t> code = loadSpirv(path);
  return ShaderModule(device, code, path.filename().string());
}

ShaderModule::~ShaderModule() {
  if (m_module) vkDestroyShaderModule(m_device->handle(), m_module, nullptr);
}

ShaderModule::ShaderModule(ShaderModule&& other) noexcept {
  *this = std::move(other);
}

ShaderModule& ShaderModule::operator=(ShaderModule&& other) noexcept {
  if (this == &other) return *this;
  if (m_module) vkDestroyShaderModule(m_device->handle(), m_module, nullptr);
  m_device = other.m_device;
  m_module = std::exchange(other.m_module, VK_NULL_HANDLE);
  m_name = std::move(other.m_name);
  return *this;
}

// --- SpecializationConstants -------------------------------------------------------------------

void SpecializationConstants::setBytes(uint32_t id, const void* value) {
  uint32_t word;
  std::memcpy(&word, value, 4);
  for (auto& e : m_entries) {
    if (e.constantID == id) {
      m_data[e.offset / 4] = word;
      return;
    }
  }
  m_entries.push_back({id, static_cast<uint32_t>(m_data.size() * 4), 4});
  m_data.push_back(word);
}

SpecializationConstants& SpecializationConstants::set(uint32_t id, uint32_t value) {
  setBytes(id, &value);
  return *this;
}
SpecializationConstants& SpecializationConstants::set(uint32_t id, int32_t value) {
  setBytes(id, &value);
  return *this;
}
SpecializationConstants& SpecializationConstants::set(uint32_t id, float value) {
  setBytes(id, &value);
  return *this;
}

const VkSpecializationInfo* SpecializationConstants::info() const {
  if (m_entries.empty()) return nullptr;
  m_info.mapEntryCount = static_cast<uint32_t>(m_entries.size());
  m_info.pMapEntries = m_entries.data();
  m_info.dataSize = m_data.size() * 4;
  m_info.pData = m_data.data();
  return &m_info;
}

// --- PipelineLayout ----------------------------------------------------------------------------

PipelineLayout::PipelineLayout(const Device& device,
                               std::span<const VkDescriptorSetLayout> setLayouts,
                               std::span<const VkPushConstantRange> pushConstants, std::string name)
    : m_device(&device), m_name(std::move(name)) {
  for (const auto& range : pushConstants) {
    if (range.offset + range.size > device.caps().maxPushConstantsSize) {
      fail("pipeline layout '" + m_name + "': push constants end at byte " +
           std::to_string(range.offset + range.size) + ", beyond maxPushConstantsSize " +
           std::to_string(device.caps().maxPushConstantsSize));
    }
  }
  if (setLayouts.size() > device.caps().maxBoundDescriptorSets) {
    fail("pipeline layout '" + m_name + "': " + std::to_string(setLayouts.size()) +
         " descriptor sets, beyond maxBoundDescriptorSets " +
         std::to_string(device.caps().maxBoundDescriptorSets));
  }
  VkPipelineLayoutCreateInfo info =
      makeStruct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
  info.setLayoutCount = static_cast<uint32_t>(setLayouts.size());
  info.pSetLayouts = setLayouts.data();
  info.pushConstantRangeCount = static_cast<uint32_t>(pushConstants.size());
  info.pPushConstantRanges = pushConstants.data();
  CAUSTICS_VK_CHECK(vkCreatePipelineLayout(device.handle(), &info, nullptr, &m_layout));
  device.setName(m_layout, m_name);
}

PipelineLayout::~PipelineLayout() {
  if (m_layout) vkDestroyPipelineLayout(m_device->handle(), m_layout, nullptr);
}

PipelineLayout::PipelineLayout(PipelineLayout&& other) noexcept {
  *this = std::move(other);
}

PipelineLayout& PipelineLayout::operator=(PipelineLayout&& other) noexcept {
  if (this == &other) return *this;
  if (m_layout) vkDestroyPipelineLayout(m_device->handle(), m_layout, nullptr);
  m_device = other.m_device;
  m_layout = std::exchange(other.m_layout, VK_NULL_HANDLE);
  m_name = std::move(other.m_name);
  return *this;
}

// --- Pipeline ----------------------------------------------------------------------------------

Pipeline::Pipeline(const Device& device, VkPipeline pipeline, VkPipelineBindPoint bindPoint,
                   const PipelineLayout& layout, std::string name)
    : m_device(&device),
      m_pipeline(pipeline),
      m_bindPoint(bindPoint),
      m_layout(layout.handle()),
      m_name(std::move(name)) {
  device.setName(m_pipeline, m_name);
}

Pipeline::~Pipeline() {
  if (m_pipeline) vkDestroyPipeline(m_device->handle(), m_pipeline, nullptr);
}

Pipeline::Pipeline(Pipeline&& other) noexcept {
  *this = std::move(other);
}

Pipeline& Pipeline::operator=(Pipeline&& other) noexcept {
  if (this == &other) return *this;
  if (m_pipeline) vkDestroyPipeline(m_device->handle(), m_pipeline, nullptr);
  m_device = other.m_device;
  m_pipeline = std::exchange(other.m_pipeline, VK_NULL_HANDLE);
  m_bindPoint = other.m_bindPoint;
  m_layout = other.m_layout;
  m_name = std::move(other.m_name);
  return *this;
}

Pipeline createComputePipeline(const Device& device, const PipelineLayout& layout,
                               const ShaderModule& module, std::string name,
                               const SpecializationConstants* constants) {
  VkComputePipelineCreateInfo info =
      makeStruct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
  info.stage = makeStruct<VkPipelineShaderStageCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module.handle();
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = constants ? constants->info() : nullptr;
  info.layout = layout.handle();
  VkPipeline pipeline = VK_NULL_HANDLE;
  CAUSTICS_VK_CHECK(
      vkCreateComputePipelines(device.handle(), VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  return Pipeline(device, pipeline, VK_PIPELINE_BIND_POINT_COMPUTE, layout, std::move(name));
}

Pipeline createRayTracingPipeline(const Device& device, const PipelineLayout& layout,
                                  const RayTracingPipelineDesc& desc, std::string name) {
  if (desc.maxRecursionDepth > device.caps().maxRayRecursionDepth) {
    fail("ray-tracing pipeline '" + name + "': maxRecursionDepth " +
         std::to_string(desc.maxRecursionDepth) + " exceeds the device's maxRayRecursionDepth " +
         std::to_string(device.caps().maxRayRecursionDepth));
  }
  if (desc.stages.empty() || desc.groups.empty()) {
    fail("ray-tracing pipeline '" + name + "' has no stages or no groups");
  }
  VkRayTracingPipelineCreateInfoKHR info = makeStruct<VkRayTracingPipelineCreateInfoKHR>(
      VK_STRUCTURE_TYPE_RAY_TRACING_PIPELINE_CREATE_INFO_KHR);
  info.stageCount = static_cast<uint32_t>(desc.stages.size());
  info.pStages = desc.stages.data();
  info.groupCount = static_cast<uint32_t>(desc.groups.size());
  info.pGroups = desc.groups.data();
  info.maxPipelineRayRecursionDepth = desc.maxRecursionDepth;
  info.layout = layout.handle();
  VkPipeline pipeline = VK_NULL_HANDLE;
  CAUSTICS_VK_CHECK(device.fn().createRayTracingPipelines(
      device.handle(), VK_NULL_HANDLE, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  return Pipeline(device, pipeline, VK_PIPELINE_BIND_POINT_RAY_TRACING_KHR, layout,
                  std::move(name));
}

std::vector<uint8_t> getShaderGroupHandles(const Device& device, const Pipeline& pipeline,
                                           uint32_t firstGroup, uint32_t groupCount) {
  std::vector<uint8_t> handles(size_t(groupCount) * device.caps().shaderGroupHandleSize);
  CAUSTICS_VK_CHECK(device.fn().getRayTracingShaderGroupHandles(
      device.handle(), pipeline.handle(), firstGroup, groupCount, handles.size(), handles.data()));
  return handles;
}

}  // namespace caustics::vk
