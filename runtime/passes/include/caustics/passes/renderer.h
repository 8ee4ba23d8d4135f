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

// A pinhole camera: camera -> world transform (looking down local -z, +y up), vertical field of
// view, image size. Vulkan clip space (depth 0..1) with y flipped so image row 0 is the top.
// zfar 0: derived by the caller; must be > znear.
shader::GpuCamera makeCamera(const glm::mat4& cameraToWorld, float yfov, uint32_t width,
                             uint32_t height, float znear, float zfar, uint32_t frame = 0);
// Camera -> world of a camera at `eye` looking at `target` (up: +y unless parallel).
glm::mat4 lookAtCameraToWorld(const glm::vec3& eye, const glm::vec3& target,
                              const glm::vec3& up = {0, 1, 0});

class Renderer {
 public:
  // settings.caustics false (or a build without the caustic passes) leaves them out.
  Renderer(vk::Device& device, scene::GpuScene& scene, const FrameSettings& settings);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Records, submits and waits for one frame (settings.frame = frame). Returns GPU times per pass.
  std::vector<vk::ScopeTime> renderFrame(const shader::GpuCamera& camera, uint32_t frame);
  // The passes that ran in the last frame.
  const std::vector<std::string>& lastPasses() const { return m_lastPasses; }
  // An RGBA image resource read back as 4 floats per pixel (RGBA32F, RGBA16F or RGBA8 UNORM),
  // row 0 at the top.
  std::vector<float> readImage(const std::string& name);
  // A caustic accumulation buffer (res::kCausticsIllumination / kCausticsMixed) decoded to 3
  // floats per pixel; all zeros when the buffer is absent or the caustic passes did not run.
  std::vector<float> readCaustics(const std::string& name);
  // A buffer resource read back as 32-bit words.
  std::vector<uint32_t> readWords(const std::string& name);
  // Every pass's stats() merged (sums for equal keys).
  std::map<std::string, double> stats() const;
  bool causticPasses() const { return m_causticPasses; }

  FrameGraph& graph() { return m_graph; }
  FrameResources& resources() { return m_resources; }
  const FrameSettings& settings() const { return m_settings; }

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
};

}  // namespace caustics::passes
