// Access to a caustic accumulation buffer (layout: shared/caustics.h).
//
// The includer chooses where the buffer is bound:
//   #define CAUSTICS_ACCUM_SET <set>          (default 0)
//   #define CAUSTICS_ACCUM_BINDING <binding>  (default kCausticBindingAccumulation)
// Readers: vec3 readCaustic(uint pixel) decodes float or fixed point, chosen by the
//   specialization constant constant_id = kCausticsFixedPointConstantId (0) `causticsFixedPoint`
//   (host: 1 when !caps().bufferFloat32AtomicAdd, i.e. when caustic_trace_fixed.rgen.spv is used).
// Writers (caustic_trace): #define CAUSTICS_ACCUM_WRITE and CAUSTICS_FIXED_POINT (0/1) before
//   including; addCaustic(pixel, radiance, u) adds atomically (u: uniform [0,1) for stochastic
//   rounding in fixed point) and counts the deposit (word kCausticCountWord). Returns 1 when a
//   fixed-point word saturated. The float variant
//   needs `#extension GL_EXT_shader_atomic_float : require` at the top of the shader.
// Include shared/caustics.h first.
#ifndef CAUSTICS_SHADERS_COMMON_CAUSTICS_GLSL
#define CAUSTICS_SHADERS_COMMON_CAUSTICS_GLSL

#ifndef CAUSTICS_ACCUM_SET
#define CAUSTICS_ACCUM_SET 0
#endif
#ifndef CAUSTICS_ACCUM_BINDING
#define CAUSTICS_ACCUM_BINDING 10
#endif

layout(set = CAUSTICS_ACCUM_SET, binding = CAUSTICS_ACCUM_BINDING,
       scalar) buffer CausticAccumWords {
  uint causticWords[];
};

#ifndef CAUSTICS_ACCUM_WRITE
layout(constant_id = 0) const uint causticsFixedPoint = 0u;

vec3 readCaustic(uint pixel) {
  uint base = pixel * kCausticWordsPerPixel;
  uvec3 w = uvec3(causticWords[base], causticWords[base + 1u], causticWords[base + 2u]);
  if (causticsFixedPoint != 0u) return vec3(w) * kCausticFixedScale;
  return uintBitsToFloat(w);
}
#else

#if CAUSTICS_FIXED_POINT
uint addCausticWord(uint index, float v, float u) {
  uint add = uint(min(floor(v / kCausticFixedScale + u), 4294967040.0));
  if (add == 0u) return 0u;
  uint old = atomicAdd(causticWords[index], add);
  if (old > kCausticFixedSaturated - add) {
    // Wrapped: pin the word at the saturated value (later wrapping adds pin it again).
    atomicMax(causticWords[index], kCausticFixedSaturated);
    return 1u;
  }
  return 0u;
}
#else
layout(set = CAUSTICS_ACCUM_SET, binding = CAUSTICS_ACCUM_BINDING,
       scalar) buffer CausticAccumFloats {
  float causticFloats[];
};
uint addCausticWord(uint index, float v, float u) {
  if (v != 0.0) atomicAdd(causticFloats[index], v);
  return 0u;
}
#endif

// One deposit: its radiance and +1 on the pixel's deposit count (shared/caustics.h).
uint addCaustic(uint pixel, vec3 radiance, float u) {
  uint base = pixel * kCausticWordsPerPixel;
  uint sat = addCausticWord(base, radiance.r, u);
  sat |= addCausticWord(base + 1u, radiance.g, u);
  sat |= addCausticWord(base + 2u, radiance.b, u);
  atomicAdd(causticWords[base + kCausticCountWord], 1u);
  return sat;
}
#endif

#endif
