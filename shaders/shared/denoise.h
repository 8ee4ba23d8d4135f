// Bindings and push constants of the caustic denoiser (docs/runtime.md, "Denoising"), shared by
// runtime/passes/src/denoise.cpp and shaders/passes/denoise_*.comp.glsl.
#ifndef CAUSTICS_SHADERS_SHARED_DENOISE_H
#define CAUSTICS_SHADERS_SHARED_DENOISE_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

// denoise_temporal (set 0): one dispatch per caustic layer.
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCaustics, 0u);     // uint words (shared/caustics.h)
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPosition, 1u);     // rgba32f: world pos, linear depth
CAUSTICS_CONST(uint, kDenoiseTemporalBindingNormal, 2u);       // rgba16f: world normal, material
CAUSTICS_CONST(uint, kDenoiseTemporalBindingMotion, 3u);       // sampler2D (rg32f), texelFetch
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPrevGuide, 4u);    // rgba32ui: last frame's guide
CAUSTICS_CONST(uint, kDenoiseTemporalBindingGuide, 5u);        // rgba32ui: this frame's guide
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPrevColor, 6u);    // rgba32f: rgb, history length
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPrevMoments, 7u);  // rgba32f: E[l], E[l^2], E[N]
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCurColor, 8u);
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCurMoments, 9u);
// rgba32f: rgb, variance of the luminance of the temporal mean: the first a-trous input
CAUSTICS_CONST(uint, kDenoiseTemporalBindingOutput, 10u);
CAUSTICS_CONST(uint, kDenoiseTemporalBindingTiles, 11u);  // uint per 8x8 tile: output activity

// The guide (denoise_guide.glsl): the G-buffer as the denoiser reads it, one rgba32ui texel a
// pixel: the world position's float bits and the octahedral normal (packSnorm2x16); background:
// a NaN position. The a-trous stages read it once a tap (one load for the G-buffer instead of
// two), and it is next frame's history geometry (the history taps' loads halve: the temporal
// pass's 5 %; the a-trous got no faster, docs/bench/README.md). The writeGeometry dispatch of
// denoise_temporal writes it.

// denoise_pairs, denoise_weights and denoise_atrous (set 0): per iteration and layer,
// denoise_pairs evaluates the symmetric pair weight w(p, q) once per pair (each pixel its
// forward half of the kernel's offsets), denoise_weights sums each pixel's normalisation
// W_p = sum_q h w(p, q) (the weight it sends out) from them, then denoise_atrous gathers
// out_q = sum_p a_pq c_p, a_pq = h w(p, q) / max(W_p, W_q): a scatter written as a gather, so
// every pixel's energy is redistributed, none created or lost (docs/runtime.md, "Denoising").
CAUSTICS_CONST(uint, kDenoiseAtrousBindingInput, 0u);        // rgba32f: rgb, variance of luminance
CAUSTICS_CONST(uint, kDenoiseAtrousBindingOutput, 1u);       // rgba32f: rgb, variance of luminance
CAUSTICS_CONST(uint, kDenoiseAtrousBindingGuide, 2u);        // rgba32ui: the guide (above)
CAUSTICS_CONST(uint, kDenoiseAtrousBindingWeights, 3u);      // r32f: W_p (weights writes it)
CAUSTICS_CONST(uint, kDenoiseAtrousBindingInputTiles, 4u);   // uint per tile: the input's activity
CAUSTICS_CONST(uint, kDenoiseAtrousBindingOutputTiles, 5u);  // uint per tile: the output's
// w(p, p + d step) per pixel and forward offset d, two 16-bit unorm weights a uint (slots 2k and
// 2k + 1 in word k, word-major: [k][y][x]): denoise_pairs writes it, the other two stages read it
// at p for forward d and at p + d step for backward d.
CAUSTICS_CONST(uint, kDenoiseAtrousBindingPairs, 6u);
// The widest a-trous kernel's radius in taps (the 5x5; kDenoiseAtrousRadiusConstantId is 1 or
// this), and the forward half of its non-centre offsets (24 / 2): the pair buffer's slots per
// pixel.
CAUSTICS_CONST(uint, kDenoiseMaxAtrousRadius, 2u);
CAUSTICS_CONST(uint, kDenoiseMaxForwardPairs,
               ((2u * kDenoiseMaxAtrousRadius + 1u) * (2u * kDenoiseMaxAtrousRadius + 1u) - 1u) /
                   2u);
// The pair buffer's uints a pixel: two weights a word (unorm16: w is in [0, 1]; half the float
// buffer's traffic, docs/runtime.md "Denoising").
CAUSTICS_CONST(uint, kDenoisePairWords, (kDenoiseMaxForwardPairs + 1u) / 2u);

// Tiles: every denoiser dispatch runs 8x8 workgroups, one per tile of kDenoiseTile px, and
// writes for its output image one uint per tile, nonzero when a pixel of the tile has a colour
// or a variance. An a-trous iteration of step S reads only what lies within 2 S px, so a tile
// whose input tiles within that reach are all inactive writes zeros without reading a tap
// (most of a caustic layer is black: "skip what a scene doesn't need").
CAUSTICS_CONST(uint, kDenoiseTile, 8u);
// The tile lists (DenoiseAtrousPush::skipInactiveTiles): per layer a uint buffer that
// denoise_tile_lists fills before each iteration's stages, which are dispatched indirectly over
// it, a workgroup per listed tile (an unlisted tile costs nothing):
//   word kDenoiseTileArgsStride i + 0..2: VkDispatchIndirectCommand of iteration i's
//     denoise_pairs and denoise_weights, over list 0 (the tiles with an active input tile
//     within 2 R S px: denoise_atrous reads their W);
//   word kDenoiseTileArgsStride i + kDenoiseTileArgsAtrous + 0..2: that of its denoise_atrous,
//     over list 1 (the tiles with an active input within R S px, and those to clear: nothing
//     within reach but a stale output, entries marked kDenoiseTileClear);
//   from word kDenoiseTileListsHeader: list 0, then list 1, a tile count of words each (tile
//   index y * tilesX + x).
CAUSTICS_CONST(uint, kDenoiseAtrousBindingTileLists, 7u);
// The a-trous iterations at most (DenoiseSettings::atrousIterations, checked in setScene; the
// 8th has a step of 128 px).
CAUSTICS_CONST(uint, kDenoiseMaxAtrousIterations, 8u);
CAUSTICS_CONST(uint, kDenoiseTileArgsStride, 8u);
CAUSTICS_CONST(uint, kDenoiseTileArgsAtrous, 4u);
CAUSTICS_CONST(uint, kDenoiseTileListsHeader, kDenoiseMaxAtrousIterations* kDenoiseTileArgsStride);
CAUSTICS_CONST(uint, kDenoiseTileClear, 0x80000000u);

// The a-trous kernel's radius in taps, a specialization constant of denoise_pairs,
// denoise_weights and denoise_atrous (DenoiseSettings::atrousWideIterations): 2, the 5x5 B3-spline
// (24 taps), or 1, the 3x3 linear B-spline (8 taps: the iteration costs 0.4x, docs/runtime.md
// "Denoising").
CAUSTICS_CONST(uint, kDenoiseAtrousRadiusConstantId, 1u);

// Reprojected history is rejected where the previous surface is farther than this fraction of
// the linear depth from the current pixel's tangent plane, or its normal turned more than
// acos(kDenoiseNormalCos).
CAUSTICS_CONST(float, kDenoisePlaneTolerance, 0.01f);
CAUSTICS_CONST(float, kDenoiseNormalCos, 0.9f);
// A pixel whose motion vector is shorter than this (px) did not move: the view-dependent mixed
// layer keeps its history only there (denoise_temporal).
CAUSTICS_CONST(float, kDenoiseStillMotion, 1e-3f);
// From this history length on, the temporal moments' variance (SVGF sec. 4.2) may raise the shot
// noise's estimate (it also sees noise the deposit count does not: deposits of unequal size).
CAUSTICS_CONST(uint, kDenoiseMinMomentsHistory, 4u);

// The noise models of denoise_temporal (docs/runtime.md, "Denoising"):
// - deposits (caustics_illumination): the count word counts independent deposits, the shot noise
//   is var(l) = s E[l];
// - photons (caustics_mixed): a pixel's deposits all come from the one photon sphere its camera
//   path left this frame (the inverse photon map), so they are one sample, not N: the count is
//   read as min(N, 1);
// - samples (direct_sampled): the count word holds the luminance x of the pixel's area-light and
//   environment samples (one each: shared/caustics.h); one sample of unknown mean has
//   var ~ x^2, taken as the larger of x^2 and its 3x3 mean (an empty neighbour of a speckle is
//   uncertain too). Angular sources (the sun's disc) vary only in their penumbra and count 0.
CAUSTICS_CONST(uint, kDenoiseNoiseDeposits, 0u);
CAUSTICS_CONST(uint, kDenoiseNoisePhotons, 1u);
CAUSTICS_CONST(uint, kDenoiseNoiseSamples, 2u);

struct DenoiseTemporalPush {
  uvec2 size;
  uint maxHistory;
  float clampSigma;
  uint resetHistory;  // 1: ignore the history (first frame, resetHistory(), teleport)
  uint
      writeGeometry;  // 1: this dispatch writes the guide (the a-trous input, next frame's history)
  // 1: the layer's words are float bits (shading's direct_sampled.words), whatever the caustic
  // buffers' encoding (kCausticsFixedPointConstantId)
  uint floatWords;
  uint noiseModel;  // kDenoiseNoise*: what the count word says about the layer's noise
};
CAUSTICS_ASSERT_SIZE(DenoiseTemporalPush, 32);

// The a-trous stages (denoise_pairs, denoise_weights, denoise_atrous) of one iteration.
struct DenoiseAtrousPush {
  uvec2 size;
  uint stepSize;  // 1, 2, 4, ...: tap spacing of this iteration
  uint copyOnly;  // 1: output = input (0 iterations; denoise_atrous only)
  float sigmaLuminance;
  float sigmaNormal;
  float sigmaPlane;
  float skipRelativeStd;
  // 1: tiles with nothing within reach are skipped (same result, faster): the stages run over
  // the tile lists (kDenoiseAtrousBindingTileLists), not the whole grid.
  uint skipInactiveTiles;
  // The linear view depth of a guide position x: dot(depthPlane.xyz, x) + depthPlane.w (minus the
  // view matrix's third row, as the G-buffer's depth: common/gbuffer_encode.glsl).
  vec4 depthPlane;
  uint iteration;  // its tile lists' arguments: word kDenoiseTileArgsStride * iteration
  uint _pad0, _pad1;
};
CAUSTICS_ASSERT_SIZE(DenoiseAtrousPush, 64);

CAUSTICS_SHADER_END

#endif  // CAUSTICS_SHADERS_SHARED_DENOISE_H
