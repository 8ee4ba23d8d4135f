// Acceleration-structure objects: a VkAccelerationStructureKHR and the buffer that stores it. The
// builders (what goes in, sizes, scratch, build commands) live in rt/.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>

#include "caustics/vk/resources.h"

namespace caustics::vk {

class Device;

class AccelerationStructure {
 public:
  AccelerationStructure() = default;
  AccelerationStructure(const Device& device, VkAccelerationStructureTypeKHR type,
                        VkDeviceSize size, std::string name);
  ~AccelerationStructure();
  AccelerationStructure(AccelerationStructure&& other) noexcept;
  AccelerationStructure& operator=(AccelerationStructure&& other) noexcept;
  AccelerationStructure(const AccelerationStructure&) = delete;
  AccelerationStructure& operator=(const AccelerationStructure&) = delete;

  explicit operator bool() const { return m_as != VK_NULL_HANDLE; }
  VkAccelerationStructureKHR handle() const { return m_as; }
  // What TLAS instances reference
  // (VkAccelerationStructureInstanceKHR::accelerationStructureReference).
  VkDeviceAddress address() const { return m_address; }
  VkDeviceSize size() const { return m_buffer.size(); }
  VkAccelerationStructureTypeKHR type() const { return m_type; }
  const Buffer& buffer() const { return m_buffer; }
  const std::string& name() const { return m_buffer.name(); }

 private:
  void destroy();
  const Device* m_device = nullptr;
  VkAccelerationStructureKHR m_as = VK_NULL_HANDLE;
  VkAccelerationStructureTypeKHR m_type = VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR;
  VkDeviceAddress m_address = 0;
  Buffer m_buffer;
};

// vkGetAccelerationStructureBuildSizesKHR for a device build.
VkAccelerationStructureBuildSizesInfoKHR accelerationStructureBuildSizes(
    const Device& device, const VkAccelerationStructureBuildGeometryInfoKHR& info,
    std::span<const uint32_t> maxPrimitiveCounts);

}  // namespace caustics::vk
