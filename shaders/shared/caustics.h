// Caustic accumulation buffers and the caustic passes' push constants (docs/runtime.md,
// "Caustic tracing"). Shared by the caustic_trace / light_maps shaders, the composite (through
// common/caustics.glsl) and the C++ readback.
//
// Layout of `caustics_illumination` (and `caustics_mixed`, same layout): 4 words per camera pixel,
// word 4 * (y * width + x) + c: c = 0, 1, 2 the channels R, G, B, radiance in W/(sr m^2); c = 3
// (kCausticCountWord) the number of deposits that landed in the pixel this frame (uint, both
// modes): the shot noise the denoiser's variance comes from (docs/runtime.md, "Denoising": a
// pixel's sum of N deposits of mean size s has variance ~ N s^2, so from the first frame on
// var(l) ~ l^2 / N, not the local contrast of the image). A colour word is either
// - a float (device has shaderBufferFloat32AtomicAdd: atomicAdd on float), or
// - fixed point (fallback): an unsigned 32-bit count of kCausticFixedScale W/(sr m^2).
//   Scale 2^-12: resolution 2.4e-4 (0.05 % of a typical direct radiance ~0.5), range
//   2^32 * 2^-12 = 1.05e6 per pixel. A splat is rounded stochastically (floor(v / scale + u),
//   u uniform in [0, 1)), so splats smaller than one unit stay unbiased. An add that would wrap
//   saturates the word at 0xFFFFFFFF (kCausticFixedSaturated), which decodes to +infinity-like
//   1.05e6 and stays there ("sticky"), so an overflow is visible instead of wrapping to black.
// shading's Monte Carlo part (direct_sampled.words) has the same layout with float colour words
// and, in the count word, the float bits of the luminance of its area-light and environment
// samples (common/lighting.glsl sampledLight: the part whose value is noise).
// The mode is chosen by the host: the SPIR-V variant caustic_trace_fixed.rgen.spv is the
// fixed-point one; readers use the specialization constant kCausticsFixedPointConstantId.
#ifndef CAUSTICS_SHADERS_SHARED_CAUSTICS_H
#define CAUSTICS_SHADERS_SHARED_CAUSTICS_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

CAUSTICS_CONST(uint, kCausticWordsPerPixel, 4u);
CAUSTICS_CONST(uint, kCausticCountWord, 3u);  // the deposit count (uint) within a pixel's words
CAUSTICS_CONST(float, kCausticFixedScale, 1.0f / 4096.0f);  // W/(sr m^2) per unit
CAUSTICS_CONST(uint, kCausticFixedSaturated, 0xFFFFFFFFu);
// constant_id of the "accumulation is fixed point" specialization constant (uint 0 / 1) used by
// readers of the buffer (common/caustics.glsl).
CAUSTICS_CONST(uint, kCausticsFixedPointConstantId, 0u);

// Descriptor bindings of caustic_trace (set 0; one set per light-map texture array). The
// light_maps raster pipeline has its own set 0 with only the vertex-pulling bindings 1..4.
CAUSTICS_CONST(uint, kCausticBindingTlas, 0u);
CAUSTICS_CONST(uint, kCausticBindingVertices, 1u);
CAUSTICS_CONST(uint, kCausticBindingIndices, 2u);
CAUSTICS_CONST(uint, kCausticBindingGeometries, 3u);
CAUSTICS_CONST(uint, kCausticBindingInstances, 4u);
CAUSTICS_CONST(uint, kCausticBindingMaterials, 5u);
CAUSTICS_CONST(uint, kCausticBindingLights, 6u);
CAUSTICS_CONST(uint, kCausticBindingLightViews, 7u);
CAUSTICS_CONST(uint, kCausticBindingCamera, 8u);
CAUSTICS_CONST(uint, kCausticBindingGbufferPosition, 9u);
CAUSTICS_CONST(uint, kCausticBindingAccumulation, 10u);
CAUSTICS_CONST(uint, kCausticBindingStats, 11u);
CAUSTICS_CONST(uint, kCausticBindingMapPosition, 12u);
CAUSTICS_CONST(uint, kCausticBindingMapNormal, 13u);
CAUSTICS_CONST(uint, kCausticBindingMapMaterial, 14u);
CAUSTICS_CONST(uint, kCausticBindingLayerViews, 15u);     // uint per layer: light view, ~0u none
CAUSTICS_CONST(uint, kCausticBindingViewInstances, 16u);  // bitset per view over instances
CAUSTICS_CONST(uint, kCausticBindingEmitters, 17u);       // GpuEmitter[] (area lights)
// The trace-only baseline's segment log (FrameSettings::traceOnlyBaseline; caustic_trace writes,
// caustic_trace_only replays): per texel ray, the number of segments after its first, and those
// segments (CausticSegment, CausticPush::logSegments slots a ray).
CAUSTICS_CONST(uint, kCausticBindingSegmentCounts, 18u);
CAUSTICS_CONST(uint, kCausticBindingSegments, 19u);
CAUSTICS_CONST(uint, kCausticBindingTextures, 20u);  // the scene's sampler2D[] (bindless: last)

CAUSTICS_CONST(uint, kCausticNoView, 0xFFFFFFFFu);

// Counters written by caustic_trace (atomics), read back for stats.
struct CausticStats {
  uint raysTraced;  // every traceRayEXT call
  uint deposits;    // splats that passed the camera depth test
  uint saturated;   // fixed point: adds that saturated a word
  uint invalid;     // NaN/Inf splats dropped (should stay 0)
  // caustic_trace_only (the trace-only baseline, run after caustic_trace in the same frame): its
  // rays, which are caustic_trace's first segments (shaders/passes/caustic_trace_only.rgen.glsl).
  uint traceOnlyRays;
  // caustic_trace's first-segment rays (passes/caustic_texel_rays.glsl), which traceOnlyRays
  // must equal.
  uint firstSegmentRays;
  // Reference mode: visibility rays to the camera (one per deposit candidate that faces the
  // camera on screen; also counted in raysTraced).
  uint visibilityRays;
  uint _pad2;
};
CAUSTICS_ASSERT_SIZE(CausticStats, 32);

// One segment of a light path after its first, as caustic_trace traced it against the scene TLAS
// (tMin 0, gl_RayFlagsNoneEXT): the trace-only baseline traces it again.
struct CausticSegment {
  vec3 origin;
  float tMax;
  vec3 dir;
  uint mask;  // the instance mask (0xFF; kMaskDiffuse for an exit probe)
};
CAUSTICS_ASSERT_SIZE(CausticSegment, 32);

// Push constants of caustic_trace (one texture array per dispatch).
struct CausticPush {
  uint resolution;  // texels per side of this array's layers
  uint layers;
  uint instanceWords;  // words per view in the view-instance bitset
  uint maxDepth;       // specular events
  float raysPerTexel;  // may be fractional (a stratified subset of texels)
  uint seed;
  uint frame;
  float specularRoughness;  // GGX lobes up to this roughness are traced (the bake threshold)
  float depthRelTolerance;  // camera depth test: |d - d_gbuffer| <= rel * d + abs
  float depthAbsTolerance;  // CausticOptions::depthSceneTolerance x the scene's radius
  // Reference mode (FrameSettings::reference; docs/runtime.md, "Reference"), 0 / 1: every texel
  // of every view gets rays (no light-map mask, zero budgets too), the flux is the exact density
  // at the jittered point, and a deposit is tested with a visibility ray to the camera instead of
  // the depth test.
  uint reference;
  // FrameSettings::lightMaps == Off, 0 / 1: every texel of a view with a ray budget gets rays
  // (no light-map mask; light_maps does not run).
  uint everyTexel;
  // The trace-only baseline (FrameSettings::traceOnlyBaseline, not in reference mode): the
  // segments a texel ray may log after its first (2 x maxDepth: an exit probe and a segment per
  // event); 0: no log.
  uint logSegments;
};
CAUSTICS_ASSERT_SIZE(CausticPush, 52);

// Push constants of one light_maps draw (one geometry of one instance into one view's layer).
// viewProj is the view's projection times its view matrix with the depth row replaced
// (lightMapRasterMatrix): x, y and w, hence the texel grid, are the baked view's.
struct LightMapPush {
  mat4 viewProj;
  uint instance;  // GpuInstance index
  uint geometry;  // global geometry index: instances[instance].firstGeometry + g
  uint material;  // the geometry's material (stored + 1 in lm_material)
  uint _pad0;
};
CAUSTICS_ASSERT_SIZE(LightMapPush, 80);

// Payload of the caustic rays (closest hit / miss).
struct CausticHit {
  vec3 position;   // world
  float t;         // < 0: miss
  vec3 normal;     // world shading normal (interpolated), unit
  uint material;   // index into materials
  vec3 geoNormal;  // world geometric normal, unit, cross(v1 - v0, v2 - v0) order
  uint instance;   // custom index (GpuInstance)
  vec2 uv;         // texture coordinates at the hit (the raygen evaluates the material there)
  uint _padUv;
  // Mixed caustics, same-traversal variant: photon-sphere candidates the trace collected
  // (photon_sphere_collect.rahit; the scene's closest hit and miss leave it alone).
  uint photonCandidates;
};
CAUSTICS_ASSERT_SIZE(CausticHit, 64);

CAUSTICS_SHADER_END

#ifdef __cplusplus
#include <cmath>
namespace caustics::shader {
// Host decoder of one accumulation word (the composite's readCaustic, on the CPU).
inline float decodeCausticWord(uint32_t word, bool fixedPoint) {
  if (fixedPoint)
    return static_cast<float>(static_cast<double>(word) * static_cast<double>(kCausticFixedScale));
  float f;
  static_assert(sizeof(f) == sizeof(word));
  __builtin_memcpy(&f, &word, sizeof(f));
  return f;
}
}  // namespace caustics::shader
#else
// The same decoder on the GPU (composite, denoise_temporal); fixedPoint: the passes'
// kCausticsFixedPointConstantId specialization constant.
float decodeCausticWord(uint word, bool fixedPoint) {
  return fixedPoint ? float(word) * kCausticFixedScale : uintBitsToFloat(word);
}
#endif

#endif  // CAUSTICS_SHADERS_SHARED_CAUSTICS_H
