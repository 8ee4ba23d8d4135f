#version 460
// Observation caustics (E S+ D, method.md): for pixels whose G-buffer material has camera lobes
// (common/material.glsl tracesCameraLobes: class Specular or Mixed, or a rough metal or rough
// glass), follow the camera path by reflection or refraction, chosen by
// importance sampling the Fresnel-weighted lobes with a per-pixel PCG stream seeded by
// (seed, frame, pixel), for at most maxDepth specular events (the G-buffer surface is the first).
// Inside glass, Beer-Lambert absorption (KHR_materials_volume): T = attenuationColor^(t / d).
// The path is shaded at its first diffuse hit with direct light + shadow rays (common/lighting),
// scaled by (n_camera / n_surface)^2 (method.md, (1)); a mixed hit adds its diffuse part and
// continues, the delta lights deterministic, the Monte Carlo lights (area, environment, angular
// sources) one sample per hit (common/lighting.glsl). A miss adds the environment's radiance
// (0 without one). Each specular event is common/specular_event.glsl's, as the light and photon
// paths take it: the clear coat, Fresnel-weighted reflection and refraction, GGX micro normals
// for rough lobes (every roughness: no cutoff for the camera), Russian roulette.
// The camera's medium: air, unless the G-buffer surface is the back side of a closed (non
// thin-walled) transmissive mesh, i.e. the camera is inside it: then the path starts inside with
// n_camera = ior and Beer-Lambert from the camera to the surface. eta = 1/ior entering, ior leaving
// a volume, from the side of the geometric normal the ray meets (as caustic_trace_body.glsl);
// thin-walled surfaces always use 1/ior.
// Host: common/pixel_trace.glsl's bindings (output: observation); miss 0 = shadow.rmiss, miss 1 =
// observation.rmiss; hit group 0 = observation.rchit.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "common/pixel_trace.glsl"
#include "common/payload.glsl"
#include "shared/interface.h"

layout(location = 0) rayPayloadEXT HitPayload payload;

uint rngState;
float nextRandom() {
  rngState = pcgHash(rngState);
  return uintToUnitFloat(rngState);
}

// What common/specular_event.glsl needs from its includer.
float rnd() {
  return nextRandom();
}
float maxComponent(vec3 v) {
  return max(v.x, max(v.y, v.z));
}
const uint kNoMedium = 0xFFFFFFFFu;
#include "common/specular_event.glsl"

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  GbufferTexel g = loadGbuffer(pixel);
  if (g.background || !tracesCameraLobes(g.m)) {
    imageStore(outImage, pixel, vec4(0.0, 0.0, 0.0, 1.0));
    return;
  }
  rngState = pcgHash(uint(pixel.y) * gl_LaunchSizeEXT.x + uint(pixel.x) +
                     pcgHash(pc.seed ^ pcgHash(pc.frame + 0x9E3779B9u)));

  // The current surface: starts as the G-buffer's, seen from the camera.
  vec3 p = g.position;
  vec3 n = g.normal;  // faces the camera side
  uint matIndex = g.material;
  MaterialSample m = g.m;
  GpuMaterial first = materials[matIndex];
  // Seeing the back of a closed transmissive mesh: the camera is inside its volume.
  bool cameraInside = !g.frontSide && first.thickness > 0.0 && m.transmission > 0.0;
  bool entering = !cameraInside;
  vec3 d = normalize(p - camera.position);
  float reach = distance(p, camera.position);  // the segment that ended at p (ray_offset.glsl)
  vec3 throughput = vec3(1.0);
  vec3 radiance = vec3(0.0);
  uint medium = cameraInside ? matIndex : kNoMedium;  // the volume the path is in
  float cameraIor = cameraInside ? max(first.ior, 1.0) : 1.0;  // n_r of method.md (1)
  if (cameraInside && first.attenuationDistance > 0.0) {
    throughput *= pow(max(first.attenuationColor, vec3(1e-6)),
                      vec3(distance(camera.position, p) / first.attenuationDistance));
  }

  float lambda = 0.0;  // the path's wavelength once it meets a dispersive volume
  for (uint depth = 0u; depth < pc.maxDepth; ++depth) {
    GpuMaterial gm = materials[matIndex];
    // n on the incident side.
    if (dot(n, d) > 0.0) n = -n;
    // The interface rule as the caustic and photon paths take it (common/specular_event.glsl:
    // the clear coat, the base's reflection and transmission, GGX micro normals for rough lobes,
    // Russian roulette after the first event).
    float eta;
    // Every lobe is traced here, however rough (roughness cutoff 1): the camera sees frosted glass
    // and glossy paint; the caustic paths trace only lobes up to CausticPush::specularRoughness.
    uint lobe = specularEvent(gm, m, matIndex, n, entering, 1.0, depth, vec3(1.0), d, throughput,
                              medium, lambda, eta);
    if (lobe == kSpecularAbsorbed) break;
    vec3 origin = offsetOrigin(p, n, d, reach);

    traceRayEXT(tlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 1, origin, 0.0, d, 1e30, 0);
    // Radiance scales with n^2 across interfaces: (n_camera / n_surface)^2, method.md (1).
    float mediumIor = medium != kNoMedium ? max(materials[medium].ior, 1.0) : 1.0;
    float nRatio = cameraIor / mediumIor;
    if (payload.t < 0.0) {
      radiance += throughput * environmentRadiance(d) * (nRatio * nRatio);
      break;
    }
    // Beer-Lambert inside glass: glTF volume, sigma = -ln(attenuationColor) / attenuationDistance.
    if (medium != kNoMedium && materials[medium].attenuationDistance > 0.0) {
      throughput *= pow(max(materials[medium].attenuationColor, vec3(1e-6)),
                        vec3(payload.t / materials[medium].attenuationDistance));
    }
    SurfaceHit h =
        fetchSurface(payload.instance, payload.geometry, payload.primitive, payload.bary);
    p = h.position;
    reach = payload.t;
    n = h.normal;
    matIndex = h.material;
    m = evalMaterial(matIndex, h.uv);
    entering = payload.frontFace == 1u;
    if (m.materialClass != kMaterialSpecular) {
      // Diffuse or mixed: shade the diffuse base here (common/material.glsl baseAlbedo).
      vec3 ns = dot(n, d) > 0.0 ? -n : n;
      vec3 rho = baseAlbedo(m, materials[matIndex], abs(dot(ns, d)));
      vec3 shaded = directLight(p, ns, rho, pc.lightCount, reach) +
                    sampledLight(p, ns, rho, pc.lightCount, reach, rngState) +
                    environment.ambient * rho + surfaceEmission(matIndex, h.uv);
      radiance += throughput * shaded * (nRatio * nRatio);
      if (!tracesCameraLobes(m)) break;
    }
  }
  imageStore(outImage, pixel, vec4(radiance, 1.0));
}
