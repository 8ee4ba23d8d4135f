#version 460
// Observation miss (miss index 1): the path left the scene.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "common/payload.glsl"

layout(location = 0) rayPayloadInEXT HitPayload payload;

void main() {
  payload.t = -1.0;
}
