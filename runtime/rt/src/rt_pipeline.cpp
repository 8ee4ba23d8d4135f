#include "caustics/rt/rt_pipeline.h"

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

uint32_t RtPipeline::groupCount(SbtKind kind) const {
  uint32_t n = 0;
  for (SbtKind k : m_groupKinds)
    n += k == kind ? 1 : 0;
  return n;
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
  uint32_t n = 0;
  for (SbtKind k : m_groupKinds)
    n += k == kind ? 1 : 0;
  return n;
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

uint32_t RtPipelineBuilder::addRaygen(const vk::ShaderModule& module,
                                      const vk::SpecializationConstants* constants) {
  auto g = emptyGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR);
  g.generalShader = addStage(VK_SHADER_STAGE_RAYGEN_BIT_KHR, module, constants);
  const uint32_t index = count(SbtKind::Raygen);
  m_groups.push_back(g);
  m_groupKinds.push_back(SbtKind::Raygen);
  return index;
}

uint32_t RtPipelineBuilder::addMiss(const vk::ShaderModule& module,
                                    const vk::SpecializationConstants* constants) {
  auto g = emptyGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR);
  g.generalShader = addStage(VK_SHADER_STAGE_MISS_BIT_KHR, module, constants);
  const uint32_t index = count(SbtKind::Miss);
  m_groups.push_back(g);
  m_groupKinds.push_back(SbtKind::Miss);
  return index;
}

uint32_t RtPipelineBuilder::addCallable(const vk::ShaderModule& module,
                                        const vk::SpecializationConstants* constants) {
  auto g = emptyGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_GENERAL_KHR);
  g.generalShader = addStage(VK_SHADER_STAGE_CALLABLE_BIT_KHR, module, constants);
  const uint32_t index = count(SbtKind::Callable);
  m_groups.push_back(g);
  m_groupKinds.push_back(SbtKind::Callable);
  return index;
}

uint32_t RtPipelineBuilder::addTriangleHitGroup(const vk::ShaderModule* closestHit,
                                                const vk::ShaderModule* anyHit,
                                                const vk::SpecializationConstants* constants) {
  auto g = emptyGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_TRIANGLES_HIT_GROUP_KHR);
  if (closestHit)
    g.closestHitShader = addStage(VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, *closestHit, constants);
  if (anyHit) g.anyHitShader = addStage(VK_SHADER_STAGE_ANY_HIT_BIT_KHR, *anyHit, constants);
  const uint32_t index = count(SbtKind::Hit);
  m_groups.push_back(g);
  m_groupKinds.push_back(SbtKind::Hit);
  return index;
}

uint32_t RtPipelineBuilder::addProceduralHitGroup(const vk::ShaderModule& intersection,
                                                  const vk::ShaderModule* closestHit,
                                                  const vk::ShaderModule* anyHit,
                                                  const vk::SpecializationConstants* constants) {
  auto g = emptyGroup(VK_RAY_TRACING_SHADER_GROUP_TYPE_PROCEDURAL_HIT_GROUP_KHR);
  g.intersectionShader = addStage(VK_SHADER_STAGE_INTERSECTION_BIT_KHR, intersection, constants);
  if (closestHit)
    g.closestHitShader = addStage(VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR, *closestHit, constants);
  if (anyHit) g.anyHitShader = addStage(VK_SHADER_STAGE_ANY_HIT_BIT_KHR, *anyHit, constants);
  const uint32_t index = count(SbtKind::Hit);
  m_groups.push_back(g);
  m_groupKinds.push_back(SbtKind::Hit);
  return index;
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
