// Helpers of the caustic denoiser's shaders (denoise_temporal, denoise_weights, denoise_atrous).
#ifndef CAUSTICS_DENOISE_COMMON_GLSL
#define CAUSTICS_DENOISE_COMMON_GLSL

// Rec. 709 luminance of linear RGB: the scalar whose moments and differences drive the filter.
float luminance(vec3 c) {
  return dot(c, vec3(0.2126, 0.7152, 0.0722));
}

bool finite3(vec3 v) {
  return !any(isnan(v)) && !any(isinf(v));
}

bool insideImage(ivec2 q, uvec2 size) {
  return all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, ivec2(size)));
}

// The B3-spline taps h = (3/8, 1/4, 1/16) of |offset| 0, 1, 2 (Dammertz et al. 2010).
const float kDenoiseB3[3] = float[3](3.0 / 8.0, 1.0 / 4.0, 1.0 / 16.0);

// What the a-trous weight of a pair reads at one pixel: G-buffer and the iteration's input (its
// luminance and the variance of that luminance). valid: a foreground pixel inside the image.
struct DenoiseTap {
  vec3 position;
  float invDepth;  // 1 / linear view depth
  vec3 normal;
  vec4 value;  // the input: rgb, variance of its luminance
  float l;     // luminance(value.rgb)
  float variance;
  bool valid;
  bool frozen;  // converged (denoise_tap.glsl): it neither sends nor receives
};

// The edge-stopping weight of a pair (SVGF, Schied et al. 2017, eq. 3-5), symmetric in a and b
// so that the kernel a_pq it defines is symmetric (denoise_atrous):
//   w_plane = exp(-max(|n_a.(x_b - x_a)| / z_a, |n_b.(x_a - x_b)| / z_b) / sigmaPlane),
//   w_n     = max(0, n_a.n_b)^sigmaNormal,
//   w_l     = exp(-(l_a - l_b)^2 / (2 sigmaLuminance^2 (var_a + var_b))):
// a test of "same mean": l_a - l_b has variance var_a + var_b where both estimate one signal, so
// luminances more than a couple of shot-noise standard deviations apart are different signals (a
// focus and its dark flank) and exchange nothing, within them they are one and average.
// Evaluated as one exp2 of the sum of the three exponents (w_n's as sigmaNormal log2(n_a.n_b)):
// a pair costs a log2, an exp2 and a reciprocal, where three exponentials, a power and three
// divisions cost twice the special-function work (the a-trous stages evaluate 48 pairs a pixel).
struct DenoiseWeightScales {
  float plane;      // log2(e) / sigmaPlane
  float normal;     // sigmaNormal
  float luminance;  // 2 sigmaLuminance^2 / log2(e)
};

DenoiseWeightScales denoiseWeightScales(float sigmaPlane, float sigmaNormal, float sigmaLuminance) {
  const float kLog2e = 1.4426950408889634;
  return DenoiseWeightScales(kLog2e / sigmaPlane, sigmaNormal,
                             2.0 * sigmaLuminance * sigmaLuminance / kLog2e);
}

float denoisePairWeight(DenoiseTap a, DenoiseTap b, DenoiseWeightScales k) {
  if (!a.valid || !b.valid || a.frozen || b.frozen) return 0.0;
  vec3 ab = b.position - a.position;
  float plane = max(abs(dot(a.normal, ab)) * a.invDepth, abs(dot(b.normal, ab)) * b.invDepth);
  float cosine = dot(a.normal, b.normal);
  // max(0, cos)^sigmaNormal: 0 for cos <= 0 (1 when sigmaNormal = 0, as pow(0, 0)).
  float normalTerm = k.normal == 0.0 ? 0.0 : cosine > 0.0 ? k.normal * log2(cosine) : -1e30;
  float dl = a.l - b.l;
  float lumTerm = dl * dl / (k.luminance * (a.variance + b.variance) + 1e-30);
  return exp2(normalTerm - plane * k.plane - lumTerm);
}

// The tile of pixel q (kDenoiseTile px a side) and the tile grid of an image.
uvec2 denoiseTileCount(uvec2 size) {
  return (size + uvec2(kDenoiseTile - 1u)) / kDenoiseTile;
}

#endif
