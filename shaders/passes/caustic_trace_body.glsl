// caustic_trace: illumination caustics (method.md, "Illumination caustics"; docs/runtime.md,
// "Caustic tracing"). One invocation per light-map texel of one texture array
// (res x res x layers); the entry points caustic_trace.rgen.glsl (float atomics) and
// caustic_trace_fixed.rgen.glsl (fixed point) include this body.
//
// Host binds: set 0 (passes/caustic_scene.glsl) plus the camera (binding 8, GpuCamera), the
// G-buffer position (binding 9, rgba32f storage image, GENERAL; w = linear view depth, <= 0: no
// surface), the accumulation buffer (binding 10), stats (binding 11, CausticStats); push constants
// CausticPush (its `reference` flag switches the reference mode: docs/runtime.md, "Reference").
// Defines: CAUSTICS_FIXED_POINT (0/1), set by the entry point.
// Mixed caustics: set 1 (passes/photon_set.glsl), hit group 1 (photon_sphere.rint + .rahit) and
// miss 1 test the photon spheres at every diffuse deposit (passes/photon_gather.glsl); in the
// same-traversal variant tracePath's segments trace the scene+spheres TLAS (set 1, binding 13)
// and hit group 2 (photon_sphere.rint + photon_sphere_collect.rahit) collects the candidates.

#include "shared/scene_types.h"
#include "shared/optics.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"

layout(set = 0, binding = 8, scalar) readonly buffer Camera {
  GpuCamera camera;
};
layout(set = 0, binding = 9, rgba32f) uniform readonly image2D gbufferPosition;
layout(set = 0, binding = 11, scalar) buffer Stats {
  CausticStats stats;
};

#define CAUSTICS_ACCUM_WRITE
#include "common/caustics.glsl"

layout(location = 0) rayPayloadEXT CausticHit hit;

// Mixed caustics: the photon-sphere test (set 1; docs/runtime.md, "Mixed caustics").
#include "shared/photon.h"
#include "passes/photon_gather.glsl"

#include "common/path_rng.glsl"

bool cameraSees(vec3 p, vec3 ng, vec3 toCam, float d);

// The trace-only baseline's log (pc.logSegments != 0; shared/caustics.h): each scene segment of
// the path after its first, replayed by caustic_trace_only over exactly these rays.
uint loggedSegments;
void logSegment(vec3 origin, vec3 d, float tMax, uint mask) {
  if (loggedSegments >= pc.logSegments) return;
  segments[texelRayIndex * pc.logSegments + loggedSegments] = CausticSegment(origin, tMax, d, mask);
  loggedSegments++;
}

// Splat of flux `phi` landing on a diffuse point p (normal n facing the incoming light, geometric
// normal ng, albedo rho) into the camera pixel it projects to, if the camera sees p: real time,
// a depth test against the G-buffer instead of a visibility ray, as the method does; reference
// mode (pc.reference), an exact visibility ray to the camera (cameraSees).
void deposit(vec3 p, vec3 n, vec3 ng, vec3 phi, vec3 rho) {
  vec4 clip = camera.viewProj * vec4(p, 1.0);
  if (clip.w <= 0.0) return;
  vec2 ndc = clip.xy / clip.w;
  if (any(greaterThanEqual(abs(ndc), vec2(1.0)))) return;
  ivec2 res = ivec2(camera.resolution);
  ivec2 ip = clamp(ivec2((ndc * 0.5 + 0.5) * camera.resolution), ivec2(0), res - 1);
  float depth = -(camera.view * vec4(p, 1.0)).z;
  if (pc.reference == 0u) {
    float gDepth = imageLoad(gbufferPosition, ip).w;
    if (!(gDepth > 0.0) ||
        abs(depth - gDepth) > pc.depthRelTolerance * depth + pc.depthAbsTolerance)
      return;
  }
  vec3 toCam = camera.position - p;
  float d = length(toCam);
  float cosView = dot(n, toCam / d);
  if (cosView <= 0.0) return;  // the camera sees the other side of the receiver
  if (pc.reference != 0u && !cameraSees(p, ng, toCam / d, d)) return;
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

// Origins off a surface: common/ray_offset.glsl, with the segment that ended at p (the payload
// of the last trace) as the reach.
#include "common/ray_offset.glsl"

// Reference mode: the exact visibility of p from the camera's pinhole, a shadow ray (any hit
// blocks: glass and mirrors too, as light seen through them is a mixed caustic) instead of the
// depth test's tolerance. The payload's t is restored: the same-traversal sphere test reads it.
bool cameraSees(vec3 p, vec3 ng, vec3 dir, float d) {
  float savedT = hit.t;
  vec3 origin = offsetOrigin(p, ng, dir, hit.t);
  float tMax = length(camera.position - origin);
  hit.t = 0.0;  // the miss shader writes -1: nothing between p and the camera
  traceRayEXT(sceneTlas, gl_RayFlagsTerminateOnFirstHitEXT | gl_RayFlagsSkipClosestHitShaderEXT,
              0xFF, 0, 0, 0, origin, 0.0, dir, tMax, 0);
  atomicAdd(stats.raysTraced, 1u);
  atomicAdd(stats.visibilityRays, 1u);
  bool visible = hit.t < 0.0;
  hit.t = savedT;
  return visible;
}

#include "common/specular_event.glsl"

// uv: the hit's texture coordinates (CausticHit::uv): the material is evaluated there
// (common/material.glsl), textures and their transforms included, as every pass does.
void tracePath(vec3 pos, vec3 n, vec3 ng, uint mat, vec2 uv, vec3 d, vec3 phi) {
  vec3 phi0 = phi;
  uint medium = kNoMedium;
  uint events = 0u;
  float lambda = 0.0;  // the path's wavelength once it meets a dispersive volume
  for (;;) {
    GpuMaterial m = materials[mat];
    MaterialSample s = evalMaterial(mat, uv);
    bool front = dot(d, ng) < 0.0;
    vec3 nf = dot(d, n) < 0.0 ? n : -n;  // shading normal on the incoming side
    // 1. diffuse receiver (diffuse class, or the diffuse part of a mixed surface), only after at
    //    least one specular event: a first diffuse hit is direct light, shaded elsewhere.
    if (m.materialClass != kMaterialSpecular && events > 0u) {
      // The base's albedo as the camera sees it (common/material.glsl baseAlbedo).
      float cosV = abs(dot(normalize(camera.position - pos), n));
      vec3 rho = baseAlbedo(s, m, cosV, cosV);
      deposit(pos, nf, ng, phi, rho);
      gatherPhotonSpheres(pos, nf, d, phi);  // mixed caustics: spheres this segment ends in
    }
    if (m.materialClass == kMaterialDiffuse || events >= pc.maxDepth) break;

    // 2. a specular event (common/specular_event.glsl): the light path's weight is its flux phi.
    float eta;
    uint lobe = specularEvent(m, s, mat, nf, nf, front, pc.specularRoughness, events, phi0, d, phi,
                              medium, lambda, eta);
    if (lobe == kSpecularAbsorbed) break;
    events++;

    // Leaving a medium: first the exit probe for a receiver coplanar with the face
    // (common/ray_offset.glsl; not the face's own instance), then the segment.
    float reach = hit.t;
    uint from = hit.instance;
    bool landed = false;
    if (lobe == kSpecularRefracted && !front) {
      vec3 probeOrigin;
      float probeLength = exitProbe(pos, ng, d, reach, probeOrigin);
      traceExitProbe(probeOrigin, d, probeLength);
      atomicAdd(stats.raysTraced, 1u);
      logSegment(probeOrigin, d, probeLength, kMaskDiffuse);
      landed = hit.t >= 0.0 && hit.instance != from;
    }
    // The scene, or scene + photon spheres in one traversal (photon_gather.glsl).
    if (!landed) {
      vec3 origin = offsetOrigin(pos, ng, d, reach);
      traceLightSegment(origin, d);
      atomicAdd(stats.raysTraced, 1u);
      logSegment(origin, d, 1e30, 0xFFu);
    }
    if (hit.t < 0.0) break;
    // Beer-Lambert inside glass: glTF volume, sigma = -ln(attenuationColor) / attenuationDistance.
    if (medium != kNoMedium && materials[medium].attenuationDistance > 0.0)
      phi *= pow(materials[medium].attenuationColor,
                 vec3(hit.t / materials[medium].attenuationDistance));
    pos = hit.position;
    n = hit.normal;
    ng = hit.geoNormal;
    mat = hit.material;
    uv = hit.uv;
  }
}

// The flux of a ray through image-plane NDC point `ndc` of view v, with `size` the texel's
// rectangle on the plane z = -1 (docs/runtime.md, "Units"). Perspective (with P the projection):
// the point on z = -1 is x = (ndc.x + P[2][0]) / P[0][0] (off-centre frusta included) and
// Phi = I * Omega_texel * spot falloff * range window; orthographic: the rectangle is an area,
// Phi = E * A.
//
// Area lights: `source` = A cos(theta_y) (passes/caustic_texel_rays.glsl) turns the radiance
// L = light.intensity into the sample's intensity L A cos(theta_y); 1 for the other lights.
vec3 texelFlux(GpuLightView v, GpuLight light, vec2 ndc, vec2 size, vec3 dir, float dist,
               vec3 source) {
  mat4 P = v.proj;
  if (v.projection != 0u) return light.intensity * (size.x * size.y);
  vec2 plane = (ndc + vec2(P[2][0], P[2][1])) / vec2(P[0][0], P[1][1]);
  // Reference mode: the exact density at the jittered point, dOmega/dA = (1 + |x|^2)^(-3/2) on
  // the plane z = -1, times the texel's area (the point is uniform in the texel: pdf 1 / A), so
  // the estimate of the texel's flux is unbiased; real time: the solid angle of a texel-sized
  // rectangle at the point (equal to second order in the texel size).
  float omega = pc.reference != 0u ? size.x * size.y * pow(1.0 + dot(plane, plane), -1.5)
                                   : planeSolidAngle(plane, size);
  vec3 phi = light.intensity * (omega * source) * rangeWindow(dist, light.range);
  if (light.type == kLightSpot)
    phi *= spotFalloff(dot(dir, light.direction), light.cosInnerCone, light.cosOuterCone);
  return phi;
}

#include "passes/caustic_texel_rays.glsl"

// The first segment of one ray of a texel (passes/caustic_texel_rays.glsl): it counts only if it
// lands on a specular instance of this view too; then the light path goes on from its hit.
void traceFirstSegment(TexelRays t, vec2 ndc, vec3 origin, vec3 dir) {
  hit.t = -1.0;
  // From the light: a relative tMin (common/ray_offset.glsl) skips a surface the light sits on.
  traceRayEXT(sceneTlas, gl_RayFlagsNoneEXT, 0xFF, 0, 0, 0, origin, offsetDistance(origin, 0.0),
              dir, 1e30, 0);
  atomicAdd(stats.raysTraced, 1u);
  if (hit.t < 0.0 || !viewCoversInstance(t.view, hit.instance) ||
      materials[hit.material].materialClass == kMaterialDiffuse)
    return;
  vec3 phi = texelFlux(t.v, lights[t.v.light], ndc, t.size, dir, hit.t, t.source) / t.nRays;
  tracePath(hit.position, hit.normal, hit.geoNormal, hit.material, hit.uv, dir, phi);
}

// One texel ray: its path, and (with the baseline's log) how many segments it logged.
void traceTexelRay(TexelRays t, vec2 ndc, vec3 origin, vec3 dir) {
  loggedSegments = 0u;
  traceFirstSegment(t, ndc, origin, dir);
  if (pc.logSegments != 0u) segmentCounts[texelRayIndex] = loggedSegments;
}

void main() {
  uint rays = traceTexelRays(gl_LaunchIDEXT);
  // The trace-only baseline's check: its rays must equal these (trace_only_test.cpp).
  if (rays > 0u) atomicAdd(stats.firstSegmentRays, rays);
}
