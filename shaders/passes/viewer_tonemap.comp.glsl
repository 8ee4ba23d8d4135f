#version 460
// The viewer's display transform with progressive accumulation: while the view rests, accum sums
// the frames' hdr and the display is their mean (caustics-render --frames N averages the same way),
// then ldr = sRGB(ACES(exposure * mean)), the curve of caustics_image's PNG writer (Narkowicz 2015
// ACES fit, then IEC 61966-2-1): a viewer screenshot matches caustics-render's PNG of the frames.
// Host: set 0 = {0: hdr (rgba32f), 1: ldr (rgba8), 2: accum (rgba32f)}, push constants
// TonemapPush (sampleCount 1 restarts the sum); dispatch ceil(size / 8).
#extension GL_GOOGLE_include_directive : require

#include "shared/viewer.h"

layout(local_size_x = 8, local_size_y = 8) in;
layout(push_constant, scalar) uniform Push {
  TonemapPush pc;
};
layout(set = 0, binding = kTonemapBindingHdr, rgba32f) uniform readonly image2D hdr;
layout(set = 0, binding = kTonemapBindingLdr, rgba8) uniform writeonly image2D ldr;
layout(set = 0, binding = kTonemapBindingAccum, rgba32f) uniform image2D accum;

vec3 aces(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgbEncode(vec3 y) {
  return mix(12.92 * y, 1.055 * pow(y, vec3(1.0 / 2.4)) - 0.055, greaterThan(y, vec3(0.0031308)));
}

void main() {
  uvec2 pixel = gl_GlobalInvocationID.xy;
  if (any(greaterThanEqual(pixel, pc.size))) return;
  vec3 sum = imageLoad(hdr, ivec2(pixel)).rgb;
  if (pc.sampleCount > 1u) sum += imageLoad(accum, ivec2(pixel)).rgb;
  imageStore(accum, ivec2(pixel), vec4(sum, 1.0));
  vec3 x = pc.exposure * (sum / float(max(pc.sampleCount, 1u)));
  // NaN and negative inputs map to 0, as in image::toneMapChannel.
  x = mix(vec3(0.0), x, greaterThan(x, vec3(0.0)));
  vec3 y = aces(x);
  if (pc.encodeSrgb != 0u) y = srgbEncode(y);
  imageStore(ldr, ivec2(pixel), vec4(y, 1.0));
}
