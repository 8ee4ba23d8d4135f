// light_maps pass and the state shared with caustic_trace (docs/runtime.md, "Caustic tracing").
#include "caustics/passes/light_maps.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <glm/gtc/type_ptr.hpp>
#include <stdexcept>
#include <string>

#include "caustics/formats/package.h"
#include "caustics/passes/photon_passes.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/transfer.h"

#ifndef CAUSTICS_SPIRV_DIR
#error "CAUSTICS_SPIRV_DIR must be defined by the build (runtime/passes/CMakeLists.txt)"
#endif

namespace caustics::passes {

namespace {

constexpr VkShaderStageFlags kRtStages = CausticState::kStages;

vk::DescriptorBinding binding(uint32_t b, VkDescriptorType type, const char* name,
                              bool partiallyBound = false) {
  return {b, type, 1, kRtStages, partiallyBound, false, name};
}

vk::Buffer makeBuffer(vk::Device& device, VkDeviceSize size, const std::string& name) {
  vk::BufferDesc d;
  d.size = size;
  d.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  d.name = name;
  return vk::Buffer(device, d);
}

vk::Image makeMap(vk::Device& device, VkFormat format, uint32_t res, uint32_t layers,
                  const std::string& name) {
  vk::ImageDesc d;
  d.format = format;
  d.width = res;
  d.height = res;
  d.layers = layers;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT |
            VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
            VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  d.name = name;
  return vk::Image(device, d);
}

// The segment log's slots (shared/caustics.h): rays a texel may have (caustic_texel_rays.glsl:
// floor(N), plus one for fractional N) and segments a ray may log after its first (an exit probe
// and a segment per specular event).
uint32_t logRaysPerTexel(float raysPerTexel) {
  return uint32_t(std::ceil(raysPerTexel));
}
uint32_t logSegmentsPerRay(uint32_t maxDepth) {
  return 2 * maxDepth;
}

bool isPowerOfTwo(uint32_t v) {
  return v != 0 && (v & (v - 1)) == 0;
}

}  // namespace

std::filesystem::path defaultSpirvDir() {
  if (const char* env = std::getenv("CAUSTICS_SPIRV_DIR"); env && *env) return env;
  return CAUSTICS_SPIRV_DIR;
}

bool causticsFixedPoint(const vk::Device& device, const CausticOptions& options) {
  return options.forceFixedPoint || !device.caps().bufferFloat32AtomicAdd;
}

glm::mat4 lightMapRasterMatrix(const formats::LightViewRecord& v, uint32_t viewIndex) {
  const glm::dmat4 view = glm::dmat4(glm::make_mat4(v.view.data()));
  glm::dmat4 proj = glm::dmat4(glm::make_mat4(v.proj.data()));
  auto fail = [&](const std::string& what) {
    throw std::invalid_argument("light_maps: light view " + std::to_string(viewIndex) + " " + what);
  };
  // Column-major: proj[c][r]. The depth row (r = 2) maps view-space z to clip z.
  const double a = proj[2][2], b = proj[3][2];
  if (!(a != 0.0)) fail("has a projection without depth (proj[2][2] = 0)");
  if (v.projection == formats::Projection::Perspective) {
    if (proj[2][3] != -1.0 || proj[3][3] != 0.0) {
      fail("is perspective but its projection's w row is not (0, 0, -1, 0) (proj[2][3] = " +
           std::to_string(proj[2][3]) + ", proj[3][3] = " + std::to_string(proj[3][3]) + ")");
    }
    // z_ndc = (a z + b) / -z is 0 at z = -near: near = b / a.
    const double near = b / a;
    if (!(near > 0.0)) fail("has near distance " + std::to_string(near) + " (must be > 0)");
    // Reversed depth without far plane: z_clip = n', w = -z, so z_ndc = n' / depth, in (0, 1]
    // for depth >= n'; affine in screen space (1 / w is), so the depth test stays exact.
    proj[0][2] = proj[1][2] = proj[2][2] = 0.0;
    proj[3][2] = 1e-3 * near;
  } else {
    if (proj[0][3] != 0.0 || proj[1][3] != 0.0 || proj[2][3] != 0.0 || proj[3][3] != 1.0) {
      fail("is orthographic but its projection's w row is not (0, 0, 0, 1)");
    }
    // z_ndc = a z + b: near at z_ndc = 0, far at 1 (depth d = -z).
    const double near = b / a, far = (b - 1.0) / a;
    if (!(far > near)) {
      fail("has depth range [" + std::to_string(near) + ", " + std::to_string(far) + "]");
    }
    // Reversed: z_ndc = 1 - (d - near) / (1000 (far - near)): 1 at the near plane (where the
    // trace's rays start), 0 a thousand box depths away.
    const double range = 1000.0 * (far - near);
    proj[0][2] = proj[1][2] = 0.0;
    proj[2][2] = 1.0 / range;
    proj[3][2] = 1.0 - near / range;
  }
  return glm::mat4(proj * view);
}

std::string lightMapName(const char* kind, uint32_t array) {
  return std::string(kind) + "." + std::to_string(array);
}

shader::CausticPush CausticState::push(const MapArray& a, const FrameSettings& s) const {
  shader::CausticPush p{};
  p.resolution = a.resolution;
  p.layers = a.layers;
  p.instanceWords = m_instanceWords;
  // Reference mode: paths up to referenceMaxDepth events (Russian roulette ends them unbiased).
  p.maxDepth = s.reference ? s.referenceMaxDepth : s.maxDepth;
  p.reference = s.reference ? 1u : 0u;
  p.everyTexel = s.lightMaps == LightMapMode::Off ? 1u : 0u;
  // The log exists only if setScene's settings asked for the baseline (caustic_trace_only is
  // built then too); a frame that needs more slots than it has is refused.
  if (s.traceOnlyBaseline && !s.reference && m_logSegments > 0) {
    const uint32_t raysPerTexel = logRaysPerTexel(s.raysPerTexel);
    const uint32_t segments = logSegmentsPerRay(s.maxDepth);
    if (raysPerTexel > m_logRaysPerTexel || segments > m_logSegments) {
      throw std::runtime_error(
          "caustic passes: the trace-only baseline's segment log holds " +
          std::to_string(m_logRaysPerTexel) + " rays a texel and " + std::to_string(m_logSegments) +
          " segments a ray, this frame needs " + std::to_string(raysPerTexel) + " and " +
          std::to_string(segments) +
          " (traceOnlyBaseline, raysPerTexel or maxDepth changed after setScene)");
    }
    p.logSegments = m_logSegments;
  }
  p.raysPerTexel = s.raysPerTexel;
  p.seed = s.seed;
  p.frame = s.frame;
  p.specularRoughness = m_options.specularRoughness;
  p.depthRelTolerance = m_options.depthRelTolerance;
  p.depthAbsTolerance = m_options.depthSceneTolerance * m_sceneRadius;
  return p;
}

void CausticState::setScene(scene::GpuScene& scene, FrameResources& resources,
                            const FrameSettings& settings) {
  vk::Device& device = scene.device();
  const formats::Package& pkg = scene.package();
  m_scene = &scene;
  m_sceneRadius = 0.5f * glm::length(scene.boundsMax() - scene.boundsMin());
  if (settings.width == 0 || settings.height == 0) {
    throw std::invalid_argument("caustic passes: frame size " + std::to_string(settings.width) +
                                "x" + std::to_string(settings.height) + " is empty");
  }
  if (!(settings.raysPerTexel >= 0.0f) || settings.raysPerTexel > 1024.0f) {
    throw std::invalid_argument("caustic passes: rays per texel " +
                                std::to_string(settings.raysPerTexel) + " is outside [0, 1024]");
  }
  if (settings.mapResolution != 0 &&
      (!isPowerOfTwo(settings.mapResolution) || settings.mapResolution > 8192)) {
    throw std::invalid_argument("caustic passes: --map-res " +
                                std::to_string(settings.mapResolution) +
                                " is not a power of two in [1, 8192]");
  }
  if (settings.reference && (settings.referenceMaxDepth == 0 || settings.referenceMaxDepth > 64)) {
    throw std::invalid_argument("caustic passes: reference max depth " +
                                std::to_string(settings.referenceMaxDepth) + " is outside [1, 64]");
  }
  m_fixedPoint = causticsFixedPoint(device, m_options);
  m_needed = scene.hasSpecular() && !pkg.lightViews.empty();

  // Accumulation buffers exist even when nothing traces: the composite reads zeros.
  const VkDeviceSize words =
      VkDeviceSize(settings.width) * settings.height * shader::kCausticWordsPerPixel;
  m_accumulation = makeBuffer(device, words * 4, res::kCausticsIllumination);
  m_mixed = makeBuffer(device, words * 4, res::kCausticsMixed);
  m_stats = makeBuffer(device, sizeof(shader::CausticStats), kCausticStatsBuffer);
  device.submitOnce([&](vk::CommandBuffer& cmd) {
    for (vk::Buffer* b : {&m_accumulation, &m_mixed, &m_stats}) {
      cmd.transition(*b, vk::state::kTransferDst);
      cmd.fillBuffer(*b, 0);
    }
  });
  resources.set(res::kCausticsIllumination, m_accumulation);
  resources.set(res::kCausticsMixed, m_mixed);
  resources.set(kCausticStatsBuffer, m_stats);

  // Which lights get traced: those with a view of non-zero budget (culled lights have no view).
  std::vector<bool> traced(pkg.lights.size(), false);
  for (const auto& v : pkg.lightViews) {
    if (v.light < traced.size() && v.rayBudget > 0) traced[v.light] = true;
  }
  m_lightsTraced = 0;
  for (bool t : traced)
    m_lightsTraced += t ? 1u : 0u;
  m_lightsSkipped = static_cast<uint32_t>(pkg.lights.size()) - m_lightsTraced;
  m_arrays.clear();
  m_boundCamera = VK_NULL_HANDLE;
  m_boundPosition = VK_NULL_HANDLE;
  if (!m_needed) {
    m_lightsTraced = 0;
    m_lightsSkipped = static_cast<uint32_t>(pkg.lights.size());
    return;
  }

  m_setLayout = vk::DescriptorSetLayout(
      device,
      {binding(shader::kCausticBindingTlas, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, "tlas"),
       binding(shader::kCausticBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "vertices"),
       binding(shader::kCausticBindingIndices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "indices"),
       binding(shader::kCausticBindingGeometries, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "geometries"),
       binding(shader::kCausticBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "instances"),
       binding(shader::kCausticBindingMaterials, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "materials"),
       binding(shader::kCausticBindingLights, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "lights"),
       binding(shader::kCausticBindingLightViews, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "light views"),
       // Camera and G-buffer are bound per frame by caustic_trace (light_maps has its own set).
       binding(shader::kCausticBindingCamera, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "camera", true),
       binding(shader::kCausticBindingGbufferPosition, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
               "gbuffer position", true),
       binding(shader::kCausticBindingAccumulation, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
               "accumulation"),
       binding(shader::kCausticBindingStats, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "stats"),
       binding(shader::kCausticBindingMapPosition, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, "lm position"),
       binding(shader::kCausticBindingMapNormal, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, "lm normal"),
       binding(shader::kCausticBindingMapMaterial, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, "lm material"),
       binding(shader::kCausticBindingLayerViews, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "layer views"),
       binding(shader::kCausticBindingViewInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
               "view instances"),
       binding(shader::kCausticBindingEmitters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "emitters"),
       binding(shader::kCausticBindingSegmentCounts, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
               "segment counts"),
       binding(shader::kCausticBindingSegments, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "segments"),
       // The material textures of the caustic and photon paths' hits (common/material.glsl).
       {shader::kCausticBindingTextures, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
        scene.textureCount(), kRtStages, true, false, "textures"}},
      "caustics");
  const VkPushConstantRange range{kRtStages, 0, sizeof(shader::CausticPush)};
  // Set 1: the photon spheres of mixed caustics (photon_passes.h owns its contents).
  m_photonSetLayout = makePhotonSetLayout(device);
  const VkDescriptorSetLayout setHandles[] = {m_setLayout.handle(), m_photonSetLayout.handle()};
  m_layout = vk::PipelineLayout(device, setHandles, std::span(&range, 1), "caustics");

  const std::filesystem::path dir =
      (m_options.spirvDir.empty() ? defaultSpirvDir() : m_options.spirvDir) / "passes";
  const auto chit = vk::ShaderModule::fromFile(device, dir / "caustic.rchit.spv");
  // MASK / BLEND geometries (non-opaque) run the alpha test (common/alpha_test.glsl).
  const auto alphaTest = vk::ShaderModule::fromFile(device, dir / "caustic_alpha_test.rahit.spv");
  const auto miss = vk::ShaderModule::fromFile(device, dir / "caustic.rmiss.spv");
  const auto traceGen = vk::ShaderModule::fromFile(
      device, dir / (m_fixedPoint ? "caustic_trace_fixed.rgen.spv" : "caustic_trace.rgen.spv"));
  // Hit group 0: scene triangles (every package instance has SBT offset 0); caustic_trace adds the
  // photon spheres' procedural hit group 1 and miss 1 (shared/photon.h).
  const auto sphereInt = vk::ShaderModule::fromFile(device, dir / "photon_sphere.rint.spv");
  const auto sphereHit = vk::ShaderModule::fromFile(
      device, dir / (m_fixedPoint ? "photon_sphere_fixed.rahit.spv" : "photon_sphere.rahit.spv"));
  const auto sphereMiss = vk::ShaderModule::fromFile(device, dir / "photon_sphere.rmiss.spv");
  // Hit group 2: the same spheres in the scene's own traversal (same-traversal variant).
  const auto sphereCollect =
      vk::ShaderModule::fromFile(device, dir / "photon_sphere_collect.rahit.spv");
  {
    rt::RtPipelineBuilder b;
    b.addRaygen(traceGen);
    b.addMiss(miss);
    b.addTriangleHitGroup(&chit, &alphaTest);
    b.addMiss(sphereMiss);
    b.addProceduralHitGroup(sphereInt, nullptr, &sphereHit);
    b.addProceduralHitGroup(sphereInt, nullptr, &sphereCollect);
    b.setMaxRecursionDepth(1);
    tracePipeline = b.build(device, m_layout, "caustic_trace");
    traceSbt = rt::ShaderBindingTable(device, tracePipeline,
                                      rt::SbtRecords::onePerGroup(tracePipeline), "caustic_trace");
  }

  // Which instances each view covers: a bitset per view over package instances.
  m_instanceWords = std::max<uint32_t>(1, static_cast<uint32_t>((pkg.instances.size() + 31) / 32));
  std::vector<uint32_t> bits(size_t(m_instanceWords) * pkg.lightViews.size(), 0u);
  for (size_t v = 0; v < pkg.lightViews.size(); ++v) {
    for (uint32_t s : pkg.lightViews[v].instances) {
      const uint32_t inst = pkg.specularInstances.at(s).instance;
      bits[v * m_instanceWords + inst / 32] |= 1u << (inst % 32);
    }
  }
  m_viewInstances = makeBuffer(device, bits.size() * 4, "caustics view instances");
  vk::uploadBuffer(device, m_viewInstances, std::span<const uint32_t>(bits));

  // The trace-only baseline's segment log: every texel ray of an array may log 2 x maxDepth
  // segments (an exit probe and a segment per specular event); not in reference mode.
  const bool log = settings.traceOnlyBaseline && !settings.reference;
  m_logRaysPerTexel = log ? std::max(1u, logRaysPerTexel(settings.raysPerTexel)) : 0u;
  m_logSegments = log ? logSegmentsPerRay(settings.maxDepth) : 0u;

  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {
      {&m_setLayout, static_cast<uint32_t>(pkg.textureArrays.size())}};
  m_pool = vk::DescriptorPool(device, sets, "caustics");
  for (uint32_t a = 0; a < pkg.textureArrays.size(); ++a) {
    MapArray m;
    m.resolution =
        settings.mapResolution ? settings.mapResolution : pkg.textureArrays[a].resolution;
    m.layers = pkg.textureArrays[a].layers;
    // At least two layers: a one-layer image's default view would be 2D, the shaders use arrays.
    const uint32_t imageLayers = std::max<uint32_t>(2, m.layers);
    std::vector<uint32_t> table(imageLayers, shader::kCausticNoView);
    for (uint32_t v = 0; v < pkg.lightViews.size(); ++v) {
      const auto& view = pkg.lightViews[v];
      if (view.textureArray != a) continue;
      table.at(view.layer) = v;
      m.anyBudget = m.anyBudget || view.rayBudget > 0;
    }
    m.layerViews = makeBuffer(device, table.size() * 4, lightMapName("lm_layer_views", a));
    vk::uploadBuffer(device, m.layerViews, std::span<const uint32_t>(table));
    m.position = makeMap(device, VK_FORMAT_R32G32B32A32_SFLOAT, m.resolution, imageLayers,
                         lightMapName("lm_position", a));
    m.normal = makeMap(device, VK_FORMAT_R16G16B16A16_SFLOAT, m.resolution, imageLayers,
                       lightMapName("lm_normal", a));
    m.material = makeMap(device, VK_FORMAT_R32_UINT, m.resolution, imageLayers,
                         lightMapName("lm_material", a));
    const VkDeviceSize rays =
        VkDeviceSize(m.resolution) * m.resolution * imageLayers * m_logRaysPerTexel;
    const VkDeviceSize logBytes = rays * m_logSegments * sizeof(shader::CausticSegment);
    constexpr VkDeviceSize kMaxLogBytes = VkDeviceSize(2) << 30;
    if (logBytes > kMaxLogBytes) {
      throw std::invalid_argument(
          "caustic passes: the trace-only baseline's segment log of texture array " +
          std::to_string(a) + " would take " + std::to_string(logBytes >> 20) +
          " MiB (over 2048): lower --rays-per-texel, --max-depth or --map-res");
    }
    m.segmentCounts =
        makeBuffer(device, std::max<VkDeviceSize>(rays * 4, 16), lightMapName(kSegmentCounts, a));
    m.segments =
        makeBuffer(device, std::max<VkDeviceSize>(logBytes, sizeof(shader::CausticSegment)),
                   lightMapName(kSegments, a));
    m.set = m_pool.allocate(m_setLayout, 0, lightMapName("caustics", a));
    writeSet(m, nullptr, nullptr);
    m_arrays.push_back(std::move(m));
  }
  for (uint32_t a = 0; a < m_arrays.size(); ++a) {
    resources.set(lightMapName("lm_position", a), m_arrays[a].position);
    resources.set(lightMapName("lm_normal", a), m_arrays[a].normal);
    resources.set(lightMapName("lm_material", a), m_arrays[a].material);
    resources.set(lightMapName(kSegmentCounts, a), m_arrays[a].segmentCounts);
    resources.set(lightMapName(kSegments, a), m_arrays[a].segments);
  }
}

void CausticState::writeSet(MapArray& m, vk::Buffer* camera, vk::Image* gbufferPosition) {
  scene::GpuScene& scene = *m_scene;
  vk::DescriptorWriter w(m_setLayout);
  w.accelerationStructure(shader::kCausticBindingTlas, scene.tlas())
      .buffer(shader::kCausticBindingVertices, scene.vertices())
      .buffer(shader::kCausticBindingIndices, scene.indices())
      .buffer(shader::kCausticBindingGeometries, scene.geometries())
      .buffer(shader::kCausticBindingInstances, scene.instances())
      .buffer(shader::kCausticBindingMaterials, scene.materials())
      .buffer(shader::kCausticBindingLights, scene.lights())
      .buffer(shader::kCausticBindingLightViews, scene.lightViews())
      .buffer(shader::kCausticBindingAccumulation, m_accumulation)
      .buffer(shader::kCausticBindingStats, m_stats)
      .image(shader::kCausticBindingMapPosition, m.position, VK_IMAGE_LAYOUT_GENERAL)
      .image(shader::kCausticBindingMapNormal, m.normal, VK_IMAGE_LAYOUT_GENERAL)
      .image(shader::kCausticBindingMapMaterial, m.material, VK_IMAGE_LAYOUT_GENERAL)
      .buffer(shader::kCausticBindingLayerViews, m.layerViews)
      .buffer(shader::kCausticBindingViewInstances, m_viewInstances)
      .buffer(shader::kCausticBindingEmitters, scene.emitters())
      .buffer(shader::kCausticBindingSegmentCounts, m.segmentCounts)
      .buffer(shader::kCausticBindingSegments, m.segments);
  for (uint32_t i = 0; i < scene.textureCount(); ++i) {
    w.image(shader::kCausticBindingTextures, scene.texture(i),
            VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, scene.sampler(), i);
  }
  // Camera and G-buffer are partially bound: only caustic_trace reads them (bindFrame).
  if (camera) w.buffer(shader::kCausticBindingCamera, *camera);
  if (gbufferPosition) {
    w.image(shader::kCausticBindingGbufferPosition, *gbufferPosition, VK_IMAGE_LAYOUT_GENERAL);
  }
  w.update(scene.device(), m.set);
}

void CausticState::bindFrame(vk::Buffer& camera, vk::Image& gbufferPosition) {
  if (camera.handle() == m_boundCamera && gbufferPosition.view() == m_boundPosition) return;
  for (MapArray& a : m_arrays)
    writeSet(a, &camera, &gbufferPosition);
  m_boundCamera = camera.handle();
  m_boundPosition = gbufferPosition.view();
}

PassIo LightMapsPass::io() const {
  PassIo io;
  for (uint32_t a = 0; a < m_state->arrays().size(); ++a) {
    for (const char* kind : {"lm_position", "lm_normal", "lm_material"}) {
      io.outputs.push_back(
          {lightMapName(kind, a), ResourceKind::Image, vk::state::kColorAttachment, false});
    }
  }
  return io;
}

void LightMapsPass::setScene(scene::GpuScene& scene, FrameResources& resources,
                             const FrameSettings& settings) {
  m_layers.clear();  // its image views go before the images setScene replaces
  m_drawsRecorded = 0;
  m_state->setScene(scene, resources, settings);
  if (!m_state->needed()) return;
  vk::Device& device = scene.device();
  const formats::Package& pkg = scene.package();

  // Set 0: what the vertex shader pulls (bindings 1-4 as in caustic_scene.glsl).
  constexpr VkShaderStageFlags kStages = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  auto storage = [&](uint32_t b, const char* name) {
    return vk::DescriptorBinding{
        b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT, false, false, name};
  };
  m_setLayout = vk::DescriptorSetLayout(device,
                                        {storage(shader::kCausticBindingVertices, "vertices"),
                                         storage(shader::kCausticBindingIndices, "indices"),
                                         storage(shader::kCausticBindingGeometries, "geometries"),
                                         storage(shader::kCausticBindingInstances, "instances")},
                                        "light_maps");
  const VkPushConstantRange range{kStages, 0, sizeof(shader::LightMapPush)};
  const VkDescriptorSetLayout setHandle = m_setLayout.handle();
  m_layout =
      vk::PipelineLayout(device, std::span(&setHandle, 1), std::span(&range, 1), "light_maps");
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&m_setLayout, 1}};
  m_pool = vk::DescriptorPool(device, sets, "light_maps");
  m_set = m_pool.allocate(m_setLayout, 0, "light_maps");
  vk::DescriptorWriter(m_setLayout)
      .buffer(shader::kCausticBindingVertices, scene.vertices())
      .buffer(shader::kCausticBindingIndices, scene.indices())
      .buffer(shader::kCausticBindingGeometries, scene.geometries())
      .buffer(shader::kCausticBindingInstances, scene.instances())
      .update(device, m_set);

  const std::filesystem::path dir =
      (m_state->options().spirvDir.empty() ? defaultSpirvDir() : m_state->options().spirvDir) /
      "passes";
  const auto vert = vk::ShaderModule::fromFile(device, dir / "light_maps.vert.spv");
  const auto frag = vk::ShaderModule::fromFile(device, dir / "light_maps.frag.spv");
  vk::GraphicsPipelineDesc desc;
  desc.colorFormats = {VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                       VK_FORMAT_R32_UINT};
  desc.depthFormat = VK_FORMAT_D32_SFLOAT;
  desc.cullMode = VK_CULL_MODE_NONE;          // rays from the light hit either side
  desc.depthCompare = VK_COMPARE_OP_GREATER;  // reversed depth (lightMapRasterMatrix)
  m_pipeline = vk::createGraphicsPipeline(device, m_layout, vert, frag, desc, "light_maps");

  // Global geometry index of (mesh, 0), as GpuScene uploads them (mesh by mesh).
  std::vector<uint32_t> meshFirstGeometry;
  uint32_t firstGeometry = 0;
  for (const auto& m : pkg.meshes) {
    meshFirstGeometry.push_back(firstGeometry);
    firstGeometry += static_cast<uint32_t>(m.geometries.size());
  }
  uint32_t maxResolution = 0;
  for (uint32_t v = 0; v < pkg.lightViews.size(); ++v) {
    const formats::LightViewRecord& view = pkg.lightViews[v];
    if (view.rayBudget == 0) continue;  // caustic_trace never reads its layer
    CausticState::MapArray& a = m_state->arrays().at(view.textureArray);
    LayerRaster l;
    l.resolution = a.resolution;
    const std::string name = "light_maps view " + std::to_string(v);
    l.position = vk::ImageView(device, a.position, view.layer, name + " position");
    l.normal = vk::ImageView(device, a.normal, view.layer, name + " normal");
    l.material = vk::ImageView(device, a.material, view.layer, name + " material");
    const glm::mat4 viewProj = lightMapRasterMatrix(view, v);
    // Only the specular/mixed geometries of the view's instances: the trace's rays start only on
    // those, and check the hit themselves.
    for (uint32_t s : view.instances) {
      const uint32_t inst = pkg.specularInstances.at(s).instance;
      const uint32_t mesh = pkg.instances.at(inst).mesh;
      const auto& geometries = pkg.meshes.at(mesh).geometries;
      for (uint32_t g = 0; g < geometries.size(); ++g) {
        const uint32_t material = geometries[g].material;
        if (pkg.materials.at(material).cls == formats::MaterialClass::Diffuse) continue;
        shader::LightMapPush push{};
        push.viewProj = viewProj;
        push.instance = inst;
        push.geometry = meshFirstGeometry[mesh] + g;
        push.material = material;
        l.draws.push_back({push, geometries[g].indexCount});
      }
    }
    maxResolution = std::max(maxResolution, l.resolution);
    m_layers.push_back(std::move(l));
  }
  if (maxResolution > 0) {
    vk::ImageDesc d;
    d.format = VK_FORMAT_D32_SFLOAT;
    d.width = maxResolution;
    d.height = maxResolution;
    d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
    d.name = "light_maps depth";
    m_depth = vk::Image(device, d);
  }
}

bool LightMapsPass::enabled(const FrameContext& ctx) const {
  // LightMapMode::Off: caustic_trace traces every texel and never reads the maps.
  return ctx.settings.caustics && m_state->needed() &&
         ctx.settings.lightMaps == LightMapMode::Raster;
}

void LightMapsPass::execute(FrameContext& ctx) {
  // The frame graph moved the arrays to COLOR_ATTACHMENT_OPTIMAL; layers of views without rays
  // are not written (caustic_trace skips them).
  m_drawsRecorded = 0;
  VkClearValue zero{};  // position / normal 0 (w = 0: no surface), material 0, depth 0 (far)
  for (const LayerRaster& l : m_layers) {
    // The depth image is reused by every layer: order this layer's clear after the last one's
    // depth writes.
    ctx.cmd.transition(m_depth, vk::state::kDepthAttachment);
    const VkImageLayout colour = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    const vk::RenderingAttachment colours[] = {{l.position.handle(), colour, true, zero},
                                               {l.normal.handle(), colour, true, zero},
                                               {l.material.handle(), colour, true, zero}};
    const vk::RenderingAttachment depth = vk::attachment(m_depth, zero);
    const VkExtent2D extent{l.resolution, l.resolution};
    vk::cmdBeginRendering(ctx.cmd, colours, &depth, extent);
    ctx.cmd.bindPipeline(m_pipeline);
    ctx.cmd.bindDescriptorSet(m_pipeline, 0, m_set);
    vk::cmdSetViewport(ctx.cmd, extent);
    for (const Draw& d : l.draws) {
      ctx.cmd.pushConstants(m_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                            d.push);
      vk::cmdDraw(ctx.cmd, d.indexCount);
    }
    vk::cmdEndRendering(ctx.cmd);
    m_drawsRecorded += static_cast<uint32_t>(l.draws.size());
  }
}

}  // namespace caustics::passes
