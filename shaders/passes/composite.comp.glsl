#version 460
// Composite: hdr = direct + observation + caustics_illumination + caustics_mixed. The caustic
// buffers are optional (hasIllumination / hasMixed = 0: a dummy is bound and read as 0); their
// format is shared/caustics.h's: 3 words per pixel, float bits or fixed point
// (specialization constant kCausticsFixedPointConstantId = 1, scale kCausticFixedScale).
// Host: set 0 = {0: direct, 1: observation (rgba32f storage images), 2, 3: caustic buffers,
// 4: hdr (rgba32f)}, push constants CompositePush; dispatch ceil(size / 8).
#extension GL_GOOGLE_include_directive : require

#include "shared/render_passes.h"
#include "shared/caustics.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(push_constant, scalar) uniform Push { CompositePush pc; };
layout(set = 0, binding = kCompositeBindingDirect, rgba32f) uniform readonly image2D direct;
layout(set = 0, binding = kCompositeBindingObservation, rgba32f) uniform readonly image2D
    observation;
layout(set = 0, binding = kCompositeBindingIllumination, scalar) readonly buffer Illumination {
  uint illumination[];
};
layout(set = 0, binding = kCompositeBindingMixed, scalar) readonly buffer Mixed { uint mixed[]; };
layout(constant_id = kCausticsFixedPointConstantId) const uint kFixedPoint = 0u;

float decodeWord(uint w) {
  return kFixedPoint != 0u ? float(w) * kCausticFixedScale : uintBitsToFloat(w);
}
layout(set = 0, binding = kCompositeBindingHdr, rgba32f) uniform writeonly image2D hdr;

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (any(greaterThanEqual(pixel, pc.size))) return;
  vec3 sum = imageLoad(direct, ivec2(pixel)).rgb + imageLoad(observation, ivec2(pixel)).rgb;
  uint i = 3u * (pixel.y * pc.size.x + pixel.x);
  if (pc.hasIllumination != 0u) {
    sum += vec3(decodeWord(illumination[i]), decodeWord(illumination[i + 1u]),
                decodeWord(illumination[i + 2u]));
  }
  if (pc.hasMixed != 0u) {
    sum += vec3(decodeWord(mixed[i]), decodeWord(mixed[i + 1u]), decodeWord(mixed[i + 2u]));
  }
  imageStore(hdr, ivec2(pixel), vec4(sum, 1.0));
}
