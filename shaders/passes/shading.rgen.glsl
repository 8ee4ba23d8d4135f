#version 460
// Direct light per G-buffer pixel (docs/runtime.md, "Light"): Lambert diffuse (baseColor
// (1-metallic)(1-transmission)) with ray-traced shadows. `output` (direct) holds the
// deterministic part: the delta lights, emission, the optional (non-physical, default 0) ambient
// fill, and on background pixels the environment seen along the camera ray; `sampled` holds the
// Monte Carlo part: area lights, directional lights with an angular size, the environment's
// light (common/lighting.glsl, sampledLight). Specular parts are left to the observation pass.
// The G-buffer holds no texture coordinates: where a material has an emissive texture, one
// camera ray through the pixel finds the surface's uv (fetchSurface) for its texel.
// Host: common/pixel_trace.glsl's bindings (output: direct) + kPassBindingSampled; miss 0 =
// shadow.rmiss, miss 1 = observation.rmiss; hit group 0 = observation.rchit.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "common/pixel_trace.glsl"
#include "common/payload.glsl"
#include "shared/caustics.h"

layout(location = 0) rayPayloadEXT HitPayload payload;

layout(set = 1, binding = kPassBindingSampled, rgba32f) uniform writeonly image2D sampledImage;
layout(set = 1, binding = kPassBindingSampledWords, scalar) writeonly buffer SampledWords {
  uint sampledWords[];
};

// The Monte Carlo part twice: the image (composite, readback) and float-bit words, the
// denoiser's input format (shared/caustics.h's layout: RGB and, as the count word, the float
// bits of the luminance of its area-light and environment samples, the part whose value is
// noise: the denoiser's variance estimate).
void storeSampled(ivec2 pixel, vec3 c, float noiseLuminance) {
  imageStore(sampledImage, pixel, vec4(c, 1.0));
  uint i = kCausticWordsPerPixel * (uint(pixel.y) * gl_LaunchSizeEXT.x + uint(pixel.x));
  sampledWords[i] = floatBitsToUint(c.r);
  sampledWords[i + 1u] = floatBitsToUint(c.g);
  sampledWords[i + 2u] = floatBitsToUint(c.b);
  sampledWords[i + kCausticCountWord] = floatBitsToUint(noiseLuminance);
}

// The camera ray through the centre of `pixel` (unit, world space).
vec3 cameraRayDirection(ivec2 pixel) {
  vec2 ndc = (vec2(pixel) + 0.5) / camera.resolution * 2.0 - 1.0;
  vec4 v = camera.projInverse * vec4(ndc, 0.5, 1.0);
  return normalize(mat3(camera.viewInverse) * (v.xyz / v.w));
}

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  GbufferTexel g = loadGbuffer(pixel);
  if (g.background) {
    imageStore(outImage, pixel, vec4(environmentRadiance(cameraRayDirection(pixel)), 1.0));
    storeSampled(pixel, vec3(0.0), 0.0);
    return;
  }
  // The diffuse base as the camera sees it (common/material.glsl baseAlbedo: what the specular
  // layers and the clear coat leave).
  vec3 toCamera = normalize(camera.position - g.position);
  vec3 rho = baseAlbedo(g.m, materials[g.material], abs(dot(g.normal, toCamera)),
                        abs(dot(g.coatNormal, toCamera)));
  // The offset's reach: the camera distance (the G-buffer point's error, common/ray_offset.glsl).
  float reach = distance(camera.position, g.position);
  vec3 emission = materials[g.material].emissive;
  if (materials[g.material].emissiveTexture >= 0 && any(greaterThan(emission, vec3(0.0)))) {
    traceRayEXT(tlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 1, camera.position, 0.0,
                cameraRayDirection(pixel), 1e30, 0);
    if (payload.t >= 0.0) {
      SurfaceHit h =
          fetchSurface(payload.instance, payload.geometry, payload.primitive, payload.bary);
      emission = surfaceEmission(h.material, h.uv);
    }
  }
  vec3 radiance = directLight(g.position, g.normal, rho, pc.lightCount, reach) +
                  environment.ambient * rho + emission;
  uint rng = lightStream(pc.seed, pc.frame, uvec2(pixel), gl_LaunchSizeEXT.x, 0x68E31DA4u);
  float noiseLuminance;
  vec3 sampled = sampledLight(g.position, g.normal, rho, pc.lightCount, reach, rng, noiseLuminance);
  imageStore(outImage, pixel, vec4(radiance, 1.0));
  storeSampled(pixel, sampled, noiseLuminance);
}
