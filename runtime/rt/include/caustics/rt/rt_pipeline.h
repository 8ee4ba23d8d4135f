// Ray-tracing pipeline builder: raygen / miss / hit groups (triangle and procedural) and callables.
//
//   RtPipelineBuilder b;
//   b.addRaygen(rgen);                                 // raygen group 0
//   b.addMiss(miss);                                   // miss group 0
//   b.addTriangleHitGroup(&chit);                      // hit group 0
//   b.addProceduralHitGroup(rint, &sphereChit);        // hit group 1 (intersection shader)
//   RtPipeline p = b.build(device, layout, "caustic trace");
//
// Group indices are per kind (raygen, miss, hit, callable), in the order added; they are what
// SbtRecord::group refers to. The photon-sphere test of the caustic pass is one procedural hit
// group: TLAS instances of sphere BLASes point their instanceShaderBindingTableRecordOffset at it,
// so spheres and triangles share one traversal (or sit in a second TLAS with the same SBT).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "caustics/rt/sbt.h"
#include "caustics/vk/pipeline.h"

namespace caustics::rt {

class RtPipeline {
 public:
  RtPipeline() = default;
  RtPipeline(vk::Pipeline pipeline, std::vector<SbtKind> groupKinds, std::vector<uint8_t> handles,
             SbtProperties props);

  const vk::Pipeline& pipeline() const { return m_pipeline; }
  uint32_t groupCount(SbtKind kind) const;
  // The handle of group `index` of `kind` (handleSize bytes).
  const uint8_t* handle(SbtKind kind, uint32_t index) const;
  const SbtProperties& sbtProperties() const { return m_props; }

 private:
  vk::Pipeline m_pipeline;
  std::vector<SbtKind> m_groupKinds;  // pipeline group order
  std::vector<uint8_t> m_handles;     // handleSize bytes per group, pipeline group order
  SbtProperties m_props;
};

class RtPipelineBuilder {
 public:
  uint32_t addRaygen(const vk::ShaderModule& module,
                     const vk::SpecializationConstants* constants = nullptr);
  uint32_t addMiss(const vk::ShaderModule& module,
                   const vk::SpecializationConstants* constants = nullptr);
  // Triangle hit group; either shader may be null (a null closest hit records nothing on hit).
  uint32_t addTriangleHitGroup(const vk::ShaderModule* closestHit,
                               const vk::ShaderModule* anyHit = nullptr,
                               const vk::SpecializationConstants* constants = nullptr);
  // Procedural (AABB) hit group: the intersection shader reports hits, the others are optional.
  uint32_t addProceduralHitGroup(const vk::ShaderModule& intersection,
                                 const vk::ShaderModule* closestHit,
                                 const vk::ShaderModule* anyHit = nullptr,
                                 const vk::SpecializationConstants* constants = nullptr);
  uint32_t addCallable(const vk::ShaderModule& module,
                       const vk::SpecializationConstants* constants = nullptr);
  // 1 = trace only from raygen (no recursive traceRayEXT in hit/miss shaders).
  void setMaxRecursionDepth(uint32_t depth) { m_maxRecursion = depth; }

  RtPipeline build(const vk::Device& device, const vk::PipelineLayout& layout,
                   const std::string& name) const;

 private:
  uint32_t addStage(VkShaderStageFlagBits stage, const vk::ShaderModule& module,
                    const vk::SpecializationConstants* constants);
  uint32_t count(SbtKind kind) const;
  uint32_t addGroup(const VkRayTracingShaderGroupCreateInfoKHR& group, SbtKind kind);
  uint32_t addGeneral(VkShaderStageFlagBits stage, SbtKind kind, const vk::ShaderModule& module,
                      const vk::SpecializationConstants* constants);
  uint32_t addHitGroup(VkRayTracingShaderGroupTypeKHR type, const vk::ShaderModule* intersection,
                       const vk::ShaderModule* closestHit, const vk::ShaderModule* anyHit,
                       const vk::SpecializationConstants* constants);
  std::vector<VkPipelineShaderStageCreateInfo> m_stages;
  std::vector<VkRayTracingShaderGroupCreateInfoKHR> m_groups;
  std::vector<SbtKind> m_groupKinds;
  uint32_t m_maxRecursion = 1;
};

}  // namespace caustics::rt
