// caustic_trace: illumination caustics (method.md, "Illumination caustics"; docs/runtime.md,
// "Caustic tracing"). One invocation per light-map texel of one texture array
// (res x res x layers); the entry points caustic_trace.rgen.glsl (float atomics) and
// caustic_trace_fixed.rgen.glsl (fixed point) include this body.
//
// Host binds: set 0 (passes/caustic_scene.glsl) plus the camera (binding 8, GpuCamera), the
// G-buffer position (binding 9, rgba32f storage image, GENERAL; w = linear view depth, <= 0: no
// surface), the accumulation buffer (binding 10), stats (binding 11, CausticStats); push constants
// CausticPush. Defines: CAUSTICS_FIXED_POINT (0/1), set by the entry point.
// Mixed caustics: set 1 (passes/photon_set.glsl), hit group 1 (photon_sphere.rint + .rahit) and
// miss 1 test the photon spheres at every diffuse deposit (passes/photon_gather.glsl).

#include "shared/scene_types.h"
#include "shared/optics.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"

layout(set = 0, binding = 8, scalar) readonly buffer Camera { GpuCamera camera; };
layout(set = 0, binding = 9, rgba32f) uniform readonly image2D gbufferPosition;
layout(set = 0, binding = 11, scalar) buffer Stats { CausticStats stats; };

#define CAUSTICS_ACCUM_WRITE
#include "common/caustics.glsl"

layout(location = 0) rayPayloadEXT CausticHit hit;

// Mixed caustics: the photon-sphere test (set 1; docs/runtime.md, "Mixed caustics").
#include "shared/photon.h"
#include "passes/photon_gather.glsl"

const uint kNoMedium = 0xFFFFFFFFu;

uint rngState;
float rnd() {
  rngState = pcgHash(rngState);
  return uintToUnitFloat(rngState);
}

float maxComponent(vec3 v) { return max(v.x, max(v.y, v.z)); }

// Splat of flux `phi` landing on a diffuse point p (normal n facing the incoming light, albedo
// rho) into the camera pixel it projects to, if the camera sees p (depth test against the
// G-buffer instead of a visibility ray, as the method does).
void deposit(vec3 p, vec3 n, vec3 phi, vec3 rho) {
  vec4 clip = camera.viewProj * vec4(p, 1.0);
  if (clip.w <= 0.0) return;
  vec2 ndc = clip.xy / clip.w;
  if (any(greaterThanEqual(abs(ndc), vec2(1.0)))) return;
  ivec2 res = ivec2(camera.resolution);
  ivec2 ip = clamp(ivec2((ndc * 0.5 + 0.5) * camera.resolution), ivec2(0), res - 1);
  float depth = -(camera.view * vec4(p, 1.0)).z;
  float gDepth = imageLoad(gbufferPosition, ip).w;
  if (!(gDepth > 0.0) || abs(depth - gDepth) > pc.depthRelTolerance * depth + pc.depthAbsTolerance)
    return;
  vec3 toCam = camera.position - p;
  float d = length(toCam);
  float cosView = dot(n, toCam / d);
  if (cosView <= 0.0) return;  // the camera sees the other side of the receiver
  // The pixel's solid angle: its rectangle on the camera's z = -1 plane.
  vec2 halfExtent = vec2(camera.tanHalfFovY * camera.aspect, camera.tanHalfFovY);
  float omega = planeSolidAngle(ndc * halfExtent, 2.0 * halfExtent / camera.resolution);
  vec3 radiance = causticSplatRadiance(phi, rho, omega, d, cosView);
  if (any(isnan(radiance)) || any(isinf(radiance))) {
    atomicAdd(stats.invalid, 1u);
    return;
  }
  uint sat = addCaustic(uint(ip.y * res.x + ip.x), radiance, rnd());
  atomicAdd(stats.deposits, 1u);
  if (sat != 0u) atomicAdd(stats.saturated, 1u);
}

// Offset origin off a surface toward the side `dir` leaves to (avoids self-intersection).
vec3 offsetOrigin(vec3 p, vec3 ng, vec3 dir) {
  float scale = 1e-4 * (1.0 + maxComponent(abs(p)));
  return p + (dot(dir, ng) >= 0.0 ? ng : -ng) * scale;
}

// albedo: the surface's textured base colour (CausticHit::baseColor), used for every baseColor
// term of the glTF material below.
void tracePath(vec3 pos, vec3 n, vec3 ng, uint mat, vec3 albedo, vec3 d, vec3 phi) {
  vec3 phi0 = phi;
  uint medium = kNoMedium;
  uint events = 0u;
  for (;;) {
    GpuMaterial m = materials[mat];
    bool front = dot(d, ng) < 0.0;
    vec3 nf = dot(d, n) < 0.0 ? n : -n;  // shading normal on the incoming side
    float cosIn = max(dot(-d, nf), 0.0);
    // glTF specular layer of a dielectric: F0 = 0.04 * specularColor * specularFactor (Schlick);
    // metals: F0 = baseColor.
    vec3 f0 = mix(vec3(0.04) * m.specularColor * m.specularFactor, albedo, m.metallic);
    // 1. diffuse receiver (diffuse class, or the diffuse part of a mixed surface), only after at
    //    least one specular event: a first diffuse hit is direct light, shaded elsewhere.
    if (m.materialClass != kMaterialSpecular && events > 0u) {
      vec3 rho = albedo;
      if (m.materialClass == kMaterialMixed)
        rho *= (1.0 - m.metallic) * (1.0 - m.transmission) *
               (vec3(1.0) - fresnelSchlick(f0, cosIn));
      deposit(pos, nf, phi, rho);
      gatherPhotonSpheres(pos, nf, d, phi);  // mixed caustics: spheres this segment ends in
    }
    if (m.materialClass == kMaterialDiffuse || events >= pc.maxDepth) break;

    // 2. a specular event: the micro normal (GGX VNDF for rough-but-specular lobes), then
    //    reflect or refract chosen by Fresnel.
    vec3 mn = nf;
    if (m.roughness > 1e-3 && m.roughness <= pc.specularRoughness) {
      Basis b = makeBasis(nf);
      vec3 ve = toLocal(b, -d);
      if (ve.z > 0.0) mn = toWorld(b, sampleGgxVndf(ve, m.roughness * m.roughness, rnd(), rnd()));
    }
    float cosI = dot(-d, mn);
    if (cosI <= 0.0) break;
    if (m.transmission > 0.5 && m.metallic < 0.5) {
      // Dielectric interface: reflect with probability F (exact Fresnel), refract otherwise;
      // the Fresnel weight cancels against its probability. Entering/leaving by the geometric
      // normal (closed glass, outward oriented).
      float eta = front ? 1.0 / m.ior : m.ior;
      float fr = fresnelDielectric(cosI, eta);
      vec3 t = refractDirection(d, mn, eta);
      if (rnd() < fr || t == vec3(0.0)) {
        d = reflectDirection(d, mn);
      } else {
        d = normalize(t);
        phi *= albedo;  // glTF: transmitted light is tinted by the base colour
        medium = front ? mat : kNoMedium;
      }
    } else if (m.metallic >= 0.5) {
      phi *= fresnelSchlick(albedo, cosI);  // conductor: always reflects
      d = reflectDirection(d, mn);
    } else {
      // Specular layer of a dielectric (the rest is diffuse/absorbed): reflect with probability
      // max(F), weight F / max(F).
      vec3 fr = fresnelSchlick(f0, cosI);
      float p = maxComponent(fr);
      if (rnd() >= p) break;
      phi *= fr / p;
      d = reflectDirection(d, mn);
    }
    if (dot(d, d) < 0.5) break;
    // Russian roulette after the first bounce (an absorption event, method.md).
    if (events >= 1u) {
      float q = min(1.0, maxComponent(phi) / max(maxComponent(phi0), 1e-30));
      if (rnd() >= q) break;
      phi /= q;
    }
    events++;

    hit.t = -1.0;
    traceRayEXT(sceneTlas, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 0, offsetOrigin(pos, ng, d), 0.0, d,
                1e30, 0);
    atomicAdd(stats.raysTraced, 1u);
    if (hit.t < 0.0) break;
    // Beer-Lambert inside glass: glTF volume, sigma = -ln(attenuationColor) / attenuationDistance.
    if (medium != kNoMedium && materials[medium].attenuationDistance > 0.0)
      phi *= pow(materials[medium].attenuationColor,
                 vec3(hit.t / materials[medium].attenuationDistance));
    pos = hit.position;
    n = hit.normal;
    ng = hit.geoNormal;
    mat = hit.material;
    albedo = hit.baseColor;
  }
}

// The flux of a ray through image-plane NDC point `ndc` of view v, with `size` the texel's
// rectangle on the plane z = -1 (docs/runtime.md, "Units"). Perspective (with P the projection):
// the point on z = -1 is x = (ndc.x + P[2][0]) / P[0][0] (off-centre frusta included) and
// Phi = I * Omega_texel * spot falloff * range window; orthographic: the rectangle is an area,
// Phi = E * A.
vec3 texelFlux(GpuLightView v, GpuLight light, vec2 ndc, vec2 size, vec3 dir, float dist) {
  mat4 P = v.proj;
  if (v.projection != 0u) return light.intensity * (size.x * size.y);
  vec2 plane = (ndc + vec2(P[2][0], P[2][1])) / vec2(P[0][0], P[1][1]);
  vec3 phi = light.intensity * planeSolidAngle(plane, size) * rangeWindow(dist, light.range);
  if (light.type == kLightSpot)
    phi *= spotFalloff(dot(dir, light.direction), light.cosInnerCone, light.cosOuterCone);
  return phi;
}

void main() {
  uvec3 id = gl_LaunchIDEXT;
  uint view = layerViews[id.z];
  if (view == kCausticNoView) return;
  GpuLightView v = lightViews[view];
  if (v.rayBudget == 0u) return;
  ivec3 texel = ivec3(id);
  // The visibility map is the ray density: texels without a specular surface get no rays.
  if (imageLoad(mapPosition, texel).w == 0.0 || imageLoad(mapMaterial, texel).x == 0u) return;
  GpuLight light = lights[v.light];
  vec2 ndc = texelNdc(id.xy, pc.resolution);
  vec2 texelNdcSize = vec2(2.0 / float(pc.resolution));
  vec2 size = abs(texelNdcSize / vec2(v.proj[0][0], v.proj[1][1]));

  // Fractional rays per texel: ray k < floor(N) always runs, ray floor(N) runs for a stratified
  // fraction fract(N) of the texels (a golden-ratio sequence over the texel index, offset per
  // frame and seed); every ray carries Phi / N, so the expected sum is Phi.
  float nRays = max(pc.raysPerTexel, 0.0);
  uint whole = uint(floor(nRays));
  float frac = nRays - float(whole);
  uint texelIndex = (id.z * pc.resolution + id.y) * pc.resolution + id.x;
  uint stream = pcgHash(pcgHash(pc.seed) ^ (pc.frame * 0x9E3779B9u));
  uint count = whole + (frac > 0.0 ? 1u : 0u);
  for (uint k = 0u; k < count; ++k) {
    if (k == whole) {
      float u = uintToUnitFloat(texelIndex * 2654435769u + stream);
      if (u >= frac) break;
    }
    rngState = pcgHash(stream ^ pcgHash(texelIndex * 64u + k));
    // Each ray starts at a uniformly jittered point of its texel, found by tracing the light's
    // ray through it (the texel centre's stored point would give every ray of a texel the same
    // path: a regular, aliased pattern that more rays do not refine). The jittered ray counts
    // only if it lands on a specular instance of this view too.
    vec2 ndcJ = ndc + (vec2(rnd(), rnd()) - 0.5) * texelNdcSize;
    vec3 origin, dir;
    texelRay(v, ndcJ, origin, dir);
    hit.t = -1.0;
    traceRayEXT(sceneTlas, gl_RayFlagsOpaqueEXT, 0xFF, 0, 0, 0, origin, 1e-4, dir, 1e30, 0);
    atomicAdd(stats.raysTraced, 1u);
    if (hit.t < 0.0 || !viewCoversInstance(view, hit.instance) ||
        materials[hit.material].materialClass == kMaterialDiffuse)
      continue;
    vec3 phi = texelFlux(v, light, ndcJ, size, dir, hit.t) / nRays;
    tracePath(hit.position, hit.normal, hit.geoNormal, hit.material, hit.baseColor, dir, phi);
  }
}
