// The caustic denoiser (issue 6; docs/runtime.md, "Denoising"): denoise_temporal (reprojected
// temporal accumulation with disocclusion tests and history clamping) then denoise_atrous
// (edge-aware a-trous wavelet filter, SVGF), each timed as its own pass. Run after the caustic
// passes and before composite when FrameSettings::denoise is set and the caustic passes ran.
//
// Inputs: the caustic buffers (res::kCausticsIllumination, optional res::kCausticsMixed),
// gbuffer.position, gbuffer.normal, gbuffer.motion. Outputs: res::kCausticsIlluminationDenoised
// and res::kCausticsMixedDenoised (RGBA32F: rgb radiance, a = variance of the mean); only layers
// whose buffer exists are denoised. The passes own the history (colour + length, luminance
// moments, last frame's position and normal), ping-ponged.
#pragma once

#include <array>
#include <memory>

#include "caustics/passes/pass.h"
#include "caustics/vk/descriptors.h"
#include "caustics/vk/pipeline.h"

namespace caustics::passes {

// What the two passes share: the images, pipelines and the history bookkeeping.
struct DenoiseState {
  // illumination, mixed (caustic words), shading's Monte Carlo part (direct_sampled: float words)
  static constexpr int kLayers = 3;
  bool fixedPoint = false;      // encoding of the caustic words (shared/caustics.h)
  bool active = false;          // set by the renderer: the denoiser runs this frame
  bool causticsActive = false;  // the caustic passes ran: their layers are denoised too
  // The scene has a Monte Carlo light (GpuScene::hasSampledLight): direct_sampled is denoised.
  // Without one it is 0 everywhere, and its temporal pass and a-trous dispatches are skipped.
  bool sampledActive = true;
  bool resetPending = true;  // the next frame ignores the history
  // The layers' pair buffers hold finite values (zeros at first) and their a-trous tile flags
  // say what the images hold (all set at first: every tile stale).
  bool buffersCleared = false;
  uint32_t parity = 0;       // history images [parity] are this frame's
  uint32_t guideParity = 0;  // the guide the temporal pass wrote this frame
  uint32_t width = 0, height = 0;
  std::array<bool, kLayers> present{};
  struct Layer {
    // history: (rgb, length), (E[l], E[l^2], E[N], E[min(N, 1)]; shading's: E[x^2] for E[N])
    vk::Image color[2], moments[2];
    vk::Image temporal;  // the temporal result (rgb, variance): the a-trous input
    vk::Image weights;   // an iteration's normalisation W_p (denoise_weights)
    // An iteration's pair weights w(p, p + d step), kDenoisePairWords uints a pixel (two unorm16
    // each, denoise_pairs); zeroed once (buffersCleared), since a tile skip leaves stale ones.
    vk::Buffer pairs;
    // Tile activity (shared/denoise.h kDenoiseTile) of temporal, scratch[0], scratch[1], output.
    vk::Buffer tiles[4];
    // An iteration's tile lists and their dispatch arguments (denoise_tile_lists; the tile skip).
    vk::Buffer tileLists;
    vk::Image scratch[2];  // a-trous ping-pong
    vk::Image output;      // registered as the layer's .denoised resource
    // The a-trous chain: its input, the ping-pong, its output (tiles[] in the same order).
    std::array<vk::Image*, 4> chain() { return {&temporal, &scratch[0], &scratch[1], &output}; }
    VkDescriptorSet temporalSets[2] = {};
    // [guide parity][(src, dst) pair, atrousSetIndex()]: the sets read this frame's guide
    VkDescriptorSet atrousSets[2][6] = {};
  };
  std::array<Layer, kLayers> layers;
  // The guide (shared/denoise.h): [parity] is this frame's (denoise_temporal writes it), the other
  // last frame's (its history taps read it).
  vk::Image guide[2];
  vk::Sampler nearest;
  vk::DescriptorSetLayout temporalSetLayout, atrousSetLayout;
  vk::DescriptorPool pool;
  vk::PipelineLayout temporalLayout, atrousLayout;
  vk::Pipeline temporalPipeline;
  // [0]: the 3x3 kernel, [1]: the 5x5 (kDenoiseAtrousRadiusConstantId 1, 2)
  vk::Pipeline tileListsPipeline[2], pairsPipeline[2], weightsPipeline[2], atrousPipeline[2];
  uint32_t historyResets = 0;  // frames that started without history
};

// The a-trous descriptor set reading `src` and writing `dst`, images numbered temporal 0,
// scratch 1 and 2, output 3; the pairs an iteration chain uses (0->1, 1->2, 2->1, 0/1/2->3).
int atrousSetIndex(int src, int dst);
// The image (0 temporal, 1, 2 scratch, 3 output) iteration i of n writes (n >= 1): scratch
// images alternate, the last iteration writes the output.
int atrousTarget(uint32_t iteration, uint32_t iterations);

class DenoiseTemporalPass : public Pass {
 public:
  explicit DenoiseTemporalPass(std::shared_ptr<DenoiseState> state) : m_state(std::move(state)) {}
  std::string_view name() const override { return "denoise_temporal"; }
  PassIo io() const override;
  void setScene(scene::GpuScene& scene, FrameResources& resources,
                const FrameSettings& settings) override;
  bool enabled(const FrameContext& ctx) const override;
  void execute(FrameContext& ctx) override;
  std::map<std::string, double> stats() const override;

 private:
  std::shared_ptr<DenoiseState> m_state;
};

class DenoiseAtrousPass : public Pass {
 public:
  explicit DenoiseAtrousPass(std::shared_ptr<DenoiseState> state) : m_state(std::move(state)) {}
  std::string_view name() const override { return "denoise_atrous"; }
  PassIo io() const override;
  void setScene(scene::GpuScene&, FrameResources&, const FrameSettings&) override {}
  bool enabled(const FrameContext& ctx) const override;
  void execute(FrameContext& ctx) override;

 private:
  std::shared_ptr<DenoiseState> m_state;
};

// Adds denoise_temporal and denoise_atrous; returns their shared state (Renderer toggles
// active / resetPending on it). Settings are checked in setScene (maxHistory >= 1,
// atrousIterations <= 8, atrousWideIterations <= 8, sigmas > 0, clampSigma >= 0).
std::shared_ptr<DenoiseState> addDenoisePasses(FrameGraph& graph, bool causticsFixedPoint);

}  // namespace caustics::passes
