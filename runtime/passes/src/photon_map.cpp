// Mixed caustics: photon_map, the host step and photon_spheres (photon_passes.h; docs/runtime.md,
// "Mixed caustics").
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "caustics/passes/photon_passes.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/transfer.h"

namespace caustics::passes {

namespace {

constexpr VkShaderStageFlags kPhotonStages =
    VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR |
    VK_SHADER_STAGE_MISS_BIT_KHR | VK_SHADER_STAGE_INTERSECTION_BIT_KHR |
    VK_SHADER_STAGE_ANY_HIT_BIT_KHR | VK_SHADER_STAGE_COMPUTE_BIT;

vk::DescriptorBinding binding(uint32_t b, VkDescriptorType type, const char* name,
                              bool partiallyBound = false) {
  return {b, type, 1, kPhotonStages, partiallyBound, false, name};
}

vk::Buffer makeBuffer(vk::Device& device, VkDeviceSize size, VkBufferUsageFlags usage,
                      vk::MemoryUsage memory, const std::string& name) {
  vk::BufferDesc d;
  d.size = std::max<VkDeviceSize>(size, 16);
  d.usage = usage;
  d.memory = memory;
  d.name = name;
  return vk::Buffer(device, d);
}

constexpr VkBufferUsageFlags kStorage =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

// The G-buffer images photon_map's camera paths start from (photon_set.glsl PHOTON_SET_GBUFFER).
const char* const kGbufferImages[] = {res::kPosition, res::kNormal, res::kMaterial, res::kAlbedo,
                                      res::kCoat};

}  // namespace

vk::DescriptorSetLayout makePhotonSetLayout(const vk::Device& device) {
  constexpr VkDescriptorType kBuf = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  constexpr VkDescriptorType kImg = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  return vk::DescriptorSetLayout(
      device,
      {binding(shader::kPhotonBindingTlas, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR,
               "photon tlas", true),  // absent until a frame has records
       binding(shader::kPhotonBindingRecords, kBuf, "photon records"),
       binding(shader::kPhotonBindingCounters, kBuf, "photon counters"),
       binding(shader::kPhotonBindingSlots, kBuf, "photon slots"),
       binding(shader::kPhotonBindingAabbs, kBuf, "photon aabbs"),
       binding(shader::kPhotonBindingSlices, kBuf, "photon slices"),
       binding(shader::kPhotonBindingFrame, kBuf, "photon frame"),
       binding(shader::kPhotonBindingMixed, kBuf, "caustics mixed"),
       // Camera and G-buffer: photon_map only (absent in graphs without a full G-buffer).
       binding(shader::kPhotonBindingCamera, kBuf, "camera", true),
       binding(shader::kPhotonBindingPosition, kImg, "gbuffer position", true),
       binding(shader::kPhotonBindingNormal, kImg, "gbuffer normal", true),
       binding(shader::kPhotonBindingMaterial, kImg, "gbuffer material", true),
       binding(shader::kPhotonBindingAlbedo, kImg, "gbuffer albedo", true),
       binding(shader::kPhotonBindingCoat, kImg, "gbuffer coat", true),
       binding(shader::kPhotonBindingStats, kBuf, "photon stats"),
       // Same traversal (absent / placeholder-sized unless FrameSettings::photonTest selects it).
       binding(shader::kPhotonBindingSceneTlas, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR,
               "photon scene tlas", true),
       binding(shader::kPhotonBindingCandidates, kBuf, "photon candidates"),
       binding(shader::kPhotonBindingKeys, kBuf, "photon keys")},
      "photon spheres");
}

float photonPixelSpread(float tanHalfFovY, uint32_t height) {
  return 2.0f * tanHalfFovY / float(std::max<uint32_t>(height, 1));
}

float referencePhotonRadiusFactor(uint32_t frame, float alpha) {
  return static_cast<float>(std::pow(double(frame) + 1.0, (double(alpha) - 1.0) / 2.0));
}

bool PhotonSliceLayout::grow(const std::vector<uint32_t>& counts) {
  bool changed = capacities.size() != counts.size();
  capacities.resize(counts.size(), 0);
  for (size_t o = 0; o < counts.size(); ++o) {
    if (counts[o] <= capacities[o]) continue;
    capacities[o] = std::max(kMinCapacity, std::bit_ceil(counts[o]));
    changed = true;
  }
  if (!changed) return false;
  offsets.assign(counts.size(), 0);
  uint64_t total = 0;
  for (size_t o = 0; o < counts.size(); ++o) {
    offsets[o] = static_cast<uint32_t>(total);
    total += capacities[o];
  }
  if (total >= (uint64_t(1) << 24)) {
    // The slice offset is the TLAS instance's 24-bit custom index.
    throw std::runtime_error("photon spheres: " + std::to_string(total) +
                             " AABB slots exceed the 2^24 an instance custom index addresses");
  }
  totalSlots = static_cast<uint32_t>(total);
  return true;
}

void PhotonState::setScene(scene::GpuScene& scene, FrameResources& resources,
                           const FrameSettings& settings) {
  m_scene = &scene;
  m_device = &scene.device();
  m_settings = settings;
  m_needed = m_caustics->needed();
  m_ranMap = false;
  m_built = false;
  m_recordCount = m_requested = m_specularPixels = m_builtObjects = 0;
  if (!(settings.photonRadiusScale > 0.0f) || settings.photonRadiusScale > 100.0f) {
    throw std::invalid_argument("photon spheres: radius scale " +
                                std::to_string(settings.photonRadiusScale) +
                                " is outside (0, 100]");
  }
  if (!m_needed) return;
  vk::Device& device = *m_device;
  m_objects = std::max<uint32_t>(1, static_cast<uint32_t>(scene.package().instances.size()));
  // One record per pixel: a camera path records at every diffuse/mixed hit, but only mixed hits
  // continue, so almost every path writes at most one; overflow is counted (photon_requested).
  m_capacity = settings.width * settings.height;
  m_records = makeBuffer(device, VkDeviceSize(m_capacity) * sizeof(shader::PhotonRecord), kStorage,
                         vk::MemoryUsage::GpuOnly, kPhotonRecords);
  m_counters = makeBuffer(device, sizeof(shader::PhotonCounters) + 4 * VkDeviceSize(m_objects),
                          kStorage, vk::MemoryUsage::Readback, kPhotonCounters);
  // Written by caustic_trace's any-hit shaders: read back with a staging copy (vk::readBuffer).
  m_stats =
      makeBuffer(device, sizeof(shader::PhotonStats), kStorage | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                 vk::MemoryUsage::GpuOnly, kPhotonStats);
  // Offsets, then capacities (photon_sort.comp's bitonic steps).
  m_slices = makeBuffer(device, 8 * VkDeviceSize(m_objects), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                        vk::MemoryUsage::Dynamic, "photon slices");
  // Same traversal: kPhotonMaxCandidates (slot, t) per caustic_trace launch index, reused by
  // every texture array's dispatch (caustic_trace orders them with a barrier).
  m_sameTraversal = settings.photonTest == PhotonTest::SameTraversal;
  VkDeviceSize launches = 1;
  if (m_sameTraversal) {
    for (const CausticState::MapArray& a : m_caustics->arrays()) {
      launches = std::max<VkDeviceSize>(
          launches, VkDeviceSize(a.resolution) * a.resolution * std::max<uint32_t>(a.layers, 1));
    }
  }
  m_candidates =
      makeBuffer(device, launches * shader::kPhotonMaxCandidates * 8,
                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUsage::GpuOnly, "photon candidates");
  m_frame = makeBuffer(device, sizeof(shader::PhotonFrame), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                       vk::MemoryUsage::Dynamic, "photon frame");
  m_layout = PhotonSliceLayout{};
  m_blases.reset();
  m_tlas.reset();
  m_sceneTlas.reset();
  m_blasObjects.clear();
  createStructures();  // placeholder slot buffers so every binding is valid
  writeFrame(0);

  const std::filesystem::path dir =
      (m_caustics->options().spirvDir.empty() ? defaultSpirvDir()
                                              : m_caustics->options().spirvDir) /
      "passes";
  const auto gen = vk::ShaderModule::fromFile(device, dir / "photon_map.rgen.spv");
  const auto miss = vk::ShaderModule::fromFile(device, dir / "photon_map.rmiss.spv");
  const auto chit = vk::ShaderModule::fromFile(device, dir / "photon_map.rchit.spv");
  // MASK / BLEND geometries (non-opaque) run the alpha test (common/alpha_test.glsl).
  const auto alphaTest = vk::ShaderModule::fromFile(device, dir / "caustic_alpha_test.rahit.spv");
  rt::RtPipelineBuilder b;
  b.addRaygen(gen);
  b.addMiss(miss);
  b.addTriangleHitGroup(&chit, &alphaTest);
  b.setMaxRecursionDepth(1);
  m_mapPipeline = b.build(device, m_caustics->layout(), "photon_map");
  m_mapSbt = rt::ShaderBindingTable(device, m_mapPipeline,
                                    rt::SbtRecords::onePerGroup(m_mapPipeline), "photon_map");
  const auto sort = vk::ShaderModule::fromFile(device, dir / "photon_sort.comp.spv");
  {
    const VkDescriptorSetLayout setHandles[] = {m_caustics->setLayout().handle(),
                                                m_caustics->photonSetLayout().handle()};
    const VkPushConstantRange range{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(shader::PhotonSortPush)};
    m_sortLayout = vk::PipelineLayout(device, setHandles, std::span(&range, 1), "photon_sort");
  }
  m_sortPipeline = vk::createComputePipeline(device, m_sortLayout, sort, "photon_sort");

  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {
      {&m_caustics->photonSetLayout(), 1}};
  m_pool = vk::DescriptorPool(device, sets, "photon spheres");
  m_set = m_pool.allocate(m_caustics->photonSetLayout(), 0, "photon spheres");
  m_caustics->photonSet = m_set;
  // Without the full G-buffer (e.g. the caustic test harness) nothing can start camera paths:
  // the set stays valid for caustic_trace, photon_map never runs.
  m_hasGbuffer = resources.has(res::kCamera);
  for (const char* image : kGbufferImages)
    m_hasGbuffer = m_hasGbuffer && resources.has(image);
  m_camera = m_hasGbuffer ? &resources.buffer(res::kCamera) : nullptr;
  m_position = m_hasGbuffer ? &resources.image(res::kPosition) : nullptr;
  m_normal = m_hasGbuffer ? &resources.image(res::kNormal) : nullptr;
  m_material = m_hasGbuffer ? &resources.image(res::kMaterial) : nullptr;
  m_albedo = m_hasGbuffer ? &resources.image(res::kAlbedo) : nullptr;
  m_coat = m_hasGbuffer ? &resources.image(res::kCoat) : nullptr;
  writeSet();
  resources.set(kPhotonRecords, m_records);
  resources.set(kPhotonCounters, m_counters);
  resources.set(kPhotonSlots, m_slots);
  resources.set(kPhotonAabbs, m_aabbs);
  resources.set(kPhotonStats, m_stats);
}

void PhotonState::writeSet() {
  vk::DescriptorWriter w(m_caustics->photonSetLayout());
  if (m_tlas) w.accelerationStructure(shader::kPhotonBindingTlas, m_tlas->tlas());
  if (m_sceneTlas) w.accelerationStructure(shader::kPhotonBindingSceneTlas, m_sceneTlas->tlas());
  w.buffer(shader::kPhotonBindingRecords, m_records)
      .buffer(shader::kPhotonBindingCounters, m_counters)
      .buffer(shader::kPhotonBindingSlots, m_slots)
      .buffer(shader::kPhotonBindingAabbs, m_aabbs)
      .buffer(shader::kPhotonBindingSlices, m_slices)
      .buffer(shader::kPhotonBindingFrame, m_frame)
      .buffer(shader::kPhotonBindingMixed, m_caustics->mixed())
      .buffer(shader::kPhotonBindingStats, m_stats)
      .buffer(shader::kPhotonBindingCandidates, m_candidates)
      .buffer(shader::kPhotonBindingKeys, m_keys);
  if (m_hasGbuffer) {
    w.buffer(shader::kPhotonBindingCamera, *m_camera)
        .image(shader::kPhotonBindingPosition, *m_position, VK_IMAGE_LAYOUT_GENERAL)
        .image(shader::kPhotonBindingNormal, *m_normal, VK_IMAGE_LAYOUT_GENERAL)
        .image(shader::kPhotonBindingMaterial, *m_material, VK_IMAGE_LAYOUT_GENERAL)
        .image(shader::kPhotonBindingAlbedo, *m_albedo, VK_IMAGE_LAYOUT_GENERAL)
        .image(shader::kPhotonBindingCoat, *m_coat, VK_IMAGE_LAYOUT_GENERAL);
  }
  w.update(*m_device, m_set);
}

void PhotonState::createStructures() {
  vk::Device& device = *m_device;
  const uint32_t slots = std::max<uint32_t>(m_layout.totalSlots, PhotonSliceLayout::kMinCapacity);
  m_slots =
      makeBuffer(device, 4 * VkDeviceSize(slots), kStorage, vk::MemoryUsage::GpuOnly, kPhotonSlots);
  m_aabbs = makeBuffer(device, sizeof(VkAabbPositionsKHR) * VkDeviceSize(slots),
                       kStorage | VK_BUFFER_USAGE_SHADER_DEVICE_ADDRESS_BIT |
                           VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR,
                       vk::MemoryUsage::GpuOnly, kPhotonAabbs);
  m_keys = makeBuffer(device, 4 * VkDeviceSize(slots), kStorage, vk::MemoryUsage::GpuOnly,
                      "photon keys");
  m_blases.reset();
  m_tlas.reset();
  m_sceneTlas.reset();
  m_blasObjects.clear();
  if (m_layout.totalSlots == 0) return;
  // One BLAS of procedural AABBs per object (the paper's grouping), sized for the object's slice
  // and built each frame with the frame's count (setPrimitiveCount), so a slice serves every count
  // up to its capacity without re-creating the structures.
  m_blases.emplace(device);
  for (uint32_t o = 0; o < m_layout.capacities.size(); ++o) {
    if (m_layout.capacities[o] == 0) continue;
    rt::BlasDesc d;
    d.name = "photon spheres " + std::to_string(o);
    rt::AabbGeometry a;
    a.address = m_aabbs.address() + sizeof(VkAabbPositionsKHR) * VkDeviceSize(m_layout.offsets[o]);
    a.count = m_layout.capacities[o];
    a.opaque = false;            // the any-hit shader deposits
    a.noDuplicateAnyHit = true;  // ... once per sphere
    d.aabbs.push_back(a);
    m_blases->add(std::move(d));
    m_blasObjects.push_back(o);
  }
  m_blases->finalize();
  // The TLAS: one instance per object BLAS; the records are in world space, so the 3x4 transform
  // is the identity; the custom index is the object's first slot.
  m_tlas.emplace(device, "photon spheres");
  for (uint32_t i = 0; i < m_blasObjects.size(); ++i) {
    m_tlas->addInstance(rt::makeInstance(glm::mat4(1.0f), m_blases->address(i),
                                         m_layout.offsets[m_blasObjects[i]], 0xFF, 0));
  }
  m_tlas->finalize();
  if (!m_sameTraversal) return;
  // Same traversal: the scene's instances as GpuScene builds them (custom index = instance, SBT
  // offset 0: caustic.rchit, the package's masks) plus the sphere BLASes (mask bit 7, SBT offset
  // kPhotonHitGroupCollect).
  const formats::Package& pkg = m_scene->package();
  std::vector<VkDeviceAddress> meshes(pkg.meshes.size());
  for (uint32_t m = 0; m < meshes.size(); ++m)
    meshes[m] = m_scene->blas(m).address();
  std::vector<formats::AsInstanceRecord> records = pkg.asInstances;
  for (size_t i = 0; i < records.size(); ++i) {
    records[i].instanceCustomIndex = static_cast<uint32_t>(i);
    records[i].instanceShaderBindingTableRecordOffset = 0;
  }
  m_sceneTlas.emplace(device, "photon scene + spheres");
  m_sceneTlas->setInstances(records, meshes);
  for (uint32_t i = 0; i < m_blasObjects.size(); ++i) {
    m_sceneTlas->addInstance(rt::makeInstance(
        glm::mat4(1.0f), m_blases->address(i), m_layout.offsets[m_blasObjects[i]],
        static_cast<uint8_t>(shader::kPhotonSphereMask), shader::kPhotonHitGroupCollect));
  }
  m_sceneTlas->finalize();
}

void PhotonState::writeFrame(uint32_t sphereCount) {
  shader::PhotonFrame f{};
  f.sphereCount = sphereCount;
  f.objects = m_objects;
  f.width = m_settings.width;
  f.capacity = m_capacity;
  f.pixelSpread = m_pixelSpread;
  // Reference mode: the progressive radius of frame i (referencePhotonRadiusFactor).
  f.radiusScale = m_settings.photonRadiusScale *
                  (m_settings.reference ? referencePhotonRadiusFactor(m_settings.frame) : 1.0f);
  f.photonTest =
      m_sameTraversal ? shader::kPhotonTestSameTraversal : shader::kPhotonTestSecondTrace;
  m_frame.write(&f, sizeof(f));
}

void PhotonState::cmdMap(FrameContext& ctx) {
  if ((ctx.settings.photonTest == PhotonTest::SameTraversal) != m_sameTraversal) {
    throw std::runtime_error(
        "photon spheres: FrameSettings::photonTest changed after setScene (the candidate buffer "
        "and the scene+spheres TLAS are made there); call FrameGraph::setScene again");
  }
  m_settings = ctx.settings;
  m_pixelSpread = photonPixelSpread(ctx.camera.tanHalfFovY, ctx.settings.height);
  writeFrame(0);  // no spheres until the host step found records
  m_ranMap = true;
  m_built = false;
  vk::CommandBuffer& cmd = ctx.cmd;
  for (vk::Buffer* b : {&m_counters, &m_stats, &m_caustics->mixed()}) {
    cmd.transition(*b, vk::state::kTransferDst);
    cmd.fillBuffer(*b, 0);
    cmd.transition(*b, vk::state::kRayTracingReadWrite);
  }
  CausticState::MapArray& a = m_caustics->arrays().front();
  cmd.bindPipeline(m_mapPipeline.pipeline());
  cmd.bindDescriptorSet(m_mapPipeline.pipeline(), 0, a.set);
  cmd.bindDescriptorSet(m_mapPipeline.pipeline(), shader::kPhotonSet, m_set);
  cmd.pushConstants(m_caustics->layout(), CausticState::kStages, m_caustics->push(a, ctx.settings));
  m_mapSbt.cmdTraceRays(cmd, ctx.settings.width, ctx.settings.height, 1);
  cmd.transition(m_counters, vk::state::kHostRead);
}

void PhotonState::readCounts() {
  std::vector<uint32_t> words(4 + m_objects);
  m_counters.read(words.data(), words.size() * 4);
  m_recordCount = std::min(words[0], m_capacity);
  m_requested = words[1];
  m_specularPixels = words[2];
  m_counts.assign(words.begin() + 4, words.end());
  if (m_recordCount == 0) {
    writeFrame(0);  // empty map: nothing to build, nothing to test
    return;
  }
  if (m_layout.grow(m_counts)) {
    // The first command buffer completed and the next is not recorded yet: the set may change.
    createStructures();
    writeSet();
  }
  std::vector<uint32_t> slices = m_layout.offsets;
  slices.insert(slices.end(), m_layout.capacities.begin(), m_layout.capacities.end());
  m_slices.write(slices.data(), slices.size() * 4);
  writeFrame(m_recordCount);
}

void PhotonState::cmdBuildSpheres(FrameContext& ctx) {
  vk::CommandBuffer& cmd = ctx.cmd;
  // The per-object counts become the scatter's cursors.
  cmd.transition(m_counters, vk::state::kTransferDst);
  cmd.fillBuffer(m_counters, 0, sizeof(shader::PhotonCounters), 4 * VkDeviceSize(m_objects));
  cmd.transition(m_counters, vk::state::kComputeReadWrite);
  cmd.transition(m_aabbs, vk::state::kComputeReadWrite);
  cmd.transition(m_slots, vk::state::kComputeReadWrite);
  cmd.transition(m_records, vk::state::kComputeRead);
  // Unused slots sort last (keys of valid records have 30 bits).
  cmd.transition(m_keys, vk::state::kTransferDst);
  cmd.fillBuffer(m_keys, 0xFFFFFFFFu);
  cmd.transition(m_keys, vk::state::kComputeReadWrite);
  cmd.bindPipeline(m_sortPipeline);
  cmd.bindDescriptorSet(m_sortPipeline, shader::kPhotonSet, m_set);
  shader::PhotonSortPush push{};
  const glm::vec3 lo = m_scene->boundsMin(), hi = m_scene->boundsMax();
  const glm::vec3 extent = glm::max(hi - lo, glm::vec3(1e-6f));
  push.boundsMin = glm::vec4(lo, 0.0f);
  push.boundsScale = glm::vec4(1023.0f / extent, 0.0f);
  push.mode = shader::kPhotonSortScatter;
  cmd.pushConstants(m_sortLayout, VK_SHADER_STAGE_COMPUTE_BIT, push);
  cmd.dispatch((m_recordCount + 63) / 64);
  m_sortSteps = 0;
  // PhotonSort::Auto: only where the BVH builder takes its primitives in input order (lavapipe,
  // a CPU device); GPU drivers order them themselves (FrameSettings::photonSort).
  const bool sort = m_settings.photonSort == PhotonSort::On ||
                    (m_settings.photonSort == PhotonSort::Auto &&
                     m_device->caps().type == VK_PHYSICAL_DEVICE_TYPE_CPU);
  if (sort) {
    // Bitonic sort of every slice at once (y = object); a slice of capacity c takes part in the
    // steps with k <= c, exactly its own sort's steps, so every slice with records is sorted
    // completely. The steps with j < 128 run in shared memory (kPhotonSortLocal): one dispatch
    // per merge stage instead of up to 7.
    uint32_t maxCapacity = 0;
    for (uint32_t o = 0; o < m_counts.size(); ++o) {
      if (m_counts[o] > 0) maxCapacity = std::max(maxCapacity, m_layout.capacities[o]);
    }
    const uint32_t blocks = std::max<uint32_t>(1, maxCapacity / 128);
    const auto step = [&](uint32_t mode, uint32_t k, uint32_t j, uint32_t groups) {
      cmd.memoryBarrier(vk::state::kComputeReadWrite, vk::state::kComputeReadWrite);
      push.mode = mode;
      push.k = k;
      push.j = j;
      cmd.pushConstants(m_sortLayout, VK_SHADER_STAGE_COMPUTE_BIT, push);
      cmd.dispatch(groups, m_objects);
      ++m_sortSteps;
    };
    if (maxCapacity > 1) step(shader::kPhotonSortLocal, 0, 0, blocks);
    for (uint32_t k = 256; k <= maxCapacity; k *= 2) {
      for (uint32_t j = k / 2; j >= 128; j /= 2)
        step(shader::kPhotonSortStep, k, j, (maxCapacity / 2 + 63) / 64);
      step(shader::kPhotonSortLocal, k, 0, blocks);
    }
    if (m_sortSteps > 0) {
      cmd.memoryBarrier(vk::state::kComputeReadWrite, vk::state::kComputeReadWrite);
      push.mode = shader::kPhotonSortAabbs;
      push.slots = m_layout.totalSlots;
      cmd.pushConstants(m_sortLayout, VK_SHADER_STAGE_COMPUTE_BIT, push);
      cmd.dispatch((m_layout.totalSlots + 63) / 64);
    }
  }
  cmd.transition(m_aabbs, vk::state::kAsBuildInput);
  cmd.transition(m_slots, vk::state::kRayTracingRead);
  cmd.transition(m_records, vk::state::kRayTracingRead);
  // Each object's BLAS builds exactly its count of its slice (0: empty). Not NaN-inactive tails:
  // lavapipe's BVH builder lets a NaN AABB poison its nodes' bounds (no sphere was ever hit).
  for (uint32_t i = 0; i < m_blasObjects.size(); ++i) {
    m_blases->setPrimitiveCount(i, 0, m_counts.at(m_blasObjects[i]));
  }
  m_blases->cmdBuild(cmd);
  m_tlas->cmdBuild(cmd);
  if (m_sceneTlas) m_sceneTlas->cmdBuild(cmd);
  cmd.memoryBarrier(vk::state::kAsBuildWrite, vk::state::kAsTrace);
  m_built = true;
  m_builtObjects = static_cast<uint32_t>(m_blasObjects.size());
}

std::map<std::string, double> PhotonState::stats() const {
  std::map<std::string, double> out;
  shader::PhotonStats s{};
  if (m_ranMap && m_needed) {
    const std::vector<std::byte> bytes = vk::readBuffer(*m_device, m_stats);
    std::memcpy(&s, bytes.data(), sizeof(s));
  }
  const bool ran = m_ranMap && m_needed;
  out["photon_records"] = ran ? m_recordCount : 0.0;
  out["photon_requested"] = ran ? m_requested : 0.0;
  out["photon_specular_pixels"] = ran ? m_specularPixels : 0.0;
  out["photon_builds"] = m_built ? 1.0 : 0.0;
  out["photon_objects"] = m_built ? m_builtObjects : 0.0;
  out["photon_sphere_tests"] = s.sphereTests;
  out["photon_sphere_hits"] = s.sphereHits;
  out["photon_invalid"] = s.invalid;
  out["photon_saturated"] = s.saturated;
  out["photon_candidates"] = s.candidates;
  out["photon_candidate_overflows"] = s.candidateOverflows;
  out["photon_candidates_dropped"] = s.candidatesDropped;
  out["photon_sort_steps"] = m_built ? m_sortSteps : 0.0;
  return out;
}

PassIo PhotonMapPass::io() const {
  PassIo io;
  io.inputs.push_back({res::kCamera, ResourceKind::Buffer, vk::state::kRayTracingRead, false});
  for (const char* image : kGbufferImages) {
    io.inputs.push_back({image, ResourceKind::Image, vk::state::kRayTracingRead, false});
  }
  for (const char* buffer : {kPhotonRecords, kPhotonCounters, kPhotonStats, res::kCausticsMixed}) {
    io.outputs.push_back({buffer, ResourceKind::Buffer, vk::state::kRayTracingReadWrite, false});
  }
  return io;
}

void PhotonMapPass::setScene(scene::GpuScene& scene, FrameResources& resources,
                             const FrameSettings& settings) {
  m_state->setScene(scene, resources, settings);
}

bool PhotonMapPass::enabled(const FrameContext& ctx) const {
  return ctx.settings.caustics && ctx.settings.mixedCaustics && m_state->mapAvailable();
}

void PhotonMapPass::execute(FrameContext& ctx) {
  m_state->cmdMap(ctx);
}

void PhotonMapPass::hostStep(FrameContext&) {
  m_state->readCounts();
}

PassIo PhotonSpheresPass::io() const {
  PassIo io;
  io.inputs.push_back({kPhotonRecords, ResourceKind::Buffer, vk::state::kComputeRead, false});
  for (const char* buffer : {kPhotonCounters, kPhotonSlots, kPhotonAabbs}) {
    io.outputs.push_back({buffer, ResourceKind::Buffer, vk::state::kComputeReadWrite, false});
  }
  return io;
}

bool PhotonSpheresPass::enabled(const FrameContext& ctx) const {
  // Empty maps skip the build (and caustic_trace skips the test: PhotonFrame::sphereCount 0).
  return ctx.settings.caustics && ctx.settings.mixedCaustics && m_state->mapAvailable() &&
         m_state->records() > 0;
}

void PhotonSpheresPass::execute(FrameContext& ctx) {
  m_state->cmdBuildSpheres(ctx);
}

}  // namespace caustics::passes
