#version 460
// Observation caustics (E S+ D, method.md): for pixels whose G-buffer material has a specular part
// (class Specular or Mixed), follow the camera path through mirrors and glass, for at most
// pc.maxDepth specular events (FrameSettings::observationDepth; the G-buffer surface is the
// first). Smooth specular surfaces are deterministic (docs/runtime.md, "Observation"): where both
// lobes of the interface rule (shared/interface.h) carry light, the path splits and follows both,
// each with its Fresnel weight, while the pixel's ray budget (kObservationRayBudget segments) and
// branch stack (kObservationMaxBranches) allow and the branch's throughput is at least
// kObservationSplitThroughput; past those, one lobe is chosen by importance sampling (PCG stream
// seeded by (seed, frame, pixel)), and a branch whose throughput falls below the threshold goes
// on by Russian roulette: unbiased either way, never dropped.
// Inside glass, Beer-Lambert absorption (KHR_materials_volume): T = attenuationColor^(t / d).
// A path is shaded at every diffuse or mixed hit with direct light + shadow rays (common/lighting),
// scaled by (n_camera / n_surface)^2 (method.md, (1)): the delta lights deterministic, the Monte
// Carlo lights (area, environment, angular sources) one sample per hit. A miss adds the
// environment's radiance (0 without one). Specular lobes are treated as perfect (delta).
// The camera's medium: air, unless the G-buffer surface is the back side of a closed (non
// thin-walled) transmissive mesh, i.e. the camera is inside it: then the path starts inside with
// n_camera = ior and Beer-Lambert from the camera to the surface.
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

// One pending ray of the camera path: where it starts and goes, what it carries, its medium.
struct Branch {
  vec3 origin;
  vec3 d;
  vec3 throughput;
  vec3 mediumAttenuation;
  float mediumDistance;
  float mediumIor;
  uint inside;
  uint depth;  // specular events so far
};

Branch stack[kObservationMaxBranches];
uint sp = 0u;
uint rays = 0u;  // segments traced or pending for this pixel

// The specular event at surface (p, n) of material matIndex, sample m, for the branch b arriving
// along b.d (entering: by the geometric front): pushes the branches it continues with.
void specularEvent(Branch b, vec3 p, vec3 n, uint matIndex, MaterialSample m, bool entering,
                   float reach) {
  GpuMaterial gm = materials[matIndex];
  if (dot(n, b.d) > 0.0) n = -n;  // on the incident side
  float cosI = clamp(-dot(b.d, n), 0.0, 1.0);
  InterfaceLobes l =
      interfaceLobes(m.baseColor, m.metallic, m.transmission, gm.ior, gm.specularFactor,
                     gm.specularColor, gm.thickness, entering, cosI);
  float lr = luminance709(l.reflect);
  float lt = luminance709(l.transmit);
  vec3 t = l.thin != 0u ? b.d : refractDirection(b.d, n, l.eta);
  if (t == vec3(0.0)) lt = 0.0;
  if (lr + lt <= 0.0) return;
  Branch r = b, tr = b;
  r.depth = tr.depth = b.depth + 1u;
  r.d = reflectDirection(b.d, n);
  r.origin = offsetOrigin(p, n, r.d, reach);
  if (l.thin == 0u) {
    tr.d = normalize(t);
    tr.inside = entering ? 1u : 0u;
    tr.mediumIor = entering ? max(gm.ior, 1.0) : 1.0;
    tr.mediumAttenuation = gm.attenuationColor;
    tr.mediumDistance = gm.attenuationDistance;
  }
  tr.origin = offsetOrigin(p, n, tr.d, reach);
  bool split = lr > 0.0 && lt > 0.0 && sp + 2u <= uint(kObservationMaxBranches) &&
               rays + sp + 2u <= kObservationRayBudget &&
               luminance709(b.throughput) >= kObservationSplitThroughput;
  if (split) {
    r.throughput *= l.reflect;
    tr.throughput *= l.transmit;
    stack[sp++] = tr;
    stack[sp++] = r;
    return;
  }
  // One lobe, chosen by importance sampling (the weight divided by its probability).
  float pReflect = lr / (lr + lt);
  bool reflected = nextRandom() < pReflect;
  Branch c = reflected ? r : tr;
  c.throughput *= reflected ? l.reflect / pReflect : l.transmit / (1.0 - pReflect);
  // Russian roulette below the split threshold: survive with q, carry 1 / q.
  float q = min(1.0, luminance709(c.throughput) / kObservationSplitThroughput);
  if (q < 1.0) {
    if (nextRandom() >= q) return;
    c.throughput /= q;
  }
  if (sp < uint(kObservationMaxBranches)) stack[sp++] = c;
}

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  GbufferTexel g = loadGbuffer(pixel);
  if (g.background || g.m.materialClass == kMaterialDiffuse) {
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
  b.inside = cameraInside ? 1u : 0u;
  b.mediumIor = cameraInside ? max(first.ior, 1.0) : 1.0;
  b.mediumAttenuation = cameraInside ? first.attenuationColor : vec3(1.0);
  b.mediumDistance = cameraInside ? first.attenuationDistance : 0.0;
  b.depth = 0u;
  float cameraIor = b.mediumIor;  // n_r of method.md (1)
  if (cameraInside && b.mediumDistance > 0.0) {
    b.throughput *= pow(max(b.mediumAttenuation, vec3(1e-6)),
                        vec3(distance(camera.position, g.position) / b.mediumDistance));
  }
  // The G-buffer surface is the first event (its own diffuse part is in `direct`).
  specularEvent(b, g.position, g.normal, g.material, g.m, !cameraInside,
                distance(g.position, camera.position));

  vec3 radiance = vec3(0.0);
  while (sp > 0u) {
    Branch c = stack[--sp];
    ++rays;
    traceRayEXT(tlas, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 1, c.origin, 0.0, c.d, 1e30, 0);
    // Radiance scales with n^2 across interfaces: (n_camera / n_surface)^2, method.md (1).
    float nRatio = cameraIor / c.mediumIor;
    if (payload.t < 0.0) {
      radiance += c.throughput * environmentRadiance(c.d) * (nRatio * nRatio);
      continue;
    }
    if (c.inside != 0u && c.mediumDistance > 0.0) {
      c.throughput *= pow(max(c.mediumAttenuation, vec3(1e-6)), vec3(payload.t / c.mediumDistance));
    }
    SurfaceHit h =
        fetchSurface(payload.instance, payload.geometry, payload.primitive, payload.bary);
    MaterialSample m = evalMaterial(h.material, h.uv);
    if (m.materialClass != kMaterialSpecular) {
      // Diffuse or mixed: shade the diffuse part here.
      vec3 ns = dot(h.normal, c.d) > 0.0 ? -h.normal : h.normal;
      vec3 rho = diffuseAlbedo(m);
      vec3 shaded = directLight(h.position, ns, rho, pc.lightCount, payload.t) +
                    sampledLight(h.position, ns, rho, pc.lightCount, payload.t, rngState) +
                    environment.ambient * rho + surfaceEmission(h.material, h.uv);
      radiance += c.throughput * shaded * (nRatio * nRatio);
      if (m.materialClass == kMaterialDiffuse) continue;
    }
    if (c.depth < pc.maxDepth)
      specularEvent(c, h.position, h.normal, h.material, m, payload.frontFace == 1u, payload.t);
  }
  imageStore(outImage, pixel, vec4(radiance, 1.0));
}
