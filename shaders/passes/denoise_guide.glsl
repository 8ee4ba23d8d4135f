// The denoiser's guide texel (shared/denoise.h, "The guide"): the G-buffer's world position (its
// float bits) and normal (octahedral, packSnorm2x16: within 0.004 degrees) in one rgba32ui texel,
// background a NaN position. Written by denoise_temporal, read by its history taps and the
// a-trous stages. Include after shared/optics.h.
#ifndef CAUSTICS_DENOISE_GUIDE_GLSL
#define CAUSTICS_DENOISE_GUIDE_GLSL

const uint kDenoiseGuideBackground = 0x7fc00000u;  // a quiet NaN: no G-buffer position has it

// position: the G-buffer's (world position, linear depth; background depth <= 0).
uvec4 encodeDenoiseGuide(vec4 position, vec3 normal) {
  if (position.w <= 0.0) return uvec4(kDenoiseGuideBackground, 0u, 0u, 0u);
  return uvec4(floatBitsToUint(position.xyz), packSnorm2x16(octEncode(normal)));
}

bool denoiseGuideValid(uvec4 g) {
  return g.x != kDenoiseGuideBackground;
}

vec3 denoiseGuidePosition(uvec4 g) {
  return uintBitsToFloat(g.xyz);
}

vec3 denoiseGuideNormal(uvec4 g) {
  return octDecode(unpackSnorm2x16(g.w));
}

#endif
