// Bindings and push constants of the caustic denoiser (docs/runtime.md, "Denoising"), shared by
// runtime/passes/src/denoise.cpp and shaders/passes/denoise_*.comp.glsl.
#ifndef CAUSTICS_SHADERS_SHARED_DENOISE_H
#define CAUSTICS_SHADERS_SHARED_DENOISE_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

// denoise_temporal (set 0): one dispatch per caustic layer.
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCaustics, 0u);      // uint words (shared/caustics.h)
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPosition, 1u);      // rgba32f: world pos, linear depth
CAUSTICS_CONST(uint, kDenoiseTemporalBindingNormal, 2u);        // rgba16f: world normal, material
CAUSTICS_CONST(uint, kDenoiseTemporalBindingMotion, 3u);        // sampler2D (rg32f), texelFetch
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPrevPosition, 4u);  // rgba32f, last frame's position
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPrevNormal, 5u);    // rgba32f, last frame's normal
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCurPosition, 6u);   // rgba32f, copy for next frame
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCurNormal, 7u);     // rgba32f, copy for next frame
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPrevColor, 8u);     // rgba32f: rgb, history length
CAUSTICS_CONST(uint, kDenoiseTemporalBindingPrevMoments, 9u);   // rgba32f: E[l], E[l^2]
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCurColor, 10u);
CAUSTICS_CONST(uint, kDenoiseTemporalBindingCurMoments, 11u);
CAUSTICS_CONST(uint, kDenoiseTemporalBindingOutput, 12u);  // rgba32f: rgb, variance of the mean

// denoise_atrous (set 0): one dispatch per iteration and layer.
CAUSTICS_CONST(uint, kDenoiseAtrousBindingInput, 0u);   // rgba32f: rgb, variance
CAUSTICS_CONST(uint, kDenoiseAtrousBindingOutput, 1u);  // rgba32f: rgb, variance
CAUSTICS_CONST(uint, kDenoiseAtrousBindingPosition, 2u);
CAUSTICS_CONST(uint, kDenoiseAtrousBindingNormal, 3u);

// Reprojected history is rejected where the previous surface is farther than this fraction of
// the linear depth from the current pixel's tangent plane, or its normal turned more than
// acos(kDenoiseNormalCos).
CAUSTICS_CONST(float, kDenoisePlaneTolerance, 0.01f);
CAUSTICS_CONST(float, kDenoiseNormalCos, 0.9f);
// Below this history length the variance comes from the 3x3 neighbourhood (SVGF sec. 4.2).
CAUSTICS_CONST(uint, kDenoiseMinMomentsHistory, 4u);

struct DenoiseTemporalPush {
  uvec2 size;
  uint maxHistory;
  float clampSigma;
  uint resetHistory;   // 1: ignore the history (first frame, resetHistory(), teleport)
  uint writeGeometry;  // 1: this dispatch copies position/normal for the next frame
  // 1: the layer's words are float bits (shading's direct_sampled.words), whatever the caustic
  // buffers' encoding (kCausticsFixedPointConstantId)
  uint floatWords;
  uint _pad1;
};
CAUSTICS_ASSERT_SIZE(DenoiseTemporalPush, 32);

struct DenoiseAtrousPush {
  uvec2 size;
  uint stepSize;  // 1, 2, 4, ...: tap spacing of this iteration
  uint copyOnly;  // 1: output = input (0 iterations)
  float sigmaLuminance;
  float sigmaNormal;
  float sigmaPlane;
  float skipRelativeStd;
};
CAUSTICS_ASSERT_SIZE(DenoiseAtrousPush, 32);

CAUSTICS_SHADER_END

#endif  // CAUSTICS_SHADERS_SHARED_DENOISE_H
