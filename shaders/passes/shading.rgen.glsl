#version 460
// Direct light per G-buffer pixel: Lambert diffuse (baseColor (1-metallic)(1-transmission)) from
// every light with ray-traced shadows, plus kAmbient * diffuse albedo and emission. Specular
// parts are left to the observation pass; background pixels get kEnvironmentRadiance.
// Host: set 0 = scene (with TLAS), set 1 = {0..3: G-buffer storage images, 4: direct (rgba32f)},
// push constants TracePush; miss 0 = shadow.rmiss; one (empty) hit group.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#define CAUSTICS_SCENE_TLAS
#include "common/scene.glsl"
#include "common/lighting.glsl"

layout(push_constant, scalar) uniform Push { TracePush pc; };
layout(set = 1, binding = kPassBindingPosition, rgba32f) uniform readonly image2D gPosition;
layout(set = 1, binding = kPassBindingNormal, rgba16f) uniform readonly image2D gNormal;
layout(set = 1, binding = kPassBindingAlbedo, rgba8) uniform readonly image2D gAlbedo;
layout(set = 1, binding = kPassBindingMaterial, rgba16f) uniform readonly image2D gMaterial;
layout(set = 1, binding = kPassBindingOutput, rgba32f) uniform writeonly image2D outDirect;

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  vec4 position = imageLoad(gPosition, pixel);
  if (position.w <= 0.0) {
    imageStore(outDirect, pixel, vec4(vec3(kEnvironmentRadiance), 1.0));
    return;
  }
  vec4 normal = imageLoad(gNormal, pixel);
  vec3 baseColor = imageLoad(gAlbedo, pixel).rgb;
  vec4 material = imageLoad(gMaterial, pixel);
  vec3 rho = baseColor * (1.0 - material.x) * (1.0 - material.z);
  vec3 n = normalize(normal.xyz);
  vec3 radiance = directLight(position.xyz, n, rho, pc.lightCount) + kAmbient * rho +
                  materials[uint(normal.w + 0.5)].emissive;
  imageStore(outDirect, pixel, vec4(radiance, 1.0));
}
