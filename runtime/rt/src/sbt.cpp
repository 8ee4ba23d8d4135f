#include "caustics/rt/sbt.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "caustics/rt/rt_pipeline.h"
#include "caustics/vk/check.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/device.h"
#include "caustics/vk/transfer.h"

namespace caustics::rt {

namespace {

bool isPowerOfTwo(uint64_t v) {
  return v != 0 && (v & (v - 1)) == 0;
}
uint64_t alignUp(uint64_t v, uint64_t a) {
  return (v + a - 1) & ~(a - 1);
}

}  // namespace

const char* toString(SbtKind kind) {
  switch (kind) {
    case SbtKind::Raygen:
      return "raygen";
    case SbtKind::Miss:
      return "miss";
    case SbtKind::Hit:
      return "hit";
    case SbtKind::Callable:
      return "callable";
  }
  return "?";
}

SbtProperties sbtProperties(const vk::Device& device) {
  const vk::DeviceCapabilities& c = device.caps();
  return {c.shaderGroupHandleSize, c.shaderGroupHandleAlignment, c.shaderGroupBaseAlignment,
          c.maxShaderGroupStride};
}

SbtLayout computeSbtLayout(const SbtProperties& props, const std::array<uint32_t, 4>& counts,
                           const std::array<uint32_t, 4>& dataSizes) {
  if (props.handleSize == 0) throw std::invalid_argument("SBT: shaderGroupHandleSize is 0");
  if (!isPowerOfTwo(props.handleAlignment)) {
    throw std::invalid_argument("SBT: shaderGroupHandleAlignment " +
                                std::to_string(props.handleAlignment) + " is not a power of two");
  }
  if (!isPowerOfTwo(props.baseAlignment)) {
    throw std::invalid_argument("SBT: shaderGroupBaseAlignment " +
                                std::to_string(props.baseAlignment) + " is not a power of two");
  }
  if (counts[0] == 0) throw std::invalid_argument("SBT: at least one raygen record is needed");
  SbtLayout layout;
  uint64_t offset = 0;
  for (int k = 0; k < 4; ++k) {
    SbtRegionLayout& r = layout.regions[k];
    r.count = counts[k];
    if (counts[k] == 0) continue;  // {0, 0, 0}
    uint64_t stride = alignUp(uint64_t(props.handleSize) + dataSizes[k], props.handleAlignment);
    if (k == static_cast<int>(SbtKind::Raygen)) stride = alignUp(stride, props.baseAlignment);
    if (stride > props.maxStride) {
      throw std::invalid_argument(std::string("SBT: ") + toString(static_cast<SbtKind>(k)) +
                                  " record stride " + std::to_string(stride) + " (handle " +
                                  std::to_string(props.handleSize) + " + data " +
                                  std::to_string(dataSizes[k]) + ") exceeds maxShaderGroupStride " +
                                  std::to_string(props.maxStride));
    }
    offset = alignUp(offset, props.baseAlignment);
    r.offset = offset;
    r.stride = stride;
    r.size = stride * counts[k];
    offset += r.size;
  }
  layout.totalSize = alignUp(offset, props.baseAlignment);
  return layout;
}

SbtRecords SbtRecords::onePerGroup(const RtPipeline& pipeline) {
  SbtRecords r;
  for (uint32_t i = 0; i < pipeline.groupCount(SbtKind::Raygen); ++i)
    r.raygen.push_back({i, {}});
  for (uint32_t i = 0; i < pipeline.groupCount(SbtKind::Miss); ++i)
    r.miss.push_back({i, {}});
  for (uint32_t i = 0; i < pipeline.groupCount(SbtKind::Hit); ++i)
    r.hit.push_back({i, {}});
  for (uint32_t i = 0; i < pipeline.groupCount(SbtKind::Callable); ++i) {
    r.callable.push_back({i, {}});
  }
  return r;
}

ShaderBindingTable::ShaderBindingTable(vk::Device& device, const RtPipeline& pipeline,
                                       const SbtRecords& records, std::string name) {
  const std::vector<SbtRecord>* lists[4] = {&records.raygen, &records.miss, &records.hit,
                                            &records.callable};
  std::array<uint32_t, 4> counts{};
  std::array<uint32_t, 4> dataSizes{};
  for (int k = 0; k < 4; ++k) {
    counts[k] = static_cast<uint32_t>(lists[k]->size());
    dataSizes[k] = 0;
    for (const SbtRecord& rec : *lists[k]) {
      dataSizes[k] = std::max(dataSizes[k], static_cast<uint32_t>(rec.data.size()));
      if (rec.group >= pipeline.groupCount(static_cast<SbtKind>(k))) {
        vk::fail("SBT '" + name + "': a " + toString(static_cast<SbtKind>(k)) +
                 " record uses group " + std::to_string(rec.group) + " but pipeline '" +
                 pipeline.pipeline().name() + "' has " +
                 std::to_string(pipeline.groupCount(static_cast<SbtKind>(k))) + " such group(s)");
      }
    }
  }
  const SbtProperties& props = pipeline.sbtProperties();
  try {
    m_layout = computeSbtLayout(props, counts, dataSizes);
  } catch (const std::invalid_argument& e) {
    vk::fail("SBT '" + name + "': " + e.what());
  }

  std::vector<uint8_t> bytes(m_layout.totalSize, 0);
  for (int k = 0; k < 4; ++k) {
    const SbtRegionLayout& r = m_layout.regions[k];
    for (uint32_t i = 0; i < r.count; ++i) {
      const SbtRecord& rec = (*lists[k])[i];
      uint8_t* dst = bytes.data() + r.offset + i * r.stride;
      std::memcpy(dst, pipeline.handle(static_cast<SbtKind>(k), rec.group), props.handleSize);
      if (!rec.data.empty()) std::memcpy(dst + props.handleSize, rec.data.data(), rec.data.size());
    }
  }
  vk::BufferDesc desc;
  desc.size = m_layout.totalSize;
  desc.usage = VK_BUFFER_USAGE_SHADER_BINDING_TABLE_BIT_KHR;
  desc.memory = vk::MemoryUsage::GpuOnly;
  desc.minAlignment = props.baseAlignment;
  desc.name = std::move(name);
  m_buffer = vk::Buffer(device, desc);
  vk::uploadBuffer(device, m_buffer, std::as_bytes(std::span<const uint8_t>(bytes)));
}

VkStridedDeviceAddressRegionKHR ShaderBindingTable::region(SbtKind kind) const {
  const SbtRegionLayout& r = m_layout.region(kind);
  if (r.count == 0) return {0, 0, 0};
  return {m_buffer.address() + r.offset, r.stride, r.size};
}

VkStridedDeviceAddressRegionKHR ShaderBindingTable::raygen(uint32_t index) const {
  const SbtRegionLayout& r = m_layout.region(SbtKind::Raygen);
  if (index >= r.count) {
    vk::fail("SBT '" + m_buffer.name() + "': raygen record " + std::to_string(index) + " of " +
             std::to_string(r.count));
  }
  // The raygen region of one trace is one record: size == stride
  // (VUID-vkCmdTraceRaysKHR-size-04023).
  return {m_buffer.address() + r.offset + index * r.stride, r.stride, r.stride};
}

void ShaderBindingTable::cmdTraceRays(vk::CommandBuffer& cmd, uint32_t width, uint32_t height,
                                      uint32_t depth, uint32_t raygenIndex) {
  cmd.transition(m_buffer, vk::state::kShaderBindingTable);
  cmd.traceRays(raygen(raygenIndex), miss(), hit(), callable(), width, height, depth);
}

}  // namespace caustics::rt
