// The scene's descriptor set (set 0 of the render passes, shared/render_passes.h): TLAS, scene
// buffers, camera and the bindless texture array. One per pass pipeline layout that uses it.
#pragma once

#include <filesystem>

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

// Where the render passes' SPIR-V lives: $CAUSTICS_SPIRV_DIR, else the build's spirv/ folder.
std::filesystem::path spirvDir();

}  // namespace caustics::passes
