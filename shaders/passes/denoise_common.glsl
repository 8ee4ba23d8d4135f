// Helpers of the caustic denoiser's shaders (denoise_temporal, denoise_atrous).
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

#endif
