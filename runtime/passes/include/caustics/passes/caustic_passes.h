// The caustic passes (issue 3 d/e): light_maps then caustic_trace (docs/runtime.md, "Caustic
// tracing"). Both are skipped (enabled() false) when the scene has no specular material, no light
// view, or FrameSettings::caustics is false; a view with zero ray budget dispatches nothing.
//
// Outputs: `caustics_illumination` (and a zero `caustics_mixed`, same layout, for the photon-sphere
// pass to come): per pixel RGB radiance, cleared and re-estimated every frame
// (shaders/shared/caustics.h). Stats of caustic_trace: rays_traced, lights_traced,
// lights_skipped, first_segment_rays (plus deposits, saturated, invalid).
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "caustics/passes/light_maps.h"

namespace caustics::passes {

class CausticTracePass : public Pass {
 public:
  explicit CausticTracePass(std::shared_ptr<CausticState> state) : m_state(std::move(state)) {}
  std::string_view name() const override { return "caustic_trace"; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  bool enabled(const FrameContext& ctx) const override;
  void execute(FrameContext& ctx) override;
  std::map<std::string, double> stats() const override;

 private:
  std::shared_ptr<CausticState> m_state;
  vk::Device* m_device = nullptr;
  bool m_ran = false;
};

// caustic_trace_only: the trace-only baseline (issue 3 §7), run after caustic_trace only when
// FrameSettings::traceOnlyBaseline is set (its pipeline is built only then). It traces exactly
// caustic_trace's first-segment rays with a t-only payload and no shading or deposit
// (shaders/passes/caustic_trace_only.rgen.glsl); its own timer scope, same frame, same TLAS.
// Stats: trace_only_rays (CausticStats::traceOnlyRays; equals caustic_trace's
// first_segment_rays: both generate them with shaders/passes/caustic_texel_rays.glsl).
class CausticTraceOnlyPass : public Pass {
 public:
  explicit CausticTraceOnlyPass(std::shared_ptr<CausticState> state) : m_state(std::move(state)) {}
  std::string_view name() const override { return "caustic_trace_only"; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  bool enabled(const FrameContext& ctx) const override;
  void execute(FrameContext& ctx) override;
  std::map<std::string, double> stats() const override;

 private:
  std::shared_ptr<CausticState> m_state;
  vk::Device* m_device = nullptr;
  rt::RtPipeline m_pipeline;
  rt::ShaderBindingTable m_sbt;
  bool m_built = false;
  bool m_ran = false;
};

void addCausticPasses(FrameGraph& graph);
void addCausticPasses(FrameGraph& graph, const CausticOptions& options);

// Decodes an accumulation buffer read back from the GPU (kCausticWordsPerPixel words per pixel).
std::vector<glm::vec3> decodeCaustics(std::span<const uint32_t> words, bool fixedPoint);

}  // namespace caustics::passes
