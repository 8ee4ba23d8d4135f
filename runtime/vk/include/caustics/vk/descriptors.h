// Descriptor-set layouts, pools and checked writes.
//
// A layout is described as data (DescriptorBinding: binding, type, count, stages, name), the way a
// pass declares its inputs and outputs. DescriptorWriter checks every write against that layout
// (binding exists, descriptor type matches, array element in range, buffer offset alignment) and
// names the layout and the binding when it does not, instead of leaving it to the validation layer
// or to undefined behaviour in release builds.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace caustics::vk {

class AccelerationStructure;
class Buffer;
class Device;
class Image;

struct DescriptorBinding {
  uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  uint32_t count = 1;
  VkShaderStageFlags stages = VK_SHADER_STAGE_ALL;
  // Bindless arrays: not every element needs a valid descriptor...
  bool partiallyBound = false;
  // ...and the last binding's count is chosen per set at allocation.
  bool variableCount = false;
  std::string name;
};

const char* toString(VkDescriptorType type);

class DescriptorSetLayout {
 public:
  DescriptorSetLayout() = default;
  DescriptorSetLayout(const Device& device, std::vector<DescriptorBinding> bindings,
                      std::string name);
  ~DescriptorSetLayout();
  DescriptorSetLayout(DescriptorSetLayout&& other) noexcept;
  DescriptorSetLayout& operator=(DescriptorSetLayout&& other) noexcept;
  DescriptorSetLayout(const DescriptorSetLayout&) = delete;
  DescriptorSetLayout& operator=(const DescriptorSetLayout&) = delete;

  VkDescriptorSetLayout handle() const { return m_layout; }
  const std::vector<DescriptorBinding>& bindings() const { return m_bindings; }
  const DescriptorBinding* find(uint32_t binding) const;
  const std::string& name() const { return m_name; }

 private:
  const Device* m_device = nullptr;
  VkDescriptorSetLayout m_layout = VK_NULL_HANDLE;
  std::vector<DescriptorBinding> m_bindings;
  std::string m_name;
};

class DescriptorPool {
 public:
  DescriptorPool() = default;
  // Sized for `sets` sets of each listed layout.
  DescriptorPool(const Device& device,
                 std::span<const std::pair<const DescriptorSetLayout*, uint32_t>> layouts,
                 std::string name);
  ~DescriptorPool();
  DescriptorPool(DescriptorPool&& other) noexcept;
  DescriptorPool& operator=(DescriptorPool&& other) noexcept;
  DescriptorPool(const DescriptorPool&) = delete;
  DescriptorPool& operator=(const DescriptorPool&) = delete;

  // `variableCount`: element count of a variable-count last binding (0 = its declared count).
  VkDescriptorSet allocate(const DescriptorSetLayout& layout, uint32_t variableCount = 0,
                           std::string_view name = {});
  void reset();
  VkDescriptorPool handle() const { return m_pool; }

 private:
  const Device* m_device = nullptr;
  VkDescriptorPool m_pool = VK_NULL_HANDLE;
  std::string m_name;
};

class DescriptorWriter {
 public:
  explicit DescriptorWriter(const DescriptorSetLayout& layout) : m_layout(&layout) {}

  DescriptorWriter& buffer(uint32_t binding, const Buffer& buffer, VkDeviceSize offset = 0,
                           VkDeviceSize range = VK_WHOLE_SIZE, uint32_t arrayElement = 0);
  DescriptorWriter& image(uint32_t binding, VkImageView view, VkImageLayout layout,
                          VkSampler sampler = VK_NULL_HANDLE, uint32_t arrayElement = 0);
  DescriptorWriter& image(uint32_t binding, const Image& image, VkImageLayout layout,
                          VkSampler sampler = VK_NULL_HANDLE, uint32_t arrayElement = 0);
  DescriptorWriter& sampler(uint32_t binding, VkSampler sampler, uint32_t arrayElement = 0);
  DescriptorWriter& accelerationStructure(uint32_t binding, VkAccelerationStructureKHR as,
                                          uint32_t arrayElement = 0);
  DescriptorWriter& accelerationStructure(uint32_t binding, const AccelerationStructure& as,
                                          uint32_t arrayElement = 0);

  // Writes everything queued into `set` (allocated with this writer's layout). Bindings that are
  // not partially bound must all have been written by now (checked).
  void update(const Device& device, VkDescriptorSet set);

 private:
  const DescriptorBinding& check(uint32_t binding, uint32_t arrayElement,
                                 std::initializer_list<VkDescriptorType> allowed,
                                 const char* what) const;

  struct Write {
    uint32_t binding;
    uint32_t arrayElement;
    VkDescriptorType type;
    size_t infoIndex;
  };
  const DescriptorSetLayout* m_layout;
  std::vector<Write> m_writes;
  std::vector<VkDescriptorBufferInfo> m_bufferInfos;
  std::vector<VkDescriptorImageInfo> m_imageInfos;
  std::vector<VkAccelerationStructureKHR> m_structures;
};

}  // namespace caustics::vk
