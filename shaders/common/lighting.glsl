// Direct light at a Lambertian point with ray-traced shadows (raygen shaders only): the delta
// lights (point, spot, directional without an angular size: deterministic) and the Monte Carlo
// lights (directional lights with an angular size, area lights, the environment). The pipeline's
// miss shader 0 must be passes/shadow.rmiss (sets the payload to 1). Any surface the alpha test
// keeps (common/alpha_test.glsl) blocks, glass and mirrors included: light through specular
// surfaces arrives as caustics (caustic_trace), never as direct light. Include after
// common/scene.glsl with CAUSTICS_SCENE_TLAS defined.
#ifndef CAUSTICS_COMMON_LIGHTING_GLSL
#define CAUSTICS_COMMON_LIGHTING_GLSL

#include "shared/optics.h"
#include "common/ray_offset.glsl"
#include "common/environment.glsl"
#include "common/emitters.glsl"

layout(location = 1) rayPayloadEXT uint shadowVisible;

float traceShadow(vec3 origin, vec3 dir, float tMax) {
  shadowVisible = 0u;
  traceRayEXT(tlas, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsSkipClosestHitShaderEXT, 0xFF, 0,
              0, 0, origin, 0.0, dir, tMax, 1);
  return float(shadowVisible);
}

float lightRandom(inout uint state) {
  state = pcgHash(state);
  return uintToUnitFloat(state);
}

// A directional light's source has an angular size (the sun's disc): its shadows and caustics
// are sampled within the cone; 1 is a delta direction.
bool hasSourceCone(GpuLight l) {
  return l.type == kLightDirectional && l.cosSourceRadius < 1.0;
}

// Outgoing radiance of a Lambertian point p (normal n facing the viewer, albedo rho) lit by the
// delta lights: sum of (rho / pi) I cos / d^2 * spot falloff * range window (point, spot) or
// (rho / pi) E cos (directional), each times its shadow ray's visibility. Deterministic.
vec3 directLight(vec3 p, vec3 n, vec3 rho, uint lightCount, float reach) {
  vec3 sum = vec3(0.0);
  if (max(rho.r, max(rho.g, rho.b)) <= 0.0) return sum;
  vec3 origin = offsetOrigin(p, n, n, reach);
  for (uint i = 0u; i < lightCount; ++i) {
    GpuLight l = lights[i];
    if (l.type == kLightArea || hasSourceCone(l)) continue;  // sampledLight
    vec3 toLight;
    float dist;
    vec3 contribution;
    if (l.type == kLightDirectional) {
      toLight = -l.direction;
      float c = dot(n, toLight);
      if (c <= 0.0) continue;
      dist = 1e30;
      contribution = rho * CAUSTICS_INV_PI * l.intensity * c;
    } else {
      vec3 d = l.position - p;
      dist = length(d);
      if (dist <= 0.0) continue;
      toLight = d / dist;
      float c = dot(n, toLight);
      if (c <= 0.0) continue;
      float w = rangeWindow(dist, l.range);
      if (l.type == kLightSpot) {
        w *= spotFalloff(dot(-toLight, l.direction), l.cosInnerCone, l.cosOuterCone);
      }
      if (w <= 0.0) continue;
      contribution = lambertPointLight(rho, l.intensity, c, dist) * w;
    }
    sum += contribution * traceShadow(origin, toLight, dist * 0.999);
  }
  return sum;
}

// One sample of the area lights: an emitter triangle chosen by power (GpuEmitter::cdf), a
// uniform point y on it; (rho / pi) L cos_x cos_y / |x - y|^2 / pdf_A * visibility with
// pdf_A = P(triangle) / area (pbrt-v4 4th ed. §12.2: area lights sampled by area).
vec3 areaLightSample(vec3 p, vec3 n, vec3 rho, vec3 origin, inout uint rng) {
  uint count = environment.emitterCount;
  if (count == 0u) return vec3(0.0);
  uint lo = findEmitter(0u, count - 1u, lightRandom(rng), false);
  GpuEmitter e = emitters[lo];
  float pTriangle = e.cdf - (lo > 0u ? emitters[lo - 1u].cdf : 0.0);
  if (pTriangle <= 0.0 || e.area <= 0.0) return vec3(0.0);
  // The triangle's radiance: the light's, times its emissive texture's mean over the triangle.
  vec2 b = sampleTriangleBarycentric(lightRandom(rng), lightRandom(rng));
  vec3 y = e.p0 + b.x * e.e1 + b.y * e.e2;
  GpuLight l = lights[e.light];
  vec3 toLight = y - origin;
  float dist2 = dot(toLight, toLight);
  if (dist2 <= 0.0) return vec3(0.0);
  float dist = sqrt(dist2);
  toLight /= dist;
  float cosX = dot(n, toLight);
  float cosY = -dot(e.normal, toLight);
  if (l.twoSided != 0u) cosY = abs(cosY);
  if (cosX <= 0.0 || cosY <= 0.0) return vec3(0.0);
  vec3 f =
      rho * CAUSTICS_INV_PI * l.intensity * e.scale * (cosX * cosY / dist2) * (e.area / pTriangle);
  // Stop short of the emitter itself (its surface is the segment's end).
  return f * traceShadow(origin, toLight, dist * (1.0 - 1e-4));
}

// The environment at a Lambertian point: one cosine-weighted direction and (with a map) one
// direction from the map's distribution, combined by the balance heuristic (Veach 1997, §9.2).
// A constant environment needs only the first: its estimate is rho * L * visibility.
vec3 environmentLight(vec3 n, vec3 rho, vec3 origin, inout uint rng) {
  if (environment.enabled == 0u) return vec3(0.0);
  vec3 sum = vec3(0.0);
  Basis frame = makeBasis(n);
  vec3 d = toWorld(frame, sampleCosineHemisphere(lightRandom(rng), lightRandom(rng)));
  float pdfCos = max(dot(n, d), 0.0) * CAUSTICS_INV_PI;
  if (pdfCos > 0.0) {
    float w = environment.hasMap != 0u ? misBalance(pdfCos, environmentPdf(d)) : 1.0;
    // (rho / pi) L cos / pdfCos = rho L.
    sum += w * rho * environmentRadiance(d) * traceShadow(origin, d, 1e30);
  }
  if (environment.hasMap != 0u) {
    float pdfMap;
    vec3 dm = environmentSample(lightRandom(rng), lightRandom(rng), pdfMap);
    float c = dot(n, dm);
    if (pdfMap > 0.0 && c > 0.0) {
      float w = misBalance(pdfMap, c * CAUSTICS_INV_PI);
      sum += w * rho * CAUSTICS_INV_PI * environmentRadiance(dm) * (c / pdfMap) *
             traceShadow(origin, dm, 1e30);
    }
  }
  return sum;
}

// The Monte Carlo lights at a Lambertian point (one sample each: directional lights with an
// angular size, the area lights, the environment). Noisy per frame, unbiased: the shading pass
// writes it to its own image so the denoiser can filter it. noiseLuminance: the luminance of
// the area-light and environment samples, whose value varies from sample to sample wherever
// they land (the denoiser's noise estimate, shared/caustics.h's count word for direct_sampled);
// an angular source's sample varies only in its penumbra (visible or not) and is left out.
vec3 sampledLight(vec3 p, vec3 n, vec3 rho, uint lightCount, float reach, inout uint rng,
                  out float noiseLuminance) {
  noiseLuminance = 0.0;
  vec3 sum = vec3(0.0);
  if (max(rho.r, max(rho.g, rho.b)) <= 0.0) return sum;
  vec3 origin = offsetOrigin(p, n, n, reach);
  for (uint i = 0u; i < lightCount; ++i) {
    GpuLight l = lights[i];
    if (!hasSourceCone(l)) continue;
    // A direction uniform in the source's cone: E cos(n, w) per sample, E the irradiance normal
    // to the source (a uniform disc; exact to O(radius^2) for the sun's 0.27 degrees).
    vec3 toLight =
        toWorld(makeBasis(-l.direction),
                sampleUniformCone(l.cosSourceRadius, lightRandom(rng), lightRandom(rng)));
    float c = dot(n, toLight);
    if (c <= 0.0) continue;
    sum += rho * CAUSTICS_INV_PI * l.intensity * c * traceShadow(origin, toLight, 1e30);
  }
  vec3 noisy = areaLightSample(p, n, rho, origin, rng);  // then the environment: stream order
  noisy += environmentLight(n, rho, origin, rng);
  noiseLuminance = dot(noisy, vec3(0.2126, 0.7152, 0.0722));
  return sum + noisy;
}

// The per-pixel stream of the Monte Carlo lights: (seed, frame, pixel), decorrelated from the
// observation pass's own stream by `salt`.
uint lightStream(uint seed, uint frame, uvec2 pixel, uint width, uint salt) {
  return pcgHash(pixel.y * width + pixel.x + pcgHash(seed ^ pcgHash(frame + salt)));
}

#endif  // CAUSTICS_COMMON_LIGHTING_GLSL
