// Direct light from every punctual light with ray-traced shadows (raygen shaders only).
// The pipeline's miss shader 0 must be passes/shadow.rmiss (sets the payload to 1). Any hit
// blocks, glass and mirrors included: light through specular surfaces arrives as caustics
// (caustic_trace), never as direct light. Include after common/scene.glsl with
// CAUSTICS_SCENE_TLAS defined.
#ifndef CAUSTICS_COMMON_LIGHTING_GLSL
#define CAUSTICS_COMMON_LIGHTING_GLSL

#include "shared/optics.h"
#include "common/ray_offset.glsl"

layout(location = 1) rayPayloadEXT uint shadowVisible;

float traceShadow(vec3 origin, vec3 dir, float tMax) {
  shadowVisible = 0u;
  traceRayEXT(
      tlas,
      gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsOpaqueEXT | gl_RayFlagsSkipClosestHitShaderEXT,
      0xFF, 0, 0, 0, origin, 0.0, dir, tMax, 1);
  return float(shadowVisible);
}

// Outgoing radiance of a Lambertian point p (normal n facing the viewer, albedo rho) lit directly:
// sum over lights of (rho / pi) I cos / d^2 * spot falloff * range window (point, spot) or
// (rho / pi) E cos (directional), each times its shadow ray's visibility.
vec3 directLight(vec3 p, vec3 n, vec3 rho, uint lightCount, float reach) {
  vec3 sum = vec3(0.0);
  if (max(rho.r, max(rho.g, rho.b)) <= 0.0) return sum;
  vec3 origin = offsetOrigin(p, n, n, reach);
  for (uint i = 0u; i < lightCount; ++i) {
    GpuLight l = lights[i];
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

#endif  // CAUSTICS_COMMON_LIGHTING_GLSL
