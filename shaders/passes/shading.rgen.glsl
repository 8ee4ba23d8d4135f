#version 460
// Direct light per G-buffer pixel: Lambert diffuse (baseColor (1-metallic)(1-transmission)) from
// every light with ray-traced shadows, plus kAmbient * diffuse albedo and emission. Specular
// parts are left to the observation pass; background pixels get kEnvironmentRadiance.
// Host: common/pixel_trace.glsl's bindings (output: direct); miss 0 = shadow.rmiss; one (empty)
// hit group.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "common/pixel_trace.glsl"

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  GbufferTexel g = loadGbuffer(pixel);
  if (g.background) {
    imageStore(outImage, pixel, vec4(vec3(kEnvironmentRadiance), 1.0));
    return;
  }
  vec3 rho = diffuseAlbedo(g.m);
  // The offset's reach: the camera distance (the G-buffer point's error, common/ray_offset.glsl).
  vec3 radiance =
      directLight(g.position, g.normal, rho, pc.lightCount, distance(camera.position, g.position)) +
      kAmbient * rho + materials[g.material].emissive;
  imageStore(outImage, pixel, vec4(radiance, 1.0));
}
