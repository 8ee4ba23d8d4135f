// The a-trous stages' shared interface (denoise_pairs, denoise_weights, denoise_atrous): their
// workgroup, push constants and set 0 (shared/denoise.h kDenoiseAtrousBinding*; denoise_atrous
// adds its output image, denoise_pairs writes the pair buffer the others read), the tile activity
// (denoise_tiles.glsl), their reads of one pixel (the G-buffer and the iteration's input: rgb,
// variance of its luminance) as a DenoiseTap, the kernel, and the pair weights' slots. Include
// after shared/denoise.h and passes/denoise_common.glsl.
#ifndef CAUSTICS_DENOISE_TAP_GLSL
#define CAUSTICS_DENOISE_TAP_GLSL

layout(local_size_x = 8, local_size_y = 8) in;  // one workgroup per tile (kDenoiseTile)
layout(push_constant, scalar) uniform Push {
  DenoiseAtrousPush pc;
};
layout(set = 0, binding = kDenoiseAtrousBindingInput, rgba32f) uniform readonly image2D src;
layout(set = 0, binding = kDenoiseAtrousBindingGuide, rgba32ui) uniform readonly uimage2D guide;
// W_p: denoise_weights writes it, denoise_atrous reads it.
layout(set = 0, binding = kDenoiseAtrousBindingWeights, r32f) uniform image2D weights;
layout(set = 0, binding = kDenoiseAtrousBindingInputTiles, scalar) readonly buffer InTiles {
  uint inTiles[];
};
// The output's tile activity: denoise_atrous writes it, denoise_tile_lists reads what the output
// image holds before the iteration (a tile with a stale nonzero flag must be cleared).
layout(set = 0, binding = kDenoiseAtrousBindingOutputTiles, scalar) buffer OutTiles {
  uint outTiles[];
};
// The tile lists and their dispatch arguments (shared/denoise.h): denoise_tile_lists writes them,
// the stages read their workgroup's tile (workTile).
layout(set = 0, binding = kDenoiseAtrousBindingTileLists, scalar) buffer TileLists {
  uint tileLists[];
};

// w(p, p + d step) for the forward offsets d of each pixel (denoise_pairs writes, the other
// stages read): slot i - kAtrousForward for forward offset i, two unorm16 slots a uint, words
// [k][y][x] (pairWordIndex, storedPairWeight); kDenoisePairWords words, the widest kernel's.
layout(set = 0, binding = kDenoiseAtrousBindingPairs, scalar) buffer Pairs {
  uint pairs[];
};

#define DENOISE_TILES_INPUT
#include "passes/denoise_tiles.glsl"

// Two loads a tap (the guide, the input), issued unconditionally at a clamped pixel: loads behind
// the inside and background branches cost 6 % more on the H100 (docs/bench/README.md).
DenoiseTap loadTap(ivec2 q) {
  ivec2 c = clamp(q, ivec2(0), ivec2(pc.size) - 1);
  uvec4 g = imageLoad(guide, c);
  vec4 v = imageLoad(src, c);
  DenoiseTap t;
  t.valid = insideImage(q, pc.size) && denoiseGuideValid(g);
  t.position = denoiseGuidePosition(g);
  t.invDepth = 1.0 / (dot(pc.depthPlane.xyz, t.position) + pc.depthPlane.w);
  t.normal = denoiseGuideNormal(g);
  t.value = t.valid ? v : vec4(0.0);
  t.l = luminance(t.value.rgb);
  t.variance = t.value.a;
  // Frozen: converged (std <= skipRelativeStd l). An empty pixel (l = 0) is not: its 0 is one
  // draw of an unknown density, and the same-mean weight lets a sparse neighbour (a deposit or
  // two: (l / std)^2 = N small) spread into it while a dense flank (N large) does not.
  t.frozen =
      t.valid && t.l > 0.0 && t.variance <= pc.skipRelativeStd * pc.skipRelativeStd * t.l * t.l;
  return t;
}

float pairWeight(DenoiseTap a, DenoiseTap b) {
  return denoisePairWeight(a, b,
                           denoiseWeightScales(pc.sigmaPlane, pc.sigmaNormal, pc.sigmaLuminance));
}

// The kernel (shared/denoise.h kDenoiseAtrousRadiusConstantId): radius 2, the B3-spline taps
// h = (3/8, 1/4, 1/16) (Dammertz et al. 2010), or radius 1, the linear B-spline h = (1/2, 1/4).
// Both are separable, sum to 1 and are symmetric, which is all the energy-conserving kernel a_pq
// needs (denoise_atrous).
layout(constant_id = kDenoiseAtrousRadiusConstantId) const int kAtrousRadius = 2;
const int kAtrousSide = 2 * kAtrousRadius + 1;
const int kAtrousTaps = kAtrousSide * kAtrousSide - 1;  // non-centre

// The i-th of the non-centre offsets of the kernel, in taps (not pixels).
ivec2 atrousOffset(int i) {
  int k = i < kAtrousTaps / 2 ? i : i + 1;  // skip the centre
  return ivec2(k % kAtrousSide - kAtrousRadius, k / kAtrousSide - kAtrousRadius);
}

float atrousH(int k) {
  return kAtrousRadius == 2 ? kDenoiseB3[k] : (k == 0 ? 0.5 : 0.25);
}

float atrousTapWeight(ivec2 d) {
  return atrousH(abs(d.x)) * atrousH(abs(d.y));
}

// Offsets i >= kAtrousTaps / 2 follow the centre in row-major order (forward), and offset
// kAtrousTaps - 1 - i is -offset(i): the pair (p, p + offset(i) step) is stored once, at p in
// slot i - kAtrousTaps / 2 when i is forward, else at p + offset(i) step in the slot of its
// mirror. denoise_pairs evaluates each pair once (12 a pixel for the 5x5, not the 48 of the two
// stages evaluating it from both ends, as before; they are the same float: the pair weight is
// symmetric, its operands commute).
const int kAtrousForward = kAtrousTaps / 2;

bool forwardTap(int i) {
  return i >= kAtrousForward;
}

// The forward slots' words: slots 2k and 2k + 1 of pixel p in word k.
const int kAtrousPairWords = (kAtrousTaps / 2 + 1) / 2;

uint pairWordIndex(int word, ivec2 p) {
  return (uint(word) * pc.size.y + uint(p.y)) * pc.size.x + uint(p.x);
}

// The weights are stored as 16-bit unorm (w is in [0, 1]: a product of exponentials and a
// clamped cosine power): half the traffic of floats, and both ends of a pair read the one
// stored value, so the kernel stays symmetric and the iteration conserves energy exactly
// whatever the rounding (denoise_atrous). The rounding (1.5e-5) is far below the weights'
// own tolerance: a w under 7.6e-6 becomes 0 and moves nothing.
float storedSlot(int slot, ivec2 p) {
  return unpackUnorm2x16(pairs[pairWordIndex(slot >> 1, p)])[slot & 1];
}

// The stored w(q, q + offset(i) step) (no kernel tap h): 0 where the partner is outside the
// image, and where either pixel is background or frozen (denoisePairWeight).
float storedPairWeight(ivec2 q, int i) {
  if (forwardTap(i)) return storedSlot(i - kAtrousForward, q);
  ivec2 p = q + atrousOffset(i) * int(pc.stepSize);
  // Branch-free, as loadTap: the read at a clamped pixel, the outside a select.
  float w =
      storedSlot(kAtrousTaps - 1 - i - kAtrousForward, clamp(p, ivec2(0), ivec2(pc.size) - 1));
  return insideImage(p, pc.size) ? w : 0.0;
}

// The list of denoise_pairs and denoise_weights (0) and that of denoise_atrous (1).
const uint kTileListWeights = 0u;
const uint kTileListAtrous = 1u;

// This workgroup's tile: with the tile skip, entry gl_WorkGroupID.x of the stage's list
// (denoise_tile_lists; `clear`: nothing within reach, zeros to write), else the grid's.
struct WorkTile {
  ivec2 tile;
  uint index;  // in the tile buffers
  bool clear;
};

WorkTile workTile(uint list) {
  uvec2 grid = tileGrid(pc.size);
  WorkTile w;
  if (pc.skipInactiveTiles == 0u) {
    w.tile = ivec2(gl_WorkGroupID.xy);
    w.index = tileIndex(w.tile, grid);
    w.clear = false;
    return w;
  }
  uint entry = tileLists[kDenoiseTileListsHeader + list * grid.x * grid.y + gl_WorkGroupID.x];
  w.index = entry & ~kDenoiseTileClear;
  w.tile = ivec2(w.index % grid.x, w.index / grid.x);
  w.clear = (entry & kDenoiseTileClear) != 0u;
  return w;
}

// The pixel of this invocation in `tile`.
ivec2 workPixel(WorkTile w) {
  return w.tile * int(kDenoiseTile) + ivec2(gl_LocalInvocationID.xy);
}

#endif
