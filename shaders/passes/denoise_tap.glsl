// The a-trous stages' shared interface (denoise_weights, denoise_atrous): their workgroup, push
// constants and set 0 (shared/denoise.h kDenoiseAtrousBinding*; denoise_atrous adds its output
// image), the tile activity (denoise_tiles.glsl), and their reads of one pixel: the G-buffer and
// the iteration's input (rgb, variance of its luminance) as a DenoiseTap. Include after
// shared/denoise.h and passes/denoise_common.glsl.
#ifndef CAUSTICS_DENOISE_TAP_GLSL
#define CAUSTICS_DENOISE_TAP_GLSL

layout(local_size_x = 8, local_size_y = 8) in;  // one workgroup per tile (kDenoiseTile)
layout(push_constant, scalar) uniform Push {
  DenoiseAtrousPush pc;
};
layout(set = 0, binding = kDenoiseAtrousBindingInput, rgba32f) uniform readonly image2D src;
layout(set = 0, binding = kDenoiseAtrousBindingPosition, rgba32f) uniform readonly image2D position;
layout(set = 0, binding = kDenoiseAtrousBindingNormal, rgba16f) uniform readonly image2D normals;
// W_p: denoise_weights writes it, denoise_atrous reads it.
layout(set = 0, binding = kDenoiseAtrousBindingWeights, r32f) uniform image2D weights;
layout(set = 0, binding = kDenoiseAtrousBindingInputTiles, scalar) readonly buffer InTiles {
  uint inTiles[];
};
// Written by denoise_atrous (the output's tile activity).
layout(set = 0, binding = kDenoiseAtrousBindingOutputTiles, scalar) writeonly buffer OutTiles {
  uint outTiles[];
};

#define DENOISE_TILES_INPUT
#include "passes/denoise_tiles.glsl"

DenoiseTap loadTap(ivec2 q) {
  DenoiseTap t;
  t.valid = false;
  t.frozen = false;
  t.value = vec4(0.0);
  t.position = vec3(0.0);
  t.depth = 0.0;
  t.normal = vec3(0.0);
  t.l = 0.0;
  t.variance = 0.0;
  if (!insideImage(q, pc.size)) return t;
  vec4 pos = imageLoad(position, q);
  if (pos.w <= 0.0) return t;
  vec4 g = imageLoad(src, q);
  t.value = g;
  t.valid = true;
  t.position = pos.xyz;
  t.depth = pos.w;
  t.normal = imageLoad(normals, q).xyz;
  t.l = luminance(g.rgb);
  t.variance = g.a;
  // Frozen: converged (std <= skipRelativeStd l). An empty pixel (l = 0) is not: its 0 is one
  // draw of an unknown density, and the same-mean weight lets a sparse neighbour (a deposit or
  // two: (l / std)^2 = N small) spread into it while a dense flank (N large) does not.
  t.frozen = t.l > 0.0 && t.variance <= pc.skipRelativeStd * pc.skipRelativeStd * t.l * t.l;
  return t;
}

float pairWeight(DenoiseTap a, DenoiseTap b) {
  return denoisePairWeight(a, b, pc.sigmaPlane, pc.sigmaNormal, pc.sigmaLuminance);
}

// The i-th of the 24 non-centre offsets of the 5x5 kernel, in taps (not pixels).
ivec2 atrousOffset(int i) {
  int k = i < 12 ? i : i + 1;  // skip the centre (k = 12)
  return ivec2(k % 5 - 2, k / 5 - 2);
}

float atrousTapWeight(ivec2 d) {
  return kDenoiseB3[abs(d.x)] * kDenoiseB3[abs(d.y)];
}

#endif
