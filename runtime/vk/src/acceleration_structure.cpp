#include "caustics/vk/acceleration_structure.h"

#include <utility>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::vk {

AccelerationStructure::AccelerationStructure(const Device& device,
                                             VkAccelerationStructureTypeKHR type, VkDeviceSize size,
                                             std::string name)
    : m_device(&device), m_type(type) {
  if (size == 0) fail("acceleration structure '" + name + "': size is 0");
  BufferDesc desc;
  desc.size = size;
  desc.usage = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_STORAGE_BIT_KHR;
  desc.memory = MemoryUsage::GpuOnly;
  // The AS must start 256-byte aligned within its buffer (VUID-...-offset-03734); at offset 0 that
  // is the buffer's own alignment.
  desc.minAlignment = 256;
  desc.name = std::move(name);
  m_buffer = Buffer(device, desc);
  VkAccelerationStructureCreateInfoKHR info = makeStruct<VkAccelerationStructureCreateInfoKHR>(
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_CREATE_INFO_KHR);
  info.buffer = m_buffer.handle();
  info.offset = 0;
  info.size = size;
  info.type = type;
  CAUSTICS_VK_CHECK(
      device.fn().createAccelerationStructure(device.handle(), &info, nullptr, &m_as));
  VkAccelerationStructureDeviceAddressInfoKHR addressInfo =
      makeStruct<VkAccelerationStructureDeviceAddressInfoKHR>(
          VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_DEVICE_ADDRESS_INFO_KHR);
  addressInfo.accelerationStructure = m_as;
  m_address = device.fn().getAccelerationStructureDeviceAddress(device.handle(), &addressInfo);
  device.setName(m_as, m_buffer.name());
}

AccelerationStructure::~AccelerationStructure() {
  destroy();
}

void AccelerationStructure::destroy() {
  if (m_as) m_device->fn().destroyAccelerationStructure(m_device->handle(), m_as, nullptr);
  m_as = VK_NULL_HANDLE;
  m_buffer = Buffer();
}

AccelerationStructure::AccelerationStructure(AccelerationStructure&& other) noexcept {
  *this = std::move(other);
}

AccelerationStructure& AccelerationStructure::operator=(AccelerationStructure&& other) noexcept {
  if (this == &other) return *this;
  destroy();
  m_device = other.m_device;
  m_as = std::exchange(other.m_as, VK_NULL_HANDLE);
  m_type = other.m_type;
  m_address = std::exchange(other.m_address, 0);
  m_buffer = std::move(other.m_buffer);
  return *this;
}

VkAccelerationStructureBuildSizesInfoKHR accelerationStructureBuildSizes(
    const Device& device, const VkAccelerationStructureBuildGeometryInfoKHR& info,
    std::span<const uint32_t> maxPrimitiveCounts) {
  if (maxPrimitiveCounts.size() != info.geometryCount) {
    fail("accelerationStructureBuildSizes: " + std::to_string(info.geometryCount) +
         " geometries but " + std::to_string(maxPrimitiveCounts.size()) + " primitive counts");
  }
  VkAccelerationStructureBuildSizesInfoKHR sizes =
      makeStruct<VkAccelerationStructureBuildSizesInfoKHR>(
          VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_SIZES_INFO_KHR);
  device.fn().getAccelerationStructureBuildSizes(device.handle(),
                                                 VK_ACCELERATION_STRUCTURE_BUILD_TYPE_DEVICE_KHR,
                                                 &info, maxPrimitiveCounts.data(), &sizes);
  return sizes;
}

}  // namespace caustics::vk
