// One renderer = the frame graph of every pass (gbuffer, shading, observation, the caustic passes
// when built and wanted, composite), its camera buffer and readback. Used by caustics-render and
// the tests.
#pragma once

#include <glm/glm.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "caustics/passes/pass.h"
#include "caustics/vk/timer.h"
#include "shared/scene_types.h"

namespace caustics::passes {

class CompositePass;
struct DenoiseState;

// A pinhole camera: camera -> world transform (looking down local -z, +y up), vertical field of
// view, image size. Vulkan clip space (depth 0..1) with y flipped so image row 0 is the top.
// zfar 0: derived by the caller; must be > znear.
shader::GpuCamera makeCamera(const glm::mat4& cameraToWorld, float yfov, uint32_t width,
                             uint32_t height, float znear, float zfar, uint32_t frame = 0);
// Camera -> world of a camera at `eye` looking at `target` (up: +y unless parallel).
glm::mat4 lookAtCameraToWorld(const glm::vec3& eye, const glm::vec3& target,
                              const glm::vec3& up = {0, 1, 0});
// The default framing of a scene (caustics-render, caustics-bench, the viewer): looking at the
// bounds' centre from the +z, +y side, the bounding sphere filling the vertical field of view.
glm::mat4 framingCameraToWorld(const glm::vec3& boundsMin, const glm::vec3& boundsMax, float yfov);
// makeCamera with clip planes fitted to the scene bounds: with R the bounding-sphere radius and F
// the eye's distance to the bounds' centre + R, znear (0: 1e-3 F, at least 1e-4) and
// zfar = max(2 F, 10 znear).
shader::GpuCamera makeSceneCamera(const glm::mat4& cameraToWorld, float yfov, float znear,
                                  const glm::vec3& boundsMin, const glm::vec3& boundsMax,
                                  uint32_t width, uint32_t height, uint32_t frame = 0);
// `cameraToWorld` turned by `angle` radians about the vertical (+y) axis through `pivot`: an
// orbit at the same height and distance (caustics-render --orbit, caustics-bench's flicker arc).
glm::mat4 orbitCameraToWorld(const glm::mat4& cameraToWorld, const glm::vec3& pivot, float angle);

class Renderer {
 public:
  // settings.caustics false (or a build without the caustic passes) leaves them out.
  Renderer(vk::Device& device, scene::GpuScene& scene, const FrameSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Records, submits and waits for one frame (settings.frame = frame). Returns GPU times per pass.
  // camera.prevViewProj is replaced by the viewProj of the camera rendered last (its own viewProj
  // on the first frame and after resetHistory()): callers pass successive cameras.
  std::vector<vk::ScopeTime> renderFrame(const shader::GpuCamera& camera, uint32_t frame);
  // The next frame has no history: zero motion, and the denoiser starts afresh (disocclusion
  // everywhere). For camera cuts.
  void resetHistory();
  // Whether the denoiser (settings.denoise) ran in the last frame.
  bool denoiseRan() const { return m_denoiseRan; }
  // Whether it filtered direct_sampled in the last frame: only where the scene has a Monte Carlo
  // light (GpuScene::hasSampledLight); else res::kDirectSampledDenoised is stale and the raw
  // res::kDirectSampled (0) is what composite summed.
  bool sampledDenoiseRan() const { return m_sampledDenoiseRan; }
  // The passes that ran in the last frame.
  const std::vector<std::string>& lastPasses() const { return m_lastPasses; }
  // An image resource read back as 4 floats per pixel (RGBA32F, RGBA16F or RGBA8 UNORM; RG32F
  // as (x, y, 0, 0)), row 0 at the top.
  std::vector<float> readImage(const std::string& name);
  // A caustic accumulation buffer (res::kCausticsIllumination / kCausticsMixed) decoded to 3
  // floats per pixel; all zeros when the buffer is absent or the caustic passes did not run.
  std::vector<float> readCaustics(const std::string& name);
  // A caustic layer as composite summed it in the last frame, 3 floats per pixel: the denoised
  // image (rgb of "<name>.denoised") when the denoiser ran, else readCaustics(name).
  std::vector<float> readCausticLayer(const std::string& name);
  // A buffer resource read back as 32-bit words.
  std::vector<uint32_t> readWords(const std::string& name);
  // Every pass's stats() merged (sums for equal keys).
  std::map<std::string, double> stats() const;
  bool causticPasses() const { return m_causticPasses; }

  FrameGraph& graph() { return m_graph; }
  FrameResources& resources() { return m_resources; }
  const FrameSettings& settings() const { return m_settings; }
  // The viewer's live controls: copies only the fields the passes read per frame (raysPerTexel,
  // maxDepth, caustics and mixedCaustics on/off, photonRadiusScale, seed, denoise, denoiser,
  // compositeLayers). Size, mapResolution and the other fields are structural: a new Renderer.
  // Turning caustics on in a renderer built without the caustic passes changes nothing.
  void setFrameSettings(const FrameSettings& s) {
    m_settings.raysPerTexel = s.raysPerTexel;
    m_settings.maxDepth = s.maxDepth;
    m_settings.caustics = s.caustics;
    m_settings.mixedCaustics = s.mixedCaustics;
    m_settings.photonRadiusScale = s.photonRadiusScale;
    m_settings.seed = s.seed;
    m_settings.denoise = s.denoise;
    m_settings.denoiser = s.denoiser;
    m_settings.compositeLayers = s.compositeLayers;
  }

 private:
  vk::Device& m_device;
  scene::GpuScene& m_scene;
  FrameSettings m_settings;
  vk::Buffer m_camera;
  FrameResources m_resources;
  FrameGraph m_graph;
  CompositePass* m_composite = nullptr;
  bool m_causticPasses = false;
  bool m_causticsRan = false;
  bool m_fixedPoint = false;
  std::unique_ptr<vk::GpuTimer> m_timer;
  std::vector<std::string> m_lastPasses;
  std::shared_ptr<DenoiseState> m_denoise;  // null without the denoiser
  bool m_denoiseRan = false;
  bool m_sampledDenoiseRan = false;
  glm::mat4 m_prevViewProj{1.0f};
  bool m_hasPrevCamera = false;
};

}  // namespace caustics::passes
