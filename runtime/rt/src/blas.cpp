#include "caustics/rt/blas.h"

#include <algorithm>
#include <string>

#include "caustics/vk/check.h"
#include "caustics/vk/device.h"

namespace caustics::rt {

namespace {

VkDeviceSize alignUp(VkDeviceSize v, VkDeviceSize a) {
  return (v + a - 1) / a * a;
}

uint32_t indexSize(VkIndexType type) {
  switch (type) {
    case VK_INDEX_TYPE_UINT16:
      return 2;
    case VK_INDEX_TYPE_UINT32:
      return 4;
    default:
      return 0;
  }
}

// Component size of the vertex formats acceleration structures accept in practice.
uint32_t vertexComponentSize(VkFormat format) {
  switch (format) {
    case VK_FORMAT_R32G32B32_SFLOAT:
    case VK_FORMAT_R32G32_SFLOAT:
      return 4;
    case VK_FORMAT_R16G16B16A16_SFLOAT:
    case VK_FORMAT_R16G16_SFLOAT:
    case VK_FORMAT_R16G16B16A16_SNORM:
      return 2;
    default:
      return 0;
  }
}

}  // namespace

struct BlasBuilder::Item {
  BlasDesc desc;
  std::vector<VkAccelerationStructureGeometryKHR> geometries;
  std::vector<VkAccelerationStructureBuildRangeInfoKHR> ranges;
  std::vector<uint32_t> primitiveCounts;
  VkAccelerationStructureBuildSizesInfoKHR sizes{};
  VkDeviceSize scratchOffset = 0;  // within the shared scratch buffer, for its batch
  vk::AccelerationStructure as;

  VkAccelerationStructureBuildGeometryInfoKHR buildInfo(BuildMode mode) const {
    auto info = vk::makeStruct<VkAccelerationStructureBuildGeometryInfoKHR>(
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_BUILD_GEOMETRY_INFO_KHR);
    info.type = VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR;
    info.flags = desc.flags;
    if (desc.allowCompaction)
      info.flags |= VK_BUILD_ACCELERATION_STRUCTURE_ALLOW_COMPACTION_BIT_KHR;
    if (desc.allowUpdate) info.flags |= VK_BUILD_ACCELERATION_STRUCTURE_ALLOW_UPDATE_BIT_KHR;
    info.mode = mode == BuildMode::Update ? VK_BUILD_ACCELERATION_STRUCTURE_MODE_UPDATE_KHR
                                          : VK_BUILD_ACCELERATION_STRUCTURE_MODE_BUILD_KHR;
    info.geometryCount = static_cast<uint32_t>(geometries.size());
    info.pGeometries = geometries.data();
    return info;
  }
};

BlasBuilder::BlasBuilder(vk::Device& device) : m_device(&device) {}
BlasBuilder::~BlasBuilder() = default;
BlasBuilder::BlasBuilder(BlasBuilder&&) noexcept = default;
BlasBuilder& BlasBuilder::operator=(BlasBuilder&&) noexcept = default;

uint32_t BlasBuilder::add(BlasDesc desc) {
  if (m_finalized) vk::fail("BlasBuilder::add('" + desc.name + "') after finalize()");
  const std::string who = "BLAS '" + desc.name + "'";
  if (desc.triangles.empty() == desc.aabbs.empty()) {
    vk::fail(who + ": needs either triangle geometries or AABB geometries (has " +
             std::to_string(desc.triangles.size()) + " triangle and " +
             std::to_string(desc.aabbs.size()) + " AABB geometries)");
  }
  const vk::DeviceCapabilities& caps = m_device->caps();
  auto item = std::make_unique<Item>();
  uint64_t primitives = 0;
  for (size_t g = 0; g < desc.triangles.size(); ++g) {
    const TriangleGeometry& t = desc.triangles[g];
    const std::string where = who + " triangle geometry " + std::to_string(g);
    const uint32_t component = vertexComponentSize(t.vertexFormat);
    if (component == 0)
      vk::fail(where + ": unsupported vertex format " + std::to_string(t.vertexFormat));
    if (t.vertexAddress == 0) vk::fail(where + ": no vertex buffer");
    // An indexed geometry with no index is an empty one (a package geometry with no triangle
    // left): built with primitiveCount 0, which the spec allows (no primitive, nothing to hit),
    // so the BLAS keeps its geometry numbering (gl_GeometryIndexEXT).
    const bool empty = t.indexAddress != 0 && t.indexCount == 0;
    if (!empty && t.vertexCount == 0) vk::fail(where + ": no vertices");
    if (t.vertexAddress % component != 0 || t.vertexStride % component != 0) {
      vk::fail(where + ": vertex address/stride must be multiples of " + std::to_string(component) +
               " (address " + std::to_string(t.vertexAddress) + ", stride " +
               std::to_string(t.vertexStride) + ")");
    }
    if (!empty && t.firstVertex >= t.vertexCount) {
      vk::fail(where + ": firstVertex " + std::to_string(t.firstVertex) +
               " is not below the vertex count " + std::to_string(t.vertexCount));
    }
    // Vertices the build sees once the address is moved to firstVertex (below).
    const uint32_t vertices = empty ? 1u : t.vertexCount - t.firstVertex;
    uint32_t triangles = 0;
    if (t.indexAddress) {
      const uint32_t isz = indexSize(t.indexType);
      if (isz == 0) vk::fail(where + ": unsupported index type " + std::to_string(t.indexType));
      if (t.indexCount % 3 != 0) {
        vk::fail(where + ": index count " + std::to_string(t.indexCount) +
                 " is not a multiple of 3");
      }
      if (t.indexAddress % isz != 0) {
        vk::fail(where + ": index address " + std::to_string(t.indexAddress) +
                 " is not aligned to the index size " + std::to_string(isz));
      }
      triangles = t.indexCount / 3;
    } else {
      if (vertices % 3 != 0) {
        vk::fail(where + ": non-indexed vertex count " + std::to_string(vertices) +
                 " (from firstVertex " + std::to_string(t.firstVertex) +
                 ") is not a multiple of 3");
      }
      triangles = vertices / 3;
    }
    if (t.transformAddress % 16 != 0) {
      vk::fail(where + ": transform address " + std::to_string(t.transformAddress) +
               " is not 16-byte aligned");
    }
    auto geometry = vk::makeStruct<VkAccelerationStructureGeometryKHR>(
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR);
    geometry.geometryType = VK_GEOMETRY_TYPE_TRIANGLES_KHR;
    geometry.flags = t.opaque ? VK_GEOMETRY_OPAQUE_BIT_KHR : 0;
    auto& tri = geometry.geometry.triangles;
    tri = vk::makeStruct<VkAccelerationStructureGeometryTrianglesDataKHR>(
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_TRIANGLES_DATA_KHR);
    tri.vertexFormat = t.vertexFormat;
    // firstVertex is applied here, not in the build range: the spec reads indexed vertex i at
    // vertexData + (firstVertex + i) * stride and non-indexed ones from vertexData + firstVertex *
    // stride, so moving the address by firstVertex * stride and passing firstVertex = 0 reads the
    // same bytes on a conforming driver, and is also right on lavapipe (Mesa 25.0), which ignores
    // the range's firstVertex for indexed triangles. The address stays aligned: the stride is a
    // multiple of the component size (checked above).
    tri.vertexData.deviceAddress =
        t.vertexAddress + (empty ? 0 : VkDeviceAddress(t.firstVertex) * t.vertexStride);
    tri.vertexStride = t.vertexStride;
    // maxVertex: the highest vertex index the build may read, relative to the moved address.
    tri.maxVertex = vertices - 1;
    tri.indexType = t.indexAddress ? t.indexType : VK_INDEX_TYPE_NONE_KHR;
    tri.indexData.deviceAddress = t.indexAddress;
    tri.transformData.deviceAddress = t.transformAddress;
    item->geometries.push_back(geometry);
    item->ranges.push_back({triangles, 0, 0, 0});  // firstVertex: folded into the address
    item->primitiveCounts.push_back(triangles);
    primitives += triangles;
  }
  for (size_t g = 0; g < desc.aabbs.size(); ++g) {
    const AabbGeometry& a = desc.aabbs[g];
    const std::string where = who + " AABB geometry " + std::to_string(g);
    if (a.address == 0 || a.count == 0) vk::fail(where + ": no AABBs");
    if (a.address % 8 != 0 || a.stride % 8 != 0 || a.stride < sizeof(VkAabbPositionsKHR)) {
      vk::fail(where +
               ": AABB address/stride must be multiples of 8 and the stride at least 24 "
               "(address " +
               std::to_string(a.address) + ", stride " + std::to_string(a.stride) + ")");
    }
    auto geometry = vk::makeStruct<VkAccelerationStructureGeometryKHR>(
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_KHR);
    geometry.geometryType = VK_GEOMETRY_TYPE_AABBS_KHR;
    geometry.flags =
        (a.opaque ? VK_GEOMETRY_OPAQUE_BIT_KHR : 0) |
        (a.noDuplicateAnyHit ? VK_GEOMETRY_NO_DUPLICATE_ANY_HIT_INVOCATION_BIT_KHR : 0);
    geometry.geometry.aabbs = vk::makeStruct<VkAccelerationStructureGeometryAabbsDataKHR>(
        VK_STRUCTURE_TYPE_ACCELERATION_STRUCTURE_GEOMETRY_AABBS_DATA_KHR);
    geometry.geometry.aabbs.data.deviceAddress = a.address;
    geometry.geometry.aabbs.stride = a.stride;
    item->geometries.push_back(geometry);
    item->ranges.push_back({a.count, 0, 0, 0});
    item->primitiveCounts.push_back(a.count);
    primitives += a.count;
  }
  if (item->geometries.size() > caps.maxGeometryCount) {
    vk::fail(who + ": " + std::to_string(item->geometries.size()) +
             " geometries exceed maxGeometryCount " + std::to_string(caps.maxGeometryCount));
  }
  if (primitives > caps.maxPrimitiveCount) {
    vk::fail(who + ": " + std::to_string(primitives) + " primitives exceed maxPrimitiveCount " +
             std::to_string(caps.maxPrimitiveCount));
  }
  item->desc = std::move(desc);
  m_items.push_back(std::move(item));
  return static_cast<uint32_t>(m_items.size() - 1);
}

void BlasBuilder::finalize(VkDeviceSize scratchBudget) {
  if (m_finalized) vk::fail("BlasBuilder::finalize() called twice");
  if (m_items.empty()) vk::fail("BlasBuilder::finalize(): no BLAS was added");
  const VkDeviceSize scratchAlign =
      std::max<VkDeviceSize>(1, m_device->caps().minAccelerationStructureScratchOffsetAlignment);
  // Sizes, then greedy batches in insertion order: a batch is closed when the next build's
  // scratch would exceed the budget (a build larger than the budget gets a batch of its own).
  VkDeviceSize batchBytes = 0;
  VkDeviceSize scratchSize = 0;
  for (uint32_t i = 0; i < m_items.size(); ++i) {
    Item& item = *m_items[i];
    const auto info = item.buildInfo(BuildMode::Build);
    item.sizes = vk::accelerationStructureBuildSizes(*m_device, info, item.primitiveCounts);
    item.as = vk::AccelerationStructure(*m_device, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR,
                                        item.sizes.accelerationStructureSize, item.desc.name);
    VkDeviceSize need = item.sizes.buildScratchSize;
    if (item.desc.allowUpdate) need = std::max(need, item.sizes.updateScratchSize);
    need = alignUp(std::max<VkDeviceSize>(need, 1), scratchAlign);
    if (m_batches.empty() || (batchBytes > 0 && batchBytes + need > scratchBudget)) {
      m_batches.emplace_back();
      batchBytes = 0;
    }
    item.scratchOffset = batchBytes;
    batchBytes += need;
    m_batches.back().push_back(i);
    scratchSize = std::max(scratchSize, batchBytes);
  }
  vk::BufferDesc desc;
  desc.size = scratchSize;
  desc.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  desc.memory = vk::MemoryUsage::GpuOnly;
  desc.minAlignment = scratchAlign;
  desc.name = "BLAS scratch";
  m_scratch = vk::Buffer(*m_device, desc);
  bool anyCompaction = false;
  for (const auto& item : m_items)
    anyCompaction = anyCompaction || item->desc.allowCompaction;
  if (anyCompaction) {
    m_compactionQueries =
        vk::QueryPool(*m_device, VK_QUERY_TYPE_ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR,
                      static_cast<uint32_t>(m_items.size()), "BLAS compacted sizes");
  }
  m_finalized = true;
}

void BlasBuilder::setPrimitiveCount(uint32_t index, uint32_t geometry, uint32_t count) {
  if (index >= m_items.size()) {
    vk::fail("BlasBuilder::setPrimitiveCount: BLAS " + std::to_string(index) + " of " +
             std::to_string(m_items.size()));
  }
  Item& item = *m_items[index];
  if (geometry >= item.ranges.size() || count > item.primitiveCounts[geometry]) {
    vk::fail("BLAS '" + item.desc.name + "': geometry " + std::to_string(geometry) + " of " +
             std::to_string(item.ranges.size()) + ", count " + std::to_string(count) +
             " (sized for " +
             std::to_string(geometry < item.primitiveCounts.size() ? item.primitiveCounts[geometry]
                                                                   : 0u) +
             ")");
  }
  item.ranges[geometry].primitiveCount = count;
}

void BlasBuilder::cmdBuild(vk::CommandBuffer& cmd, BuildMode mode) {
  if (!m_finalized) vk::fail("BlasBuilder::cmdBuild() before finalize()");
  if (m_compacted)
    vk::fail("BlasBuilder::cmdBuild() after compaction (compacted BLASes are final)");
  if (mode == BuildMode::Update) {
    if (!m_built) vk::fail("BlasBuilder::cmdBuild(Update) before a full build");
    for (const auto& item : m_items) {
      if (!item->desc.allowUpdate) {
        vk::fail("BLAS '" + item->desc.name + "': update requested but allowUpdate is false");
      }
    }
  }
  for (size_t b = 0; b < m_batches.size(); ++b) {
    if (b > 0) {
      // The next batch reuses the scratch memory: wait for the previous builds.
      cmd.memoryBarrier(vk::state::kAsBuildWrite, vk::state::kAsBuildWrite);
    }
    std::vector<VkAccelerationStructureBuildGeometryInfoKHR> infos;
    std::vector<const VkAccelerationStructureBuildRangeInfoKHR*> ranges;
    for (uint32_t i : m_batches[b]) {
      Item& item = *m_items[i];
      auto info = item.buildInfo(mode);
      info.dstAccelerationStructure = item.as.handle();
      info.srcAccelerationStructure = mode == BuildMode::Update ? item.as.handle() : VK_NULL_HANDLE;
      info.scratchData.deviceAddress = m_scratch.address() + item.scratchOffset;
      infos.push_back(info);
      ranges.push_back(item.ranges.data());
    }
    cmd.buildAccelerationStructures(infos, ranges);
  }
  if (m_compactionQueries.handle()) {
    cmd.memoryBarrier(vk::state::kAsBuildWrite, vk::state::kAsBuildWrite);
    std::vector<VkAccelerationStructureKHR> handles;
    for (const auto& item : m_items)
      handles.push_back(item->as.handle());
    cmd.resetQueries(m_compactionQueries, 0, m_compactionQueries.count());
    cmd.writeAccelerationStructureProperties(
        handles, VK_QUERY_TYPE_ACCELERATION_STRUCTURE_COMPACTED_SIZE_KHR, m_compactionQueries, 0);
  }
  // Results feed TLAS builds and traversal.
  cmd.memoryBarrier(
      vk::state::kAsBuildWrite,
      {VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR |
           VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
       VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR, VK_IMAGE_LAYOUT_UNDEFINED});
  m_built = true;
}

void BlasBuilder::cmdCompact(vk::CommandBuffer& cmd) {
  if (!m_built) vk::fail("BlasBuilder::cmdCompact() before cmdBuild()");
  if (m_compacted) vk::fail("BlasBuilder::cmdCompact() called twice");
  if (!m_compactionQueries.handle()) return;  // no BLAS allows compaction
  std::vector<uint64_t> sizes(m_items.size());
  if (!m_compactionQueries.results(0, static_cast<uint32_t>(m_items.size()), sizes, false)) {
    vk::fail(
        "BlasBuilder::cmdCompact(): the compacted sizes are not available yet; the commands "
        "recorded by cmdBuild() must have completed");
  }
  for (size_t i = 0; i < m_items.size(); ++i) {
    Item& item = *m_items[i];
    if (!item.desc.allowCompaction) continue;
    if (sizes[i] == 0 || sizes[i] > item.sizes.accelerationStructureSize) {
      vk::fail("BLAS '" + item.desc.name + "': driver reported compacted size " +
               std::to_string(sizes[i]) + " for a structure of " +
               std::to_string(item.sizes.accelerationStructureSize) + " bytes");
    }
    vk::AccelerationStructure compacted(*m_device, VK_ACCELERATION_STRUCTURE_TYPE_BOTTOM_LEVEL_KHR,
                                        sizes[i], item.desc.name);
    cmd.copyAccelerationStructure(item.as.handle(), compacted.handle(),
                                  VK_COPY_ACCELERATION_STRUCTURE_MODE_COMPACT_KHR);
    m_retired.push_back(std::move(item.as));
    item.as = std::move(compacted);
  }
  cmd.memoryBarrier(
      vk::state::kAsBuildWrite,
      {VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR |
           VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
       VK_ACCESS_2_ACCELERATION_STRUCTURE_READ_BIT_KHR, VK_IMAGE_LAYOUT_UNDEFINED});
  m_compacted = true;
}

void BlasBuilder::releaseRetired() {
  m_retired.clear();
}

uint32_t BlasBuilder::count() const {
  return static_cast<uint32_t>(m_items.size());
}

const vk::AccelerationStructure& BlasBuilder::blas(uint32_t index) const {
  if (index >= m_items.size()) {
    vk::fail("BlasBuilder: BLAS " + std::to_string(index) + " of " +
             std::to_string(m_items.size()));
  }
  if (!m_items[index]->as)
    vk::fail("BlasBuilder: BLAS " + std::to_string(index) + " not finalized");
  return m_items[index]->as;
}

std::vector<VkDeviceAddress> BlasBuilder::addresses() const {
  std::vector<VkDeviceAddress> out;
  for (uint32_t i = 0; i < count(); ++i)
    out.push_back(blas(i).address());
  return out;
}

BlasStats BlasBuilder::stats() const {
  BlasStats s;
  s.scratchBytes = m_scratch.size();
  s.batches = static_cast<uint32_t>(m_batches.size());
  for (const auto& item : m_items) {
    s.structureBytes += item->as.size();
    s.uncompactedBytes += item->sizes.accelerationStructureSize;
    for (uint32_t c : item->primitiveCounts)
      s.primitives += c;
  }
  return s;
}

std::vector<vk::AccelerationStructure> BlasBuilder::take() {
  std::vector<vk::AccelerationStructure> out;
  for (auto& item : m_items)
    out.push_back(std::move(item->as));
  m_items.clear();
  m_finalized = m_built = false;
  return out;
}

std::vector<vk::AccelerationStructure> buildBlases(vk::Device& device,
                                                   std::vector<BlasDesc> descs) {
  BlasBuilder builder(device);
  bool compaction = false;
  for (auto& d : descs) {
    compaction = compaction || d.allowCompaction;
    builder.add(std::move(d));
  }
  builder.finalize();
  device.submitOnce([&](vk::CommandBuffer& cmd) { builder.cmdBuild(cmd); }, "BLAS build");
  if (compaction) {
    device.submitOnce([&](vk::CommandBuffer& cmd) { builder.cmdCompact(cmd); }, "BLAS compaction");
    builder.releaseRetired();
  }
  return builder.take();
}

}  // namespace caustics::rt
