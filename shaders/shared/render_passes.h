// Bindings and push constants of the render passes (gbuffer, shading, observation, composite),
// shared by runtime/passes (C++) and shaders/passes (GLSL). docs/runtime.md describes the passes.
#ifndef CAUSTICS_SHADERS_SHARED_RENDER_PASSES_H
#define CAUSTICS_SHADERS_SHARED_RENDER_PASSES_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

// Set 0: the scene (runtime/passes SceneSet), the same in every pass.
CAUSTICS_CONST(uint, kSceneBindingTlas, 0u);
CAUSTICS_CONST(uint, kSceneBindingVertices, 1u);    // GpuVertex[]
CAUSTICS_CONST(uint, kSceneBindingIndices, 2u);     // uint[]
CAUSTICS_CONST(uint, kSceneBindingGeometries, 3u);  // GpuGeometry[]
CAUSTICS_CONST(uint, kSceneBindingInstances, 4u);   // GpuInstance[]
CAUSTICS_CONST(uint, kSceneBindingMaterials, 5u);   // GpuMaterial[]
CAUSTICS_CONST(uint, kSceneBindingLights, 6u);      // GpuLight[]
CAUSTICS_CONST(uint, kSceneBindingCamera, 7u);      // GpuCamera
CAUSTICS_CONST(uint, kSceneBindingEmitters, 8u);    // GpuEmitter[]
// GpuEnvironment, then its sampling tables (float[]).
CAUSTICS_CONST(uint, kSceneBindingEnvironment, 9u);
CAUSTICS_CONST(uint, kSceneBindingEnvironmentMap, 10u);  // sampler2D (1x1 black without a map)
CAUSTICS_CONST(uint, kSceneBindingTextures, 11u);        // sampler2D[] (variable count: last)

// Set 1 of the per-pixel passes: the G-buffer (storage images) and the pass's output.
CAUSTICS_CONST(uint, kPassBindingPosition, 0u);  // rgba32f: world position, linear view depth
CAUSTICS_CONST(uint, kPassBindingNormal, 1u);    // rgba16f: world normal, material index
CAUSTICS_CONST(uint, kPassBindingAlbedo, 2u);    // rgba8: base colour (linear)
CAUSTICS_CONST(uint, kPassBindingMaterial,
               3u);                            // rgba16f: metallic, roughness, transmission, class
CAUSTICS_CONST(uint, kPassBindingOutput, 4u);  // rgba32f
// shading only: its Monte Carlo part (environment, area lights, sources with an angular size),
// rgba32f; `output` holds the deterministic part (delta lights, emission, ambient, background).
CAUSTICS_CONST(uint, kPassBindingSampled, 5u);
// shading only: the same as float-bit words, 4 per pixel with a sample count (the denoiser's input
// format).
CAUSTICS_CONST(uint, kPassBindingSampledWords, 6u);
// rgba16f: clear coat (textured factor, roughness) and the coat's normal (octahedral,
// shared/optics.h octEncode). Read only where the pixel's material has a coat (scenes without one
// bind a 1x1 placeholder: docs/runtime.md, "Resources and formats").
CAUSTICS_CONST(uint, kPassBindingCoat, 7u);
// The ray-traced G-buffer (gbuffer.rgen) only: gbuffer.motion (rg32f), written as a storage image.
CAUSTICS_CONST(uint, kPassBindingMotion, 8u);

// Composite (compute): set 0.
CAUSTICS_CONST(uint, kCompositeBindingDirect, 0u);
CAUSTICS_CONST(uint, kCompositeBindingObservation, 1u);
CAUSTICS_CONST(uint, kCompositeBindingIllumination, 2u);  // caustic buffer (or a dummy)
CAUSTICS_CONST(uint, kCompositeBindingMixed, 3u);         // caustic buffer (or a dummy)
CAUSTICS_CONST(uint, kCompositeBindingHdr, 4u);
CAUSTICS_CONST(uint, kCompositeBindingIlluminationDenoised, 5u);  // rgba32f (or a dummy)
CAUSTICS_CONST(uint, kCompositeBindingMixedDenoised, 6u);         // rgba32f (or a dummy)
// CompositePush::hasIllumination / hasMixed: where the composite reads a caustic layer.
CAUSTICS_CONST(uint, kCompositeSourceNone, 0u);
CAUSTICS_CONST(uint, kCompositeSourceBuffer, 1u);    // the raw accumulation buffer
CAUSTICS_CONST(uint, kCompositeSourceDenoised, 2u);  // the denoiser's image

CAUSTICS_CONST(uint, kCompositeBindingSampled, 7u);          // shading's Monte Carlo part (rgba32f)
CAUSTICS_CONST(uint, kCompositeBindingSampledDenoised, 8u);  // its denoised image (or a dummy)

struct GbufferPush {
  uint instance;
  uint geometry;  // global geometry index: instances[instance].firstGeometry + g
};
CAUSTICS_ASSERT_SIZE(GbufferPush, 8);

// The observation pass's deterministic splitting (observation.rgen.glsl): branches pending at
// once, the default segments per pixel that splitting may spend (FrameSettings::
// observationRayBudget), and the throughput (luminance) below which a branch is not split but
// continues by Russian roulette.
CAUSTICS_CONST(uint, kObservationMaxBranches, 8u);
CAUSTICS_CONST(uint, kObservationRayBudget, 24u);
CAUSTICS_CONST(float, kObservationSplitThroughput, 0.02f);

struct TracePush {
  uint seed;
  uint frame;
  uint maxDepth;  // specular events of an observation path (FrameSettings::observationDepth)
  uint lightCount;
  uint rayBudget;  // observation: segments a pixel's splits may spend (observationRayBudget)
};
CAUSTICS_ASSERT_SIZE(TracePush, 20);

struct CompositePush {
  uvec2 size;
  uint hasIllumination;  // kCompositeSource*: none (0), raw buffer, denoised image
  uint hasMixed;
  uint layers;  // bits of passes::CompositeLayer (direct 1, observation 2, illumination 4, mixed 8)
  uint hasSampledDenoised;  // 1: direct_sampled comes from the denoiser's image
};
CAUSTICS_ASSERT_SIZE(CompositePush, 24);

CAUSTICS_SHADER_END

#endif  // CAUSTICS_SHADERS_SHARED_RENDER_PASSES_H
