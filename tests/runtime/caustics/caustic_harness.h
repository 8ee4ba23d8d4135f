// Test rig for the caustic passes: writes small glTF scenes, bakes them, and runs light_maps +
// caustic_trace through the frame graph with a ray-traced stand-in for the G-buffer position
// (shaders/tests/caustics_gbuffer.rgen.glsl), then reads the accumulation back.
#pragma once

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "caustics/formats/package.h"
#include "caustics/passes/caustic_passes.h"
#include "caustics/scene/gpu_scene.h"

namespace caustics::test {

struct TestMaterial {
  // A constructor, not an aggregate: materials written {colour, metallic, roughness} leave the
  // texture empty without a missing-initializer warning.
  TestMaterial(glm::vec4 base = {0.8f, 0.8f, 0.8f, 1.0f}, float metal = 0.0f, float rough = 1.0f,
               std::string texture = {})
      : baseColor(base), metallic(metal), roughness(rough), baseColorTexture(std::move(texture)) {}
  glm::vec4 baseColor;
  float metallic;
  float roughness;
  std::string baseColorTexture;  // image file in the glTF's folder (sRGB), empty: none
  // Merged into the glTF material object: emissiveFactor, extensions (transmission, volume,
  // ior, emissive_strength), doubleSided, ...
  nlohmann::json extra = nlohmann::json::object();
};
// Solid glass (IOR 1.5, KHR_materials_volume: it refracts in and out).
TestMaterial solidGlass();

struct TestMesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<uint32_t> indices;
  uint32_t material = 0;
  std::vector<glm::vec2> uvs;  // TEXCOORD_0, empty: all (0, 0)
};
struct TestPointLight {
  glm::vec3 position{0.0f};
  float intensity = 1.0f;  // cd, taken as W/sr
};
struct TestDirectionalLight {
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // where the light travels
  float intensity = 1.0f;                  // lux, taken as W/m^2
  float angularDiameter = 0.0f;            // radians (extras.angularDiameter); 0: a delta
};

// An axis-aligned quad (4 vertices, 2 triangles, counter-clockwise seen from `normal`).
TestMesh makeQuad(glm::vec3 corner, glm::vec3 edgeU, glm::vec3 edgeV, glm::vec3 normal,
                  uint32_t material);
// A UV sphere (outward normals, counter-clockwise from outside): `rings` x `segments` quads.
TestMesh makeSphere(glm::vec3 centre, float radius, uint32_t rings, uint32_t segments,
                    uint32_t material);
// A flat disc of `segments` triangles around `centre` in the plane normal to `normal` (its
// front face: counter-clockwise seen from `normal`).
TestMesh makeDisc(glm::vec3 centre, float radius, glm::vec3 normal, uint32_t segments,
                  uint32_t material);
// Writes `dir`/`name`.gltf + .bin (KHR_lights_punctual point lights, then directional ones).
// `sceneExtras`: the scene's extras (e.g. {"caustics": {"environment": ...}}).
std::filesystem::path writeGltf(const std::filesystem::path& dir, const std::string& name,
                                const std::vector<TestMesh>& meshes,
                                const std::vector<TestMaterial>& materials,
                                const std::vector<TestPointLight>& lights,
                                const std::vector<TestDirectionalLight>& directional = {},
                                const nlohmann::json& sceneExtras = nullptr);
formats::Package bake(const std::filesystem::path& gltf);

shader::GpuCamera makeCamera(glm::vec3 position, glm::vec3 target, glm::vec3 up, float yfov,
                             uint32_t width, uint32_t height);

class CausticHarness {
 public:
  CausticHarness(vk::Device& device, formats::Package package, const std::filesystem::path& gltf,
                 const shader::GpuCamera& camera, const passes::FrameSettings& settings,
                 const passes::CausticOptions& options = {});
  ~CausticHarness();

  // One frame with `settings` (frame index and seed as given); the decoded caustic radiance.
  std::vector<glm::vec3> frame(const passes::FrameSettings& settings);
  // Mean of `frames` frames (frame index 0..frames-1).
  std::vector<glm::vec3> accumulate(passes::FrameSettings settings, uint32_t frames);
  const std::vector<std::string>& ran() const { return m_ran; }
  std::map<std::string, double> stats() const;
  // Raw accumulation words of the last frame.
  const std::vector<uint32_t>& words() const { return m_words; }
  bool fixedPoint() const { return m_fixedPoint; }
  // gbuffer.position read back: xyz world, w linear depth (0: background).
  const std::vector<glm::vec4>& positions() const { return m_positions; }
  // Layer `layer` of a light map of texture array `array` (RGBA32F position) read back.
  std::vector<glm::vec4> lightMapPositions(uint32_t layer, uint32_t array = 0);
  // Draws the light_maps pass recorded in the last frame.
  uint32_t lightMapDraws() const;
  const passes::FrameGraph& graph() const { return m_graph; }
  scene::GpuScene& scene() { return *m_scene; }

 private:
  struct GbufferPipeline;
  vk::Device* m_device;
  std::unique_ptr<scene::GpuScene> m_scene;
  shader::GpuCamera m_camera;
  passes::FrameSettings m_settings;
  passes::FrameResources m_resources;
  passes::FrameGraph m_graph;
  vk::Buffer m_cameraBuffer;
  vk::Image m_position;
  std::vector<glm::vec4> m_positions;
  std::vector<uint32_t> m_words;
  std::vector<std::string> m_ran;
  bool m_fixedPoint = false;
};

void writePng(const std::filesystem::path& path, uint32_t width, uint32_t height,
              const std::vector<glm::vec3>& rgb, float exposure);

}  // namespace caustics::test
