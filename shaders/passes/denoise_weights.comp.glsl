#version 460
// Denoiser stage 2b (docs/runtime.md, "Denoising"): the normalisation of one a-trous iteration.
// Each foreground pixel p exchanges with its 5x5 or 3x3 footprint (denoise_tap.glsl's kernel h,
// taps spaced stepSize px) in proportion to h w(p, q) (denoise_common.glsl's symmetric pair weight,
// which denoise_pairs stored once per pair); this pass writes W_p = sum_q h w(p, q) (the centre
// tap h_0^2 included, so W_p > 0), denoise_atrous divides by it. Host: set 0 =
// kDenoiseAtrousBinding* (output and output tiles unused), push DenoiseAtrousPush; dispatched as
// denoise_pairs (list 0 with the tile skip: unlisted tiles write nothing).
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "shared/optics.h"
#include "passes/denoise_common.glsl"
#include "passes/denoise_guide.glsl"
#include "passes/denoise_tap.glsl"

void main() {
  ivec2 p = workPixel(workTile(kTileListWeights));
  if (!insideImage(p, pc.size)) return;
  float sum = atrousH(0) * atrousH(0);
  // A background or frozen pixel's pairs are all 0 (denoise_pairs): W_p = h_0^2, read from its
  // own texels instead of its 24 pair weights (most of a sunlit layer is frozen: the pool's
  // a-trous took 1.41x its time reading them, docs/bench/denoiser-2026-12-25-c).
  DenoiseTap a = loadTap(p);
  if (a.valid && !a.frozen) {
    for (int i = 0; i < kAtrousTaps; ++i)
      sum += atrousTapWeight(atrousOffset(i)) * storedPairWeight(p, i);
  }
  imageStore(weights, p, vec4(sum, 0.0, 0.0, 0.0));
}
