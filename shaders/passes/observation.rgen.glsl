#version 460
// Observation caustics (E S+ D, method.md): for pixels whose G-buffer material has a specular part
// (class Specular or Mixed), follow the camera path by reflection or refraction, chosen by
// importance sampling the Fresnel-weighted lobes with a per-pixel PCG stream seeded by
// (seed, frame, pixel), for at most maxDepth specular events (the G-buffer surface is the first).
// Inside glass, Beer-Lambert absorption (KHR_materials_volume): T = attenuationColor^(t / d).
// The path is shaded at its first diffuse hit with direct light + shadow rays (common/lighting),
// scaled by (n_camera / n_surface)^2 (method.md, (1)); a mixed hit adds its diffuse part and
// continues. A miss adds kEnvironmentRadiance. Specular lobes are treated as perfect (delta).
// Host: set 0 = scene (with TLAS), set 1 = {0..3: G-buffer, 4: observation (rgba32f)}, push
// constants TracePush; miss 0 = shadow.rmiss, miss 1 = observation.rmiss; hit group 0 =
// observation.rchit.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#define CAUSTICS_SCENE_TLAS
#include "common/scene.glsl"
#include "common/lighting.glsl"
#include "common/payload.glsl"

layout(push_constant, scalar) uniform Push { TracePush pc; };
layout(set = 1, binding = kPassBindingPosition, rgba32f) uniform readonly image2D gPosition;
layout(set = 1, binding = kPassBindingNormal, rgba16f) uniform readonly image2D gNormal;
layout(set = 1, binding = kPassBindingAlbedo, rgba8) uniform readonly image2D gAlbedo;
layout(set = 1, binding = kPassBindingMaterial, rgba16f) uniform readonly image2D gMaterial;
layout(set = 1, binding = kPassBindingOutput, rgba32f) uniform writeonly image2D outObservation;

layout(location = 0) rayPayloadEXT HitPayload payload;

uint rngState;
float nextRandom() {
  rngState = pcgHash(rngState);
  return uintToUnitFloat(rngState);
}

float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  vec4 position = imageLoad(gPosition, pixel);
  vec4 material = imageLoad(gMaterial, pixel);
  uint cls = uint(material.w + 0.5);
  if (position.w <= 0.0 || material.w < 0.0 || cls == kMaterialDiffuse) {
    imageStore(outObservation, pixel, vec4(0.0, 0.0, 0.0, 1.0));
    return;
  }
  rngState = pcgHash(uint(pixel.y) * gl_LaunchSizeEXT.x + uint(pixel.x) +
                     pcgHash(pc.seed ^ pcgHash(pc.frame + 0x9E3779B9u)));

  // The current surface: starts as the G-buffer's, seen from the camera (in air, n = 1).
  vec3 p = position.xyz;
  vec3 n = normalize(imageLoad(gNormal, pixel).xyz);  // faces the camera side
  uint matIndex = uint(imageLoad(gNormal, pixel).w + 0.5);
  MaterialSample m;
  m.baseColor = imageLoad(gAlbedo, pixel).rgb;
  m.metallic = material.x;
  m.roughness = material.y;
  m.transmission = material.z;
  m.materialClass = cls;
  bool entering = true;  // the camera is in air: the primary surface is entered from outside
  vec3 d = normalize(p - camera.position);
  vec3 throughput = vec3(1.0);
  vec3 radiance = vec3(0.0);
  bool inside = false;  // inside a transmissive volume
  float mediumIor = 1.0;
  vec3 mediumAttenuation = vec3(1.0);
  float mediumDistance = 0.0;

  for (uint depth = 0u; depth < pc.maxDepth; ++depth) {
    GpuMaterial gm = materials[matIndex];
    // n on the incident side.
    if (dot(n, d) > 0.0) n = -n;
    float cosI = clamp(-dot(d, n), 0.0, 1.0);
    float ior = max(gm.ior, 1.0);
    float eta = entering ? 1.0 / ior : ior;  // n_incident / n_transmitted
    float fresnel = fresnelDielectric(cosI, eta);
    vec3 wReflect = m.metallic * fresnelSchlick(m.baseColor, cosI) +
                    (1.0 - m.metallic) * fresnel * gm.specularFactor * gm.specularColor;
    vec3 wRefract = (1.0 - m.metallic) * m.transmission * (1.0 - fresnel) * m.baseColor;
    float lr = luminance(wReflect);
    float lt = luminance(wRefract);
    if (lr + lt <= 0.0) break;
    float pReflect = lr / (lr + lt);
    bool thin = gm.thickness <= 0.0;  // glTF: thickness 0 = thin-walled, no refraction offset
    vec3 origin;
    if (nextRandom() < pReflect) {
      throughput *= wReflect / pReflect;
      d = reflectDirection(d, n);
      origin = offsetRay(p, n);
    } else {
      throughput *= wRefract / (1.0 - pReflect);
      if (!thin) {
        d = normalize(refractDirection(d, n, eta));
        inside = entering;
        mediumIor = inside ? ior : 1.0;
        mediumAttenuation = gm.attenuationColor;
        mediumDistance = gm.attenuationDistance;
      }
      origin = offsetRay(p, -n);
    }

    traceRayEXT(tlas, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 1, origin, 0.0, d, 1e30, 0);
    if (payload.t < 0.0) {
      radiance += throughput * kEnvironmentRadiance;
      break;
    }
    if (inside && mediumDistance > 0.0) {
      throughput *= pow(max(mediumAttenuation, vec3(1e-6)), vec3(payload.t / mediumDistance));
    }
    SurfaceHit h = fetchSurface(payload.instance, payload.geometry, payload.primitive,
                                payload.bary);
    p = h.position;
    n = h.normal;
    matIndex = h.material;
    m = evalMaterial(matIndex, h.uv);
    entering = payload.frontFace == 1u;
    if (m.materialClass != kMaterialSpecular) {
      // Diffuse or mixed: shade the diffuse part here (radiance n^2 law toward the camera's air).
      vec3 ns = dot(n, d) > 0.0 ? -n : n;
      vec3 rho = diffuseAlbedo(m);
      vec3 shaded = directLight(p, ns, rho, pc.lightCount) + kAmbient * rho +
                    materials[matIndex].emissive;
      radiance += throughput * shaded / (mediumIor * mediumIor);
      if (m.materialClass == kMaterialDiffuse) break;
    }
  }
  imageStore(outObservation, pixel, vec4(radiance, 1.0));
}
