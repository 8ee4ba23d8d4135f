#version 460
// Observation caustics (E S+ D, method.md): for pixels whose G-buffer material has camera lobes
// (common/material.glsl tracesCameraLobes: class Specular or Mixed, or a rough metal or rough
// glass), follow the camera path through its specular lobes (per-pixel PCG stream seeded by
// (seed, frame, pixel)) for at most pc.maxDepth specular events (FrameSettings::observationDepth;
// the G-buffer surface is the first). Smooth specular surfaces are deterministic (docs/runtime.md,
// "Observation"): every lobe is followed with its weight while the branch stack
// (kObservationMaxBranches), the pixel's segment budget (pc.rayBudget) and the branch's
// throughput (kObservationSplitThroughput) allow; past those one lobe is chosen by importance
// sampling, and a weak branch goes on by Russian roulette: unbiased, never dropped.
// Inside glass, Beer-Lambert absorption (KHR_materials_volume): T = attenuationColor^(t / d).
// A branch is shaded at every diffuse or mixed hit with direct light + shadow rays
// (common/lighting), scaled by (n_camera / n_surface)^2 (method.md, (1)); a mixed hit adds its
// diffuse part and continues, the delta lights deterministic, the Monte Carlo lights (area,
// environment, angular sources) one sample per hit (common/lighting.glsl). A miss adds the
// environment's radiance (0 without one). Each specular event is common/specular_event.glsl's, as
// the light and photon paths take it (specularLobes: the clear coat, Fresnel-weighted reflection
// and refraction, GGX micro normals for rough lobes at every roughness: no cutoff for the camera).
// The camera's medium: air, unless the G-buffer surface is the back side of a closed (non
// thin-walled) transmissive mesh, i.e. the camera is inside it: then the path starts inside with
// n_camera = ior and Beer-Lambert from the camera to the surface. Entering or leaving a volume is
// decided by the side of the geometric normal the ray meets (as caustic_trace_body.glsl).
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

// One pending ray of the camera path: where it starts and goes, what it carries, its medium.
struct Branch {
  vec3 origin;
  vec3 d;
  vec3 throughput;
  uint medium;   // the volume it travels in (a material index), kNoMedium: air
  uint depth;    // specular events so far
  float reach;   // the length of the segment that ended at origin (common/ray_offset.glsl)
  float lambda;  // its wavelength once it met a dispersive volume (shared/spectral.h)
};

Branch stack[kObservationMaxBranches];
uint sp = 0u;
uint rays = 0u;  // segments traced or pending for this pixel

void push(Branch b) {
  if (sp < kObservationMaxBranches) stack[sp++] = b;
}

// The specular event at surface (p, n) of material matIndex (sample m; the clear coat's normal
// nCoat) for branch b arriving along b.d (entering: by the geometric front): the shared lobes
// (common/specular_event.glsl specularLobes, every roughness traced for the camera). Smooth
// surfaces split: every lobe is followed with its weight while the branch stack, the pixel's
// segment budget and the branch's throughput allow (deterministic: no noise at glass and mirrors);
// otherwise one lobe is chosen by importance sampling, and below kObservationSplitThroughput the
// branch goes on by Russian roulette. Unbiased either way.
void scatter(Branch b, vec3 p, vec3 n, vec3 nCoat, uint matIndex, MaterialSample m, bool entering) {
  GpuMaterial gm = materials[matIndex];
  if (dot(n, b.d) > 0.0) {  // on the incident side
    n = -n;
    nCoat = -nCoat;
  }
  SpecularLobe lobes[kMaxSpecularLobes];
  uint count = specularLobes(gm, m, n, nCoat, entering, 1.0, b.d, b.lambda, b.throughput, lobes);
  if (count == 0u) return;
  bool rough = m.roughness > 1e-3 || (m.clearcoat > 0.0 && m.clearcoatRoughness > 1e-3);
  bool split = count > 1u && !rough && sp + count <= kObservationMaxBranches &&
               rays + sp + count <= pc.rayBudget &&
               luminance709(b.throughput) >= kObservationSplitThroughput;
  float total = lobesLuminance(lobes, count);
  if (total <= 0.0) return;
  uint chosen = split ? 0u : chooseLobe(lobes, count, total, nextRandom());
  for (uint k = 0u; k < count; ++k) {
    if (!split && k != chosen) continue;
    SpecularLobe l = lobes[k];
    Branch c = b;
    c.depth = b.depth + 1u;
    c.d = l.d;
    c.throughput *= split ? l.weight : l.weight * (total / luminance709(l.weight));
    if (l.refracted != 0u && l.thin == 0u) c.medium = entering ? matIndex : kNoMedium;
    c.origin = offsetOrigin(p, n, c.d, b.reach);
    if (!split) {
      // Russian roulette below the split threshold: survive with q, carry 1 / q.
      float q = min(1.0, luminance709(c.throughput) / kObservationSplitThroughput);
      if (q < 1.0) {
        if (nextRandom() >= q) return;
        c.throughput /= q;
      }
    }
    push(c);
  }
}

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  GbufferTexel g = loadGbuffer(pixel);
  if (g.background || !tracesCameraLobes(g.m)) {
    imageStore(outImage, pixel, vec4(0.0, 0.0, 0.0, 1.0));
    return;
  }
  rngState = pcgHash(uint(pixel.y) * gl_LaunchSizeEXT.x + uint(pixel.x) +
                     pcgHash(pc.seed ^ pcgHash(pc.frame + 0x9E3779B9u)));

  GpuMaterial first = materials[g.material];
  // Seeing the back of a closed transmissive mesh: the camera is inside its volume.
  bool cameraInside = !g.frontSide && first.thickness > 0.0 && g.m.transmission > 0.0;
  Branch b;
  b.d = normalize(g.position - camera.position);
  b.origin = camera.position;
  b.throughput = vec3(1.0);
  b.medium = cameraInside ? g.material : kNoMedium;
  b.depth = 0u;
  b.reach = distance(g.position, camera.position);
  b.lambda = 0.0;
  if (cameraInside && first.attenuationDistance > 0.0) {
    b.throughput *=
        pow(max(first.attenuationColor, vec3(1e-6)), vec3(b.reach / first.attenuationDistance));
  }
  // The G-buffer surface is the first event (no ray to it).
  scatter(b, g.position, g.normal, g.coatNormal, g.material, g.m, !cameraInside);

  vec3 radiance = vec3(0.0);
  // Every pending branch is traced: splits stop at the budget, and past it each branch goes on
  // as one path (at most maxDepth events), so nothing is dropped and the segments stay below
  // rayBudget + kObservationMaxBranches * maxDepth.
  while (sp > 0u) {
    Branch c = stack[--sp];
    rays++;
    traceRayEXT(tlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 1, c.origin, 0.0, c.d, 1e30, 0);
    // Radiance scales with n^2 across interfaces: (n_camera / n_surface)^2, method.md (1), both
    // at the branch's wavelength in a dispersive volume (common/material.glsl volumeIor).
    float cameraIor = cameraInside ? max(volumeIor(first, c.lambda), 1.0) : 1.0;
    float mediumIor =
        c.medium != kNoMedium ? max(volumeIor(materials[c.medium], c.lambda), 1.0) : 1.0;
    float nRatio = cameraIor / mediumIor;
    if (payload.t < 0.0) {
      radiance += c.throughput * environmentRadiance(c.d) * (nRatio * nRatio);
      continue;
    }
    // Beer-Lambert inside glass: glTF volume, sigma = -ln(attenuationColor) / attenuationDistance.
    if (c.medium != kNoMedium && materials[c.medium].attenuationDistance > 0.0) {
      c.throughput *= pow(max(materials[c.medium].attenuationColor, vec3(1e-6)),
                          vec3(payload.t / materials[c.medium].attenuationDistance));
    }
    SurfaceHit h =
        fetchSurface(payload.instance, payload.geometry, payload.primitive, payload.bary);
    MaterialSample m = evalMaterial(h.material, h.uv);
    c.reach = payload.t;
    if (m.materialClass != kMaterialSpecular) {
      // Diffuse or mixed: shade the diffuse base here (common/material.glsl baseAlbedo).
      vec3 ns = dot(h.normal, c.d) > 0.0 ? -h.normal : h.normal;
      float cosV = abs(dot(ns, c.d));
      vec3 rho = baseAlbedo(m, materials[h.material], cosV, cosV);
      float noiseLuminance;  // observation's noise is not denoised: unused
      vec3 shaded =
          directLight(h.position, ns, rho, pc.lightCount, c.reach) +
          sampledLight(h.position, ns, rho, pc.lightCount, c.reach, rngState, noiseLuminance) +
          environment.ambient * rho + surfaceEmission(h.material, h.uv);
      radiance += c.throughput * shaded * (nRatio * nRatio);
    }
    if (!tracesCameraLobes(m) || c.depth >= pc.maxDepth) continue;
    scatter(c, h.position, h.normal, h.normal, h.material, m, payload.frontFace == 1u);
  }
  imageStore(outImage, pixel, vec4(radiance, 1.0));
}
