// caustic_trace_only: the trace-only baseline of caustic_trace (caustic_passes.h; issue 3 §7).
#include <cstring>
#include <string>

#include "caustics/passes/caustic_passes.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/transfer.h"

namespace caustics::passes {

PassIo CausticTraceOnlyPass::io() const {
  PassIo io;
  for (uint32_t a = 0; a < m_state->arrays().size(); ++a) {
    for (const char* kind : {"lm_position", "lm_material"}) {
      io.inputs.push_back(
          {lightMapName(kind, a), ResourceKind::Image, vk::state::kRayTracingRead, false});
    }
  }
  // The segments caustic_trace logged this frame (shared/caustics.h).
  for (uint32_t a = 0; a < m_state->arrays().size(); ++a) {
    for (const char* kind : {kSegmentCounts, kSegments}) {
      io.inputs.push_back(
          {lightMapName(kind, a), ResourceKind::Buffer, vk::state::kRayTracingRead, false});
    }
  }
  // caustic_trace cleared the counters this frame; this pass adds traceOnlyRays.
  io.outputs.push_back(
      {kCausticStatsBuffer, ResourceKind::Buffer, vk::state::kRayTracingReadWrite, false});
  return io;
}

void CausticTraceOnlyPass::setScene(scene::GpuScene& scene, FrameResources&,
                                    const FrameSettings& settings) {
  // Runs after light_maps' setScene, which built the shared state and pipeline layout.
  m_device = &scene.device();
  m_ran = false;
  m_built = false;
  if (!settings.traceOnlyBaseline || !m_state->needed()) return;
  vk::Device& device = scene.device();
  const CausticOptions& o = m_state->options();
  const std::filesystem::path dir =
      (o.spirvDir.empty() ? defaultSpirvDir() : o.spirvDir) / "passes";
  const auto gen = vk::ShaderModule::fromFile(device, dir / "caustic_trace_only.rgen.spv");
  const auto miss = vk::ShaderModule::fromFile(device, dir / "caustic_trace_only.rmiss.spv");
  const auto chit = vk::ShaderModule::fromFile(device, dir / "caustic_trace_only.rchit.spv");
  // MASK / BLEND geometries (non-opaque) run the alpha test (common/alpha_test.glsl).
  const auto alphaTest = vk::ShaderModule::fromFile(device, dir / "caustic_alpha_test.rahit.spv");
  rt::RtPipelineBuilder b;
  b.addRaygen(gen);
  b.addMiss(miss);
  b.addTriangleHitGroup(&chit, &alphaTest);  // hit group 0, as caustic_trace's scene triangles
  b.setMaxRecursionDepth(1);
  m_pipeline = b.build(device, m_state->layout(), "caustic_trace_only");
  m_sbt = rt::ShaderBindingTable(device, m_pipeline, rt::SbtRecords::onePerGroup(m_pipeline),
                                 "caustic_trace_only");
  m_built = true;
}

bool CausticTraceOnlyPass::enabled(const FrameContext& ctx) const {
  return ctx.settings.caustics && ctx.settings.traceOnlyBaseline && m_built && m_state->needed();
}

void CausticTraceOnlyPass::execute(FrameContext& ctx) {
  for (CausticState::MapArray& a : m_state->arrays()) {
    // As caustic_trace: zero ray budget dispatches nothing (the reference traces every view).
    if (!a.anyBudget && !ctx.settings.reference) continue;
    ctx.cmd.bindPipeline(m_pipeline.pipeline());
    ctx.cmd.bindDescriptorSet(m_pipeline.pipeline(), 0, a.set);
    ctx.cmd.pushConstants(m_state->layout(), CausticState::kStages, m_state->push(a, ctx.settings));
    m_sbt.cmdTraceRays(ctx.cmd, a.resolution, a.resolution, a.layers);
  }
  m_ran = true;
}

std::map<std::string, double> CausticTraceOnlyPass::stats() const {
  shader::CausticStats s{};
  if (m_ran && m_device) {
    const std::vector<std::byte> bytes = vk::readBuffer(*m_device, m_state->stats());
    std::memcpy(&s, bytes.data(), sizeof(s));
  }
  return {{"trace_only_rays", double(s.traceOnlyRays)}};
}

}  // namespace caustics::passes
