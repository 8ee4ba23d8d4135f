// Top-level acceleration structures over formats::AsInstanceRecord.
//
// AsInstanceRecord is byte-compatible with VkAccelerationStructureInstanceKHR (static_asserts in
// tlas.cpp, bit fields checked in tests/runtime/tlas_layout_test.cpp), so the baked instances are
// copied as they are. On disk accelerationStructureReference holds the mesh index;
// setInstances() replaces it with that mesh's BLAS device address.
//
// Phased like BlasBuilder:
//   TlasBuilder t(device, "scene");
//   t.setInstances(package.asInstances, blases.addresses());   // 1
//   t.finalize();                                             // 2: sizes, AS, scratch, instances
//   t.cmdBuild(cmd);                                          // 3: repeatable; Update refits
// Edit instance(i) (transforms, masks) between builds. cmdBuild writes the instance buffer from
// the host at record time: the previous build that read it must have completed (one frame in
// flight), and one command buffer holds at most one cmdBuild of this TLAS.
// Instances generated on the GPU (e.g. photon spheres) use cmdBuildFromDevice instead.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/formats/package.h"
#include "caustics/rt/blas.h"
#include "caustics/vk/acceleration_structure.h"
#include "caustics/vk/resources.h"

namespace caustics::rt {

// Row-major 3x4 object-to-world from a column-major glm matrix (the last row must be 0 0 0 1).
void toInstanceTransform(const glm::mat4& objectToWorld, float out[3][4]);

// A filled instance; throws when customIndex or sbtOffset do not fit their 24 bits.
formats::AsInstanceRecord makeInstance(const glm::mat4& objectToWorld, uint64_t blasAddress,
                                       uint32_t customIndex, uint8_t mask, uint32_t sbtOffset,
                                       VkGeometryInstanceFlagsKHR flags = 0);

class TlasBuilder {
 public:
  TlasBuilder(vk::Device& device, std::string name);

  // Phase 1. `records[i].accelerationStructureReference` indexes `blasAddresses` (throws naming
  // the instance when out of range or when the address is 0).
  void setInstances(std::span<const formats::AsInstanceRecord> records,
                    std::span<const VkDeviceAddress> blasAddresses);
  // Phase 1, one at a time: accelerationStructureReference is already a BLAS device address.
  void addInstance(const formats::AsInstanceRecord& record);
  uint32_t instanceCount() const { return static_cast<uint32_t>(m_instances.size()); }
  formats::AsInstanceRecord& instance(uint32_t index);

  // Phase 2. `maxInstances` reserves room for later growth (0: the current count);
  // `allowUpdate` enables refits.
  void finalize(uint32_t maxInstances = 0, bool allowUpdate = false,
                VkBuildAccelerationStructureFlagsKHR flags =
                    VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR);
  // Phase 3: uploads the instances (host write) and records the build.
  void cmdBuild(vk::CommandBuffer& cmd, BuildMode mode = BuildMode::Build);
  // Phase 3 with `count` instances already in GPU memory at `instances` (16-byte aligned; written
  // before this, made visible with a barrier to vk::state::kAsBuildInput).
  void cmdBuildFromDevice(vk::CommandBuffer& cmd, VkDeviceAddress instances, uint32_t count,
                          BuildMode mode = BuildMode::Build);

  const vk::AccelerationStructure& tlas() const;
  VkDeviceSize scratchBytes() const { return m_scratch.size(); }

 private:
  void record(vk::CommandBuffer& cmd, VkDeviceAddress instances, uint32_t count, BuildMode mode);
  vk::Device* m_device;
  std::string m_name;
  std::vector<formats::AsInstanceRecord> m_instances;
  uint32_t m_capacity = 0;
  VkBuildAccelerationStructureFlagsKHR m_flags = 0;
  bool m_allowUpdate = false;
  bool m_built = false;
  vk::AccelerationStructure m_tlas;
  vk::Buffer m_instanceBuffer;
  vk::Buffer m_scratch;
};

}  // namespace caustics::rt
