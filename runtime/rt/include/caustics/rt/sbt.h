// Shader binding tables.
//
// Layout rules (Vulkan spec, vkCmdTraceRaysKHR valid usage), all applied in computeSbtLayout, the
// one place that does this arithmetic:
// - each region starts at a multiple of shaderGroupBaseAlignment (the buffer itself is allocated
//   with that alignment);
// - a record is a shader-group handle (shaderGroupHandleSize bytes) followed by its inline data
//   (shaderRecordEXT in GLSL); the record stride is a multiple of shaderGroupHandleAlignment and at
//   most maxShaderGroupStride;
// - the ray-generation region holds exactly one record per trace (size == stride), so raygen
// records
//   are additionally base-aligned: raygen record i is traced with offset i * stride;
// - an empty region is {0, 0, 0} (allowed for miss/hit/callable).
// Hit-group record index used by traversal (spec "Hit Shader Indexing"):
//   instanceShaderBindingTableRecordOffset + geometryIndex * sbtRecordStride + sbtRecordOffset,
// with sbtRecordStride / sbtRecordOffset the traceRayEXT arguments.
#pragma once

#include <vulkan/vulkan.h>

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "caustics/vk/resources.h"

namespace caustics::vk {
class CommandBuffer;
class Device;
}  // namespace caustics::vk

namespace caustics::rt {

class RtPipeline;

struct SbtProperties {
  uint32_t handleSize = 0;
  uint32_t handleAlignment = 0;
  uint32_t baseAlignment = 0;
  uint32_t maxStride = 0;
};
SbtProperties sbtProperties(const vk::Device& device);

enum class SbtKind : uint8_t { Raygen = 0, Miss = 1, Hit = 2, Callable = 3 };
const char* toString(SbtKind kind);

struct SbtRegionLayout {
  uint64_t offset = 0;  // from the start of the table
  uint64_t stride = 0;
  uint64_t size = 0;
  uint32_t count = 0;
};

struct SbtLayout {
  SbtRegionLayout regions[4];  // indexed by SbtKind
  uint64_t totalSize = 0;
  const SbtRegionLayout& region(SbtKind k) const { return regions[static_cast<int>(k)]; }
};

// Record counts and the largest inline-data size per region. Pure; throws std::invalid_argument
// naming the property or region when the properties are not powers of two, the raygen count is 0,
// or a stride exceeds maxStride.
// counts and dataSizes are indexed by SbtKind.
SbtLayout computeSbtLayout(const SbtProperties& props, const std::array<uint32_t, 4>& counts,
                           const std::array<uint32_t, 4>& dataSizes);

// One SBT record: which pipeline group it runs and the inline data behind the handle.
struct SbtRecord {
  uint32_t group = 0;  // index into the pipeline's groups of this record's kind (RtPipeline)
  std::vector<uint8_t> data;
};

struct SbtRecords {
  std::vector<SbtRecord> raygen;
  std::vector<SbtRecord> miss;
  std::vector<SbtRecord> hit;
  std::vector<SbtRecord> callable;
  // One record per group of each kind, in the order the groups were added, no inline data.
  static SbtRecords onePerGroup(const RtPipeline& pipeline);
};

class ShaderBindingTable {
 public:
  ShaderBindingTable() = default;
  // Writes handles + data into a GPU buffer (uploaded through staging when not host-visible).
  ShaderBindingTable(vk::Device& device, const RtPipeline& pipeline, const SbtRecords& records,
                     std::string name);

  const SbtLayout& layout() const { return m_layout; }
  // Regions for vkCmdTraceRaysKHR; raygen(i) selects raygen record i.
  VkStridedDeviceAddressRegionKHR raygen(uint32_t index = 0) const;
  VkStridedDeviceAddressRegionKHR miss() const { return region(SbtKind::Miss); }
  VkStridedDeviceAddressRegionKHR hit() const { return region(SbtKind::Hit); }
  VkStridedDeviceAddressRegionKHR callable() const { return region(SbtKind::Callable); }
  const vk::Buffer& buffer() const { return m_buffer; }

  // Records vkCmdTraceRaysKHR with this table (and the barrier that makes its upload visible).
  void cmdTraceRays(vk::CommandBuffer& cmd, uint32_t width, uint32_t height, uint32_t depth = 1,
                    uint32_t raygenIndex = 0);

 private:
  VkStridedDeviceAddressRegionKHR region(SbtKind kind) const;
  SbtLayout m_layout;
  vk::Buffer m_buffer;
};

}  // namespace caustics::rt
