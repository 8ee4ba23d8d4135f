// Spectral transport for KHR_materials_dispersion (docs/materials.md "Dispersion"), shared by the
// GLSL paths (common/specular_event.glsl) and the C++ tests: the IOR per wavelength, and the RGB
// weight of one wavelength sample. Written in the common subset of GLSL and C++ (shared/optics.h).
//
// A path that meets a dispersive volume takes one wavelength (uniform in [380, 780] nm) and keeps
// it: refraction by n(lambda) separates wavelengths, so the hero wavelength's companions would be
// dropped at the first dispersive interface anyway (Wilkie et al. 2014). The path's RGB flux is
// then weighted by rgbWeights(lambda): each channel's share of the CIE 1931 observer (the
// colour-matching functions, analytic fit of Wyman, Sloan and Shirley 2013, JCGT 2(2)) through
// the XYZ -> linear Rec. 709 matrix, clamped at 0, and normalized so that its mean over the
// range is exactly 1 per channel: every channel's flux is kept in expectation (white stays
// (1, 1, 1)), and a path that never refracts dispersively gets no weight and no draw at all.
#ifndef CAUSTICS_SHADERS_SHARED_SPECTRAL_H
#define CAUSTICS_SHADERS_SHARED_SPECTRAL_H

#include "shared/optics.h"

#ifdef __cplusplus
namespace caustics::shader {
#endif

#define CAUSTICS_LAMBDA_MIN 380.0f
#define CAUSTICS_LAMBDA_RANGE 400.0f

// A Gaussian with different widths left and right of its centre (the fit's lobes).
CAUSTICS_FN float cieLobe(float lambda, float mu, float sigmaLeft, float sigmaRight) {
  float t = (lambda - mu) / (lambda < mu ? sigmaLeft : sigmaRight);
  return exp(-0.5f * t * t);
}

// CIE 1931 2-degree x-bar, y-bar, z-bar at lambda (nm): Wyman, Sloan & Shirley's multi-lobe fit.
CAUSTICS_FN vec3 cieXyz(float lambda) {
  float x = 1.056f * cieLobe(lambda, 599.8f, 37.9f, 31.0f) +
            0.362f * cieLobe(lambda, 442.0f, 16.0f, 26.7f) -
            0.065f * cieLobe(lambda, 501.1f, 20.4f, 26.2f);
  float y = 0.821f * cieLobe(lambda, 568.8f, 46.9f, 40.5f) +
            0.286f * cieLobe(lambda, 530.9f, 16.3f, 31.1f);
  float z = 1.217f * cieLobe(lambda, 437.0f, 11.8f, 36.0f) +
            0.681f * cieLobe(lambda, 459.0f, 26.0f, 13.8f);
  return vec3(x, y, z);
}

// The RGB weight of a wavelength drawn uniformly from [380, 780] nm: max(0, M xyz(lambda)) /
// integral * 400, M the XYZ -> linear Rec. 709 (D65) matrix. The integrals (176.177, 115.386,
// 109.318 nm) are of the clamped channels over the range (checked by tests/shaders/optics_test).
CAUSTICS_FN vec3 rgbWeights(float lambda) {
  vec3 c = cieXyz(lambda);
  vec3 rgb = vec3(3.2404542f * c.x - 1.5371385f * c.y - 0.4985314f * c.z,
                  -0.9692660f * c.x + 1.8760108f * c.y + 0.0415560f * c.z,
                  0.0556434f * c.x - 0.2040259f * c.y + 1.0572252f * c.z);
  return max(rgb, vec3(0.0f)) *
         (CAUSTICS_LAMBDA_RANGE / vec3(176.177322f, 115.385570f, 109.318455f));
}

CAUSTICS_FN float sampleWavelength(float u) {
  return CAUSTICS_LAMBDA_MIN + CAUSTICS_LAMBDA_RANGE * u;
}

// KHR_materials_dispersion: n(lambda) = max(n_d + (n_d - 1) / V_d (523655 / lambda^2 - 1.5168), 1)
// with 1 / V_d = dispersion / 20 (the extension stores 20 / V_d); n(587.56 nm) = n_d.
CAUSTICS_FN float dispersionIor(float ior, float dispersion, float lambda) {
  float invAbbe = dispersion / 20.0f;
  return max(ior + (ior - 1.0f) * invAbbe * (523655.0f / (lambda * lambda) - 1.5168f), 1.0f);
}

#ifdef __cplusplus
}  // namespace caustics::shader
#endif

#endif  // CAUSTICS_SHADERS_SHARED_SPECTRAL_H
