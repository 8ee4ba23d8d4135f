#version 460
// Denoiser stage 2a (docs/runtime.md, "Denoising"): the pair weights of one a-trous iteration.
// The edge-stopping weight w(p, q) (denoise_common.glsl) is symmetric, so each pair is evaluated
// once: every foreground pixel p writes w(p, p + d step) for the forward half of the kernel's
// offsets d (denoise_tap.glsl forwardTap: 12 of the 5x5's 24, 4 of the 3x3's 8; two unorm16 a
// uint, storedSlot), read from this iteration's input (luminance and its variance) and the
// guide. denoise_weights sums them into
// W_p, denoise_atrous gathers with them: before, both stages evaluated every pair from both ends
// (48 evaluations a pixel for the 5x5), and the evaluation, not the loads, is what a tap costs
// on Hopper (docs/bench/README.md, "The denoiser's cost").
// Host: set 0 = kDenoiseAtrousBinding* (output, weights and output tiles unused), push
// DenoiseAtrousPush; one workgroup per tile: ceil(size / 8), or with the tile skip indirectly
// over denoise_tile_lists' list 0 (the tiles with an active input within twice the kernel's
// reach; the others keep older pair weights, docs/runtime.md "Tiles").
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "shared/optics.h"
#include "passes/denoise_common.glsl"
#include "passes/denoise_guide.glsl"
#include "passes/denoise_tap.glsl"

void main() {
  ivec2 p = workPixel(workTile(kTileListWeights));
  if (!insideImage(p, pc.size)) return;
  DenoiseTap a = loadTap(p);
  bool sends = a.valid && !a.frozen;
  for (int k = 0; k < kAtrousPairWords; ++k) {
    vec2 w = vec2(0.0);
    for (int j = 0; j < 2; ++j) {
      int i = kAtrousForward + 2 * k + j;  // the 3x3's 4 and the 5x5's 12 slots fill their words
      if (sends) w[j] = pairWeight(a, loadTap(p + atrousOffset(i) * int(pc.stepSize)));
    }
    pairs[pairWordIndex(k, p)] = packUnorm2x16(w);
  }
}
