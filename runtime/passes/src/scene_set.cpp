#include "caustics/passes/scene_set.h"

#include <cstdlib>

#include "caustics/scene/gpu_scene.h"
#include "shared/render_passes.h"

namespace caustics::passes {

SceneSet::SceneSet(vk::Device& device, scene::GpuScene& scene, vk::Buffer& camera) {
  using namespace shader;
  const VkShaderStageFlags all = VK_SHADER_STAGE_ALL;
  const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  m_layout = vk::DescriptorSetLayout(
      device,
      {{kSceneBindingTlas, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1, all, false, false,
        "tlas"},
       {kSceneBindingVertices, storage, 1, all, false, false, "vertices"},
       {kSceneBindingIndices, storage, 1, all, false, false, "indices"},
       {kSceneBindingGeometries, storage, 1, all, false, false, "geometries"},
       {kSceneBindingInstances, storage, 1, all, false, false, "instances"},
       {kSceneBindingMaterials, storage, 1, all, false, false, "materials"},
       {kSceneBindingLights, storage, 1, all, false, false, "lights"},
       {kSceneBindingCamera, storage, 1, all, false, false, "camera"},
       {kSceneBindingEmitters, storage, 1, all, false, false, "emitters"},
       {kSceneBindingEnvironment, storage, 1, all, false, false, "environment"},
       {kSceneBindingEnvironmentMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, all, false,
        false, "environment map"},
       {kSceneBindingTextures, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, scene.textureCount(), all,
        true, false, "textures"}},
      "scene");
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&m_layout, 1}};
  m_pool = vk::DescriptorPool(device, sets, "scene");
  m_set = m_pool.allocate(m_layout, 0, "scene");
  vk::DescriptorWriter w(m_layout);
  w.accelerationStructure(kSceneBindingTlas, scene.tlas())
      .buffer(kSceneBindingVertices, scene.vertices())
      .buffer(kSceneBindingIndices, scene.indices())
      .buffer(kSceneBindingGeometries, scene.geometries())
      .buffer(kSceneBindingInstances, scene.instances())
      .buffer(kSceneBindingMaterials, scene.materials())
      .buffer(kSceneBindingLights, scene.lights())
      .buffer(kSceneBindingCamera, camera)
      .buffer(kSceneBindingEmitters, scene.emitters())
      .buffer(kSceneBindingEnvironment, scene.environment())
      .image(kSceneBindingEnvironmentMap, scene.environmentMap(),
             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, scene.environmentSampler());
  for (uint32_t i = 0; i < scene.textureCount(); ++i) {
    w.image(kSceneBindingTextures, scene.texture(i), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL,
            scene.sampler(), i);
  }
  w.update(device, m_set);
}

vk::Image makeFrameImage(vk::Device& device, uint32_t width, uint32_t height,
                         const std::string& name, VkFormat format) {
  vk::ImageDesc d;
  d.format = format;
  d.width = width;
  d.height = height;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  d.name = name;
  return vk::Image(device, d);
}

std::filesystem::path spirvDir() {
  if (const char* env = std::getenv("CAUSTICS_SPIRV_DIR"); env && *env) return env;
  return CAUSTICS_SPIRV_DIR;
}

}  // namespace caustics::passes
