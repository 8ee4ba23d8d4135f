#include "caustics/rt/tlas.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <string>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::rt {

// The baked record is copied byte for byte into the instance buffer the build reads.
static_assert(sizeof(formats::AsInstanceRecord) == sizeof(VkAccelerationStructureInstanceKHR),
              "AsInstanceRecord must be as large as VkAccelerationStructureInstanceKHR");
static_assert(offsetof(formats::AsInstanceRecord, transform) ==
                  offsetof(VkAccelerationStructureInstanceKHR, transform),
              "AsInstanceRecord::transform offset differs from Vulkan's");
static_assert(sizeof(formats::AsInstanceRecord::transform) == sizeof(VkTransformMatrixKHR),
              "AsInstanceRecord::transform size differs from VkTransformMatrixKHR");
static_assert(offsetof(formats::AsInstanceRecord, accelerationStructureReference) ==
                  offsetof(VkAccelerationStructureInstanceKHR, accelerationStructureReference),
              "AsInstanceRecord::accelerationStructureReference offset differs from Vulkan's");
static_assert(alignof(formats::AsInstanceRecord) == alignof(VkAccelerationStructureInstanceKHR),
              "AsInstanceRecord alignment differs from Vulkan's");

namespace {
VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) {
  return (v + a - 1) / a * a;
}
constexpr uint32_t k24Bits = (1u << 24) - 1;
}  // namespace

void toInstanceTransform(const glm::mat4& m, float out[3][4]) {
  const float eps = 1e-6f;
  if (std::abs(m[0][3]) > eps || std::abs(m[1][3]) > eps || std::abs(m[2][3]) > eps ||
      std::abs(m[3][3] - 1.0f) > eps) {
    vk::fail("toInstanceTransform: the matrix is projective (last row " + std::to_string(m[0][3]) +
             " " + std::to_string(m[1][3]) + " " + std::to_string(m[2][3]) + " " +
             std::to_string(m[3][3]) + ", expected 0 0 0 1)");
  }
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c)
      out[r][c] = m[c][r];  // glm: m[column][row]
  }
}

formats::AsInstanceRecord makeInstance(const glm::mat4& objectToWorld, uint64_t blasAddress,
                                       uint32_t customIndex, uint8_t mask, uint32_t sbtOffset,
                                       VkGeometryInstanceFlagsKHR flags) {
  if (customIndex > k24Bits || sbtOffset > k24Bits || flags > 0xff) {
    vk::fail("makeInstance: customIndex " + std::to_string(customIndex) + ", sbtOffset " +
             std::to_string(sbtOffset) + " must fit 24 bits and flags " + std::to_string(flags) +
             " 8 bits");
  }
  formats::AsInstanceRecord r{};
  toInstanceTransform(objectToWorld, r.transform);
  r.instanceCustomIndex = customIndex;
  r.mask = mask;
  r.instanceShaderBindingTableRecordOffset = sbtOffset;
  r.flags = flags;
  r.accelerationStructureReference = blasAddress;
  return r;
}

TlasBuilder::TlasBuilder(vk::Device& device, std::string name)
    : m_device(&device), m_name(std::move(name)) {}

void TlasBuilder::setInstances(std::span<const formats::AsInstanceRecord> records,
                               std::span<const VkDeviceAddress> blasAddresses) {
  if (m_tlas) vk::fail("TLAS '" + m_name + "': setInstances after finalize()");
  m_instances.clear();
  m_instances.reserve(records.size());
  for (size_t i = 0; i < records.size(); ++i) {
    formats::AsInstanceRecord r = records[i];
    const uint64_t ref = r.accelerationStructureReference;
    if (ref >= blasAddresses.size()) {
      vk::fail("TLAS '" + m_name + "': instance " + std::to_string(i) + " references BLAS " +
               std::to_string(ref) + " but only " + std::to_string(blasAddresses.size()) +
               " exist");
    }
    if (blasAddresses[ref] == 0) {
      vk::fail("TLAS '" + m_name + "': instance " + std::to_string(i) + " references BLAS " +
               std::to_string(ref) + ", which has no device address");
    }
    r.accelerationStructureReference = blasAddresses[ref];
    m_instances.push_back(r);
  }
}

void TlasBuilder::addInstance(const formats::AsInstanceRecord& record) {
  if (record.accelerationStructureReference == 0) {
    vk::fail("TLAS '" + m_name + "': instance " + std::to_string(m_instances.size()) +
             " has no BLAS address");
  }
  if (m_tlas && m_instances.size() >= m_capacity) {
    vk::fail("TLAS '" + m_name + "': instance " + std::to_string(m_instances.size()) +
             " exceeds the capacity " + std::to_string(m_capacity) + " chosen at finalize()");
  }
  m_instances.push_back(record);
}

formats::AsInstanceRecord& TlasBuilder::instance(uint32_t index) {
  if (index >= m_instances.size()) {
    vk::fail("TLAS '" + m_name + "': instance " + std::to_string(index) + " of " +
             std::to_string(m_instances.size()));
  }
  return m_instances[index];
}

void TlasBuilder::finalize(uint32_t maxInstances, bool allowUpdate,
                           VkBuildAccelerationStructureFlagsKHR flags) {
  if (m_tlas) vk::fail("TLAS '" + m_name + "': finalize() called twice");
  m_capacity = std::max<uint32_t>(maxInstances, static_cast<uint32_t>(m_instances.size()));
  if (m_capacity == 0) vk::fail("TLAS '" + m_name + "': no instances and maxInstances 0");
  const vk::DeviceCapabilities& caps = m_device->caps();
  if (m_capacity > caps.maxInstanceCount) {
    vk::fail("TLAS '" + m_name + "': " + std::to_string(m_capacity) +
             " instances exceed maxInstanceCount " + std::to_string(caps.maxInstanceCount));
  }
  m_allowUpdate = allowUpdate;
  m_flags = flags | (allowUpdate ? VK_BUILD_ACCELERATION_STRUCTURE_ALLOW_UPDATE_BIT_KHR : 0);

  auto geometry = vk::makeStruct<VkAccelerationStructureGeometryKHR>(
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR);
  geometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  geometry.geometry.instances = vk::makeStruct<VkAccelerationStructureGeometryInstancesDataKHR>(
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR);
  auto info = vk::makeStruct<VkAccelerationStructureBuildGeometryInfoKHR>(
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR);
  info.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
  info.flags = m_flags;
  info.mode = VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
  info.geometryCount = 1;
  info.pGeometries = &geometry;
  const uint32_t counts[1] = {m_capacity};
  const auto sizes = vk::accelerationStructureBuildSizes(*m_device, info, counts);
  m_tlas = vk::AccelerationStructure(*m_device, VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR,
                                     sizes.accelerationStructureSize, m_name);
  const VkDeviceSize scratchAlign =
      std::max<VkDeviceSize>(1, caps.minAccelerationStructureScratchOffsetAlignment);
  VkDeviceSize scratch = sizes.buildScratchSize;
  if (allowUpdate) scratch = std::max(scratch, sizes.updateScratchSize);
  vk::BufferDesc scratchDesc;
  scratchDesc.size = alignUp(std::max<VkDeviceSize>(scratch, 1), scratchAlign);
  scratchDesc.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  scratchDesc.minAlignment = scratchAlign;
  scratchDesc.name = m_name + " scratch";
  m_scratch = vk::Buffer(*m_device, scratchDesc);

  vk::BufferDesc instanceDesc;
  instanceDesc.size = VkDeviceSize(m_capacity) * sizeof(VkAccelerationStructureInstanceKHR);
  instanceDesc.usage = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
  instanceDesc.memory = vk::MemoryUsage::Dynamic;
  instanceDesc.minAlignment = 16;  // VUID-...-03715: instance data must be 16-byte aligned
  instanceDesc.name = m_name + " instances";
  m_instanceBuffer = vk::Buffer(*m_device, instanceDesc);
}

void TlasBuilder::cmdBuild(vk::CommandBuffer& cmd, BuildMode mode) {
  if (!m_tlas) vk::fail("TLAS '" + m_name + "': cmdBuild() before finalize()");
  if (m_instances.size() > m_capacity) {
    vk::fail("TLAS '" + m_name + "': " + std::to_string(m_instances.size()) +
             " instances exceed the capacity " + std::to_string(m_capacity));
  }
  if (!m_instances.empty()) {
    m_instanceBuffer.write(m_instances.data(),
                           m_instances.size() * sizeof(formats::AsInstanceRecord));
  }
  record(cmd, m_instanceBuffer.address(), static_cast<uint32_t>(m_instances.size()), mode);
}

void TlasBuilder::cmdBuildFromDevice(vk::CommandBuffer& cmd, VkDeviceAddress instances,
                                     uint32_t count, BuildMode mode) {
  if (!m_tlas) vk::fail("TLAS '" + m_name + "': cmdBuildFromDevice() before finalize()");
  if (instances % 16 != 0) {
    vk::fail("TLAS '" + m_name + "': instance address " + std::to_string(instances) +
             " is not 16-byte aligned");
  }
  if (count > m_capacity) {
    vk::fail("TLAS '" + m_name + "': " + std::to_string(count) + " instances exceed the capacity " +
             std::to_string(m_capacity));
  }
  record(cmd, instances, count, mode);
}

void TlasBuilder::record(vk::CommandBuffer& cmd, VkDeviceAddress instances, uint32_t count,
                         BuildMode mode) {
  if (mode == BuildMode::Update) {
    if (!m_allowUpdate)
      vk::fail("TLAS '" + m_name + "': update requested but allowUpdate is false");
    if (!m_built) vk::fail("TLAS '" + m_name + "': update before a full build");
  }
  auto geometry = vk::makeStruct<VkAccelerationStructureGeometryKHR>(
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR);
  geometry.geometryType = VK_GEOMETRY_TYPE_INSTANCES_KHR;
  geometry.geometry.instances = vk::makeStruct<VkAccelerationStructureGeometryInstancesDataKHR>(
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_INSTANCES_DATA_KHR);
  geometry.geometry.instances.arrayOfPointers = VK_FALSE;
  geometry.geometry.instances.data.deviceAddress = instances;
  auto info = vk::makeStruct<VkAccelerationStructureBuildGeometryInfoKHR>(
      VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR);
  info.type = VK_ACCELERATION_STRUCTURE_TYPE_TOP_LEVEL_KHR;
  info.flags = m_flags;
  info.mode = mode == BuildMode::Update ? VK_BUILD_ACCELERATION_STRUCTURE_MODE_UPDATE_KHR
                                        : VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
  info.srcAccelerationStructure = mode == BuildMode::Update ? m_tlas.handle() : VK_NULL_HANDLE;
  info.dstAccelerationStructure = m_tlas.handle();
  info.geometryCount = 1;
  info.pGeometries = &geometry;
  info.scratchData.deviceAddress = m_scratch.address();
  const VkAccelerationStructureBuildRangeInfoKHR range{count, 0, 0, 0};
  const VkAccelerationStructureBuildRangeInfoKHR* ranges[1] = {&range};
  // A previous build of this TLAS (its scratch and destination) must be finished, and so must the
  // BLAS builds it references (BlasBuilder::cmdBuild ends with that barrier).
  cmd.memoryBarrier(vk::state::kAsBuildWrite, vk::state::kAsBuildWrite);
  cmd.buildAccelerationStructures(std::span(&info, 1), std::span(ranges, 1));
  cmd.memoryBarrier(
      vk::state::kAsBuildWrite,
      {VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
       VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR, VK_IMAGE_LAYOUT_UNDEFINED});
  m_built = true;
}

const vk::AccelerationStructure& TlasBuilder::tlas() const {
  if (!m_tlas) vk::fail("TLAS '" + m_name + "': not finalized");
  return m_tlas;
}

}  // namespace caustics::rt
