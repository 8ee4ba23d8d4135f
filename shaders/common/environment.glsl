// The environment (docs/runtime.md, "Environment"): the radiance of a ray that leaves the scene,
// and importance sampling of an equirectangular map by its piecewise-constant luminance *
// sin(theta) distribution (pbrt-v4 4th ed. §A.5.6, PiecewiseConstant2D; runtime/scene builds the
// tables). Include after common/scene.glsl (environment, environmentTables, environmentMap).
#ifndef CAUSTICS_COMMON_ENVIRONMENT_GLSL
#define CAUSTICS_COMMON_ENVIRONMENT_GLSL

#include "shared/optics.h"

// Radiance arriving from direction d (unit, pointing away from the scene). 0 without an
// environment: only the scene's own lights (the default).
vec3 environmentRadiance(vec3 d) {
  if (environment.enabled == 0u) return vec3(0.0);
  vec3 L = environment.radiance;
  if (environment.hasMap != 0u) L *= textureLod(environmentMap, equirectUv(d), 0.0).rgb;
  return L;
}

// Index i of a CDF table at `base` with n + 1 entries (cdf[0] = 0, cdf[n] = 1) such that
// cdf[i] <= u < cdf[i + 1] (binary search).
uint environmentFindInterval(uint base, uint n, float u) {
  uint lo = 0u, hi = n;
  while (lo + 1u < hi) {
    uint mid = (lo + hi) / 2u;
    if (environmentTables[base + mid] <= u)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

// The (u, v) density of texel (x, y): marginal step * conditional step * texels.
float environmentTexelPdf(uint x, uint y) {
  uint w = environment.width, h = environment.height;
  uint row = h + 1u + y * (w + 1u);
  float pv = environmentTables[y + 1u] - environmentTables[y];
  float pu = environmentTables[row + x + 1u] - environmentTables[row + x];
  return pv * float(h) * pu * float(w);
}

// Solid-angle pdf of sampling direction d with environmentSample (map only; 0 without one).
float environmentPdf(vec3 d) {
  if (environment.hasMap == 0u || environment.enabled == 0u) return 0.0;
  vec2 uv = equirectUv(d);
  uint x = min(uint(uv.x * float(environment.width)), environment.width - 1u);
  uint y = min(uint(uv.y * float(environment.height)), environment.height - 1u);
  float sinTheta = sqrt(max(0.0, 1.0 - d.y * d.y));
  if (sinTheta <= 0.0) return 0.0;
  // dOmega = 2 pi^2 sin(theta) du dv (shared/optics.h, equirectDirection).
  return environmentTexelPdf(x, y) / (2.0 * CAUSTICS_PI * CAUSTICS_PI * sinTheta);
}

// A direction drawn from the map's distribution with (u1, u2) in [0, 1)^2; pdf = its solid-angle
// density (0: reject the sample).
vec3 environmentSample(float u1, float u2, out float pdf) {
  uint w = environment.width, h = environment.height;
  uint y = environmentFindInterval(0u, h, u2);
  float c0 = environmentTables[y], c1 = environmentTables[y + 1u];
  float dv = c1 > c0 ? (u2 - c0) / (c1 - c0) : 0.5;
  uint row = h + 1u + y * (w + 1u);
  uint x = environmentFindInterval(row, w, u1);
  float r0 = environmentTables[row + x], r1 = environmentTables[row + x + 1u];
  float du = r1 > r0 ? (u1 - r0) / (r1 - r0) : 0.5;
  vec2 uv = vec2((float(x) + clamp(du, 0.0, 1.0)) / float(w),
                 (float(y) + clamp(dv, 0.0, 1.0)) / float(h));
  vec3 d = equirectDirection(uv);
  float sinTheta = sin(CAUSTICS_PI * uv.y);
  pdf = sinTheta > 0.0 ? environmentTexelPdf(x, y) / (2.0 * CAUSTICS_PI * CAUSTICS_PI * sinTheta)
                       : 0.0;
  return d;
}

#endif  // CAUSTICS_COMMON_ENVIRONMENT_GLSL
