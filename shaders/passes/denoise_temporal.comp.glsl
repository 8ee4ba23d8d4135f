#version 460
// Denoiser stage 1 (docs/runtime.md, "Denoising"): temporal accumulation of one stochastic layer
// (a caustic layer or shading's Monte Carlo part, direct_sampled).
// Reprojects last frame's history with gbuffer.motion (bilinear, each tap kept only where last
// frame's surface lies on this pixel's tangent plane and has a similar normal: disocclusions get
// no history), clamps its luminance to l_frame +- k std (k = clampSigma, std this frame's shot
// noise at the pixel), blends
//   c = mix(h_clamped, c_frame, alpha),  alpha = max(1 / (len + 1), 1 / maxHistory),
// and accumulates the moments E[l], E[l^2] (SVGF, Schied et al. 2017, sec. 4.2) and the counts
// per frame (E[N], E[min(N, 1)]; shading's layer: E[x^2]) the same way.
// The noise estimate exists from the first frame on (shared/denoise.h's noise models): for the
// caustic layers the shot noise, a pixel whose luminance l is a sum of deposits of mean size s
// has var(l) = s E[l] (a compound Poisson sum), with s the larger of the 3x3's luminance per
// deposit this frame and the history's (for the clamp also the pixel's own), and E[l] the larger
// of the pixel's and its 3x3's mean (an empty pixel beside deposits is uncertain, one with none
// around is not); for shading's layer its area-light and environment samples' squared
// luminance. From kDenoiseMinMomentsHistory frames on the temporal moments' variance may raise
// it. The variance handed to the a-trous stages is that of the temporal mean: var(l) / len. (The
// 3x3 spatial variance this replaces is the signal's contrast at a focus: it estimated a std of
// 10.9 where the error was 0.031, and the filter flattened the focus.) The pass also writes its
// output's 8x8 tile activity (denoise_tiles.glsl). Host: set 0 = shared/denoise.h's
// kDenoiseTemporalBinding*; push DenoiseTemporalPush (its writeGeometry dispatch writes this
// frame's guide, denoise_guide.glsl); specialization constant
// kCausticsFixedPointConstantId (the caustic words' encoding); dispatch ceil(size / 8), one
// workgroup per tile.
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "shared/caustics.h"
#include "shared/optics.h"
#include "passes/denoise_common.glsl"
#include "passes/denoise_guide.glsl"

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
layout(set = 0, binding = kDenoiseTemporalBindingPrevGuide,
       rgba32ui) uniform readonly uimage2D prevGuide;
layout(set = 0, binding = kDenoiseTemporalBindingGuide, rgba32ui) uniform writeonly uimage2D guide;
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
layout(set = 0, binding = kDenoiseTemporalBindingTiles, scalar) writeonly buffer OutTiles {
  uint outTiles[];
};
layout(constant_id = kCausticsFixedPointConstantId) const uint kFixedPoint = 0u;

#include "passes/denoise_tiles.glsl"

float decodeWord(uint w) {
  return pc.floatWords != 0u ? uintBitsToFloat(w) : decodeCausticWord(w, kFixedPoint != 0u);
}

uint wordIndex(ivec2 q) {
  return kCausticWordsPerPixel * (uint(q.y) * pc.size.x + uint(q.x));
}

// This frame's radiance at q; non-finite or negative words read as 0 (never propagate).
vec3 loadCaustic(ivec2 q) {
  uint i = wordIndex(q);
  vec3 c = vec3(decodeWord(words[i]), decodeWord(words[i + 1u]), decodeWord(words[i + 2u]));
  return finite3(c) ? max(c, vec3(0.0)) : vec3(0.0);
}

// This frame's counts at q (shared/caustics.h, the count word): (deposits N, min(N, 1)). The
// second is the mixed layer's count of independent samples: its deposits into one pixel all
// come from the one photon sphere the pixel's camera path left (shared/denoise.h).
vec2 loadCounts(ivec2 q) {
  uint n = words[wordIndex(q) + kCausticCountWord];
  return vec2(float(n), float(min(n, 1u)));
}

// shading's layer: the squared luminance of the pixel's area-light and environment samples (its
// count word, float bits: shared/denoise.h kDenoiseNoiseSamples), the variance of one sample.
float loadSampleVariance(ivec2 q) {
  float x = uintBitsToFloat(words[wordIndex(q) + kCausticCountWord]);
  return isnan(x) || isinf(x) ? 0.0 : x * x;
}

// The temporal result at p; returns whether it is active (a colour or a variance).
bool temporalPixel(ivec2 p) {
  vec4 pos = imageLoad(position, p);
  vec3 n = imageLoad(normals, p).xyz;
  if (pc.writeGeometry != 0u) imageStore(guide, p, encodeDenoiseGuide(pos, n));
  if (pos.w <= 0.0) {  // background: no caustic, no history
    imageStore(curColor, p, vec4(0.0));
    imageStore(curMoments, p, vec4(0.0));
    imageStore(outColor, p, vec4(0.0));
    return false;
  }
  vec3 c = loadCaustic(p);
  vec2 counts = pc.noiseModel == kDenoiseNoiseSamples ? vec2(0.0) : loadCounts(p);

  // The current frame's 3x3 over foreground pixels: luminance and deposits (the shot noise).
  float l1 = 0.0, count = 0.0;
  vec2 n1 = vec2(0.0);
  float x2 = 0.0;  // the 3x3's sum of sample variances (kDenoiseNoiseSamples)
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      ivec2 q = p + ivec2(dx, dy);
      if (!insideImage(q, pc.size) || imageLoad(position, q).w <= 0.0) continue;
      l1 += luminance(loadCaustic(q));
      if (pc.noiseModel == kDenoiseNoiseSamples) {
        x2 += loadSampleVariance(q);
      } else {
        n1 += loadCounts(q);
      }
      count += 1.0;
    }
  }

  // Bilinear reprojection; a tap counts only on the same surface (plane distance, normal).
  vec2 pixelMotion = texelFetch(motion, p, 0).xy;
  vec2 prevPixel = vec2(p) + 0.5 - pixelMotion;
  // The mixed layer (L S+ D S+ E) is seen through a specular event at the first surface: where the
  // view moved, the first surface's motion does not carry what it shows (a mirror's image, the
  // floor under the water move otherwise), so its history is elsewhere and has none here; a
  // still view keeps it. (Its lagging history made the orbit frames worse than raw.)
  bool viewDependentMoved =
      pc.noiseModel == kDenoiseNoisePhotons &&
      dot(pixelMotion, pixelMotion) > kDenoiseStillMotion * kDenoiseStillMotion;
  vec2 f = prevPixel - 0.5;
  ivec2 base = ivec2(floor(f));
  vec2 fr = f - floor(f);
  vec3 hColor = vec3(0.0);
  vec4 hMoments = vec4(0.0);
  float hLength = 0.0, hWeight = 0.0;
  if (pc.resetHistory == 0u && !viewDependentMoved) {
    for (int j = 0; j <= 1; ++j) {
      for (int i = 0; i <= 1; ++i) {
        float w = (i == 0 ? 1.0 - fr.x : fr.x) * (j == 0 ? 1.0 - fr.y : fr.y);
        ivec2 q = base + ivec2(i, j);
        if (w <= 0.0 || !insideImage(q, pc.size)) continue;
        uvec4 pg = imageLoad(prevGuide, q);
        if (!denoiseGuideValid(pg)) continue;
        if (abs(dot(n, denoiseGuidePosition(pg) - pos.xyz)) > kDenoisePlaneTolerance * pos.w)
          continue;
        if (dot(n, denoiseGuideNormal(pg)) < kDenoiseNormalCos) continue;
        vec4 hc = imageLoad(prevColor, q);
        hColor += w * hc.rgb;
        hLength += w * hc.a;
        hMoments += w * imageLoad(prevMoments, q);
        hWeight += w;
      }
    }
  }
  float len = 0.0;
  if (hWeight > 1e-3) {
    hColor /= hWeight;
    hMoments /= hWeight;
    len = hLength / hWeight;
    if (!finite3(hColor) || !finite3(hMoments.xyz) || isnan(hMoments.w) || isnan(len) || isinf(len))
      len = 0.0;
  }
  // This frame's shot noise at p (the header): var(l) = s E[l], E[l] at least the 3x3's mean.
  float lum = luminance(c);
  // Deposit sizes s (luminance per count), for both counts: the larger of the 3x3's and the
  // history's; for the clamp also the pixel's own. A rare large deposit (a firefly) is no smaller
  // for its neighbours' small ones, and a box sized by them alone would clamp it away in the
  // history, or raise the history toward it in its own frame.
  vec2 historySize = len > 0.0 ? vec2(hMoments.z > 0.0 ? hMoments.x / hMoments.z : 0.0,
                                      hMoments.w > 0.0 ? hMoments.x / hMoments.w : 0.0)
                               : vec2(0.0);
  vec2 ownSize = vec2(counts.x > 0.0 ? lum / counts.x : 0.0, counts.y > 0.0 ? lum / counts.y : 0.0);
  vec2 areaSize = vec2(n1.x > 0.0 ? l1 / n1.x : 0.0, n1.y > 0.0 ? l1 / n1.y : 0.0);
  vec2 size = max(areaSize, historySize);  // the filter's (a pixel's own N=1 is no firefly)
  vec2 clampSize = max(ownSize, size);
  // The clamp's noise: the shot noise of the independent samples (deposits; the mixed layer's
  // photons, so the photon map's own randomness does not read as lag), or shading's samples'.
  float expected = max(max(lum, l1 / count), len > 0.0 ? hMoments.x : 0.0);
  // shading's: the pixel's sample variance, its 3x3's mean and its history's (moments.z holds
  // E[x^2] for this model), so a rare bright sample in the history is not clamped away.
  float ownSampleVariance = pc.noiseModel == kDenoiseNoiseSamples ? loadSampleVariance(p) : 0.0;
  float sampleVariance = max(max(ownSampleVariance, x2 / count), len > 0.0 ? hMoments.z : 0.0);
  float frameVariance = pc.noiseModel == kDenoiseNoiseSamples   ? sampleVariance
                        : pc.noiseModel == kDenoiseNoisePhotons ? clampSize.y * expected
                                                                : clampSize.x * expected;
  // Clamp: history whose luminance this frame's value cannot explain, more than clampSigma shot-
  // noise standard deviations away from it, is pulled to that bound (lag after motion, a
  // reprojection's bilinear blur of a focus). Where the frame is precise (a focus: many deposits)
  // the box is tight and the focus stays sharp under motion; where it is sparse the box is wide
  // and the history is kept. The box is centred on the pixel's own value: a one-pixel focus line
  // keeps its level (a box around the 3x3 mean caps it at mean + 2 std = 0.74 of the peak).
  // History the clamp had to move is partly wrong: its length shrinks by the share of it the
  // bound still explains ((k std / distance)^2), so this frame weighs more where the image moved.
  if (len > 0.0) {
    float hLum = luminance(hColor);
    float halfWidth = pc.clampSigma * sqrt(frameVariance);
    float lo = max(lum - halfWidth, 0.0), hi = lum + halfWidth;
    float distance = abs(hLum - lum);
    if (hLum > hi) {
      hColor *= hi / hLum;
    } else if (hLum < lo) {
      // Too dark: this frame's colour at the bound (the history's own colour where it has one).
      hColor = hLum > 0.0 ? hColor * (lo / hLum) : c * (lo / lum);
    }
    if (distance > halfWidth) len *= (halfWidth / distance) * (halfWidth / distance);
  }
  float maxHistory = float(pc.maxHistory);
  float alpha = len > 0.0 ? max(1.0 / (len + 1.0), 1.0 / maxHistory) : 1.0;
  float newLength = min(len + 1.0, maxHistory);
  vec3 color = len > 0.0 ? mix(hColor, c, alpha) : c;
  vec4 frameMoments = pc.noiseModel == kDenoiseNoiseSamples
                          ? vec4(lum, lum * lum, ownSampleVariance, 0.0)
                          : vec4(lum, lum * lum, counts);
  vec4 moments = len > 0.0 ? mix(hMoments, frameMoments, alpha) : frameMoments;
  // The variance handed to the a-trous: the deposits' shot noise at the blended mean (the mixed
  // layer's too: within a frame its photon spheres are what the filter smooths), shading's 3x3;
  // from kDenoiseMinMomentsHistory frames on at least the temporal moments' (noise the counts
  // do not see).
  float variance = pc.noiseModel == kDenoiseNoiseSamples
                       ? sampleVariance
                       : size.x * max(luminance(color), l1 / count);
  if (newLength >= float(kDenoiseMinMomentsHistory))
    variance = max(variance, moments.y - moments.x * moments.x);
  imageStore(curColor, p, vec4(color, newLength));
  imageStore(curMoments, p, moments);
  imageStore(outColor, p, vec4(color, variance / newLength));
  return any(greaterThan(color, vec3(0.0))) || variance > 0.0;
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  bool lit = insideImage(p, pc.size) && temporalPixel(p);
  // The a-trous stages skip inactive tiles (one workgroup per tile here: the grid's).
  publishTileActivity(lit, tileIndex(ivec2(gl_WorkGroupID.xy), tileGrid(pc.size)));
}
