// caustics-viewer: the interactive viewer (docs/viewer.md). A GLFW window with a Vulkan swapchain
// and a Dear ImGui panel over the renderer's composite; fly/orbit camera; per-layer toggles;
// sliders; light on/off and drag with background re-bakes; per-pass GPU timings; screenshots.
// No raw vk* here: the window side of Vulkan is caustics_vk_window (runtime/vk).
#pragma once

#include "caustics/scene/gpu_scene.h"

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include <glm/glm.hpp>

namespace caustics::viewer {

struct ViewerOptions {
  std::filesystem::path scene;
  std::filesystem::path package;  // empty: bake in memory
  std::filesystem::path rig;
  uint32_t width = 1280, height = 720;  // window (and render) size
  std::filesystem::path screenshot;     // with frames: render `frames` frames, save, quit
  uint32_t frames = 0;                  // 0: interactive
  bool hideUi = false;                  // screenshots without the panel
  bool noCaustics = false;
  bool denoise = false;  // start with the caustic denoiser on
  uint32_t layers = 15;  // FrameSettings::compositeLayers bits (--layers; 15: all)
  int camera = -1;       // package camera index; -1: the first, else a framing of the bounds
  float exposure = 1.0f;
  float raysPerTexel = 1.0f;
  uint32_t maxDepth = 3;
  uint32_t mapRes = 0;
  bool validation = false;
  int device = -1;
  // Scripted light drags (tests, docs): name -> new world position, applied at start like a
  // drag in the panel (direct light at once, caustics after the re-bake). A --screenshot waits
  // for the re-bake.
  std::map<std::string, glm::vec3> moveLights;
  // --environment, --environment-intensity, --ambient: override the package's (and every
  // re-bake's) environment and ambient fill.
  scene::LightOverrides light;
};

// Runs the viewer until the window closes (or the screenshot is written). Returns the exit code;
// throws on errors (the caller prints them).
int runViewer(const ViewerOptions& options);

}  // namespace caustics::viewer
