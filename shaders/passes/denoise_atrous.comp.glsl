#version 460
// Denoiser stage 2c (docs/runtime.md, "Denoising"): one edge-aware a-trous iteration (SVGF,
// Schied et al. 2017; Dammertz et al. 2010) with a symmetric, doubly stochastic kernel:
//   out_q = (1 - sum_p a_pq) c_q + sum_p a_pq c_p,   a_pq = h(p - q) w(p, q) / max(W_p, W_q),
//   W_p = sum_q h(p - q) w(p, q)   (denoise_weights)
// over the kernel's taps (denoise_tap.glsl: 5x5 or 3x3 B-spline) spaced stepSize px, w the
// symmetric pair weight of denoise_common.glsl read from this iteration's input (luminance and its
// variance; the first input is the temporal result with the shot noise's variance) as
// denoise_pairs stored it, and the
// output's variance
//   var(out_q) = (1 - sum a_pq)^2 var_q + sum_p a_pq^2 var_p,
// so later, wider iterations compare smoother, surer values (SVGF eq. 2). The matrix a is
// symmetric with rows summing to 1, so its columns do too: the iteration conserves energy
// (sum_q out_q = sum_p c_p) and keeps a constant constant. SVGF's gather normalised at the
// receiver conserves no energy (on glass_sphere its first frame lost 35 % of the focus); a
// scatter normalised at the sender (a_pq = h w / W_p) conserves energy but not constants: it
// piled light up where a surface meets the background (pool's noise-free sunlit floor came out
// 5x worse than raw). A frozen pixel (converged: std below skipRelativeStd of its luminance)
// keeps its value; a pixel whose neighbours' shot noise says they differ by many standard
// deviations (a focus and its dark flank) exchanges nothing with them, so a focus stays a focus.
// Host: set 0 = kDenoiseAtrousBinding*; push DenoiseAtrousPush; one workgroup per tile:
// ceil(size / 8), or with the tile skip indirectly over denoise_tile_lists' list 1.
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "shared/optics.h"
#include "passes/denoise_common.glsl"
#include "passes/denoise_guide.glsl"
#include "passes/denoise_tap.glsl"

layout(set = 0, binding = kDenoiseAtrousBindingOutput, rgba32f) uniform writeonly image2D dst;

// One pixel's result (rgb, variance of its luminance): q keeps 1 - sum_p a_pq of its own value
// and receives a_pq c_p from each neighbour, a_pq = h w(p, q) / max(W_p, W_q) (symmetric).
vec4 filterPixel(ivec2 q) {
  DenoiseTap b = loadTap(q);
  vec4 c = b.value;
  if (!b.valid) return vec4(0.0);
  if (pc.copyOnly != 0u || b.frozen) return c;
  float wq = imageLoad(weights, q).r;
  vec3 sum = vec3(0.0);
  float keep = 1.0, variance = 0.0;
  for (int i = 0; i < kAtrousTaps; ++i) {
    ivec2 d = atrousOffset(i);
    // w > 0 only for a foreground, unfrozen p inside the image (denoise_pairs).
    float w = atrousTapWeight(d) * storedPairWeight(q, i);
    if (w <= 0.0) continue;
    ivec2 p = q + d * int(pc.stepSize);
    vec4 cp = imageLoad(src, p);
    float apq = w / max(imageLoad(weights, p).r, wq);
    sum += cp.rgb * apq;
    variance += apq * apq * cp.a;
    keep -= apq;
  }
  // An empty pixel (no colour, no variance) is the sum of what it receives: its own share is 0
  // whatever keep is (a pair of two empty pixels may be a stale weight where the tile skip left
  // it, docs/runtime.md "Tiles"; it moves nothing).
  if (c == vec4(0.0)) return vec4(sum, variance);
  // keep >= h_0^2 / W_q > 0: a_pq <= h w(p, q) / W_q and sum_p h w(p, q) = W_q - h_0^2.
  return vec4(c.rgb * keep + sum, keep * keep * c.a + variance);
}

void main() {
  WorkTile w = workTile(kTileListAtrous);
  ivec2 q = workPixel(w);
  bool inside = insideImage(q, pc.size);
  // Nothing within reach (the radius in steps) of this tile in the input, but a stale output:
  // zeros, no taps read (denoise_tile_lists; an unlisted tile's output is already 0).
  if (w.clear) {
    if (inside) imageStore(dst, q, vec4(0.0));
    if (gl_LocalInvocationIndex == 0u) outTiles[w.index] = 0u;
    return;
  }
  vec4 r = inside ? filterPixel(q) : vec4(0.0);
  if (inside) imageStore(dst, q, r);
  publishTileActivity(any(greaterThan(r, vec4(0.0))), w.index);
}
