#version 460
// Denoiser stage 2a (docs/runtime.md, "Denoising"): the normalisation of one a-trous iteration.
// Each foreground pixel p exchanges with its 5x5 footprint (B3-spline taps h spaced stepSize
// px) in proportion to h w(p, q) (denoise_common.glsl's symmetric pair weight, read from this
// iteration's input: luminance and its variance); this pass writes W_p = sum_q h w(p, q) (the
// centre tap h_0^2 = 9/64 included, so W_p > 0), denoise_atrous divides by it. Host: set 0 =
// kDenoiseAtrousBinding* (output and output tiles unused), push DenoiseAtrousPush; dispatch
// ceil(size / 8) (one workgroup per tile: inactive tiles write nothing).
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "passes/denoise_common.glsl"
#include "passes/denoise_tap.glsl"

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  // denoise_atrous reads W_p of every pixel within reach (2 steps) of an active one: a tile with
  // nothing within that reach is never read (the same test as denoise_atrous's).
  if (pc.skipInactiveTiles != 0u && !footprintActive(2u * pc.stepSize)) return;
  if (!insideImage(p, pc.size)) return;
  DenoiseTap a = loadTap(p);
  float sum = kDenoiseB3[0] * kDenoiseB3[0];
  if (a.valid && !a.frozen) {
    for (int i = 0; i < 24; ++i) {
      ivec2 d = atrousOffset(i);
      DenoiseTap b = loadTap(p + d * int(pc.stepSize));
      sum += atrousTapWeight(d) * pairWeight(a, b);
    }
  }
  imageStore(weights, p, vec4(sum, 0.0, 0.0, 0.0));
}
