#include "caustics/vk/descriptors.h"

#include <algorithm>
#include <map>
#include <set>
#include <string>

#include "caustics/vk/acceleration_structure.h"
#include "caustics/vk/check.h"
#include "caustics/vk/device.h"
#include "caustics/vk/resources.h"

namespace caustics::vk {

const char* toString(VkDescriptorType type) {
  switch (type) {
    case VK_DESCRIPTOR_TYPE_SAMPLER:
      return "SAMPLER";
    case VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER:
      return "COMBINED_IMAGE_SAMPLER";
    case VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
      return "SAMPLED_IMAGE";
    case VK_DESCRIPTOR_TYPE_STORAGE_IMAGE:
      return "STORAGE_IMAGE";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
      return "UNIFORM_BUFFER";
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER:
      return "STORAGE_BUFFER";
    case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC:
      return "UNIFORM_BUFFER_DYNAMIC";
    case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC:
      return "STORAGE_BUFFER_DYNAMIC";
    case VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT:
      return "INPUT_ATTACHMENT";
    case VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR:
      return "ACCELERATION_STRUCTURE";
    default:
      return "?";
  }
}

// --- DescriptorSetLayout -----------------------------------------------------------------------

DescriptorSetLayout::DescriptorSetLayout(const Device& device,
                                         std::vector<DescriptorBinding> bindings, std::string name)
    : m_device(&device), m_bindings(std::move(bindings)), m_name(std::move(name)) {
  std::sort(m_bindings.begin(), m_bindings.end(),
            [](const auto& a, const auto& b) { return a.binding < b.binding; });
  std::vector<VkDescriptorSetLayoutBinding> vkBindings;
  std::vector<VkDescriptorBindingFlags> flags;
  bool anyFlags = false;
  for (size_t i = 0; i < m_bindings.size(); ++i) {
    const DescriptorBinding& b = m_bindings[i];
    if (i > 0 && m_bindings[i - 1].binding == b.binding) {
      fail("descriptor set layout '" + m_name + "': binding " + std::to_string(b.binding) +
           " declared twice ('" + m_bindings[i - 1].name + "' and '" + b.name + "')");
    }
    if (b.count == 0) {
      fail("descriptor set layout '" + m_name + "': binding " + std::to_string(b.binding) + " ('" +
           b.name + "') has count 0");
    }
    if (b.variableCount && i + 1 != m_bindings.size()) {
      fail("descriptor set layout '" + m_name + "': binding " + std::to_string(b.binding) + " ('" +
           b.name + "') has a variable count but is not the last binding");
    }
    vkBindings.push_back({b.binding, b.type, b.count, b.stages, nullptr});
    VkDescriptorBindingFlags f = 0;
    if (b.partiallyBound) f |= VK_DESCRIPTOR_BINDING_PARTIALLY_BOUND_BIT;
    if (b.variableCount) f |= VK_DESCRIPTOR_BINDING_VARIABLE_DESCRIPTOR_COUNT_BIT;
    anyFlags = anyFlags || f != 0;
    flags.push_back(f);
  }
  VkDescriptorSetLayoutBindingFlagsCreateInfo flagsInfo =
      makeStruct<VkDescriptorSetLayoutBindingFlagsCreateInfo>(
          VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_BINDING_FLAGS_CREATE_INFO);
  flagsInfo.bindingCount = static_cast<uint32_t>(flags.size());
  flagsInfo.pBindingFlags = flags.data();
  VkDescriptorSetLayoutCreateInfo info = makeStruct<VkDescriptorSetLayoutCreateInfo>(
      VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
  info.pNext = anyFlags ? &flagsInfo : nullptr;
  info.bindingCount = static_cast<uint32_t>(vkBindings.size());
  info.pBindings = vkBindings.data();
  CAUSTICS_VK_CHECK(vkCreateDescriptorSetLayout(device.handle(), &info, nullptr, &m_layout));
  device.setName(m_layout, m_name);
}

DescriptorSetLayout::~DescriptorSetLayout() {
  if (m_layout) vkDestroyDescriptorSetLayout(m_device->handle(), m_layout, nullptr);
}

DescriptorSetLayout::DescriptorSetLayout(DescriptorSetLayout&& other) noexcept {
  *this = std::move(other);
}

DescriptorSetLayout& DescriptorSetLayout::operator=(DescriptorSetLayout&& other) noexcept {
  if (this == &other) return *this;
  if (m_layout) vkDestroyDescriptorSetLayout(m_device->handle(), m_layout, nullptr);
  m_device = other.m_device;
  m_layout = std::exchange(other.m_layout, VK_NULL_HANDLE);
  m_bindings = std::move(other.m_bindings);
  m_name = std::move(other.m_name);
  return *this;
}

const DescriptorBinding* DescriptorSetLayout::find(uint32_t binding) const {
  for (const auto& b : m_bindings) {
    if (b.binding == binding) return &b;
  }
  return nullptr;
}

// --- DescriptorPool ----------------------------------------------------------------------------

DescriptorPool::DescriptorPool(
    const Device& device, std::span<const std::pair<const DescriptorSetLayout*, uint32_t>> layouts,
    std::string name)
    : m_device(&device), m_name(std::move(name)) {
  std::map<VkDescriptorType, uint32_t> counts;
  uint32_t maxSets = 0;
  for (const auto& [layout, sets] : layouts) {
    maxSets += sets;
    for (const auto& b : layout->bindings())
      counts[b.type] += b.count * sets;
  }
  if (maxSets == 0) fail("descriptor pool '" + m_name + "': no sets requested");
  std::vector<VkDescriptorPoolSize> sizes;
  for (const auto& [type, count] : counts)
    sizes.push_back({type, count});
  VkDescriptorPoolCreateInfo info =
      makeStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
  info.maxSets = maxSets;
  info.poolSizeCount = static_cast<uint32_t>(sizes.size());
  info.pPoolSizes = sizes.data();
  CAUSTICS_VK_CHECK(vkCreateDescriptorPool(device.handle(), &info, nullptr, &m_pool));
  device.setName(m_pool, m_name);
}

DescriptorPool::~DescriptorPool() {
  if (m_pool) vkDestroyDescriptorPool(m_device->handle(), m_pool, nullptr);
}

DescriptorPool::DescriptorPool(DescriptorPool&& other) noexcept {
  *this = std::move(other);
}

DescriptorPool& DescriptorPool::operator=(DescriptorPool&& other) noexcept {
  if (this == &other) return *this;
  if (m_pool) vkDestroyDescriptorPool(m_device->handle(), m_pool, nullptr);
  m_device = other.m_device;
  m_pool = std::exchange(other.m_pool, VK_NULL_HANDLE);
  m_name = std::move(other.m_name);
  return *this;
}

VkDescriptorSet DescriptorPool::allocate(const DescriptorSetLayout& layout, uint32_t variableCount,
                                         std::string_view name) {
  VkDescriptorSetLayout handle = layout.handle();
  VkDescriptorSetVariableDescriptorCountAllocateInfo variable =
      makeStruct<VkDescriptorSetVariableDescriptorCountAllocateInfo>(
          VK_STRUCTURE_TYPE_DESCRIPTOR_SET_VARIABLE_DESCRIPTOR_COUNT_ALLOCATE_INFO);
  VkDescriptorSetAllocateInfo info =
      makeStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
  info.descriptorPool = m_pool;
  info.descriptorSetCount = 1;
  info.pSetLayouts = &handle;
  const auto& bindings = layout.bindings();
  if (!bindings.empty() && bindings.back().variableCount) {
    const uint32_t count = variableCount ? variableCount : bindings.back().count;
    if (count > bindings.back().count) {
      fail("descriptor pool '" + m_name + "': variable count " + std::to_string(count) +
           " for binding '" + bindings.back().name + "' of layout '" + layout.name() +
           "' exceeds its declared maximum " + std::to_string(bindings.back().count));
    }
    variable.descriptorSetCount = 1;
    variable.pDescriptorCounts = &count;
    info.pNext = &variable;
    VkDescriptorSet set = VK_NULL_HANDLE;
    CAUSTICS_VK_CHECK(vkAllocateDescriptorSets(m_device->handle(), &info, &set));
    m_device->setName(set, name);
    return set;
  }
  VkDescriptorSet set = VK_NULL_HANDLE;
  CAUSTICS_VK_CHECK(vkAllocateDescriptorSets(m_device->handle(), &info, &set));
  m_device->setName(set, name);
  return set;
}

void DescriptorPool::reset() {
  CAUSTICS_VK_CHECK(vkResetDescriptorPool(m_device->handle(), m_pool, 0));
}

// --- DescriptorWriter --------------------------------------------------------------------------

const DescriptorBinding& DescriptorWriter::check(uint32_t binding, uint32_t arrayElement,
                                                 std::initializer_list<VkDescriptorType> allowed,
                                                 const char* what) const {
  const DescriptorBinding* b = m_layout->find(binding);
  if (!b) {
    fail("descriptor set layout '" + m_layout->name() + "' has no binding " +
         std::to_string(binding) + " (writing " + what + ")");
  }
  if (std::find(allowed.begin(), allowed.end(), b->type) == allowed.end()) {
    fail("descriptor set layout '" + m_layout->name() + "': binding " + std::to_string(binding) +
         " ('" + b->name + "') is " + toString(b->type) + ", cannot write " + what);
  }
  if (arrayElement >= b->count) {
    fail("descriptor set layout '" + m_layout->name() + "': binding " + std::to_string(binding) +
         " ('" + b->name + "') has " + std::to_string(b->count) + " element(s), element " +
         std::to_string(arrayElement) + " written");
  }
  return *b;
}

DescriptorWriter& DescriptorWriter::buffer(uint32_t binding, const Buffer& buf, VkDeviceSize offset,
                                           VkDeviceSize range, uint32_t arrayElement) {
  const DescriptorBinding& b =
      check(binding, arrayElement,
            {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
             VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC},
            "a buffer");
  if (!buf) fail("descriptor binding '" + b.name + "': the buffer is empty");
  if (offset >= buf.size() || (range != VK_WHOLE_SIZE && range > buf.size() - offset)) {
    fail("descriptor binding '" + b.name + "': range [" + std::to_string(offset) + ", +" +
         std::to_string(range) + ") is outside buffer '" + buf.name() + "' of " +
         std::to_string(buf.size()) + " bytes");
  }
  // An explicit range, so update() can check it against maxStorageBufferRange.
  if (range == VK_WHOLE_SIZE) range = buf.size() - offset;
  m_writes.push_back({binding, arrayElement, b.type, m_bufferInfos.size()});
  m_bufferInfos.push_back({buf.handle(), offset, range});
  return *this;
}

DescriptorWriter& DescriptorWriter::image(uint32_t binding, VkImageView view, VkImageLayout layout,
                                          VkSampler sampler, uint32_t arrayElement) {
  const DescriptorBinding& b =
      check(binding, arrayElement,
            {VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE,
             VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_DESCRIPTOR_TYPE_INPUT_ATTACHMENT},
            "an image");
  if (b.type == VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER && sampler == VK_NULL_HANDLE) {
    fail("descriptor binding '" + b.name + "' is a combined image sampler: a sampler is needed");
  }
  if (b.type == VK_DESCRIPTOR_TYPE_STORAGE_IMAGE && layout != VK_IMAGE_LAYOUT_GENERAL) {
    fail("descriptor binding '" + b.name + "' is a storage image: the layout must be GENERAL");
  }
  m_writes.push_back({binding, arrayElement, b.type, m_imageInfos.size()});
  m_imageInfos.push_back({sampler, view, layout});
  return *this;
}

DescriptorWriter& DescriptorWriter::image(uint32_t binding, const Image& img, VkImageLayout layout,
                                          VkSampler sampler, uint32_t arrayElement) {
  return image(binding, img.view(), layout, sampler, arrayElement);
}

DescriptorWriter& DescriptorWriter::sampler(uint32_t binding, VkSampler s, uint32_t arrayElement) {
  const DescriptorBinding& b =
      check(binding, arrayElement, {VK_DESCRIPTOR_TYPE_SAMPLER}, "a sampler");
  m_writes.push_back({binding, arrayElement, b.type, m_imageInfos.size()});
  m_imageInfos.push_back({s, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_UNDEFINED});
  return *this;
}

DescriptorWriter& DescriptorWriter::accelerationStructure(uint32_t binding,
                                                          VkAccelerationStructureKHR as,
                                                          uint32_t arrayElement) {
  const DescriptorBinding& b =
      check(binding, arrayElement, {VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR},
            "an acceleration structure");
  if (as == VK_NULL_HANDLE)
    fail("descriptor binding '" + b.name + "': null acceleration structure");
  m_writes.push_back({binding, arrayElement, b.type, m_structures.size()});
  m_structures.push_back(as);
  return *this;
}

DescriptorWriter& DescriptorWriter::accelerationStructure(uint32_t binding,
                                                          const AccelerationStructure& as,
                                                          uint32_t arrayElement) {
  return accelerationStructure(binding, as.handle(), arrayElement);
}

void DescriptorWriter::update(const Device& device, VkDescriptorSet set) {
  // Every element of a binding that is not partially bound must be written.
  std::map<uint32_t, std::set<uint32_t>> written;
  for (const Write& w : m_writes)
    written[w.binding].insert(w.arrayElement);
  for (const DescriptorBinding& b : m_layout->bindings()) {
    if (b.partiallyBound || b.variableCount) continue;
    if (written[b.binding].size() != b.count) {
      fail("descriptor set of layout '" + m_layout->name() + "': binding " +
           std::to_string(b.binding) + " ('" + b.name + "') has " +
           std::to_string(written[b.binding].size()) + " of " + std::to_string(b.count) +
           " element(s) written and is not partially bound");
    }
  }
  const DeviceCapabilities& caps = device.caps();
  std::vector<VkWriteDescriptorSet> writes;
  std::vector<VkWriteDescriptorSetAccelerationStructureKHR> asWrites;
  asWrites.reserve(m_writes.size());  // stable addresses for pNext
  for (const Write& w : m_writes) {
    VkWriteDescriptorSet write =
        makeStruct<VkWriteDescriptorSet>(VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET);
    write.dstSet = set;
    write.dstBinding = w.binding;
    write.dstArrayElement = w.arrayElement;
    write.descriptorCount = 1;
    write.descriptorType = w.type;
    switch (w.type) {
      case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER:
      case VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC:
      case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
      case VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER_DYNAMIC: {
        const VkDescriptorBufferInfo& info = m_bufferInfos[w.infoIndex];
        const bool storage = w.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER ||
                             w.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER_DYNAMIC;
        const VkDeviceSize alignment =
            storage ? caps.minStorageBufferOffsetAlignment : caps.minUniformBufferOffsetAlignment;
        if (info.offset % alignment != 0) {
          fail("descriptor binding " + std::to_string(w.binding) + " of layout '" +
               m_layout->name() + "': buffer offset " + std::to_string(info.offset) +
               " is not a multiple of the device's offset alignment " + std::to_string(alignment));
        }
        if (storage && info.range > caps.maxStorageBufferRange) {
          fail("descriptor binding " + std::to_string(w.binding) + " of layout '" +
               m_layout->name() + "': range " + std::to_string(info.range) +
               " exceeds maxStorageBufferRange " + std::to_string(caps.maxStorageBufferRange) +
               " (use a device address instead)");
        }
        write.pBufferInfo = &info;
        break;
      }
      case VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR: {
        VkWriteDescriptorSetAccelerationStructureKHR as =
            makeStruct<VkWriteDescriptorSetAccelerationStructureKHR>(
                VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET_ACCELERATION_STRUCTURE_KHR);
        as.accelerationStructureCount = 1;
        as.pAccelerationStructures = &m_structures[w.infoIndex];
        asWrites.push_back(as);
        write.pNext = &asWrites.back();
        break;
      }
      default:
        write.pImageInfo = &m_imageInfos[w.infoIndex];
        break;
    }
    writes.push_back(write);
  }
  vkUpdateDescriptorSets(device.handle(), static_cast<uint32_t>(writes.size()), writes.data(), 0,
                         nullptr);
}

}  // namespace caustics::vk
