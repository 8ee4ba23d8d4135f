// caustic_trace pass and addCausticPasses (docs/runtime.md, "Caustic tracing").
#include <cstring>
#include <stdexcept>
#include <string>

#include "caustics/passes/caustic_passes.h"
#include "caustics/passes/photon_passes.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/transfer.h"

namespace caustics::passes {

PassIo CausticTracePass::io() const {
  PassIo io;
  io.inputs.push_back({res::kCamera, ResourceKind::Buffer, vk::state::kRayTracingRead, false});
  io.inputs.push_back({res::kPosition, ResourceKind::Image, vk::state::kRayTracingRead, false});
  for (uint32_t a = 0; a < m_state->arrays().size(); ++a) {
    for (const char* kind : {"lm_position", "lm_normal", "lm_material"}) {
      io.inputs.push_back(
          {lightMapName(kind, a), ResourceKind::Image, vk::state::kRayTracingRead, false});
    }
  }
  for (uint32_t a = 0; a < m_state->arrays().size(); ++a) {
    for (const char* kind : {kSegmentCounts, kSegments}) {
      io.outputs.push_back(
          {lightMapName(kind, a), ResourceKind::Buffer, vk::state::kRayTracingReadWrite, false});
    }
  }
  io.outputs.push_back(
      {res::kCausticsIllumination, ResourceKind::Buffer, vk::state::kRayTracingReadWrite, false});
  io.outputs.push_back(
      {kCausticStatsBuffer, ResourceKind::Buffer, vk::state::kRayTracingReadWrite, false});
  // Mixed caustics: the photon spheres (photon_passes.h) are tested and deposit into
  // caustics_mixed.
  for (const char* buffer : {kPhotonRecords, kPhotonSlots}) {
    io.inputs.push_back({buffer, ResourceKind::Buffer, vk::state::kRayTracingRead, true});
  }
  for (const char* buffer : {res::kCausticsMixed, kPhotonStats}) {
    io.outputs.push_back({buffer, ResourceKind::Buffer, vk::state::kRayTracingReadWrite, true});
  }
  return io;
}

void CausticTracePass::setScene(scene::GpuScene& scene, FrameResources& resources,
                                const FrameSettings&) {
  // The shared state was built by light_maps' setScene (it runs first). The camera and the
  // G-buffer are bound now: a descriptor set must not change while a command buffer uses it.
  m_device = &scene.device();
  m_ran = false;
  if (m_state->needed()) {
    m_state->bindFrame(resources.buffer(res::kCamera), resources.image(res::kPosition));
  }
}

bool CausticTracePass::enabled(const FrameContext& ctx) const {
  return ctx.settings.caustics && m_state->needed();
}

void CausticTracePass::execute(FrameContext& ctx) {
  const glm::vec2 res(float(ctx.settings.width), float(ctx.settings.height));
  if (ctx.camera.resolution != res) {
    throw std::runtime_error(
        "caustic_trace: camera resolution " + std::to_string(ctx.camera.resolution.x) + "x" +
        std::to_string(ctx.camera.resolution.y) + " differs from the frame size " +
        std::to_string(ctx.settings.width) + "x" + std::to_string(ctx.settings.height) +
        " the accumulation buffer was made for");
  }
  vk::Buffer& camera = ctx.resources.buffer(res::kCamera);
  vk::Image& position = ctx.resources.image(res::kPosition);
  if (!m_state->boundTo(camera, position)) {
    throw std::runtime_error("caustic_trace: '" + std::string(res::kCamera) + "' or '" +
                             res::kPosition +
                             "' was recreated after setScene(); call FrameGraph::setScene again");
  }

  // A fresh estimate every frame: clear the accumulation and the counters.
  for (vk::Buffer* b : {&m_state->accumulation(), &m_state->stats()}) {
    ctx.cmd.transition(*b, vk::state::kTransferDst);
    ctx.cmd.fillBuffer(*b, 0);
    ctx.cmd.transition(*b, vk::state::kRayTracingReadWrite);
  }
  bool dispatched = false;
  for (CausticState::MapArray& a : m_state->arrays()) {
    // Zero ray budget: dispatch nothing; the reference traces every view (docs/runtime.md,
    // "Reference": it must not trust the baker's flux estimate).
    if (!a.anyBudget && !ctx.settings.reference) continue;
    // The same-traversal candidate lists are per launch index, shared by the arrays' dispatches.
    if (dispatched) {
      ctx.cmd.memoryBarrier(vk::state::kRayTracingReadWrite, vk::state::kRayTracingReadWrite);
    }
    dispatched = true;
    ctx.cmd.bindPipeline(m_state->tracePipeline.pipeline());
    ctx.cmd.bindDescriptorSet(m_state->tracePipeline.pipeline(), 0, a.set);
    ctx.cmd.bindDescriptorSet(m_state->tracePipeline.pipeline(), shader::kPhotonSet,
                              m_state->photonSet);
    ctx.cmd.pushConstants(m_state->layout(), CausticState::kStages, m_state->push(a, ctx.settings));
    m_state->traceSbt.cmdTraceRays(ctx.cmd, a.resolution, a.resolution, a.layers);
  }
  m_ran = true;
}

std::map<std::string, double> CausticTracePass::stats() const {
  std::map<std::string, double> out;
  shader::CausticStats s{};
  if (m_ran && m_device) {
    const std::vector<std::byte> bytes = vk::readBuffer(*m_device, m_state->stats());
    std::memcpy(&s, bytes.data(), sizeof(s));
  }
  out["rays_traced"] = s.raysTraced;
  out["first_segment_rays"] = s.firstSegmentRays;  // = caustic_trace_only's rays
  out["deposits"] = s.deposits;
  out["saturated"] = s.saturated;
  out["invalid"] = s.invalid;
  out["visibility_rays"] = s.visibilityRays;  // reference mode's rays to the camera
  out["lights_traced"] = m_ran ? m_state->lightsTraced() : 0.0;
  out["lights_skipped"] =
      m_ran ? m_state->lightsSkipped() : m_state->lightsTraced() + m_state->lightsSkipped();
  return out;
}

void addCausticPasses(FrameGraph& graph) {
  addCausticPasses(graph, CausticOptions{});
}

void addCausticPasses(FrameGraph& graph, const CausticOptions& options) {
  auto state = std::make_shared<CausticState>(options);
  graph.add(std::make_unique<LightMapsPass>(state));
  // Mixed caustics: the inverse photon map, the host step, the sphere structures.
  auto photon = std::make_shared<PhotonState>(state);
  graph.add(std::make_unique<PhotonMapPass>(photon));
  graph.add(std::make_unique<PhotonSpheresPass>(photon));
  graph.add(std::make_unique<CausticTracePass>(state));
  graph.add(std::make_unique<CausticTraceOnlyPass>(state));  // enabled by traceOnlyBaseline only
}

std::vector<glm::vec3> decodeCaustics(std::span<const uint32_t> words, bool fixedPoint) {
  if (words.size() % shader::kCausticWordsPerPixel != 0) {
    throw std::invalid_argument("caustic accumulation: " + std::to_string(words.size()) +
                                " words is not a multiple of " +
                                std::to_string(shader::kCausticWordsPerPixel));
  }
  std::vector<glm::vec3> out(words.size() / shader::kCausticWordsPerPixel);
  for (size_t i = 0; i < out.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      out[i][c] = shader::decodeCausticWord(words[shader::kCausticWordsPerPixel * i + size_t(c)],
                                            fixedPoint);
    }
  }
  return out;
}

}  // namespace caustics::passes
