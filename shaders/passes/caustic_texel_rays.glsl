// The first-segment rays of one light-map texel (method.md, "Illumination caustics";
// docs/runtime.md, "Caustic tracing"), shared by caustic_trace (caustic_trace_body.glsl) and its
// trace-only baseline (caustic_trace_only.rgen.glsl), so the baseline generates exactly
// caustic_trace's rays: same texels, same fractional-N rule, same jittered texelRay origins and
// directions, same RNG stream. Include after passes/caustic_scene.glsl and the includer's `uint
// rngState` / `float rnd()`; the includer defines traceTexelRay (declared below) after including,
// and calls traceTexelRays.
#ifndef CAUSTICS_SHADERS_PASSES_CAUSTIC_TEXEL_RAYS_GLSL
#define CAUSTICS_SHADERS_PASSES_CAUSTIC_TEXEL_RAYS_GLSL

#include "shared/optics.h"
#include "common/ray_offset.glsl"
#include "common/emitters.glsl"

// One texel's ray set.
struct TexelRays {
  uint view;  // light view (index into lightViews)
  GpuLightView v;
  float nRays;   // rays per texel N (may be fractional): every ray carries Phi / N
  vec2 ndcSize;  // the texel's NDC extent
  vec2 size;     // the texel's rectangle on the view's plane z = -1 (texelFlux)
  // The ray's source factor: 1 for point, spot and directional lights; for an area light
  // A cos(theta_y), the emitter's area times the cosine at the ray's start, times the emissive
  // texture's colour there (texelFlux).
  vec3 source;
};

// Area lights (docs/runtime.md, "Area lights"): a ray of an area light's view starts at a point
// y of the emitter chosen uniformly by area (GpuEmitter::lightCdf) and keeps the texel's direction
// w: it carries the flux of a point light of intensity L A cos(theta_y) at y through the texel's
// solid angle (the emitter's radiant intensity, sampled by area: E[L A cos] = integral of
// L cos dA). The baker fits the view so that every direction from the whole emitter toward its
// specular surfaces is inside it. With an emissive texture the triangle is chosen by area times
// its mean texel luminance (GpuEmitter::lightCdf, GpuLight::area = the sum of those) and the ray
// carries scale / scaleLuminance of it. Returns A cos(theta_y) (times that colour), 0 where w
// leaves the back of a one-sided emitter.
vec3 areaLightOrigin(GpuLight light, vec3 dir, out vec3 origin) {
  GpuEmitter e = emitters[findEmitter(light.firstEmitter,
                                      light.firstEmitter + light.emitterCount - 1u, rnd(), true)];
  vec2 b = sampleTriangleBarycentric(rnd(), rnd());
  vec3 y = e.p0 + b.x * e.e1 + b.y * e.e2;
  float c = dot(e.normal, dir);
  if (light.twoSided != 0u) c = abs(c);
  origin = offsetOrigin(y, e.normal, dir, 0.0);
  if (c <= 0.0 || e.scaleLuminance <= 0.0) return vec3(0.0);
  return e.scale * (light.area * c / e.scaleLuminance);
}

// The includer's ray: traces (origin, dir), the ray through NDC point ndc of the texel.
// rngState is seeded for this ray and has been advanced past the jitter.
void traceTexelRay(TexelRays t, vec2 ndc, vec3 origin, vec3 dir);

// Generates the rays of texel `id` (x, y, layer) of the bound texture array and calls
// traceTexelRay for each. Returns how many rays it generated.
uint traceTexelRays(uvec3 id) {
  TexelRays t;
  t.view = layerViews[id.z];
  if (t.view == kCausticNoView) return 0u;
  t.v = lightViews[t.view];
  // A light that emits nothing (intensity 0: switched off, e.g. the viewer's light toggle)
  // deposits nothing: trace none of its rays.
  GpuLight light = lights[t.v.light];
  if (all(equal(light.intensity, vec3(0.0)))) return 0u;
  if (light.type == kLightArea && light.emitterCount == 0u) return 0u;
  // Reference mode (pc.reference): every texel of every view, so no light the mask misses (a
  // surface edge the texel centre misses, a view the baker gave no budget) is lost; a ray that
  // does not land on a specular instance of the view carries nothing (traceTexelRay).
  if (t.v.rayBudget == 0u && pc.reference == 0u) return 0u;
  // The visibility map is the ray density: texels without a specular surface get no rays. An
  // area light's map is rasterized from its centroid, but its rays start all over the emitter:
  // every texel of its (tightly fitted) view is traced. Without maps (pc.everyTexel) every texel
  // is traced and its rays find (or miss) the view's specular surfaces themselves.
  ivec3 texel = ivec3(id);
  if (pc.reference == 0u && pc.everyTexel == 0u && light.type != kLightArea &&
      (imageLoad(mapPosition, texel).w == 0.0 || imageLoad(mapMaterial, texel).x == 0u))
    return 0u;
  vec2 ndc = texelNdc(id.xy, pc.resolution);
  t.ndcSize = vec2(2.0 / float(pc.resolution));
  t.size = abs(t.ndcSize / vec2(t.v.proj[0][0], t.v.proj[1][1]));

  // Fractional rays per texel: ray k < floor(N) always runs, ray floor(N) runs for a stratified
  // fraction fract(N) of the texels (a golden-ratio sequence over the texel index, offset per
  // frame and seed); every ray carries Phi / N, so the expected sum is Phi.
  t.nRays = max(pc.raysPerTexel, 0.0);
  uint whole = uint(floor(t.nRays));
  float frac = t.nRays - float(whole);
  uint texelIndex = (id.z * pc.resolution + id.y) * pc.resolution + id.x;
  uint stream = pcgHash(pcgHash(pc.seed) ^ (pc.frame * 0x9E3779B9u));
  uint count = whole + (frac > 0.0 ? 1u : 0u);
  uint rays = 0u;
  for (uint k = 0u; k < count; ++k) {
    if (k == whole) {
      float u = uintToUnitFloat(texelIndex * 2654435769u + stream);
      if (u >= frac) break;
    }
    rngState = pcgHash(stream ^ pcgHash(texelIndex * 64u + k));
    texelRayIndex = texelIndex * count + k;
    // Each ray starts at a uniformly jittered point of its texel, found by tracing the light's
    // ray through it (the texel centre's stored point would give every ray of a texel the same
    // path: a regular, aliased pattern that more rays do not refine).
    vec2 ndcJ = ndc + (vec2(rnd(), rnd()) - 0.5) * t.ndcSize;
    vec3 origin, dir;
    texelRay(t.v, ndcJ, origin, dir);
    t.source = vec3(1.0);
    if (light.type == kLightArea) {
      t.source = areaLightOrigin(light, dir, origin);
      if (all(equal(t.source, vec3(0.0)))) continue;
    } else if (light.type == kLightDirectional && light.cosSourceRadius < 1.0) {
      // A source with an angular size (the sun's disc): the direction uniform in its cone.
      dir = toWorld(makeBasis(dir), sampleUniformCone(light.cosSourceRadius, rnd(), rnd()));
    }
    traceTexelRay(t, ndcJ, origin, dir);
    rays++;
  }
  return rays;
}

#endif  // CAUSTICS_SHADERS_PASSES_CAUSTIC_TEXEL_RAYS_GLSL
