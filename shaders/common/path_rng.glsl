// The per-invocation random stream and small helpers shared by the path tracers (caustic_trace,
// caustic_trace_only, photon_map). common/specular_event.glsl expects rnd(), maxComponent() and
// kNoMedium from here. Needs shared/optics.h (pcgHash, uintToUnitFloat) included first.
#ifndef CAUSTICS_COMMON_PATH_RNG_GLSL
#define CAUSTICS_COMMON_PATH_RNG_GLSL

const uint kNoMedium = 0xFFFFFFFFu;  // a path outside every medium

// PCG hash chain: each invocation seeds rngState from its texel/pixel, ray and frame.
uint rngState;
float rnd() {
  rngState = pcgHash(rngState);
  return uintToUnitFloat(rngState);
}

float maxComponent(vec3 v) {
  return max(v.x, max(v.y, v.z));
}

#endif  // CAUSTICS_COMMON_PATH_RNG_GLSL
