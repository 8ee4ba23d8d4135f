#include "caustics/passes/denoise_pass.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "caustics/passes/scene_set.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "shared/caustics.h"
#include "shared/denoise.h"

namespace caustics::passes {
namespace {

constexpr const char* kLayerBuffers[DenoiseState::kLayers] = {
    res::kCausticsIllumination, res::kCausticsMixed, res::kDirectSampledWords};
constexpr const char* kLayerOutputs[DenoiseState::kLayers] = {
    res::kCausticsIlluminationDenoised, res::kCausticsMixedDenoised, res::kDirectSampledDenoised};
constexpr const char* kLayerHistories[DenoiseState::kLayers] = {
    res::kCausticsIlluminationHistory, res::kCausticsMixedHistory, res::kDirectSampledHistory};
// The layer whose words are float bits (shading writes them), not the caustic encoding.
constexpr int kSampledLayer = 2;
// What each layer's count word means for its noise (shared/denoise.h, kDenoiseNoise*).
constexpr uint32_t kLayerNoise[DenoiseState::kLayers] = {
    shader::kDenoiseNoiseDeposits, shader::kDenoiseNoisePhotons, shader::kDenoiseNoiseSamples};
constexpr uint32_t kMaxAtrousIterations = shader::kDenoiseMaxAtrousIterations;

// Tiles of kDenoiseTile px (every denoiser workgroup is one) covering `n` px, or tiles of tiles.
constexpr uint32_t tilesOver(uint32_t n) {
  return (n + shader::kDenoiseTile - 1) / shader::kDenoiseTile;
}

void checkSettings(const DenoiseSettings& s) {
  auto fail = [](const std::string& what) {
    throw std::invalid_argument("denoiser settings: " + what);
  };
  if (s.maxHistory < 1) fail("maxHistory " + std::to_string(s.maxHistory) + " < 1");
  if (s.atrousIterations > kMaxAtrousIterations) {
    fail("atrousIterations " + std::to_string(s.atrousIterations) + " > " +
         std::to_string(kMaxAtrousIterations));
  }
  if (s.atrousWideIterations > kMaxAtrousIterations) {
    fail("atrousWideIterations " + std::to_string(s.atrousWideIterations) + " > " +
         std::to_string(kMaxAtrousIterations));
  }
  if (!(s.clampSigma >= 0.0f)) fail("clampSigma " + std::to_string(s.clampSigma) + " < 0");
  if (!(s.sigmaLuminance > 0.0f) || !(s.sigmaNormal >= 0.0f) || !(s.sigmaPlane > 0.0f)) {
    fail("sigmaLuminance " + std::to_string(s.sigmaLuminance) + ", sigmaNormal " +
         std::to_string(s.sigmaNormal) + ", sigmaPlane " + std::to_string(s.sigmaPlane) +
         ": need > 0, >= 0, > 0");
  }
  if (!(s.skipRelativeStd >= 0.0f))
    fail("skipRelativeStd " + std::to_string(s.skipRelativeStd) + " < 0");
}

// A layer is denoised this frame when it exists and has this frame's data (the caustic buffers
// only when the caustic passes ran, direct_sampled only when the scene has a Monte Carlo light).
bool layerRuns(const DenoiseState& s, int l) {
  return s.present[l] && (l == kSampledLayer ? s.sampledActive : s.causticsActive);
}

bool anyLayerRuns(const DenoiseState& s) {
  for (int l = 0; l < DenoiseState::kLayers; ++l) {
    if (layerRuns(s, l)) return true;
  }
  return false;
}

}  // namespace

int atrousSetIndex(int src, int dst) {
  if (dst == 3) {
    if (src < 0 || src > 2) throw std::logic_error("atrousSetIndex: source " + std::to_string(src));
    return 3 + src;
  }
  if (src == 0 && dst == 1) return 0;
  if (src == 1 && dst == 2) return 1;
  if (src == 2 && dst == 1) return 2;
  throw std::logic_error("atrousSetIndex: no set for " + std::to_string(src) + " -> " +
                         std::to_string(dst));
}

int atrousTarget(uint32_t iteration, uint32_t iterations) {
  return iteration + 1 >= iterations ? 3 : 1 + int(iteration % 2);
}

PassIo DenoiseTemporalPass::io() const {
  PassIo io;
  for (const char* b : kLayerBuffers)
    io.inputs.push_back({b, ResourceKind::Buffer, vk::state::kComputeRead, true});
  for (const char* i : {res::kPosition, res::kNormal, res::kMotion})
    io.inputs.push_back({i, ResourceKind::Image, vk::state::kComputeRead, false});
  return io;
}

void DenoiseTemporalPass::setScene(scene::GpuScene& scene, FrameResources& resources,
                                   const FrameSettings& settings) {
  using namespace shader;
  checkSettings(settings.denoiser);
  DenoiseState& s = *m_state;
  vk::Device& device = scene.device();
  s.width = settings.width;
  s.height = settings.height;
  auto image = [&](const std::string& name) {
    return makeFrameImage(device, settings.width, settings.height, "denoise: " + name);
  };
  for (int i = 0; i < 2; ++i) {
    s.guide[i] = makeFrameImage(device, settings.width, settings.height,
                                "denoise: guide " + std::to_string(i), VK_FORMAT_R32G32B32A32_UINT);
  }
  vk::SamplerDesc sd;
  sd.filter = VK_FILTER_NEAREST;
  sd.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sd.addressMode = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;
  sd.name = "denoise: motion";
  s.nearest = vk::Sampler(device, sd);

  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const VkDescriptorType img = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  s.temporalSetLayout = vk::DescriptorSetLayout(
      device,
      {{kDenoiseTemporalBindingCaustics, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, false, false,
        "caustics"},
       {kDenoiseTemporalBindingPosition, img, 1, cs, false, false, "position"},
       {kDenoiseTemporalBindingNormal, img, 1, cs, false, false, "normal"},
       {kDenoiseTemporalBindingMotion, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, cs, false,
        false, "motion"},
       {kDenoiseTemporalBindingPrevGuide, img, 1, cs, false, false, "prev guide"},
       {kDenoiseTemporalBindingGuide, img, 1, cs, false, false, "guide"},
       {kDenoiseTemporalBindingPrevColor, img, 1, cs, false, false, "prev color"},
       {kDenoiseTemporalBindingPrevMoments, img, 1, cs, false, false, "prev moments"},
       {kDenoiseTemporalBindingCurColor, img, 1, cs, false, false, "cur color"},
       {kDenoiseTemporalBindingCurMoments, img, 1, cs, false, false, "cur moments"},
       {kDenoiseTemporalBindingOutput, img, 1, cs, false, false, "output"},
       {kDenoiseTemporalBindingTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, cs, false, false,
        "tiles"}},
      "denoise_temporal");
  s.atrousSetLayout =
      vk::DescriptorSetLayout(device,
                              {{kDenoiseAtrousBindingInput, img, 1, cs, false, false, "input"},
                               {kDenoiseAtrousBindingOutput, img, 1, cs, false, false, "output"},
                               {kDenoiseAtrousBindingGuide, img, 1, cs, false, false, "guide"},
                               {kDenoiseAtrousBindingWeights, img, 1, cs, false, false, "weights"},
                               {kDenoiseAtrousBindingInputTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                1, cs, false, false, "input tiles"},
                               {kDenoiseAtrousBindingOutputTiles, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                1, cs, false, false, "output tiles"},
                               {kDenoiseAtrousBindingPairs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
                                cs, false, false, "pairs"},
                               {kDenoiseAtrousBindingTileLists, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                                1, cs, false, false, "tile lists"}},
                              "denoise_atrous");
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {
      {&s.temporalSetLayout, 2 * DenoiseState::kLayers},
      {&s.atrousSetLayout, 12 * DenoiseState::kLayers}};
  s.pool = vk::DescriptorPool(device, sets, "denoise");

  const VkImageLayout general = VK_IMAGE_LAYOUT_GENERAL;
  vk::Image& position = resources.image(res::kPosition);
  vk::Image& normal = resources.image(res::kNormal);
  vk::Image& motion = resources.image(res::kMotion);
  for (int l = 0; l < DenoiseState::kLayers; ++l) {
    s.present[l] = resources.has(kLayerBuffers[l]);
    if (!s.present[l]) continue;
    DenoiseState::Layer& L = s.layers[l];
    const std::string layer = kLayerBuffers[l];
    for (int i = 0; i < 2; ++i) {
      L.color[i] = image(layer + " color " + std::to_string(i));
      L.moments[i] = image(layer + " moments " + std::to_string(i));
      L.scratch[i] = image(layer + " scratch " + std::to_string(i));
    }
    L.temporal = image(layer + " temporal");
    // One float a pixel: the gather reads W at all 25 taps, a quarter of the traffic of RGBA32F.
    L.weights = makeFrameImage(device, settings.width, settings.height, layer + " weights",
                               VK_FORMAT_R32_SFLOAT);
    {
      vk::BufferDesc bd;
      bd.size =
          VkDeviceSize(kDenoisePairWords) * settings.width * settings.height * sizeof(uint32_t);
      bd.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
      bd.name = layer + " pairs";
      L.pairs = vk::Buffer(device, bd);
    }
    const uint32_t tilesX = tilesOver(settings.width), tilesY = tilesOver(settings.height);
    for (int t = 0; t < 4; ++t) {
      vk::BufferDesc bd;
      bd.size = VkDeviceSize(tilesX) * tilesY * sizeof(uint32_t);
      bd.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
      bd.name = layer + " tiles " + std::to_string(t);
      L.tiles[t] = vk::Buffer(device, bd);
    }
    {
      vk::BufferDesc bd;  // the arguments, then two lists of every tile
      bd.size = (VkDeviceSize(kDenoiseTileListsHeader) + 2 * VkDeviceSize(tilesX) * tilesY) *
                sizeof(uint32_t);
      bd.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                 VK_BUFFER_USAGE_TRANSFER_DST_BIT;
      bd.name = layer + " tile lists";
      L.tileLists = vk::Buffer(device, bd);
    }
    L.output = makeFrameImage(device, settings.width, settings.height, kLayerOutputs[l]);
    resources.set(kLayerOutputs[l], L.output);
    resources.set(kLayerHistories[l], L.color[0]);
    vk::Buffer& words = resources.buffer(kLayerBuffers[l]);
    for (int cur = 0; cur < 2; ++cur) {
      const int prev = 1 - cur;
      L.temporalSets[cur] = s.pool.allocate(s.temporalSetLayout, 0, "denoise_temporal");
      vk::DescriptorWriter(s.temporalSetLayout)
          .buffer(kDenoiseTemporalBindingCaustics, words)
          .image(kDenoiseTemporalBindingPosition, position, general)
          .image(kDenoiseTemporalBindingNormal, normal, general)
          .image(kDenoiseTemporalBindingMotion, motion, general, s.nearest.handle())
          .image(kDenoiseTemporalBindingPrevGuide, s.guide[prev], general)
          .image(kDenoiseTemporalBindingGuide, s.guide[cur], general)
          .image(kDenoiseTemporalBindingPrevColor, L.color[prev], general)
          .image(kDenoiseTemporalBindingPrevMoments, L.moments[prev], general)
          .image(kDenoiseTemporalBindingCurColor, L.color[cur], general)
          .image(kDenoiseTemporalBindingCurMoments, L.moments[cur], general)
          .image(kDenoiseTemporalBindingOutput, L.temporal, general)
          .buffer(kDenoiseTemporalBindingTiles, L.tiles[0])
          .update(device, L.temporalSets[cur]);
    }
    const std::array<vk::Image*, 4> chain = L.chain();
    const std::pair<int, int> pairs[6] = {{0, 1}, {1, 2}, {2, 1}, {0, 3}, {1, 3}, {2, 3}};
    for (int parity = 0; parity < 2; ++parity) {
      for (const auto& [src, dst] : pairs) {
        VkDescriptorSet& set = L.atrousSets[parity][atrousSetIndex(src, dst)];
        set = s.pool.allocate(s.atrousSetLayout, 0, "denoise_atrous");
        vk::DescriptorWriter(s.atrousSetLayout)
            .image(kDenoiseAtrousBindingInput, *chain[src], general)
            .image(kDenoiseAtrousBindingOutput, *chain[dst], general)
            .image(kDenoiseAtrousBindingGuide, s.guide[parity], general)
            .image(kDenoiseAtrousBindingWeights, L.weights, general)
            .buffer(kDenoiseAtrousBindingInputTiles, L.tiles[src])
            .buffer(kDenoiseAtrousBindingOutputTiles, L.tiles[dst])
            .buffer(kDenoiseAtrousBindingPairs, L.pairs)
            .buffer(kDenoiseAtrousBindingTileLists, L.tileLists)
            .update(device, set);
      }
    }
  }

  const VkDescriptorSetLayout temporalSets[] = {s.temporalSetLayout.handle()};
  const VkPushConstantRange temporalPush{cs, 0, sizeof(DenoiseTemporalPush)};
  s.temporalLayout =
      vk::PipelineLayout(device, temporalSets, std::span(&temporalPush, 1), "denoise_temporal");
  const VkDescriptorSetLayout atrousSets[] = {s.atrousSetLayout.handle()};
  const VkPushConstantRange atrousPush{cs, 0, sizeof(DenoiseAtrousPush)};
  s.atrousLayout =
      vk::PipelineLayout(device, atrousSets, std::span(&atrousPush, 1), "denoise_atrous");
  vk::SpecializationConstants constants;
  constants.set(kCausticsFixedPointConstantId, s.fixedPoint ? 1u : 0u);
  s.temporalPipeline = vk::createComputePipeline(
      device, s.temporalLayout,
      vk::ShaderModule::fromFile(device, spirvDir() / "passes/denoise_temporal.comp.spv"),
      "denoise_temporal", &constants);
  // denoise_tile_lists, denoise_pairs and denoise_weights read the same set layout (subsets).
  const vk::ShaderModule tileLists =
      vk::ShaderModule::fromFile(device, spirvDir() / "passes/denoise_tile_lists.comp.spv");
  const vk::ShaderModule pairs =
      vk::ShaderModule::fromFile(device, spirvDir() / "passes/denoise_pairs.comp.spv");
  const vk::ShaderModule weights =
      vk::ShaderModule::fromFile(device, spirvDir() / "passes/denoise_weights.comp.spv");
  const vk::ShaderModule atrous =
      vk::ShaderModule::fromFile(device, spirvDir() / "passes/denoise_atrous.comp.spv");
  for (uint32_t radius = 1; radius <= kDenoiseMaxAtrousRadius; ++radius) {
    vk::SpecializationConstants kernel;
    kernel.set(kDenoiseAtrousRadiusConstantId, radius);
    const std::string suffix = radius == kDenoiseMaxAtrousRadius ? " 5x5" : " 3x3";
    s.tileListsPipeline[radius - 1] = vk::createComputePipeline(
        device, s.atrousLayout, tileLists, "denoise_tile_lists" + suffix, &kernel);
    s.pairsPipeline[radius - 1] =
        vk::createComputePipeline(device, s.atrousLayout, pairs, "denoise_pairs" + suffix, &kernel);
    s.weightsPipeline[radius - 1] = vk::createComputePipeline(device, s.atrousLayout, weights,
                                                              "denoise_weights" + suffix, &kernel);
    s.atrousPipeline[radius - 1] = vk::createComputePipeline(device, s.atrousLayout, atrous,
                                                             "denoise_atrous" + suffix, &kernel);
  }
  s.resetPending = true;
  s.buffersCleared = false;
}

bool DenoiseTemporalPass::enabled(const FrameContext& ctx) const {
  return ctx.settings.denoise && m_state->active &&
         std::any_of(m_state->present.begin(), m_state->present.end(), [](bool p) { return p; });
}

void DenoiseTemporalPass::execute(FrameContext& ctx) {
  DenoiseState& s = *m_state;
  // Nothing to filter this frame (no caustics ran, no Monte Carlo light): no guide is written,
  // so the next frame that filters starts afresh.
  if (!anyLayerRuns(s)) {
    s.resetPending = true;
    return;
  }
  const uint32_t cur = s.parity, prev = 1 - s.parity;
  const auto& d = ctx.settings.denoiser;
  vk::CommandBuffer& cmd = ctx.cmd;
  cmd.transition(s.guide[prev], vk::state::kComputeRead);
  cmd.transition(s.guide[cur], vk::state::kComputeReadWrite);
  if (s.resetPending) ++s.historyResets;
  // Every layer's images behind one barrier, then the dispatches: the layers are independent
  // (only the first writes the guide, which none of them reads), so they run side by side.
  for (int l = 0; l < DenoiseState::kLayers; ++l) {
    if (!layerRuns(s, l)) continue;
    DenoiseState::Layer& L = s.layers[l];
    cmd.transition(L.color[prev], vk::state::kComputeRead);
    cmd.transition(L.moments[prev], vk::state::kComputeRead);
    cmd.transition(L.color[cur], vk::state::kComputeReadWrite);
    cmd.transition(L.moments[cur], vk::state::kComputeReadWrite);
    cmd.transition(L.temporal, vk::state::kComputeReadWrite);
    cmd.transition(L.tiles[0], vk::state::kComputeReadWrite);
  }
  cmd.flushBarriers();
  cmd.bindPipeline(s.temporalPipeline);
  bool first = true;
  for (int l = 0; l < DenoiseState::kLayers; ++l) {
    if (!layerRuns(s, l)) continue;
    DenoiseState::Layer& L = s.layers[l];
    const shader::DenoiseTemporalPush push{{s.width, s.height}, d.maxHistory,
                                           d.clampSigma,        s.resetPending ? 1u : 0u,
                                           first ? 1u : 0u,     l == kSampledLayer ? 1u : 0u,
                                           kLayerNoise[l]};
    first = false;
    cmd.bindDescriptorSet(s.temporalPipeline, 0, L.temporalSets[cur]);
    cmd.pushConstants(s.temporalLayout, VK_SHADER_STAGE_COMPUTE_BIT, push);
    cmd.dispatch(tilesOver(s.width), tilesOver(s.height));
    ctx.resources.set(kLayerHistories[l], L.color[cur]);  // readback names this frame's
  }
  s.resetPending = false;
  s.guideParity = cur;  // the a-trous stages read this frame's guide
  s.parity = prev;      // this frame's history is next frame's previous one
}

std::map<std::string, double> DenoiseTemporalPass::stats() const {
  return {{"denoise_history_resets", double(m_state->historyResets)}};
}

PassIo DenoiseAtrousPass::io() const {
  PassIo io;  // its G-buffer input is the temporal pass's guide (DenoiseState)
  for (const char* o : kLayerOutputs)
    io.outputs.push_back({o, ResourceKind::Image, vk::state::kComputeReadWrite, true});
  return io;
}

bool DenoiseAtrousPass::enabled(const FrameContext& ctx) const {
  return ctx.settings.denoise && m_state->active &&
         std::any_of(m_state->present.begin(), m_state->present.end(), [](bool p) { return p; });
}

void DenoiseAtrousPass::execute(FrameContext& ctx) {
  using namespace shader;
  DenoiseState& s = *m_state;
  if (!anyLayerRuns(s)) return;
  const auto& d = ctx.settings.denoiser;
  vk::CommandBuffer& cmd = ctx.cmd;
  // 0 iterations: one copy dispatch, so the output always holds this frame's result.
  const uint32_t dispatches = std::max(d.atrousIterations, 1u);
  cmd.transition(s.guide[s.guideParity], vk::state::kComputeRead);
  // A tile skip leaves pair weights of earlier iterations (or none) between empty pixels, where
  // they move nothing but must be finite: zeros once. The a-trous images' tile flags start set
  // (what a new image holds is unknown), so the first frame clears every tile it does not run.
  if (!s.buffersCleared) {
    for (int l = 0; l < DenoiseState::kLayers; ++l) {
      if (!s.present[l]) continue;
      DenoiseState::Layer& L = s.layers[l];
      cmd.transition(L.pairs, vk::state::kTransferDst);
      cmd.fillBuffer(L.pairs, 0);
      for (int t = 1; t < 4; ++t) {
        cmd.transition(L.tiles[t], vk::state::kTransferDst);
        cmd.fillBuffer(L.tiles[t], ~0u);
      }
    }
    s.buffersCleared = true;
  }
  // With the tile skip every stage runs over the tile lists that denoise_tile_lists builds for
  // its iteration (0 iterations: the copy runs every tile).
  const bool lists = d.skipInactiveTiles && d.atrousIterations > 0;
  if (lists) {  // this frame's dispatch counts start at 0
    for (int l = 0; l < DenoiseState::kLayers; ++l) {
      if (!layerRuns(s, l)) continue;
      cmd.transition(s.layers[l].tileLists, vk::state::kTransferDst);
      cmd.fillBuffer(s.layers[l].tileLists, 0, 0, kDenoiseTileListsHeader * sizeof(uint32_t));
    }
  }
  // The linear view depth of the guide's positions, as the G-buffer's: -(view x).z.
  const glm::mat4& view = ctx.camera.view;
  const glm::vec4 depthPlane(-view[0][2], -view[1][2], -view[2][2], -view[3][2]);
  // Iteration by iteration, each stage's dispatches of every layer behind one barrier: the
  // layers are independent, so the GPU runs them side by side, and a sparse layer's short
  // dispatch no longer waits alone for its own barrier (5-7 % off the a-trous on an H200,
  // docs/bench/denoiser-2026-12-25-b).
  const uint32_t tilesX = tilesOver(s.width), tilesY = tilesOver(s.height);
  // A stage's dispatch of each layer: one workgroup per tile (kEveryTile), one invocation per
  // tile (kOneInvocationPerTile: denoise_tile_lists, 8x8 tiles a workgroup), or one workgroup
  // per entry of the tile list whose arguments are word `argsWord` of the layer's lists.
  constexpr int64_t kEveryTile = -1, kOneInvocationPerTile = -2;
  auto dispatchLayers = [&](const vk::Pipeline& pipeline, int src, int dst, int64_t argsWord) {
    cmd.bindPipeline(pipeline);
    for (int l = 0; l < DenoiseState::kLayers; ++l) {
      if (!layerRuns(s, l)) continue;
      cmd.bindDescriptorSet(pipeline, 0,
                            s.layers[l].atrousSets[s.guideParity][atrousSetIndex(src, dst)]);
      if (argsWord == kEveryTile) {
        cmd.dispatch(tilesX, tilesY);
      } else if (argsWord == kOneInvocationPerTile) {
        cmd.dispatch(tilesOver(tilesX), tilesOver(tilesY));
      } else {
        cmd.dispatchIndirect(s.layers[l].tileLists, VkDeviceSize(argsWord) * sizeof(uint32_t));
      }
    }
  };
  int src = 0;
  for (uint32_t i = 0; i < dispatches; ++i) {
    const int dst = atrousTarget(i, dispatches);
    const int kernel = i < d.atrousWideIterations ? 1 : 0;  // 5x5, else 3x3
    const shader::DenoiseAtrousPush push{{s.width, s.height},
                                         1u << i,
                                         d.atrousIterations == 0 ? 1u : 0u,
                                         d.sigmaLuminance,
                                         d.sigmaNormal,
                                         d.sigmaPlane,
                                         d.skipRelativeStd,
                                         lists ? 1u : 0u,
                                         depthPlane,
                                         i,
                                         0u,
                                         0u};
    cmd.pushConstants(s.atrousLayout, VK_SHADER_STAGE_COMPUTE_BIT, push);
    const int64_t argsWeights = lists ? int64_t(kDenoiseTileArgsStride) * i : kEveryTile;
    const int64_t argsAtrous = lists ? argsWeights + kDenoiseTileArgsAtrous : kEveryTile;
    if (lists) {
      // The lists from the input's and the output's tile flags (after the last iteration's
      // stages read the lists and its denoise_atrous wrote this input).
      for (int l = 0; l < DenoiseState::kLayers; ++l) {
        if (!layerRuns(s, l)) continue;
        DenoiseState::Layer& L = s.layers[l];
        cmd.transition(L.tiles[src], vk::state::kComputeRead);
        cmd.transition(L.tiles[dst], vk::state::kComputeRead);
        cmd.transition(L.tileLists, vk::state::kComputeReadWrite);
      }
      cmd.flushBarriers();
      dispatchLayers(s.tileListsPipeline[kernel], src, dst, kOneInvocationPerTile);
    }
    for (int l = 0; l < DenoiseState::kLayers; ++l) {
      if (!layerRuns(s, l)) continue;
      DenoiseState::Layer& L = s.layers[l];
      cmd.transition(*L.chain()[src], vk::state::kComputeRead);
      cmd.transition(L.tiles[src], vk::state::kComputeRead);
      cmd.transition(L.pairs, vk::state::kComputeReadWrite);
      cmd.transition(L.weights, vk::state::kComputeReadWrite);
      if (lists) cmd.transition(L.tileLists, vk::state::kIndirectComputeRead);
    }
    cmd.flushBarriers();
    if (d.atrousIterations > 0) {
      // The pair weights of this iteration's scatter, each pair once, from its input; then W_p.
      dispatchLayers(s.pairsPipeline[kernel], src, dst, argsWeights);
      for (int l = 0; l < DenoiseState::kLayers; ++l) {
        if (layerRuns(s, l)) cmd.transition(s.layers[l].pairs, vk::state::kComputeRead);
      }
      cmd.flushBarriers();
      dispatchLayers(s.weightsPipeline[kernel], src, dst, argsWeights);
    }
    for (int l = 0; l < DenoiseState::kLayers; ++l) {
      if (!layerRuns(s, l)) continue;
      DenoiseState::Layer& L = s.layers[l];
      cmd.transition(L.weights, vk::state::kComputeRead);
      cmd.transition(*L.chain()[dst], vk::state::kComputeReadWrite);
      cmd.transition(L.tiles[dst], vk::state::kComputeReadWrite);
    }
    cmd.flushBarriers();
    dispatchLayers(s.atrousPipeline[kernel], src, dst, argsAtrous);
    src = dst;
  }
}

std::shared_ptr<DenoiseState> addDenoisePasses(FrameGraph& graph, bool causticsFixedPoint) {
  auto state = std::make_shared<DenoiseState>();
  state->fixedPoint = causticsFixedPoint;
  graph.add(std::make_unique<DenoiseTemporalPass>(state));
  graph.add(std::make_unique<DenoiseAtrousPass>(state));
  return state;
}

}  // namespace caustics::passes
