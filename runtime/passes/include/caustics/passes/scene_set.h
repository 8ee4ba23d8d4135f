// The scene's descriptor set (set 0 of the render passes, shared/render_passes.h): TLAS, scene
// buffers, camera and the bindless texture array. One per pass pipeline layout that uses it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "caustics/vk/descriptors.h"
#include "caustics/vk/resources.h"

namespace caustics::scene {
class GpuScene;
}

namespace caustics::passes {

class SceneSet {
 public:
  SceneSet() = default;
  SceneSet(vk::Device& device, scene::GpuScene& scene, vk::Buffer& camera);
  const vk::DescriptorSetLayout& layout() const { return m_layout; }
  VkDescriptorSet set() const { return m_set; }

 private:
  vk::DescriptorSetLayout m_layout;
  vk::DescriptorPool m_pool;
  VkDescriptorSet m_set = VK_NULL_HANDLE;
};

// A full-resolution storage image (RGBA32F unless `format` says otherwise: a per-pixel pass
// output, read back by the app), created
// and registered in `resources` under `name`.
vk::Image makeFrameImage(vk::Device& device, uint32_t width, uint32_t height,
                         const std::string& name, VkFormat format = VK_FORMAT_R32G32B32A32_SFLOAT);

// Where the render passes' SPIR-V lives: $CAUSTICS_SPIRV_DIR, else the build's spirv/ folder.
std::filesystem::path spirvDir();

}  // namespace caustics::passes
