// Bottom-level acceleration structures from triangle meshes or procedural AABBs.
//
// Phased, so a frame can rebuild without reallocating (the photon-sphere BLASes of the caustic
// pass are rebuilt every frame from GPU-written AABBs):
//   BlasBuilder b(device);
//   uint32_t quad = b.add(desc);      // 1. describe geometry (device addresses, counts, flags)
//   b.finalize();                     // 2. size queries; AS buffers and one shared scratch buffer
//   b.cmdBuild(cmd);                  // 3. record the builds (repeatable; Update mode refits)
//   ...submit, wait...
//   b.cmdCompact(cmd2);               // 4. optional: compacted copies of allowCompaction BLASes
//   ...submit, wait...; b.releaseRetired();
//
// Inputs must be visible to the build: transition the vertex/index/AABB buffers to
// vk::state::kAsBuildInput before cmdBuild. cmdBuild ends with a barrier that makes the results
// visible to TLAS builds and to ray-tracing shaders.
//
// Primitive order matters on lavapipe: its BVH builder splits in input order without a spatial
// sort, so feed primitives in spatial (Morton) order (rt/morton.h); GPU drivers sort themselves.
// Inactive AABB slots (a fixed-capacity photon-sphere BLAS) set min.x = NaN: the spec makes such
// primitives inactive, so they are never reported.
#pragma once

#include <vulkan/vulkan.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "caustics/vk/acceleration_structure.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/resources.h"

namespace caustics::vk {
class Device;
}

namespace caustics::rt {

struct TriangleGeometry {
  VkDeviceAddress vertexAddress = 0;
  VkDeviceSize vertexStride = 3 * sizeof(float);
  // Vertices readable from vertexAddress: every firstVertex + index is below it (maxVertex + 1).
  uint32_t vertexCount = 0;
  VkFormat vertexFormat = VK_FORMAT_R32G32B32_SFLOAT;
  VkDeviceAddress indexAddress = 0;  // 0: non-indexed, vertexCount / 3 triangles
  uint32_t indexCount = 0;           // a multiple of 3; 0 (indexed): an empty geometry
  VkIndexType indexType = VK_INDEX_TYPE_UINT32;
  // Added to every index (or the first vertex of non-indexed triangles). The builder folds it into
  // the vertex address and builds with a range firstVertex of 0 (lavapipe ignores the range's).
  uint32_t firstVertex = 0;
  VkDeviceAddress transformAddress = 0;  // optional VkTransformMatrixKHR (16-byte aligned)
  bool opaque = true;                    // no any-hit shader invocations
};

struct AabbGeometry {
  VkDeviceAddress address = 0;  // VkAabbPositionsKHR array, 8-byte aligned
  uint32_t count = 0;
  VkDeviceSize stride = sizeof(VkAabbPositionsKHR);
  bool opaque = true;
  bool noDuplicateAnyHit = false;  // any-hit at most once per primitive (photon-sphere deposits)
};

struct BlasDesc {
  std::string name;
  // A BLAS holds triangles or AABBs, never both (a Vulkan rule).
  std::vector<TriangleGeometry> triangles;
  std::vector<AabbGeometry> aabbs;
  VkBuildAccelerationStructureFlagsKHR flags =
      VK_BUILD_ACCELERATION_STRUCTURE_PREFER_FAST_TRACE_BIT_KHR;
  bool allowCompaction = false;
  bool allowUpdate = false;  // refit with cmdBuild(cmd, BuildMode::Update)
};

enum class BuildMode { Build, Update };

struct BlasStats {
  VkDeviceSize structureBytes = 0;  // after compaction when it ran
  VkDeviceSize uncompactedBytes = 0;
  VkDeviceSize scratchBytes = 0;  // the shared scratch buffer
  uint32_t batches = 0;           // build calls separated by scratch barriers
  uint64_t primitives = 0;
};

class BlasBuilder {
 public:
  explicit BlasBuilder(vk::Device& device);
  ~BlasBuilder();
  BlasBuilder(BlasBuilder&&) noexcept;
  BlasBuilder& operator=(BlasBuilder&&) noexcept;

  // Phase 1. Validates the description (counts, alignment, limits); returns the BLAS index.
  uint32_t add(BlasDesc desc);
  // Phase 2. Builds that together need more scratch than `scratchBudget` run in batches that share
  // one scratch buffer (a barrier between batches).
  void finalize(VkDeviceSize scratchBudget = VkDeviceSize(256) << 20);
  // Phase 3.
  void cmdBuild(vk::CommandBuffer& cmd, BuildMode mode = BuildMode::Build);
  // Between builds: the primitive count of geometry `geometry` of BLAS `index` for the next
  // cmdBuild, at most the count it was described (and sized) with; 0 builds it empty. The photon
  // spheres build each object's exact count from its capacity-sized AABB slice.
  void setPrimitiveCount(uint32_t index, uint32_t geometry, uint32_t count);
  // Phase 4 (optional): after cmdBuild's commands completed. Creates compacted copies of the BLASes
  // that allow compaction and records the copies; the originals stay alive until releaseRetired().
  void cmdCompact(vk::CommandBuffer& cmd);
  void releaseRetired();

  uint32_t count() const;
  const vk::AccelerationStructure& blas(uint32_t index) const;
  VkDeviceAddress address(uint32_t index) const { return blas(index).address(); }
  // Device addresses of every BLAS, by index (what TlasBuilder::setInstances takes).
  std::vector<VkDeviceAddress> addresses() const;
  BlasStats stats() const;

  // Moves the acceleration structures out (the builder can no longer build).
  std::vector<vk::AccelerationStructure> take();

 private:
  struct Item;
  vk::Device* m_device;
  std::vector<std::unique_ptr<Item>> m_items;
  std::vector<std::vector<uint32_t>> m_batches;  // item indices
  vk::Buffer m_scratch;
  vk::QueryPool m_compactionQueries;
  std::vector<vk::AccelerationStructure> m_retired;
  bool m_finalized = false;
  bool m_built = false;
  bool m_compacted = false;
};

// Builds, waits, compacts (when any desc allows it) and waits again; returns the BLASes in order.
std::vector<vk::AccelerationStructure> buildBlases(vk::Device& device, std::vector<BlasDesc> descs);

}  // namespace caustics::rt
