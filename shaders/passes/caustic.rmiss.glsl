#version 460
// Miss of the caustic rays: t < 0 marks "no surface". Host binds nothing it reads.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"

layout(location = 0) rayPayloadInEXT CausticHit hit;

void main() {
  hit.t = -1.0;
}
