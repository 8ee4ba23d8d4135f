// The scene on the GPU: the baked package's geometry, materials, lights, light views and
// instances, the glTF's images as textures, one BLAS per mesh and the TLAS.
//
// Loading refuses a stale or corrupt package (formats::PackageError, or a std::runtime_error
// naming the package and the first changed source file). Only the Vulkan layer calls vk*: this
// module records through caustics::vk and caustics::rt.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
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
  uint32_t lightViewCount() const { return static_cast<uint32_t>(m_package.lightViews.size()); }

  // World-space bounds of every instance (for default camera framing and ray offsets).
  glm::vec3 boundsMin() const { return m_boundsMin; }
  glm::vec3 boundsMax() const { return m_boundsMax; }

 private:
  vk::Device* m_device;
  formats::Package m_package;
  vk::Buffer m_vertices, m_indices, m_geometries, m_instances, m_materials, m_lights, m_lightViews;
  std::vector<std::unique_ptr<vk::Image>> m_textures;
  std::vector<vk::AccelerationStructure> m_blases;
  glm::vec3 m_boundsMin{0.0f}, m_boundsMax{0.0f};
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace caustics::scene
