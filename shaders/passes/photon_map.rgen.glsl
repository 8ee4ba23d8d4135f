#version 460
// photon_map: the inverse photon map of mixed caustics (method.md, "Mixed caustics";
// docs/runtime.md, "Mixed caustics"). One invocation per camera pixel; only pixels whose G-buffer
// material has a specular part (class Specular or Mixed) start a camera path, at the G-buffer point
// (no primary ray). The path follows the light-ray rules of caustic_trace (Fresnel importance
// sampling, GGX VNDF for rough-specular lobes, Russian roulette from the second event, at most
// maxDepth events); from the second surface on, every diffuse or mixed hit writes a PhotonRecord
// (position, normal, the weight T_cam (n_r/n_s)^2 (rho/pi) / (pi r^2), the pixel, the object) with
// the radius from a ray cone carried through the specular events (Akenine-Moeller et al. 2019, Ray
// Tracing Gems ch. 20):
//   width w0 = alpha * d1 at the G-buffer point (alpha = the pixel's angle), spread gamma0 = alpha;
//   reflection:  gamma' = gamma + 2 kappa w;  refraction: gamma' = eta gamma + (eta - 1) kappa w
//   (kappa: surface curvature seen from the incoming side, > 0 convex; eta = n_i / n_t);
//   w += gamma' t along each segment;  r = radiusScale * max(|w|, 0.1 alpha L) / sqrt(pi)
// (a disc of the pixel footprint's area; L the path length). Curvature: screen-space normal
// differences at the G-buffer point, the hit triangle's vertex normals after (photon_map.rchit).
// Host: set 0 = passes/caustic_scene.glsl (any texture array's set), set 1 = passes/photon_set.glsl
// with PHOTON_SET_GBUFFER; push constants CausticPush (maxDepth, seed, frame, specularRoughness);
// miss 0 = photon_map.rmiss, hit group 0 = photon_map.rchit. No specialization constants.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/optics.h"
#include "shared/caustics.h"
#include "shared/photon.h"
#include "passes/caustic_scene.glsl"
#define PHOTON_SET_GBUFFER
#include "passes/photon_set.glsl"
#include "common/gbuffer.glsl"

layout(location = 0) rayPayloadEXT PhotonHit hit;

#include "common/path_rng.glsl"

// Origins off a surface (docs/runtime.md, "Self-intersection offsets"), reach the length of the
// segment that ended at p.
#include "common/ray_offset.glsl"

#include "common/specular_event.glsl"

// Screen-space curvature at a G-buffer pixel: dot(dn, dp) / |dp|^2 toward the 4 neighbours of the
// same material (1/R on a sphere of radius R with normals facing the camera; 0 on a plane).
float screenCurvature(ivec2 pixel, vec3 p, vec3 n, float matId) {
  ivec2 size = imageSize(gPosition);
  float sum = 0.0;
  float count = 0.0;
  const ivec2 offsets[4] = ivec2[4](ivec2(1, 0), ivec2(-1, 0), ivec2(0, 1), ivec2(0, -1));
  for (int k = 0; k < 4; ++k) {
    ivec2 q = pixel + offsets[k];
    if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
    vec4 pq = imageLoad(gPosition, q);
    vec4 nq = imageLoad(gNormal, q);
    if (pq.w <= 0.0 || abs(nq.w - matId) > 0.25) continue;
    vec3 dp = pq.xyz - p;
    float dp2 = dot(dp, dp);
    if (dp2 <= 1e-12) continue;
    sum += dot(normalize(nq.xyz) - n, dp) / dp2;
    count += 1.0;
  }
  return count > 0.0 ? sum / count : 0.0;
}

void writeRecord(vec3 p, vec3 n, vec3 weightNoArea, float radius, uint pixel, uint object) {
  atomicAdd(photonCounters.requested, 1u);
  vec3 w = weightNoArea / (CAUSTICS_PI * radius * radius);
  if (any(isnan(w)) || any(isinf(w)) || maxComponent(w) <= 0.0) return;
  uint index = atomicAdd(photonCounters.records, 1u);
  if (index >= photonFrame.capacity) {
    atomicAdd(photonCounters.records, 0xFFFFFFFFu);  // undo: records stays <= capacity
    return;
  }
  PhotonRecord r;
  r.position = p;
  r.radius = radius;
  r.normal = n;
  r.pixel = pixel;
  r.weight = w;
  r.object = object;
  photonRecords[index] = r;
  atomicAdd(photonObjectCounts[object], 1u);
}

void main() {
  ivec2 pixel = ivec2(gl_LaunchIDEXT.xy);
  vec4 gp = imageLoad(gPosition, pixel);
  vec4 gm = imageLoad(gMaterial, pixel);
  if (gp.w <= 0.0 || gm.w < 0.0) return;
  uint cls = uint(gm.w + 0.5);
  if (cls == kMaterialDiffuse) return;
  atomicAdd(photonCounters.specularPixels, 1u);
  vec4 gn = imageLoad(gNormal, pixel);
  // The G-buffer point's material as the raster pass evaluated it at its uv (common/gbuffer.glsl),
  // so the first event sees the textures as every later hit does.
  GbufferTexel g = decodeGbuffer(gp, gn, imageLoad(gAlbedo, pixel), gm);
  if (hasGbufferCoat(g)) applyGbufferCoat(g, imageLoad(gCoat, pixel));
  uint pixelIndex = uint(pixel.y) * photonFrame.width + uint(pixel.x);
  rngState = pcgHash(pixelIndex ^ pcgHash(pc.seed ^ pcgHash(pc.frame + 0x6A09E667u)));

  vec3 pos = g.position;
  vec3 n = g.normal;          // faces the camera
  vec3 ng = n;                // the camera (in air) enters the primary surface from outside
  vec3 nCoat = g.coatNormal;  // the clear coat's normal (the G-buffer point's own; n at hits)
  uint mat = g.material;
  // The material: at the hits evaluated at their uv (common/material.glsl), at the G-buffer point
  // the G-buffer's (the same evaluation, in the raster pass).
  MaterialSample s = g.m;
  uint instance = 0u;
  vec3 d = normalize(pos - camera.position);
  float pathLength = length(pos - camera.position);
  float segment = pathLength;  // the segment that ended at pos (its offset's reach)
  float alpha = photonFrame.pixelSpread;
  float width = alpha * pathLength;  // ray cone at the G-buffer point
  float spread = alpha;
  float curvature = screenCurvature(pixel, pos, n, gn.w);
  vec3 T = vec3(1.0);
  vec3 T0 = T;
  uint medium = kNoMedium;
  uint events = 0u;
  float lambda = 0.0;  // the path's wavelength once it meets a dispersive volume
  bool first = true;
  for (;;) {
    GpuMaterial m = materials[mat];
    bool front = first || dot(d, ng) < 0.0;
    float side = dot(d, n) < 0.0 ? 1.0 : -1.0;
    vec3 nf = side * n;  // shading normal on the incoming side
    float kappa = side * curvature;
    float cosIn = max(dot(-d, nf), 0.0);
    // 1. a diffuse (or mixed) surface from the second on: a record. Its pixel radiance from a
    //    light segment of flux Phi ending in the sphere: T (n_r/n_s)^2 (rho/pi) Phi / (pi r^2).
    if (!first && m.materialClass != kMaterialSpecular) {
      // The base's albedo seen along the camera path (common/material.glsl baseAlbedo).
      vec3 rho = baseAlbedo(s, m, cosIn, cosIn);  // at hits the coat's normal is n
      float ior = medium != kNoMedium ? max(volumeIor(materials[medium], lambda), 1.0) : 1.0;
      float radius = photonFrame.radiusScale *
                     max(abs(width), kPhotonMinWidthFraction * alpha * pathLength) *
                     0.564189584;  // 1 / sqrt(pi)
      writeRecord(pos, nf, T * rho * CAUSTICS_INV_PI / (ior * ior), radius, pixelIndex, instance);
    }
    if (m.materialClass == kMaterialDiffuse || events >= pc.maxDepth) break;

    // 2. a specular event, as a light ray would take it (common/specular_event.glsl, shared with
    //    caustic_trace_body.glsl's tracePath); the weight is the camera path's throughput T. The
    //    ray cone (camera paths only) follows the lobe taken.
    float eta;
    uint lobe = specularEvent(m, s, mat, nf, side * nCoat, front, pc.specularRoughness, events, T0,
                              d, T, medium, lambda, eta);
    if (lobe == kSpecularAbsorbed) break;
    if (lobe == kSpecularRefracted)
      spread = eta * spread + (eta - 1.0) * kappa * width;
    else
      spread += 2.0 * kappa * width;
    events++;

    // Leaving a medium: the exit probe for a receiver coplanar with the face first
    // (common/ray_offset.glsl; diffuse instances other than the face's own), then the segment.
    bool landed = false;
    if (lobe == kSpecularRefracted && !front) {
      vec3 probeOrigin;
      float probeLength = exitProbe(pos, ng, d, segment, probeOrigin);
      hit.t = -1.0;
      traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, kMaskDiffuse, 0, 0, 0, probeOrigin, 0.0, d,
                  probeLength, 0);
      landed = hit.t >= 0.0 && hit.instance != instance;
    }
    if (!landed) {
      hit.t = -1.0;
      traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 0, offsetOrigin(pos, ng, d, segment),
                  0.0, d, 1e30, 0);
    }
    if (hit.t < 0.0) break;
    if (medium != kNoMedium && materials[medium].attenuationDistance > 0.0)
      T *= pow(materials[medium].attenuationColor,
               vec3(hit.t / materials[medium].attenuationDistance));
    width += spread * hit.t;
    pathLength += hit.t;
    segment = hit.t;
    pos = hit.position;
    n = hit.normal;
    ng = hit.geoNormal;
    mat = hit.material;
    s = evalMaterial(mat, hit.uv);
    nCoat = n;
    instance = hit.instance;
    curvature = hit.curvature;
    first = false;
  }
}
