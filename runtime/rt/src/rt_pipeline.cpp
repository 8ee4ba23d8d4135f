#include "caustics/rt/rt_pipeline.h"

#include <algorithm>
#include <string>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::rt {

RtPipeline::RtPipeline(vk::Pipeline pipeline, std::vector<SbtKind> groupKinds,
                       std::vector<uint8_t> handles, SbtProperties props)
    : m_pipeline(std::move(pipeline)),
      m_groupKinds(std::move(groupKinds)),
      m_handles(std::move(handles)),
      m_props(props) {}

namespace {
uint32_t countKind(const std::vector<SbtKind>& kinds, SbtKind kind) {
  return static_cast<uint32_t>(std::count(kinds.begin(), kinds.end(), kind));
}
}  // namespace

uint32_t RtPipeline::groupCount(SbtKind kind) const {
  return countKind(m_groupKinds, kind);
}

const uint8_t* RtPipeline::handle(SbtKind kind, uint32_t index) const {
  uint32_t seen = 0;
  for (size_t g = 0; g < m_groupKinds.size(); ++g) {
    if (m_groupKinds[g] != kind) continue;
    if (seen++ == index) return m_handles.data() + g * m_props.handleSize;
  }
  vk::fail("pipeline '" + m_pipeline.name() + "' has no " + toString(kind) + " group " +
           std::to_string(index));
}

uint32_t RtPipelineBuilder::addStage(VkShaderStageFlagBits stage, const vk::ShaderModule& module,
                                     const vk::SpecializationConstants* constants) {
  if (!module.handle()) vk::fail("RtPipelineBuilder: empty shader module");
  auto info = vk::makeStruct<VkPipelineShaderStageCreateInfo>(
      VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO);
  info.stage = stage;
  info.module = module.handle();
  info.pName = "main";
  info.pSpecializationInfo = constants ? constants->info() : nullptr;
  m_stages.push_back(info);
  return static_cast<uint32_t>(m_stages.size() - 1);
}

uint32_t RtPipelineBuilder::count(SbtKind kind) const {
  return countKind(m_groupKinds, kind);
}

namespace {
VkRayTracingShaderGroupCreateInfoKHR emptyGroup(VkRayTracingShaderGroupTypeKHR type) {
  auto g = vk::makeStruct<VkRayTracingShaderGroupCreateInfoKHR>(
      VK_STRUCTURE_TYPE_RAY_TRACING_SHADER_GROUP_CREATE_INFO_KHR);
  g.type = type;
  g.generalShader = VK_SHADER_UNUSED_KHR;
  g.closestHitShader = VK_SHADER_UNUSED_KHR;
  g.anyHitShader = VK_SHADER_UNUSED_KHR;
  g.intersectionShader = VK_SHADER_UNUSED_KHR;
  return g;
}
}  // namespace

uint32_t RtPipelineBuilder::addGroup(const VkRayTracingShaderGroupCreateInfoKHR& group,
                                     SbtKind kind) {
  const uint32_t index = count(kind);  // the group's index within its SBT region
  m_groups.push_back(group);
  m_groupKinds.push_back(kind);
  return index;
}

uint32_t RtPipelineBuilder::addGeneral(VkShaderStageFlagBits stage, SbtKind kind,
                                       const vk::ShaderModule& module,
                                       const vk::SpecializationConstants* constants) {
  auto g = emptyGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR);
  g.generalShader = addStage(stage, module, constants);
  return addGroup(g, kind);
}

uint32_t RtPipelineBuilder::addRaygen(const vk::ShaderModule& module,
                                      const vk::SpecializationConstants* constants) {
  return addGeneral(VK_SHADER_STAGE_RAYGEN_BIT_KHR, SbtKind::Raygen, module, constants);
}

uint32_t RtPipelineBuilder::addMiss(const vk::ShaderModule& module,
                                    const vk::SpecializationConstants* constants) {
  return addGeneral(VK_SHADER_STAGE_MISS_BIT_KHR, SbtKind::Miss, module, constants);
}

uint32_t RtPipelineBuilder::addCallable(const vk::ShaderModule& module,
                                        const vk::SpecializationConstants* constants) {
  return addGeneral(VK_SHADER_STAGE_CALLABLE_BIT_KHR, SbtKind::Callable, module, constants);
}

uint32_t RtPipelineBuilder::addHitGroup(VkRayTracingShaderGroupTypeKHR type,
                                        const vk::ShaderModule* intersection,
                                        const vk::ShaderModule* closestHit,
                                        const vk::ShaderModule* anyHit,
                                        const vk::SpecializationConstants* constants) {
  auto g = emptyGroup(type);
  if (intersection) {
    g.intersectionShader = addStage(VK_SHADER_STAGE_INTERSECTION_BIT_KHR, *intersection, constants);
  }
  if (closestHit)
    g.closestHitShader = addStage(VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, *closestHit, constants);
  if (anyHit) g.anyHitShader = addStage(VK_SHADER_STAGE_ANY_HIT_BIT_KHR, *anyHit, constants);
  return addGroup(g, SbtKind::Hit);
}

uint32_t RtPipelineBuilder::addTriangleHitGroup(const vk::ShaderModule* closestHit,
                                                const vk::ShaderModule* anyHit,
                                                const vk::SpecializationConstants* constants) {
  return addHitGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR, nullptr, closestHit,
                     anyHit, constants);
}

uint32_t RtPipelineBuilder::addProceduralHitGroup(const vk::ShaderModule& intersection,
                                                  const vk::ShaderModule* closestHit,
                                                  const vk::ShaderModule* anyHit,
                                                  const vk::SpecializationConstants* constants) {
  return addHitGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_PROCEDURAL_HIT_GROUP_KHR, &intersection,
                     closestHit, anyHit, constants);
}

RtPipeline RtPipelineBuilder::build(const vk::Device& device, const vk::PipelineLayout& layout,
                                    const std::string& name) const {
  if (count(SbtKind::Raygen) == 0) vk::fail("ray-tracing pipeline '" + name + "' has no raygen");
  vk::RayTracingPipelineDesc desc;
  desc.stages = m_stages;
  desc.groups = m_groups;
  desc.maxRecursionDepth = m_maxRecursion;
  vk::Pipeline pipeline = vk::createRayTracingPipeline(device, layout, desc, name);
  std::vector<uint8_t> handles =
      vk::getShaderGroupHandles(device, pipeline, 0, static_cast<uint32_t>(m_groups.size()));
  return RtPipeline(std::move(pipeline), m_groupKinds, std::move(handles), sbtProperties(device));
}

}  // namespace caustics::rt
