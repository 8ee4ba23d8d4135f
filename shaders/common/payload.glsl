// The closest-hit payload of the observation pass (location 0).
#ifndef CAUSTICS_COMMON_PAYLOAD_GLSL
#define CAUSTICS_COMMON_PAYLOAD_GLSL

struct HitPayload {
  float t;  // < 0: miss
  uint instance;
  uint geometry;
  uint primitive;
  vec2 bary;
  uint frontFace;
};

#endif
