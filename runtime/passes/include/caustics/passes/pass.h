// Render passes and the frame graph that runs them (docs/runtime.md).
//
// A pass declares its inputs and outputs as data (name, kind, the state it uses them in);
// setScene() builds its pipelines, SBT and scene-sized resources; enabled() says whether the frame
// needs it (skip what a scene doesn't need); execute() records commands. The frame graph moves
// every declared resource into the declared state (barriers) before execute() and times each pass
// with GPU timestamps.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "caustics/vk/commands.h"
#include "caustics/vk/resources.h"
#include "caustics/vk/timer.h"
#include "shared/render_passes.h"
#include "shared/scene_types.h"

namespace caustics::scene {
class GpuScene;
}

namespace caustics::passes {

// Well-known resource names shared by the passes.
namespace res {
inline constexpr const char* kCamera = "camera";              // buffer: GpuCamera
inline constexpr const char* kDepth = "gbuffer.depth";        // D32
inline constexpr const char* kPosition = "gbuffer.position";  // RGBA32F world pos, linear depth
inline constexpr const char* kNormal = "gbuffer.normal";      // RGBA16F world normal, material
inline constexpr const char* kAlbedo = "gbuffer.albedo";      // RGBA8 base colour
inline constexpr const char* kMaterial = "gbuffer.material";  // RGBA16F metal, rough, trans, class
// RGBA16F clear coat, coat roughness (textured), the coat's normal (octahedral). Full size only in
// scenes with a clear coat (formats::hasClearcoat), else a 1x1 image nothing reads.
inline constexpr const char* kCoat = "gbuffer.coat";
// RG32F: current pixel position minus the pixel position of the same world point in the previous
// frame (pixels; 0 on the background).
inline constexpr const char* kMotion = "gbuffer.motion";
inline constexpr const char* kDirect = "direct";  // RGBA32F
// RGBA32F: shading's Monte Carlo part (area lights, environment light, angular sources).
inline constexpr const char* kDirectSampled = "direct_sampled";
// The same as float-bit words (buffer, shared/caustics.h: RGB + a sample count): the denoiser's
// input.
inline constexpr const char* kDirectSampledWords = "direct_sampled.words";
// The denoiser's image of it and its history (as the caustic layers' below).
inline constexpr const char* kDirectSampledDenoised = "direct_sampled.denoised";
inline constexpr const char* kDirectSampledHistory = "direct_sampled.history";
inline constexpr const char* kObservation = "observation";  // RGBA32F
// Caustic accumulation buffers: per pixel RGB, float or fixed-point (shaders/shared/caustics.h).
inline constexpr const char* kCausticsIllumination = "caustics_illumination";  // buffer
inline constexpr const char* kCausticsMixed = "caustics_mixed";                // buffer
inline constexpr const char* kHdr = "hdr";                                     // RGBA32F composite
// The denoiser's outputs (denoise_pass.h): RGBA32F, rgb = denoised caustic radiance, a = its
// filtered luminance variance.
inline constexpr const char* kCausticsIlluminationDenoised = "caustics_illumination.denoised";
inline constexpr const char* kCausticsMixedDenoised = "caustics_mixed.denoised";
// The denoiser's history after the last frame (RGBA32F: rgb temporal result, a = history length
// in frames, 1 where the history was rejected or reset); for tests and debugging.
inline constexpr const char* kCausticsIlluminationHistory = "caustics_illumination.history";
inline constexpr const char* kCausticsMixedHistory = "caustics_mixed.history";
}  // namespace res

enum class ResourceKind { Image, Buffer };

struct ResourceUse {
  std::string name;
  ResourceKind kind = ResourceKind::Image;
  vk::ResourceState state;
  bool optional = false;  // absent resources are skipped instead of failing
};

struct PassIo {
  std::vector<ResourceUse> inputs;
  std::vector<ResourceUse> outputs;
};

// Named GPU resources of a renderer (not owned: passes or the renderer own them).
class FrameResources {
 public:
  void set(const std::string& name, vk::Image& image);
  void set(const std::string& name, vk::Buffer& buffer);
  bool has(const std::string& name) const;
  vk::Image& image(const std::string& name) const;    // throws naming the resource
  vk::Buffer& buffer(const std::string& name) const;  // throws naming the resource

 private:
  std::map<std::string, vk::Image*> m_images;
  std::map<std::string, vk::Buffer*> m_buffers;
};

// Per-frame settings (caustics-render's options).
// How caustic_trace tests the photon spheres (docs/runtime.md, "Mixed caustics"): a second
// trace per light hit against the sphere TLAS, or the spheres in the scene's traversal.
enum class PhotonTest { SecondTrace, SameTraversal };

// The caustic denoiser's parameters (docs/runtime.md, "Denoising").
struct DenoiseSettings {
  uint32_t atrousIterations = 4;  // a-trous steps 1, 2, 4, 8 px
  // The first atrousWideIterations iterations filter with the 5x5 kernel, the later ones with the
  // 3x3 (a third of the taps; shared/denoise.h kDenoiseAtrousRadiusConstantId). 1: the 1 px step
  // keeps the 5x5 (its 3x3 lets a focus's noise through: glass_sphere's first-frame p99 1.11 of
  // the converged), the wider steps smooth as well with 3x3; 0.6x the filter's cost of 4.
  uint32_t atrousWideIterations = 1;
  uint32_t maxHistory = 32;  // frames of history (NRD's 32)
  // The history's luminance clamped to this frame's value +- clampSigma shot-noise std.
  float clampSigma = 2.0f;
  // Edge-stopping of the a-trous weights (SVGF eq. 3-5): the same-mean test's width in std of
  // the luminance difference, normal-cosine exponent, plane distance relative to depth.
  float sigmaLuminance = 1.5f;
  float sigmaNormal = 128.0f;
  float sigmaPlane = 0.02f;
  // A pixel whose std of the mean is below this fraction of its luminance stops filtering
  // (converged focus lines keep their sharpness).
  float skipRelativeStd = 0.1f;
  // Tiles with nothing within an iteration's reach are skipped (the same output to float
  // rounding; off only to measure what the skip saves: caustics-render --denoise-no-tile-skip).
  bool skipInactiveTiles = true;
};

// Bits of FrameSettings::compositeLayers.
enum CompositeLayer : uint32_t {
  kCompositeDirect = 1u,
  kCompositeObservation = 2u,
  kCompositeIllumination = 4u,
  kCompositeMixed = 8u,
};
inline constexpr uint32_t kCompositeAllLayers = 15u;

// How the G-buffer finds the camera's first surfaces (docs/runtime.md, "gbuffer"): rasterized
// (the usual path), or one primary ray per pixel (GPUs with little raster hardware: the same
// texels, docs/bench/README.md).
enum class GbufferMode { Raster, RayTraced };

// Whether photon_spheres Morton-sorts the spheres before their BLAS builds (FrameSettings::
// photonSort; docs/runtime.md, "Mixed caustics").
enum class PhotonSort { Auto, On, Off };

// Which light-view texels get caustic rays (docs/runtime.md, "Caustic tracing"): those whose
// centre the rasterized visibility map (light_maps) sees on a specular surface (the method's
// mask), or every texel of a view with a ray budget, with no light_maps pass (GPUs with little
// raster hardware: the rays of the texels the mask would drop end on their first hit, cheaper
// there than the map's draws; docs/bench/README.md). The trace checks every ray's hit itself, so
// both give the same expected image; Off also keeps the flux of texels whose centre misses a
// surface's edge.
enum class LightMapMode { Raster, Off };

struct FrameSettings {
  uint32_t width = 0;
  uint32_t height = 0;
  GbufferMode gbuffer = GbufferMode::Raster;
  LightMapMode lightMaps = LightMapMode::Raster;
  float raysPerTexel = 1.0f;  // fractional: a stratified subset of texels
  uint32_t maxDepth = 3;      // specular events of a caustic (light or photon) path
  // Specular events of an observation (camera) path: a glass's two walls both ways need 4-5.
  uint32_t observationDepth = 8;
  // Segments a pixel's observation splits may spend (shaders/shared/render_passes.h): past it each
  // branch continues as one importance-sampled path (noisier, cheaper).
  uint32_t observationRayBudget = shader::kObservationRayBudget;
  uint32_t mapResolution = 0;  // 0: the package's resolutions
  bool caustics = true;
  uint32_t seed = 0;
  uint32_t frame = 0;  // index of the frame in an accumulation
  // Mixed caustics (photon_passes.h): photon spheres on/off and the radius scale k of the
  // sphere-radius rule (docs/runtime.md, "Mixed caustics").
  bool mixedCaustics = true;
  float photonRadiusScale = 1.0f;
  PhotonTest photonTest = PhotonTest::SecondTrace;
  // Morton-sort each object's spheres before the BLAS builds (photon_sort.comp); off: the atomic
  // scatter order. Auto sorts on CPU devices only (lavapipe's BVH builder does not order its
  // inputs; GPU drivers do, and there the sort costs 0.32 ms a frame on the atrium for no
  // faster trace: docs/bench/h200-2026-12-25-c/NOTES.md).
  PhotonSort photonSort = PhotonSort::Auto;
  // Benchmarks: also run caustic_trace_only (caustic_trace's first segments, trace only) after
  // caustic_trace, timed as its own pass (caustic_passes.h).
  bool traceOnlyBaseline = false;
  // Bit-identical output for a seed: the caustic buffers use the fixed-point accumulation even
  // where float atomics exist (float atomicAdd order, hence rounding, varies between runs).
  bool deterministic = false;
  // Reference mode (issue 5; docs/runtime.md, "Reference"): the caustic layers converge to the
  // physically correct image as frames accumulate: illumination caustics by light tracing
  // connected to the camera with an exact visibility ray (no depth test), mixed caustics by
  // progressive photon mapping with a shrinking radius; paths up to referenceMaxDepth specular
  // events. The layers and their units are those of the real-time passes, so images compare.
  bool reference = false;
  uint32_t referenceMaxDepth = 16;
  // Denoising of the caustic layers (issue 6; docs/runtime.md, "Denoising"): temporal
  // accumulation with reprojection and history clamping, then an edge-aware a-trous filter.
  bool denoise = false;
  DenoiseSettings denoiser;
  // Which layers the composite sums (bits of CompositeLayer); the viewer's layer toggles.
  uint32_t compositeLayers = kCompositeAllLayers;
};

struct FrameContext {
  vk::Device& device;
  vk::CommandBuffer& cmd;
  scene::GpuScene& scene;
  FrameResources& resources;
  const FrameSettings& settings;
  const shader::GpuCamera& camera;
};

class Pass {
 public:
  virtual ~Pass() = default;
  virtual std::string_view name() const = 0;
  virtual PassIo io() const = 0;
  // Pipelines, SBTs, and the outputs this pass owns (registered in `resources`).
  virtual void setScene(scene::GpuScene& scene, FrameResources& resources,
                        const FrameSettings& settings) = 0;
  virtual bool enabled(const FrameContext&) const { return true; }
  virtual void execute(FrameContext& ctx) = 0;
  // Counters for --timings (e.g. rays_traced); read after the frame completed.
  virtual std::map<std::string, double> stats() const { return {}; }
  // A host step after this pass: the graph submits what was recorded so far, waits for it, calls
  // hostStep() (e.g. read back GPU-written counts) and records the later passes into a fresh
  // command buffer (one CPU-GPU sync per frame; photon_map uses it).
  virtual bool hostStepAfter() const { return false; }
  virtual void hostStep(FrameContext&) {}
};

class FrameGraph {
 public:
  void add(std::unique_ptr<Pass> pass);
  void setScene(scene::GpuScene& scene, FrameResources& resources, const FrameSettings& settings);
  // Records every enabled pass in order, with barriers and timestamp scopes named after the pass.
  // Returns the names of the passes that ran.
  std::vector<std::string> execute(FrameContext& ctx, vk::GpuTimer* timer);
  const std::vector<std::unique_ptr<Pass>>& passes() const { return m_passes; }

 private:
  std::vector<std::unique_ptr<Pass>> m_passes;
};

}  // namespace caustics::passes
