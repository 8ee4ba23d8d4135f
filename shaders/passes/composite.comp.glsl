#version 460
// Composite: hdr = direct (+ direct_sampled, shading's Monte Carlo part) + observation +
// caustics_illumination + caustics_mixed, each layer only where its bit of pc.layers is set. A
// caustic layer comes from its raw buffer (kCompositeSourceBuffer; shared/caustics.h's format: 4
// words per pixel, float bits or fixed point, specialization constant kCausticsFixedPointConstantId
// = 1, scale kCausticFixedScale), from the denoiser's image (kCompositeSourceDenoised, rgb) or is
// absent (kCompositeSourceNone: a dummy is bound and not read). Host: set 0 = {0: direct, 1:
// observation (rgba32f storage images), 2, 3: caustic buffers, 4: hdr (rgba32f), 5, 6: denoised
// caustic images (rgba32f), 7: direct_sampled (rgba32f)}, push constants CompositePush; dispatch
// ceil(size / 8).
#extension GL_GOOGLE_include_directive : require

#include "shared/render_passes.h"
#include "shared/caustics.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(push_constant, scalar) uniform Push {
  CompositePush pc;
};
layout(set = 0, binding = kCompositeBindingDirect, rgba32f) uniform readonly image2D direct;
layout(set = 0, binding = kCompositeBindingSampled, rgba32f) uniform readonly image2D sampled;
layout(set = 0, binding = kCompositeBindingSampledDenoised,
       rgba32f) uniform readonly image2D sampledDenoised;
layout(set = 0, binding = kCompositeBindingObservation,
       rgba32f) uniform readonly image2D observation;
layout(set = 0, binding = kCompositeBindingIllumination, scalar) readonly buffer Illumination {
  uint illumination[];
};
layout(set = 0, binding = kCompositeBindingMixed, scalar) readonly buffer Mixed {
  uint mixed[];
};
layout(constant_id = kCausticsFixedPointConstantId) const uint kFixedPoint = 0u;

float decodeWord(uint w) {
  return decodeCausticWord(w, kFixedPoint != 0u);
}
layout(set = 0, binding = kCompositeBindingHdr, rgba32f) uniform writeonly image2D hdr;
layout(set = 0, binding = kCompositeBindingIlluminationDenoised,
       rgba32f) uniform readonly image2D illuminationDenoised;
layout(set = 0, binding = kCompositeBindingMixedDenoised,
       rgba32f) uniform readonly image2D mixedDenoised;

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (any(greaterThanEqual(pixel, pc.size))) return;
  // All layers on: direct + observation + ..., the same float operations as before the mask.
  vec3 sum = ((pc.layers & 1u) != 0u
                  ? imageLoad(direct, ivec2(pixel)).rgb +
                        (pc.hasSampledDenoised != 0u ? imageLoad(sampledDenoised, ivec2(pixel)).rgb
                                                     : imageLoad(sampled, ivec2(pixel)).rgb)
                  : vec3(0.0)) +
             ((pc.layers & 2u) != 0u ? imageLoad(observation, ivec2(pixel)).rgb : vec3(0.0));
  uint i = kCausticWordsPerPixel * (pixel.y * pc.size.x + pixel.x);
  if ((pc.layers & 4u) != 0u) {
    if (pc.hasIllumination == kCompositeSourceBuffer) {
      sum += vec3(decodeWord(illumination[i]), decodeWord(illumination[i + 1u]),
                  decodeWord(illumination[i + 2u]));
    } else if (pc.hasIllumination == kCompositeSourceDenoised) {
      sum += imageLoad(illuminationDenoised, ivec2(pixel)).rgb;
    }
  }
  if ((pc.layers & 8u) != 0u) {
    if (pc.hasMixed == kCompositeSourceBuffer) {
      sum += vec3(decodeWord(mixed[i]), decodeWord(mixed[i + 1u]), decodeWord(mixed[i + 2u]));
    } else if (pc.hasMixed == kCompositeSourceDenoised) {
      sum += imageLoad(mixedDenoised, ivec2(pixel)).rgb;
    }
  }
  imageStore(hdr, ivec2(pixel), vec4(sum, 1.0));
}
