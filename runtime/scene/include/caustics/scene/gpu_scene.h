// The scene on the GPU: the baked package's geometry, materials, lights, light views and
// instances, the glTF's images as textures, one BLAS per mesh and the TLAS.
//
// Loading refuses a stale or corrupt package (formats::PackageError, or a std::runtime_error
// naming the package and the first changed source file). Only the Vulkan layer calls vk*: this
// module records through caustics::vk and caustics::rt.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/formats/package.h"
#include "caustics/vk/acceleration_structure.h"
#include "caustics/vk/device.h"
#include "caustics/vk/resources.h"
#include "shared/scene_types.h"

namespace caustics::scene {

// Reads `packagePath`, validates it strictly and checks that it was baked from `gltfPath` as it is
// now (source identity). Throws with a message naming the package and the reason.
formats::Package loadPackage(const std::filesystem::path& gltfPath,
                             const std::filesystem::path& packagePath);

// CPU-side conversions from package records to GPU records (tested without a GPU).
shader::GpuMaterial toGpuMaterial(const formats::MaterialRecord& m,
                                  const std::vector<int32_t>& imageToTexture);
shader::GpuLight toGpuLight(const formats::LightRecord& l);
shader::GpuLightView toGpuLightView(const formats::LightViewRecord& v);
std::vector<shader::GpuInstance> toGpuInstances(const formats::Package& p);
std::vector<shader::GpuGeometry> toGpuGeometries(const formats::Package& p);

// The area lights' triangles in world space (runtime/scene/src/lighting.cpp): emitters of light
// l are emitters[firstEmitter[l], + emitterCount[l]); GpuEmitter::cdf runs over the scene's
// emitted power (luminance), GpuEmitter::lightCdf over each light's area. Throws naming the light
// whose emitter indices are out of range.
struct EmitterTable {
  std::vector<shader::GpuEmitter> emitters;
  std::vector<uint32_t> firstEmitter, emitterCount;  // per light (0 for non-area lights)
  std::vector<float> weightedArea;  // per light: sum of area * scaleLuminance (GpuLight::area)
  float totalPower = 0.0f;          // W, luminance
};
// The emissive texture's linear RGB texel of `material` at `uv` (the material has one).
using EmissionTexel = std::function<glm::vec3(uint32_t material, glm::vec2 uv)>;
// `texel` (may be empty: no texture is read) gives each emitter triangle of a textured material
// its mean texel over 16 stratified points (GpuEmitter::scale).
EmitterTable buildEmitters(const formats::Package& p, const EmissionTexel& texel = {});

// The sampling tables of an equirectangular map (GpuEnvironment's layout: marginal CDF over rows,
// then a CDF per row, of luminance * sin(theta)) and the integral of that function over [0,1]^2.
struct EnvironmentTables {
  std::vector<float> tables;
  float integral = 0.0f;
};
EnvironmentTables buildEnvironmentTables(uint32_t width, uint32_t height,
                                         const std::vector<float>& rgb);
// Render-time overrides of the package's environment and ambient fill (caustics-render,
// caustics-bench, the viewer: --environment, --environment-intensity, --ambient).
struct LightOverrides {
  // "none" (black), one number (grey radiance), "R,G,B", or the path of an .exr / .hdr
  // equirectangular map (its colour is white; made absolute here, relative to the working folder).
  std::optional<std::string> environment;
  std::optional<float> environmentIntensity;
  std::optional<float> ambient;  // the NON-physical fill (0: off)
};
// Applies `o` to `env`. Throws std::invalid_argument naming the option for a malformed or
// out-of-range value, std::runtime_error naming a missing image file.
void applyLightOverrides(formats::EnvironmentRecord& env, const LightOverrides& o);

// The header's levels: radiance = color * intensity, the ambient fill, and `enabled` (0 for a
// black environment or a black map: shading then traces no environment rays).
void setEnvironmentHeader(shader::GpuEnvironment& h, const formats::Vec3& color, float intensity,
                          float ambient, float mapIntegral);

class GpuScene {
 public:
  // Uploads everything and builds the BLASes and the TLAS (waits for completion).
  GpuScene(vk::Device& device, formats::Package package, const std::filesystem::path& gltfPath);
  ~GpuScene();
  GpuScene(const GpuScene&) = delete;
  GpuScene& operator=(const GpuScene&) = delete;

  const formats::Package& package() const { return m_package; }
  vk::Device& device() const { return *m_device; }

  // Storage buffers (scalar layout, shaders/shared/scene_types.h).
  vk::Buffer& vertices() { return m_vertices; }      // GpuVertex[]
  vk::Buffer& indices() { return m_indices; }        // uint[]
  vk::Buffer& geometries() { return m_geometries; }  // GpuGeometry[]
  vk::Buffer& instances() { return m_instances; }    // GpuInstance[]
  vk::Buffer& materials() { return m_materials; }    // GpuMaterial[]
  vk::Buffer& lights() { return m_lights; }          // GpuLight[] (all lights, culled included)
  vk::Buffer& lightViews() { return m_lightViews; }  // GpuLightView[]
  vk::Buffer& emitters() { return m_emitters; }      // GpuEmitter[] (area lights' triangles)
  // GpuEnvironment + the map's sampling tables (shared/scene_types.h).
  vk::Buffer& environment() { return m_environment; }
  // The equirectangular map (RGBA32F; 1x1 black without one), linear filter, repeat in u.
  const vk::Image& environmentMap() const { return *m_environmentMap; }
  VkSampler environmentSampler() const;
  const shader::GpuEnvironment& environmentHeader() const { return m_environmentHeader; }
  // Changes the environment's colour, intensity and the ambient fill in place (the viewer's
  // sliders); the image stays. Waits for the upload.
  void setEnvironmentLevels(const formats::Vec3& color, float intensity, float ambient);
  const vk::AccelerationStructure& tlas() const;
  const vk::AccelerationStructure& blas(uint32_t mesh) const { return m_blases.at(mesh); }

  // Textures: the glTF images the materials use, sampled with a linear/repeat sampler. A scene
  // without textures gets one 1x1 white texture so bindless arrays are never empty
  // (GpuMaterial's texture indices never point at it).
  uint32_t textureCount() const { return static_cast<uint32_t>(m_textures.size()); }
  const vk::Image& texture(uint32_t i) const { return *m_textures[i]; }
  VkSampler sampler() const;

  // Skip what the scene does not need (issue 3 §5).
  bool hasSpecular() const;         // any specular or mixed material
  uint32_t keptLightCount() const;  // lights not culled by the baker
  // Any Monte Carlo light (shading's direct_sampled: an area light, a directional source with an
  // angular size, or a non-black environment, as the shaders decide: hasSourceCone,
  // GpuEnvironment::enabled). Without one direct_sampled is 0 and is not denoised. The
  // environment's part follows setEnvironmentLevels.
  bool hasSampledLight() const;
  uint32_t lightViewCount() const { return static_cast<uint32_t>(m_package.lightViews.size()); }

  // World-space bounds of every instance (for default camera framing and ray offsets).
  glm::vec3 boundsMin() const { return m_boundsMin; }
  glm::vec3 boundsMax() const { return m_boundsMax; }

 private:
  vk::Device* m_device;
  formats::Package m_package;
  vk::Buffer m_vertices, m_indices, m_geometries, m_instances, m_materials, m_lights, m_lightViews;
  vk::Buffer m_emitters, m_environment;
  std::unique_ptr<vk::Image> m_environmentMap;
  shader::GpuEnvironment m_environmentHeader{};
  float m_mapIntegral = 0.0f;
  std::vector<std::unique_ptr<vk::Image>> m_textures;
  std::vector<vk::AccelerationStructure> m_blases;
  glm::vec3 m_boundsMin{0.0f}, m_boundsMax{0.0f};
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace caustics::scene
