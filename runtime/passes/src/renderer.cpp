#include "caustics/passes/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <glm/gtc/packing.hpp>

#include "caustics/passes/render_passes.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/transfer.h"

#if CAUSTICS_WITH_CAUSTIC_PASSES
#include "caustics/passes/caustic_passes.h"
#include "caustics/passes/denoise_pass.h"
#endif

namespace caustics::passes {

shader::GpuCamera makeCamera(const glm::mat4& cameraToWorld, float yfov, uint32_t width,
                             uint32_t height, float znear, float zfar, uint32_t frame) {
  if (!(zfar > znear) || !(znear > 0.0f)) {
    throw std::invalid_argument("camera: need 0 < znear < zfar (znear " + std::to_string(znear) +
                                ", zfar " + std::to_string(zfar) + ")");
  }
  shader::GpuCamera c{};
  const float aspect = float(width) / float(height);
  const float t = std::tan(0.5f * yfov);
  // Right-handed view (-z forward) -> Vulkan clip: depth 0 at znear, 1 at zfar; y flipped.
  glm::mat4 proj(0.0f);
  proj[0][0] = 1.0f / (aspect * t);
  proj[1][1] = -1.0f / t;
  proj[2][2] = zfar / (znear - zfar);
  proj[2][3] = -1.0f;
  proj[3][2] = znear * zfar / (znear - zfar);
  c.viewInverse = cameraToWorld;
  c.view = glm::inverse(cameraToWorld);
  c.proj = proj;
  c.projInverse = glm::inverse(proj);
  c.viewProj = proj * c.view;
  c.prevViewProj = c.viewProj;  // no motion; Renderer::renderFrame sets the previous frame's
  c.position = glm::vec3(cameraToWorld[3]);
  c.tanHalfFovY = t;
  c.resolution = glm::vec2(float(width), float(height));
  c.aspect = aspect;
  c.frame = frame;
  return c;
}

glm::mat4 lookAtCameraToWorld(const glm::vec3& eye, const glm::vec3& target, const glm::vec3& up) {
  const glm::vec3 back = glm::normalize(eye - target);  // camera +z
  glm::vec3 u = std::abs(glm::dot(back, glm::normalize(up))) > 0.999f ? glm::vec3(0, 0, 1) : up;
  const glm::vec3 right = glm::normalize(glm::cross(u, back));
  const glm::vec3 camUp = glm::cross(back, right);
  glm::mat4 m(1.0f);
  m[0] = glm::vec4(right, 0.0f);
  m[1] = glm::vec4(camUp, 0.0f);
  m[2] = glm::vec4(back, 0.0f);
  m[3] = glm::vec4(eye, 1.0f);
  return m;
}

namespace {
float boundingRadius(const glm::vec3& lo, const glm::vec3& hi) {
  return std::max(0.5f * glm::length(hi - lo), 1e-3f);
}
}  // namespace

glm::mat4 framingCameraToWorld(const glm::vec3& boundsMin, const glm::vec3& boundsMax, float yfov) {
  const glm::vec3 centre = 0.5f * (boundsMin + boundsMax);
  const float dist = boundingRadius(boundsMin, boundsMax) / std::sin(0.5f * yfov);
  return lookAtCameraToWorld(centre + dist * glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f)), centre);
}

shader::GpuCamera makeSceneCamera(const glm::mat4& cameraToWorld, float yfov, float znear,
                                  const glm::vec3& boundsMin, const glm::vec3& boundsMax,
                                  uint32_t width, uint32_t height, uint32_t frame) {
  const glm::vec3 centre = 0.5f * (boundsMin + boundsMax);
  const float farthest =
      glm::length(glm::vec3(cameraToWorld[3]) - centre) + boundingRadius(boundsMin, boundsMax);
  const float near = znear > 0.0f ? znear : std::max(1e-3f * farthest, 1e-4f);
  return makeCamera(cameraToWorld, yfov, width, height, near,
                    std::max(2.0f * farthest, 10.0f * near), frame);
}

glm::mat4 orbitCameraToWorld(const glm::mat4& cameraToWorld, const glm::vec3& pivot, float angle) {
  glm::mat4 r(1.0f);  // rotation about +y by angle
  r[0][0] = std::cos(angle);
  r[0][2] = -std::sin(angle);
  r[2][0] = std::sin(angle);
  r[2][2] = std::cos(angle);
  glm::mat4 toPivot(1.0f), back(1.0f);
  toPivot[3] = glm::vec4(-pivot, 1.0f);
  back[3] = glm::vec4(pivot, 1.0f);
  return back * r * toPivot * cameraToWorld;
}

Renderer::Renderer(vk::Device& device, scene::GpuScene& scene, const FrameSettings& settings)
    : m_device(device), m_scene(scene), m_settings(settings) {
  if (settings.width == 0 || settings.height == 0) {
    throw std::invalid_argument("renderer: image size " + std::to_string(settings.width) + "x" +
                                std::to_string(settings.height));
  }
  vk::BufferDesc b;
  b.size = sizeof(shader::GpuCamera);
  b.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  b.memory = vk::MemoryUsage::Dynamic;
  b.name = res::kCamera;
  m_camera = vk::Buffer(device, b);
  m_resources.set(res::kCamera, m_camera);

  m_graph.add(std::make_unique<GbufferPass>());
  m_graph.add(makeShadingPass());
  m_graph.add(makeObservationPass());
  bool fixedPoint = false;
#if CAUSTICS_WITH_CAUSTIC_PASSES
  if (settings.caustics) {
    CausticOptions options;
    options.forceFixedPoint = settings.deterministic;
    addCausticPasses(m_graph, options);
    fixedPoint = causticsFixedPoint(device, options);
    m_fixedPoint = fixedPoint;
    m_causticPasses = true;
    // After the caustic passes, before composite (docs/runtime.md, "Denoising").
    if (settings.denoise) m_denoise = addDenoisePasses(m_graph, fixedPoint);
  }
#endif
  auto composite = std::make_unique<CompositePass>(fixedPoint);
  m_composite = composite.get();
  m_graph.add(std::move(composite));
  m_graph.setScene(scene, m_resources, m_settings);
  if (vk::GpuTimer::supported(device)) {
    m_timer = std::make_unique<vk::GpuTimer>(device, 32, "frame");
  }
}

Renderer::~Renderer() = default;

void Renderer::resetHistory() {
  m_hasPrevCamera = false;
#if CAUSTICS_WITH_CAUSTIC_PASSES
  if (m_denoise) m_denoise->resetPending = true;
#endif
}

std::vector<vk::ScopeTime> Renderer::renderFrame(const shader::GpuCamera& cameraIn,
                                                 uint32_t frame) {
  m_settings.frame = frame;
  // Motion vectors reproject with the camera rendered last (its own on a first frame).
  shader::GpuCamera camera = cameraIn;
  camera.prevViewProj = m_hasPrevCamera ? m_prevViewProj : camera.viewProj;
  m_prevViewProj = camera.viewProj;
  m_hasPrevCamera = true;
  // The previous frame completed (submitOnce waits), so the host may rewrite the camera.
  m_camera.write(&camera, sizeof(camera));
  m_device.submitOnce(
      [&](vk::CommandBuffer& cmd) {
        FrameContext ctx{m_device, cmd, m_scene, m_resources, m_settings, camera};
        bool caustics = false;
        for (const auto& p : m_graph.passes()) {
          if (p->name() == "caustic_trace") caustics = p->enabled(ctx);
        }
        m_composite->setCausticsActive(caustics);
        m_causticsRan = caustics;
        bool denoise = false, sampled = false;
#if CAUSTICS_WITH_CAUSTIC_PASSES
        if (m_denoise) {
          // The denoiser runs whenever asked: direct_sampled when the scene has a Monte Carlo
          // light (else it is 0: skipped), the caustic layers when the caustic passes ran
          // (DenoiseState::causticsActive).
          denoise = m_settings.denoise;
          sampled = denoise && m_scene.hasSampledLight();
          m_denoise->active = denoise;
          m_denoise->causticsActive = caustics;
          // direct_sampled's history is stale once it was skipped (the viewer's sky slider).
          if (sampled && !m_denoise->sampledActive) m_denoise->resetPending = true;
          m_denoise->sampledActive = sampled;
          // A frame without the denoiser breaks the history: the next one starts afresh.
          if (!denoise) m_denoise->resetPending = true;
        }
#endif
        m_composite->setDenoiseActive(denoise);
        m_composite->setSampledDenoiseActive(sampled);
        m_denoiseRan = denoise;
        m_sampledDenoiseRan = sampled;
        if (m_timer) m_timer->cmdReset(cmd);
        m_lastPasses = m_graph.execute(ctx, m_timer.get());
      },
      "frame");
  return m_timer ? m_timer->resolve() : std::vector<vk::ScopeTime>{};
}

std::vector<float> Renderer::readImage(const std::string& name) {
  vk::Image& image = m_resources.image(name);
  vk::StagingBatch batch(m_device);
  const size_t index = batch.download(image);
  batch.submitAndWait();
  const std::vector<std::byte> bytes = batch.readback(index);
  const size_t pixels = size_t(image.desc().width) * image.desc().height;
  std::vector<float> out(pixels * 4);
  switch (image.format()) {
    case VK_FORMAT_R32G32B32A32_SFLOAT:
      std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
      break;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
      for (size_t i = 0; i < out.size(); ++i) {
        uint16_t h;
        std::memcpy(&h, bytes.data() + 2 * i, 2);
        out[i] = glm::unpackHalf1x16(h);
      }
      break;
    case VK_FORMAT_R8G8B8A8_UNORM:
      for (size_t i = 0; i < out.size(); ++i) {
        out[i] = float(std::to_integer<uint8_t>(bytes[i])) / 255.0f;
      }
      break;
    case VK_FORMAT_R32G32_SFLOAT:  // gbuffer.motion: (x, y, 0, 0)
      for (size_t i = 0; i < pixels; ++i) {
        std::memcpy(&out[4 * i], bytes.data() + 8 * i, 2 * sizeof(float));
        out[4 * i + 2] = 0.0f;
        out[4 * i + 3] = 0.0f;
      }
      break;
    default:
      throw std::runtime_error("readImage('" + name + "'): format " +
                               std::to_string(int(image.format())) + " is not an RGBA format");
  }
  return out;
}

std::vector<float> Renderer::readCaustics(const std::string& name) {
  const size_t pixels = size_t(m_settings.width) * m_settings.height;
  std::vector<float> out(pixels * 3, 0.0f);
  if (!m_causticsRan || !m_resources.has(name)) return out;
#if CAUSTICS_WITH_CAUSTIC_PASSES
  const std::vector<uint32_t> words = readWords(name);
  for (size_t p = 0; p < pixels && shader::kCausticWordsPerPixel * (p + 1) <= words.size(); ++p) {
    for (size_t c = 0; c < 3; ++c)
      out[3 * p + c] =
          shader::decodeCausticWord(words[shader::kCausticWordsPerPixel * p + c], m_fixedPoint);
  }
#endif
  return out;
}

std::vector<float> Renderer::readCausticLayer(const std::string& name) {
  const std::string denoised = name + ".denoised";
  if (m_denoiseRan && m_causticsRan && m_resources.has(denoised)) {
    const std::vector<float> rgba = readImage(denoised);
    std::vector<float> out(rgba.size() / 4 * 3);
    for (size_t i = 0; i < out.size() / 3; ++i) {
      for (size_t c = 0; c < 3; ++c)
        out[3 * i + c] = rgba[4 * i + c];
    }
    return out;
  }
  return readCaustics(name);
}

std::vector<uint32_t> Renderer::readWords(const std::string& name) {
  return vk::readBufferAs<uint32_t>(m_device, m_resources.buffer(name));
}

std::map<std::string, double> Renderer::stats() const {
  std::map<std::string, double> all;
  for (const auto& p : m_graph.passes()) {
    for (const auto& [k, v] : p->stats())
      all[k] += v;
  }
  return all;
}

}  // namespace caustics::passes
