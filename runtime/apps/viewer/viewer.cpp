#include "viewer.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

#include <unistd.h>
#include <glm/gtc/type_ptr.hpp>

#include "camera_controller.h"
#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/device.h"
#include "caustics/vk/imgui_overlay.h"
#include "caustics/vk/instance.h"
#include "caustics/vk/swapchain.h"
#include "caustics/vk/transfer.h"
#include "scene_source.h"
#include "tonemap.h"

namespace fs = std::filesystem;

namespace caustics::viewer {

namespace {

constexpr size_t kTimingHistory = 240;  // frames kept in the timing graph

void warn(const std::string& text) {
  std::fprintf(stderr, "caustics-viewer: warning: %s\n", text.c_str());
}

// GLFW owns the window; RAII so every exit path closes it.
struct GlfwWindow {
  GlfwWindow(uint32_t width, uint32_t height) {
    glfwSetErrorCallback([](int code, const char* text) {
      std::fprintf(stderr, "caustics-viewer: GLFW error %d: %s\n", code, text);
    });
    if (!glfwInit()) {
      throw std::runtime_error("GLFW could not initialise (no display? run under xvfb-run)");
    }
    glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
    window = glfwCreateWindow(int(width), int(height), "caustics-viewer", nullptr, nullptr);
    if (!window) {
      glfwTerminate();
      throw std::runtime_error("GLFW could not create a " + std::to_string(width) + "x" +
                               std::to_string(height) + " window");
    }
  }
  ~GlfwWindow() {
    glfwDestroyWindow(window);
    glfwTerminate();
  }
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;
  GLFWwindow* window = nullptr;
};

// The Dear ImGui context and its GLFW platform backend (no Vulkan).
struct ImGuiContextGuard {
  explicit ImGuiContextGuard(GLFWwindow* window) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to the working directory
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForVulkan(window, true);
  }
  ~ImGuiContextGuard() {
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
  }
  ImGuiContextGuard(const ImGuiContextGuard&) = delete;
  ImGuiContextGuard& operator=(const ImGuiContextGuard&) = delete;
};

// A background re-bake for moved lights (bake::bakeScene on a worker thread).
struct Rebake {
  std::future<formats::Package> result;
  std::map<std::string, glm::vec3> positions;  // what it bakes
  fs::path rigFile;                            // temporary, removed when done
};

struct Light {
  formats::LightRecord record;  // as shown (moved position)
  bool enabled = true;
  bool movable = false;  // point/spot with a name (a rig override can move it)
};

class Viewer {
 public:
  explicit Viewer(const ViewerOptions& o) : m_o(o) {}
  int run();

 private:
  void loadInitial();
  void buildScene(formats::Package package);
  void buildRenderer();
  void resetCamera();
  shader::GpuCamera gpuCamera(uint32_t frame) const;
  void uploadLights();
  void handleInput();
  void drawPanel();
  void startRebake();
  void pollRebake();
  void saveScreenshot(const fs::path& path, vk::Buffer& pixels);
  passes::FrameSettings effectiveSettings() const;

  ViewerOptions m_o;
  std::unique_ptr<GlfwWindow> m_window;
  std::unique_ptr<vk::Instance> m_instance;
  std::unique_ptr<vk::Surface> m_surface;
  std::unique_ptr<vk::Device> m_device;
  std::unique_ptr<vk::Swapchain> m_swapchain;
  std::unique_ptr<ImGuiContextGuard> m_imgui;
  std::unique_ptr<vk::ImGuiOverlay> m_overlay;
  std::unique_ptr<ToneMapPass> m_toneMap;
  std::unique_ptr<scene::GpuScene> m_scene;
  std::unique_ptr<passes::Renderer> m_renderer;

  LoadedPackage m_loaded;  // how the package came (its records move into m_scene)
  std::string m_packageStatus;
  std::vector<Light> m_lights;
  std::map<std::string, glm::vec3> m_moved;  // lights moved since the package was baked
  std::optional<Rebake> m_rebake;
  bool m_rebakeDirty = false;  // moved again while a re-bake ran
  bool m_causticsStale = false;
  std::string m_rebakeError;
  nlohmann::json m_baseRig;  // the rig as on disk (null: none)

  passes::FrameSettings m_settings;
  uint32_t m_renderW = 0, m_renderH = 0;
  CameraController m_camera;
  float m_yfov = 0.8f, m_znear = 0.01f, m_sceneRadius = 0.0f;
  float m_moveSpeed = 1.0f;
  int m_selectedLight = 0;
  bool m_showUi = true;
  bool m_draggingLight = false;  // Ctrl + LMB on the selected light
  bool m_accumulate = true;      // progressive mean of the frames while the view rests
  bool m_screenshotRequested = false;
  uint32_t m_frame = 0;  // accumulation frame index (reset when the view changes)
  double m_lastCursorX = 0.0, m_lastCursorY = 0.0;
  std::chrono::steady_clock::time_point m_lastTime;
  float m_frameMs = 0.0f;
  std::map<std::string, std::deque<float>> m_timings;
  std::vector<std::string> m_lastPasses;  // the passes timed in the last frame, in order
  std::string m_lastScreenshot;
};

passes::FrameSettings Viewer::effectiveSettings() const {
  passes::FrameSettings s = m_settings;
  // Never show caustics of a light's old position as correct: hidden until the re-bake lands.
  if (m_causticsStale) s.caustics = false;
  return s;
}

void Viewer::loadInitial() {
  SceneSource src{m_o.scene, m_o.package, m_o.rig};
  if (m_o.package.empty()) {
    std::fprintf(stderr, "caustics-viewer: no --package: baking %s in memory...\n",
                 m_o.scene.string().c_str());
  }
  m_loaded = loadOrBake(src, warn);
  if (!m_loaded.staleReason.empty()) {
    m_packageStatus = "STALE package " + m_o.package.filename().string() + " (" +
                      m_loaded.staleReason + "): re-baked in memory";
  } else if (m_loaded.baked) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " (%.1f s)", m_loaded.bakeSeconds);
    m_packageStatus = "baked in memory" + std::string(buf);
  } else {
    m_packageStatus = "package " + m_o.package.filename().string() + " (current)";
  }
  if (m_loaded.baked) std::fprintf(stderr, "caustics-viewer: %s\n", m_packageStatus.c_str());
  if (!m_loaded.rig.empty()) {
    std::ifstream in(m_loaded.rig);
    m_baseRig = nlohmann::json::parse(in, nullptr, false, true);  // comments allowed
    if (m_baseRig.is_discarded()) {
      throw std::runtime_error(m_loaded.rig.string() + ": rig is not valid JSON");
    }
  }
  m_lights.clear();
  for (const formats::LightRecord& l : m_loaded.package.lights) {
    Light light;
    light.record = l;
    light.movable = l.type != formats::LightType::Directional && !l.name.empty();
    m_lights.push_back(light);
  }
}

void Viewer::buildScene(formats::Package package) {
  m_renderer.reset();
  m_scene.reset();
  scene::applyLightOverrides(package.environment, m_o.light);
  m_scene = std::make_unique<scene::GpuScene>(*m_device, std::move(package), m_o.scene);
  const glm::vec3 lo = m_scene->boundsMin(), hi = m_scene->boundsMax();
  const bool first = m_sceneRadius <= 0.0f;
  m_sceneRadius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  if (first) m_moveSpeed = m_sceneRadius;  // a re-bake keeps the user's speed
}

void Viewer::buildRenderer() {
  m_renderer.reset();
  passes::FrameSettings s = m_settings;
  s.width = m_renderW;
  s.height = m_renderH;
  // Built with the caustic passes and the denoiser; their toggles are per frame.
  s.caustics = true;
  s.denoise = true;
  m_renderer = std::make_unique<passes::Renderer>(*m_device, *m_scene, s);
  m_frame = 0;
  uploadLights();
}

void Viewer::resetCamera() {
  const glm::vec3 lo = m_scene->boundsMin(), hi = m_scene->boundsMax();
  const glm::vec3 centre = 0.5f * (lo + hi);
  const auto& cameras = m_scene->package().cameras;
  m_znear = 0.0f;
  if (!cameras.empty() && m_o.camera < int(cameras.size())) {
    const formats::CameraRecord& c = cameras[size_t(std::max(m_o.camera, 0))];
    const glm::mat4 toWorld = glm::make_mat4(c.transform.data());
    m_camera.setCameraToWorld(toWorld, glm::length(glm::vec3(toWorld[3]) - centre));
    m_yfov = c.yfov;
    m_znear = c.znear;
  } else {
    if (m_o.camera >= 0) {
      warn("--camera " + std::to_string(m_o.camera) + ": the package has " +
           std::to_string(cameras.size()) + " cameras; framing the scene instead");
    }
    m_yfov = 0.8f;
    const glm::mat4 toWorld = passes::framingCameraToWorld(lo, hi, m_yfov);
    m_camera.setCameraToWorld(toWorld, glm::length(glm::vec3(toWorld[3]) - centre));
  }
  m_frame = 0;
  if (m_renderer) m_renderer->resetHistory();  // a camera cut: no reprojection from the old view
}

shader::GpuCamera Viewer::gpuCamera(uint32_t frame) const {
  return passes::makeSceneCamera(m_camera.cameraToWorld(), m_yfov, m_znear, m_scene->boundsMin(),
                                 m_scene->boundsMax(), m_renderW, m_renderH, frame);
}

// Direct light follows the panel at once: the shown lights (moved, switched off = intensity 0)
// overwrite the GPU light buffer. The caustic passes read the same buffer, which is why they
// stay hidden while the baked light views are out of date (m_causticsStale).
void Viewer::uploadLights() {
  std::vector<shader::GpuLight> gpu;
  for (const Light& l : m_lights) {
    formats::LightRecord r = l.record;
    if (!l.enabled) r.intensity = 0.0f;
    gpu.push_back(scene::toGpuLight(r));
  }
  if (gpu.empty()) return;
  vk::uploadBuffer(*m_device, m_scene->lights(), std::span<const shader::GpuLight>(gpu));
  // The passes issue no barriers for scene data (GpuScene makes it readable once, after its
  // upload): a staged upload (device-local memory) needs the same barrier again.
  if (!m_scene->lights().hostVisible()) {
    constexpr vk::ResourceState kSceneRead{
        VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
            VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR,
        VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT,
        VK_IMAGE_LAYOUT_UNDEFINED};
    m_device->submitOnce(
        [&](vk::CommandBuffer& cmd) { cmd.transition(m_scene->lights(), kSceneRead); },
        "lights: readable by the passes");
  }
}

void Viewer::startRebake() {
  m_rebakeDirty = false;
  Rebake r;
  r.positions = m_moved;
  r.rigFile = fs::temp_directory_path() /
              ("caustics-viewer-" + std::to_string(::getpid()) + "-rebake.rig.json");
  const nlohmann::json base = m_baseRig;
  const fs::path gltf = m_o.scene;
  const fs::path rigFile = r.rigFile;
  const auto positions = r.positions;
  // Everything the worker needs is copied: it touches no viewer state.
  r.result = std::async(std::launch::async, [base, gltf, rigFile, positions]() {
    const bool bounds = base.is_object() && base.value("units", std::string()) == "bounds";
    const BoundsFrame frame = bounds ? gltfBoundsFrame(gltf) : BoundsFrame{};
    const nlohmann::json rig = rigWithMovedLights(base, positions, frame);
    {
      std::ofstream out(rigFile);
      out << rig.dump(2);
      if (!out) throw std::runtime_error(rigFile.string() + ": cannot write the re-bake rig");
    }
    formats::Package p = bakePackage(gltf, rigFile);
    std::error_code ec;
    fs::remove(rigFile, ec);
    return p;
  });
  m_rebake = std::move(r);
  m_rebakeError.clear();
}

void Viewer::pollRebake() {
  if (!m_rebake) return;
  if (m_rebake->result.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  Rebake done = std::move(*m_rebake);
  m_rebake.reset();
  std::error_code ec;
  fs::remove(done.rigFile, ec);
  formats::Package package;
  try {
    package = done.result.get();
  } catch (const std::exception& e) {
    m_rebakeError = e.what();
    warn("re-bake failed: " + m_rebakeError);
    return;  // caustics stay hidden
  }
  if (m_rebakeDirty) {
    startRebake();  // the light moved again meanwhile: this result is already old
    return;
  }
  // Check that the rig override put each light where it was dragged (a "bounds" rig converts).
  for (const auto& [name, pos] : done.positions) {
    for (const formats::LightRecord& l : package.lights) {
      if (l.name != name) continue;
      const glm::vec3 got(l.position[0], l.position[1], l.position[2]);
      if (glm::length(got - pos) > 1e-3f * m_sceneRadius) {
        m_rebakeError = "re-bake placed light '" + name + "' elsewhere than dragged";
        warn(m_rebakeError);
        return;
      }
    }
  }
  std::fprintf(stderr, "caustics-viewer: re-baked the light views for %zu moved light(s)\n",
               done.positions.size());
  buildScene(std::move(package));
  buildRenderer();
  // Keep the on/off switches; positions now come from the new package.
  for (size_t i = 0; i < m_lights.size() && i < m_scene->package().lights.size(); ++i) {
    m_lights[i].record = m_scene->package().lights[i];
  }
  uploadLights();
  m_causticsStale = false;
}

void Viewer::handleInput() {
  ImGuiIO& io = ImGui::GetIO();
  double x = 0.0, y = 0.0;
  glfwGetCursorPos(m_window->window, &x, &y);
  const float dx = float(x - m_lastCursorX), dy = float(y - m_lastCursorY);
  m_lastCursorX = x;
  m_lastCursorY = y;
  bool moved = false;
  GLFWwindow* w = m_window->window;
  const bool ctrl = glfwGetKey(w, GLFW_KEY_LEFT_CONTROL) == GLFW_PRESS ||
                    glfwGetKey(w, GLFW_KEY_RIGHT_CONTROL) == GLFW_PRESS;
  if (!io.WantCaptureMouse) {
    const bool lmb = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
    const bool rmb = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
    const bool mmb = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_MIDDLE) == GLFW_PRESS;
    const float tanHalf = std::tan(0.5f * m_yfov);
    if (lmb && ctrl && m_selectedLight < int(m_lights.size()) &&
        m_lights[size_t(m_selectedLight)].movable) {
      if (dx != 0.0f || dy != 0.0f) {
        Light& l = m_lights[size_t(m_selectedLight)];
        const glm::vec3 p(l.record.position[0], l.record.position[1], l.record.position[2]);
        const glm::vec3 q = dragInViewPlane(p, m_camera, dx, dy, tanHalf, float(m_renderH));
        l.record.position = {q.x, q.y, q.z};
        m_moved[l.record.name] = q;
        m_causticsStale = true;
        uploadLights();
        moved = true;
      }
      m_draggingLight = true;
    } else {
      if (m_draggingLight && !m_rebake)
        startRebake();
      else if (m_draggingLight)
        m_rebakeDirty = true;
      m_draggingLight = false;
      if (lmb && (dx != 0.0f || dy != 0.0f)) {
        m_camera.orbit(dx, dy);
        moved = true;
      }
      if (rmb && (dx != 0.0f || dy != 0.0f)) {
        m_camera.look(dx, dy);
        moved = true;
      }
      if (mmb && (dx != 0.0f || dy != 0.0f)) {
        m_camera.pan(dx, dy, tanHalf, float(m_renderH));
        moved = true;
      }
    }
    if (io.MouseWheel != 0.0f) {
      m_camera.zoom(io.MouseWheel, 1e-3f * m_sceneRadius);
      moved = true;
    }
  }
  if (!io.WantCaptureKeyboard) {
    const float step = m_moveSpeed * std::min(m_frameMs, 250.0f) * 1e-3f;
    const auto key = [&](int k) { return glfwGetKey(w, k) == GLFW_PRESS ? 1.0f : 0.0f; };
    const float f = key(GLFW_KEY_W) - key(GLFW_KEY_S);
    const float r = key(GLFW_KEY_D) - key(GLFW_KEY_A);
    const float u = key(GLFW_KEY_E) - key(GLFW_KEY_Q);
    if (!ctrl && (f != 0.0f || r != 0.0f || u != 0.0f)) {
      m_camera.move(f, r, u, step);
      moved = true;
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_F12, false) || ImGui::IsKeyPressed(GLFW_KEY_P, false)) {
      m_screenshotRequested = true;
    }
    if (ImGui::IsKeyPressed(GLFW_KEY_H, false)) m_showUi = !m_showUi;
    if (ImGui::IsKeyPressed(GLFW_KEY_R, false)) {
      resetCamera();
      moved = true;
    }
  }
  if (moved) m_frame = 0;
}

void Viewer::drawPanel() {
  ImGui::SetNextWindowPos(ImVec2(8, 8), ImGuiCond_FirstUseEver);
  // Fits its content, never taller than the window (then it scrolls).
  ImGui::SetNextWindowSizeConstraints(
      ImVec2(300, 0), ImVec2(420, std::max(ImGui::GetIO().DisplaySize.y - 16, 64.0f)));
  ImGui::SetNextWindowBgAlpha(0.8f);
  ImGui::Begin("caustics", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
  // Small windows (tests, 320x240) start with the sections closed so the scene stays visible.
  const ImGuiTreeNodeFlags sections =
      ImGui::GetIO().DisplaySize.y >= 480.0f ? ImGuiTreeNodeFlags_DefaultOpen : 0;
  ImGui::Text("%s  %ux%u", m_device->caps().name.c_str(), m_renderW, m_renderH);
  ImGui::Text("frame %.1f ms (%.1f fps)", double(m_frameMs),
              m_frameMs > 0 ? 1000.0 / double(m_frameMs) : 0.0);
  if (!m_loaded.staleReason.empty()) {
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "%s", m_packageStatus.c_str());
  } else {
    ImGui::TextWrapped("%s", m_packageStatus.c_str());
  }

  passes::FrameSettings s = m_settings;
  bool structural = false;
  if (ImGui::CollapsingHeader("Passes and layers", sections)) {
    bool caustics = s.caustics, mixed = s.mixedCaustics, denoise = s.denoise;
    ImGui::Checkbox("caustic passes", &caustics);
    ImGui::SameLine();
    ImGui::Checkbox("mixed (photons)", &mixed);
    ImGui::Checkbox("denoiser", &denoise);
    s.caustics = caustics;
    s.mixedCaustics = mixed;
    s.denoise = denoise;
    const struct {
      const char* name;
      uint32_t bit;
    } layers[] = {{"direct", passes::kCompositeDirect},
                  {"observation", passes::kCompositeObservation},
                  {"illumination", passes::kCompositeIllumination},
                  {"mixed", passes::kCompositeMixed}};
    ImGui::TextDisabled("layers");
    for (size_t i = 0; i < 4; ++i) {
      bool on = (s.compositeLayers & layers[i].bit) != 0;
      if (i % 2) ImGui::SameLine(150);
      if (ImGui::Checkbox(layers[i].name, &on)) s.compositeLayers ^= layers[i].bit;
    }
    float rays = s.raysPerTexel;
    ImGui::SliderFloat("rays / texel", &rays, 0.05f, 8.0f, "%.2f", ImGuiSliderFlags_Logarithmic);
    s.raysPerTexel = rays;
    int depth = int(s.maxDepth);
    ImGui::SliderInt("max depth", &depth, 1, 8);
    s.maxDepth = uint32_t(depth);
    const uint32_t resolutions[] = {0, 64, 128, 256, 512, 1024, 2048};
    const char* names[] = {"package", "64", "128", "256", "512", "1024", "2048"};
    int current = 0;
    for (int i = 0; i < 7; ++i)
      if (resolutions[i] == m_settings.mapResolution) current = i;
    if (ImGui::Combo("map resolution", &current, names, 7)) {
      s.mapResolution = resolutions[current];
      structural = true;  // the light maps are (re)allocated in setScene: a new Renderer
    }
    if (ImGui::Checkbox("accumulate while still", &m_accumulate)) m_frame = 0;
    ImGui::SliderFloat("exposure", &m_o.exposure, 0.05f, 16.0f, "%.2f",
                       ImGuiSliderFlags_Logarithmic);
  }
  if (ImGui::CollapsingHeader("Lights", sections)) {
    // The environment and the (non-physical, default 0) ambient fill: live, no re-bake.
    // A scene without an environment (black, no map) shows 0: sliding it up makes a grey sky of
    // that radiance.
    formats::EnvironmentRecord env = m_scene->package().environment;
    const bool none = env.image.empty() && env.color == formats::Vec3{0, 0, 0};
    float intensity = none ? 0.0f : env.intensity, ambient = env.ambient;
    bool changed = ImGui::SliderFloat("environment", &intensity, 0.0f, 16.0f, "%.3f",
                                      ImGuiSliderFlags_Logarithmic);
    changed |= ImGui::SliderFloat("ambient (non-physical)", &ambient, 0.0f, 1.0f, "%.3f");
    if (changed) {
      if (none && intensity > 0.0f) {
        env.color = {1, 1, 1};
        m_o.light.environment = "1";
      }
      m_o.light.environmentIntensity = intensity;
      m_o.light.ambient = ambient;
      m_scene->setEnvironmentLevels(env.color, intensity, ambient);
      m_frame = 0;  // restart the accumulation
    }
    if (m_rebake || m_causticsStale) {
      ImGui::TextColored(ImVec4(1.0f, 0.8f, 0.2f, 1.0f),
                         m_rebake ? "re-baking light views: caustics hidden"
                                  : "light moved: caustics hidden until re-baked");
    }
    if (!m_rebakeError.empty()) {
      ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "re-bake failed: %s",
                         m_rebakeError.c_str());
    }
    bool lightsChanged = false;
    for (size_t i = 0; i < m_lights.size(); ++i) {
      Light& l = m_lights[i];
      ImGui::PushID(int(i));
      if (ImGui::Checkbox("##on", &l.enabled)) lightsChanged = true;
      ImGui::SameLine();
      if (ImGui::RadioButton(l.record.name.empty() ? "(unnamed)" : l.record.name.c_str(),
                             m_selectedLight == int(i))) {
        m_selectedLight = int(i);
      }
      if (l.movable) {
        float p[3] = {l.record.position[0], l.record.position[1], l.record.position[2]};
        if (ImGui::DragFloat3("position", p, 0.005f * m_sceneRadius)) {
          l.record.position = {p[0], p[1], p[2]};
          m_moved[l.record.name] = glm::vec3(p[0], p[1], p[2]);
          m_causticsStale = true;
          lightsChanged = true;
        }
        if (ImGui::IsItemDeactivatedAfterEdit()) {
          if (m_rebake)
            m_rebakeDirty = true;
          else
            startRebake();
        }
      }
      ImGui::PopID();
    }
    if (lightsChanged) {
      uploadLights();
      m_frame = 0;
    }
    ImGui::TextDisabled("Ctrl + left drag: move the selected light");
  }
  if (ImGui::CollapsingHeader("GPU time per pass (ms)", sections)) {
    double total = 0.0;
    for (const std::string& name : m_lastPasses)
      total += double(m_timings[name].back());
    ImGui::Text("last frame: %.2f ms on the GPU", total);
    for (const std::string& name : m_lastPasses) {  // in execution order
      const std::deque<float>& history = m_timings[name];
      std::vector<float> v(history.begin(), history.end());
      if (v.empty()) continue;
      const float peak = *std::max_element(v.begin(), v.end());
      char overlay[64];
      std::snprintf(overlay, sizeof overlay, "%.2f ms", double(v.back()));
      ImGui::PlotLines(name.c_str(), v.data(), int(v.size()), 0, overlay, 0.0f,
                       std::max(peak * 1.1f, 1e-3f), ImVec2(170, 22));
    }
  }
  if (ImGui::CollapsingHeader("Camera")) {
    const glm::vec3 e = m_camera.eye();
    ImGui::Text("eye %.2f %.2f %.2f", double(e.x), double(e.y), double(e.z));
    ImGui::SliderFloat("speed", &m_moveSpeed, 0.01f * m_sceneRadius, 10.0f * m_sceneRadius, "%.2f",
                       ImGuiSliderFlags_Logarithmic);
    if (ImGui::Button("reset (R)")) {
      resetCamera();
    }
    ImGui::TextDisabled("LMB orbit, RMB look, MMB pan, wheel zoom, WASD QE fly");
  }
  if (ImGui::Button("screenshot (F12 / P)")) m_screenshotRequested = true;
  if (!m_lastScreenshot.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s", m_lastScreenshot.c_str());
  }
  ImGui::TextDisabled("H: hide this panel");
  ImGui::End();

  if (structural) {
    m_settings = s;
    m_device->waitIdle();
    buildRenderer();
  } else {
    const bool changed =
        s.raysPerTexel != m_settings.raysPerTexel || s.maxDepth != m_settings.maxDepth ||
        s.caustics != m_settings.caustics || s.mixedCaustics != m_settings.mixedCaustics ||
        s.denoise != m_settings.denoise || s.compositeLayers != m_settings.compositeLayers;
    m_settings = s;
    if (changed) m_frame = 0;
  }
}

void Viewer::saveScreenshot(const fs::path& path, vk::Buffer& pixels) {
  const std::vector<std::byte> bytes = vk::readBuffer(*m_device, pixels);
  const VkExtent2D e = m_swapchain->extent();
  std::vector<uint8_t> rgb(size_t(e.width) * e.height * 3);
  const bool bgra = m_swapchain->bgraOrder();
  for (size_t i = 0; i < size_t(e.width) * e.height; ++i) {
    const uint8_t c0 = std::to_integer<uint8_t>(bytes[4 * i + 0]);
    const uint8_t c1 = std::to_integer<uint8_t>(bytes[4 * i + 1]);
    const uint8_t c2 = std::to_integer<uint8_t>(bytes[4 * i + 2]);
    rgb[3 * i + 0] = bgra ? c2 : c0;
    rgb[3 * i + 1] = c1;
    rgb[3 * i + 2] = bgra ? c0 : c2;
  }
  image::writePngRgb8(path, e.width, e.height, rgb);
  m_lastScreenshot = path.filename().string();
  std::fprintf(stderr, "caustics-viewer: wrote %s (%ux%u, %s)\n", path.string().c_str(), e.width,
               e.height, m_showUi ? "with the panel" : "without the panel");
}

int Viewer::run() {
  loadInitial();
  m_window = std::make_unique<GlfwWindow>(m_o.width, m_o.height);

  vk::InstanceDesc id;
  id.appName = "caustics-viewer";
  id.validation = m_o.validation;
  id.extensions = vk::windowInstanceExtensions();
  m_instance = std::make_unique<vk::Instance>(id);
  m_surface = std::make_unique<vk::Surface>(*m_instance, m_window->window);
  vk::DeviceDesc dd;
  dd.deviceIndex = m_o.device;
  dd.extensions = {VK_KHR_SWAPCHAIN_EXTENSION_NAME};
  dd.presentSurface = m_surface->handle();
  m_device = std::make_unique<vk::Device>(*m_instance, dd);

  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(m_window->window, &fbw, &fbh);
  m_swapchain =
      std::make_unique<vk::Swapchain>(*m_device, *m_surface, uint32_t(fbw), uint32_t(fbh));
  m_imgui = std::make_unique<ImGuiContextGuard>(m_window->window);
  m_overlay = std::make_unique<vk::ImGuiOverlay>(*m_device, *m_swapchain);
  m_toneMap = std::make_unique<ToneMapPass>(*m_device);

  m_settings.raysPerTexel = m_o.raysPerTexel;
  m_settings.maxDepth = m_o.maxDepth;
  m_settings.mapResolution = m_o.mapRes;
  m_settings.caustics = !m_o.noCaustics;
  m_settings.compositeLayers = m_o.layers;
  m_settings.denoise = m_o.denoise;
  m_showUi = !m_o.hideUi;
  m_renderW = m_swapchain->extent().width;
  m_renderH = m_swapchain->extent().height;
  buildScene(std::move(m_loaded.package));
  buildRenderer();
  resetCamera();

  vk::BufferDesc readbackDesc;
  readbackDesc.memory = vk::MemoryUsage::Readback;
  readbackDesc.name = "viewer screenshot";
  vk::Buffer readback;

  for (const auto& [name, pos] : m_o.moveLights) {
    bool found = false;
    for (Light& l : m_lights) {
      if (l.record.name != name) continue;
      if (!l.movable) throw std::runtime_error("--move-light: light '" + name + "' cannot move");
      l.record.position = {pos.x, pos.y, pos.z};
      found = true;
    }
    if (!found) throw std::runtime_error("--move-light: the scene has no light '" + name + "'");
    m_moved[name] = pos;
    m_causticsStale = true;
  }
  if (!m_o.moveLights.empty()) {
    uploadLights();
    startRebake();
  }

  glfwGetCursorPos(m_window->window, &m_lastCursorX, &m_lastCursorY);
  m_lastTime = std::chrono::steady_clock::now();
  const bool scripted = !m_o.screenshot.empty();
  while (!glfwWindowShouldClose(m_window->window)) {
    glfwPollEvents();
    pollRebake();

    // Window resized: new swapchain, and the render size follows (a new Renderer).
    glfwGetFramebufferSize(m_window->window, &fbw, &fbh);
    if (fbw == 0 || fbh == 0) {
      glfwWaitEvents();  // minimised
      continue;
    }
    const VkExtent2D ext = m_swapchain->extent();
    if (uint32_t(fbw) != ext.width || uint32_t(fbh) != ext.height) {
      m_swapchain->recreate(uint32_t(fbw), uint32_t(fbh));
      m_renderW = m_swapchain->extent().width;
      m_renderH = m_swapchain->extent().height;
      buildRenderer();
    }

    m_overlay->newFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
    handleInput();
    if (m_showUi) drawPanel();
    ImGui::Render();

    m_renderer->setFrameSettings(effectiveSettings());
    const std::vector<vk::ScopeTime> times = m_renderer->renderFrame(gpuCamera(m_frame), m_frame);
    m_lastPasses.clear();
    for (const vk::ScopeTime& t : times) {
      m_lastPasses.push_back(t.name);
      auto& h = m_timings[t.name];
      h.push_back(float(t.ms));
      if (h.size() > kTimingHistory) h.pop_front();
    }
    ++m_frame;

    if (!m_swapchain->acquire()) {
      m_swapchain->recreate(uint32_t(fbw), uint32_t(fbh));
      m_frame = 0;  // this frame never reached the accumulation
      continue;
    }
    // A scripted screenshot shows settled caustics: it waits for pending re-bakes.
    const bool settled = !m_rebake && !m_causticsStale;
    const bool capture = m_screenshotRequested || (scripted && m_frame >= m_o.frames && settled);
    vk::CommandBuffer cmd = m_device->beginCommands("present");
    vk::Image& hdr = m_renderer->resources().image(passes::res::kHdr);
    // Frame m_frame - 1 was just rendered: the mean of frames 0 .. m_frame - 1 while resting.
    m_toneMap->cmdRun(cmd, hdr, m_o.exposure, !m_swapchain->srgbFormat(),
                      m_accumulate ? m_frame : 1u);
    m_swapchain->cmdBlitFrom(cmd, m_toneMap->output());
    m_overlay->cmdRender(cmd, m_showUi ? ImGui::GetDrawData() : nullptr);
    if (capture) {
      const VkExtent2D e = m_swapchain->extent();
      readbackDesc.size = VkDeviceSize(e.width) * e.height * 4;
      if (!readback || readback.size() < readbackDesc.size) {
        readback = vk::Buffer(*m_device, readbackDesc);
      }
      m_swapchain->cmdCopyTo(cmd, readback);
    }
    m_device->submit(std::move(cmd)).wait();
    if (!m_swapchain->present()) m_swapchain->recreate(uint32_t(fbw), uint32_t(fbh));

    if (capture) {
      m_screenshotRequested = false;
      if (scripted) {
        saveScreenshot(m_o.screenshot, readback);
        break;
      }
      const auto stamp = std::chrono::system_clock::now().time_since_epoch();
      saveScreenshot(
          "caustics-viewer-" +
              std::to_string(std::chrono::duration_cast<std::chrono::seconds>(stamp).count()) +
              ".png",
          readback);
    }
    const auto now = std::chrono::steady_clock::now();
    m_frameMs = std::chrono::duration<float, std::milli>(now - m_lastTime).count();
    m_lastTime = now;
  }
  m_device->waitIdle();
  if (m_rebake) m_rebake->result.wait();  // the worker owns no viewer state; let it finish
  const bool problems = m_instance->validationEnabled() && m_instance->problemCount() > 0;
  const uint32_t count = m_instance->problemCount();
  m_overlay.reset();
  m_imgui.reset();
  m_toneMap.reset();
  m_renderer.reset();
  m_scene.reset();
  readback = vk::Buffer();
  m_swapchain.reset();
  m_device.reset();
  m_surface.reset();
  if (problems || (m_instance->validationEnabled() && m_instance->problemCount() > count)) {
    if (scripted) {
      std::error_code ec;
      fs::remove(m_o.screenshot, ec);  // a validated run that failed leaves no output
    }
    throw std::runtime_error(std::to_string(m_instance->problemCount()) +
                             " Vulkan validation message(s) (printed above)");
  }
  return 0;
}

}  // namespace

int runViewer(const ViewerOptions& options) {
  Viewer viewer(options);
  return viewer.run();
}

}  // namespace caustics::viewer
