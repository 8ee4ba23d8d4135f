#version 460
// Denoiser stage 1 (docs/runtime.md, "Denoising"): temporal accumulation of one stochastic layer
// (a caustic layer or shading's Monte Carlo part, direct_sampled).
// Reprojects last frame's history with gbuffer.motion (bilinear, each tap kept only where last
// frame's surface lies on this pixel's tangent plane and has a similar normal: disocclusions get
// no history), clamps it per channel to [min(mean, c) - k std, max(mean, c) + k std] of the
// current frame's 3x3 (k = clampSigma, std at least the history's per-frame std), blends
//   c = mix(h_clamped, c_frame, alpha),  alpha = max(1 / (len + 1), 1 / maxHistory),
// and accumulates the luminance moments E[l], E[l^2] the same way (SVGF, Schied et al. 2017,
// sec. 4.2). The variance handed to the a-trous stage is that of the mean: (E[l^2] - E[l]^2) / len
// (3x3 spatial variance while len < kDenoiseMinMomentsHistory).
// Host: set 0 = shared/denoise.h's kDenoiseTemporalBinding*; push DenoiseTemporalPush;
// specialization constant kCausticsFixedPointConstantId (the caustic words' encoding);
// dispatch ceil(size / 8).
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "shared/caustics.h"
#include "passes/denoise_common.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(push_constant, scalar) uniform Push {
  DenoiseTemporalPush pc;
};
layout(set = 0, binding = kDenoiseTemporalBindingCaustics, scalar) readonly buffer Caustics {
  uint words[];
};
layout(set = 0, binding = kDenoiseTemporalBindingPosition,
       rgba32f) uniform readonly image2D position;
layout(set = 0, binding = kDenoiseTemporalBindingNormal, rgba16f) uniform readonly image2D normals;
layout(set = 0, binding = kDenoiseTemporalBindingMotion) uniform sampler2D motion;
layout(set = 0, binding = kDenoiseTemporalBindingPrevPosition,
       rgba32f) uniform readonly image2D prevPosition;
layout(set = 0, binding = kDenoiseTemporalBindingPrevNormal,
       rgba32f) uniform readonly image2D prevNormal;
layout(set = 0, binding = kDenoiseTemporalBindingCurPosition,
       rgba32f) uniform writeonly image2D curPosition;
layout(set = 0, binding = kDenoiseTemporalBindingCurNormal,
       rgba32f) uniform writeonly image2D curNormal;
layout(set = 0, binding = kDenoiseTemporalBindingPrevColor,
       rgba32f) uniform readonly image2D prevColor;
layout(set = 0, binding = kDenoiseTemporalBindingPrevMoments,
       rgba32f) uniform readonly image2D prevMoments;
layout(set = 0, binding = kDenoiseTemporalBindingCurColor,
       rgba32f) uniform writeonly image2D curColor;
layout(set = 0, binding = kDenoiseTemporalBindingCurMoments,
       rgba32f) uniform writeonly image2D curMoments;
layout(set = 0, binding = kDenoiseTemporalBindingOutput,
       rgba32f) uniform writeonly image2D outColor;
layout(constant_id = kCausticsFixedPointConstantId) const uint kFixedPoint = 0u;

float decodeWord(uint w) {
  return pc.floatWords != 0u ? uintBitsToFloat(w) : decodeCausticWord(w, kFixedPoint != 0u);
}

// This frame's caustic radiance at q; non-finite or negative words read as 0 (never propagate).
vec3 loadCaustic(ivec2 q) {
  uint i = 3u * (uint(q.y) * pc.size.x + uint(q.x));
  vec3 c = vec3(decodeWord(words[i]), decodeWord(words[i + 1u]), decodeWord(words[i + 2u]));
  return finite3(c) ? max(c, vec3(0.0)) : vec3(0.0);
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (!insideImage(p, pc.size)) return;
  vec4 pos = imageLoad(position, p);
  vec3 n = imageLoad(normals, p).xyz;
  if (pc.writeGeometry != 0u) {
    imageStore(curPosition, p, pos);
    imageStore(curNormal, p, vec4(n, 0.0));
  }
  if (pos.w <= 0.0) {  // background: no caustic, no history
    imageStore(curColor, p, vec4(0.0));
    imageStore(curMoments, p, vec4(0.0));
    imageStore(outColor, p, vec4(0.0));
    return;
  }
  vec3 c = loadCaustic(p);

  // The current frame's 3x3 statistics over foreground pixels (the clamp box, the early variance).
  vec3 s1 = vec3(0.0), s2 = vec3(0.0);
  float l1 = 0.0, l2 = 0.0, count = 0.0;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      ivec2 q = p + ivec2(dx, dy);
      if (!insideImage(q, pc.size) || imageLoad(position, q).w <= 0.0) continue;
      vec3 v = loadCaustic(q);
      float l = luminance(v);
      s1 += v;
      s2 += v * v;
      l1 += l;
      l2 += l * l;
      count += 1.0;
    }
  }
  vec3 mean = s1 / count;
  vec3 sd = sqrt(max(s2 / count - mean * mean, vec3(0.0)));

  // Bilinear reprojection; a tap counts only on the same surface (plane distance, normal).
  vec2 prevPixel = vec2(p) + 0.5 - texelFetch(motion, p, 0).xy;
  vec2 f = prevPixel - 0.5;
  ivec2 base = ivec2(floor(f));
  vec2 fr = f - floor(f);
  vec3 hColor = vec3(0.0);
  vec2 hMoments = vec2(0.0);
  float hLength = 0.0, hWeight = 0.0;
  if (pc.resetHistory == 0u) {
    for (int j = 0; j <= 1; ++j) {
      for (int i = 0; i <= 1; ++i) {
        float w = (i == 0 ? 1.0 - fr.x : fr.x) * (j == 0 ? 1.0 - fr.y : fr.y);
        ivec2 q = base + ivec2(i, j);
        if (w <= 0.0 || !insideImage(q, pc.size)) continue;
        vec4 pp = imageLoad(prevPosition, q);
        if (pp.w <= 0.0) continue;
        if (abs(dot(n, pp.xyz - pos.xyz)) > kDenoisePlaneTolerance * pos.w) continue;
        if (dot(n, imageLoad(prevNormal, q).xyz) < kDenoiseNormalCos) continue;
        vec4 hc = imageLoad(prevColor, q);
        hColor += w * hc.rgb;
        hLength += w * hc.a;
        hMoments += w * imageLoad(prevMoments, q).xy;
        hWeight += w;
      }
    }
  }
  float len = 0.0;
  if (hWeight > 1e-3) {
    hColor /= hWeight;
    hMoments /= hWeight;
    len = hLength / hWeight;
    if (!finite3(vec3(hColor)) || !finite3(vec3(hMoments, len))) len = 0.0;
  }
  float maxHistory = float(pc.maxHistory);
  float alpha = len > 0.0 ? max(1.0 / (len + 1.0), 1.0 / maxHistory) : 1.0;
  float newLength = min(len + 1.0, maxHistory);
  // Clamp: history that disagrees with what this frame sees nearby (lag after motion, a
  // reprojection error) is pulled into the neighbourhood's range mean +- clampSigma * std. At low
  // ray counts a frame's 3x3 is often empty (std 0) where the history holds a converged glow, so
  // the std is at least the history's own per-frame std (its moments, per channel in proportion
  // to its colour): a box that only rejects history the frame's noise cannot explain.
  if (len > 0.0) {
    float hLum = luminance(hColor);
    float frameStd = sqrt(max(hMoments.y - hMoments.x * hMoments.x, 0.0));
    vec3 temporalStd = hLum > 0.0 ? frameStd * hColor / hLum : vec3(0.0);
    vec3 halfWidth = pc.clampSigma * max(sd, temporalStd);
    // The box spans this pixel's own value too: a one-pixel focus line lies far above its 3x3
    // mean + 2 std (a peak among 8 dark pixels: mean + 2 std = 0.74 peak), and a box around the
    // mean alone would darken it every frame, whatever the ray count.
    hColor = clamp(hColor, min(mean, c) - halfWidth, max(mean, c) + halfWidth);
  }
  vec3 color = len > 0.0 ? mix(hColor, c, alpha) : c;
  float lum = luminance(c);
  vec2 moments = len > 0.0 ? mix(hMoments, vec2(lum, lum * lum), alpha) : vec2(lum, lum * lum);
  float variance = newLength < float(kDenoiseMinMomentsHistory)
                       ? max(l2 / count - (l1 / count) * (l1 / count), 0.0)
                       : max(moments.y - moments.x * moments.x, 0.0);
  imageStore(curColor, p, vec4(color, newLength));
  imageStore(curMoments, p, vec4(moments, 0.0, 0.0));
  imageStore(outColor, p, vec4(color, variance / newLength));
}
