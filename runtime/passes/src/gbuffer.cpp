#include "caustics/passes/render_passes.h"

#include <algorithm>
#include <filesystem>
#include <iterator>
#include <stdexcept>

#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "caustics/vk/raster.h"
#include "shared/render_passes.h"

namespace caustics::passes {
namespace {
// Motion is RG32F: 16-bit floats would quantize a 1000 px offset to 0.5 px. The denoiser reads it
// with texelFetch (sampling RG32F is mandatory; storage access to RG32F needs an extra feature).
// The order is the fragment shader's output locations (gbuffer.frag.glsl).
constexpr VkFormat kColorFormats[] = {VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                      VK_FORMAT_R8G8B8A8_UNORM,      VK_FORMAT_R16G16B16A16_SFLOAT,
                                      VK_FORMAT_R32G32_SFLOAT,       VK_FORMAT_R16G16B16A16_SFLOAT};
const char* const kColorNames[] = {res::kPosition, res::kNormal, res::kAlbedo,
                                   res::kMaterial, res::kMotion, res::kCoat};
constexpr size_t kColorCount = std::size(kColorFormats);
constexpr size_t kCoatIndex = 5;
static_assert(std::size(kColorNames) == kColorCount);
}  // namespace

PassIo GbufferPass::io() const {
  PassIo io;
  if (m_rayTraced) {
    io.inputs.push_back({res::kCamera, ResourceKind::Buffer, vk::state::kRayTracingRead, false});
    for (const char* n : kColorNames)
      io.outputs.push_back({n, ResourceKind::Image, vk::state::kRayTracingReadWrite, false});
    return io;
  }
  io.inputs.push_back({res::kCamera, ResourceKind::Buffer, kGraphicsRead, false});
  io.outputs.push_back({res::kDepth, ResourceKind::Image, vk::state::kDepthAttachment, false});
  for (const char* n : kColorNames) {
    io.outputs.push_back({n, ResourceKind::Image, vk::state::kColorAttachment, false});
  }
  return io;
}

void GbufferPass::setScene(scene::GpuScene& scene, FrameResources& resources,
                           const FrameSettings& settings) {
  vk::Device& device = scene.device();
  auto image = [&](VkFormat format, VkImageUsageFlags usage, const char* name, uint32_t width,
                   uint32_t height) {
    vk::ImageDesc d;
    d.format = format;
    d.width = width;
    d.height = height;
    d.usage = usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    d.name = name;
    return vk::Image(device, d);
  };
  m_rayTraced = settings.gbuffer == GbufferMode::RayTraced;
  if (m_rayTraced && !device.caps().storageImageExtendedFormats) {
    throw std::runtime_error(
        "gbuffer: the ray-traced G-buffer needs shaderStorageImageExtendedFormats (it writes "
        "gbuffer.motion, RG32F, as a storage image), which " +
        device.caps().name + " does not support: use the raster G-buffer");
  }
  // The ray-traced G-buffer has no depth test, hence no depth image.
  if (!m_rayTraced) {
    m_depth = image(VK_FORMAT_D32_SFLOAT,
                    VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT,
                    res::kDepth, settings.width, settings.height);
    resources.set(res::kDepth, m_depth);
  }
  // The coat image is full size only where some material has a coat; otherwise it is a 1x1
  // placeholder that the readers' descriptors name and no shader reads (common/gbuffer.glsl reads
  // it only at pixels whose material has a coat), and the pass does not attach it.
  m_hasCoat = formats::hasClearcoat(scene.package());
  vk::Image* colors[] = {&m_position, &m_normal, &m_albedo, &m_material, &m_motion, &m_coat};
  static_assert(std::size(colors) == kColorCount);
  for (size_t i = 0; i < kColorCount; ++i) {
    const bool placeholder = i == kCoatIndex && !m_hasCoat;
    *colors[i] = image(kColorFormats[i],
                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT |
                           VK_IMAGE_USAGE_SAMPLED_BIT,
                       kColorNames[i], placeholder ? 1u : settings.width,
                       placeholder ? 1u : settings.height);
    resources.set(kColorNames[i], *colors[i]);
  }

  m_sceneSet = SceneSet(device, scene, resources.buffer(res::kCamera));
  if (m_rayTraced) {
    setRayTraced(device);
    return;
  }
  const VkDescriptorSetLayout sets[] = {m_sceneSet.layout().handle()};
  const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                 sizeof(shader::GbufferPush)};
  m_layout = vk::PipelineLayout(device, sets, std::span(&push, 1), "gbuffer");
  const auto vert = vk::ShaderModule::fromFile(device, spirvDir() / "passes/gbuffer.vert.spv");
  // Scenes with a clear coat write gbuffer.coat (location 5); the others draw one attachment less.
  const auto frag = vk::ShaderModule::fromFile(
      device,
      spirvDir() / (m_hasCoat ? "passes/gbuffer_coat.frag.spv" : "passes/gbuffer.frag.spv"));
  vk::GraphicsPipelineDesc desc;
  desc.colorFormats.assign(std::begin(kColorFormats),
                           std::begin(kColorFormats) + (m_hasCoat ? kColorCount : kCoatIndex));
  desc.depthFormat = VK_FORMAT_D32_SFLOAT;
  desc.cullMode = VK_CULL_MODE_NONE;  // glass back faces and double-sided planes must show
  m_pipeline = vk::createGraphicsPipeline(device, m_layout, vert, frag, desc, "gbuffer");
  // Alpha-tested geometries (MASK, BLEND) draw with the discarding variant (constant_id 0).
  m_alphaPipeline = vk::Pipeline();
  const formats::Package& p = scene.package();
  const bool anyAlpha = std::any_of(p.meshes.begin(), p.meshes.end(), [&](const auto& m) {
    return std::any_of(m.geometries.begin(), m.geometries.end(),
                       [&](const auto& g) { return formats::alphaTested(p, g); });
  });
  if (anyAlpha) {
    vk::SpecializationConstants alpha;
    alpha.set(0, uint32_t(1));
    desc.fragmentConstants = &alpha;
    m_alphaPipeline =
        vk::createGraphicsPipeline(device, m_layout, vert, frag, desc, "gbuffer (alpha-tested)");
  }
}

void GbufferPass::setRayTraced(vk::Device& device) {
  using namespace shader;
  const VkShaderStageFlags rgen = VK_SHADER_STAGE_RAYGEN_BIT_KHR;
  const VkDescriptorType img = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  // The bindings in kColorNames order (gbuffer.rgen.glsl).
  const uint32_t bindings[] = {kPassBindingPosition, kPassBindingNormal, kPassBindingAlbedo,
                               kPassBindingMaterial, kPassBindingMotion, kPassBindingCoat};
  static_assert(std::size(bindings) == kColorCount);
  std::vector<vk::DescriptorBinding> layout;
  for (size_t i = 0; i < kColorCount; ++i)
    layout.push_back({bindings[i], img, 1, rgen, false, false, kColorNames[i]});
  m_rtSetLayout = vk::DescriptorSetLayout(device, layout, "gbuffer (ray traced)");
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&m_rtSetLayout, 1}};
  m_rtPool = vk::DescriptorPool(device, sets, "gbuffer (ray traced)");
  m_rtSet = m_rtPool.allocate(m_rtSetLayout, 0, "gbuffer (ray traced)");
  vk::DescriptorWriter w(m_rtSetLayout);
  const vk::Image* images[] = {&m_position, &m_normal, &m_albedo, &m_material, &m_motion, &m_coat};
  for (size_t i = 0; i < kColorCount; ++i)
    w.image(bindings[i], *images[i], VK_IMAGE_LAYOUT_GENERAL);
  w.update(device, m_rtSet);

  const VkDescriptorSetLayout layouts[] = {m_sceneSet.layout().handle(), m_rtSetLayout.handle()};
  m_layout = vk::PipelineLayout(device, layouts, {}, "gbuffer (ray traced)");
  const std::filesystem::path dir = spirvDir() / "passes";
  const auto raygen = vk::ShaderModule::fromFile(device, dir / "gbuffer.rgen.spv");
  const auto miss = vk::ShaderModule::fromFile(device, dir / "observation.rmiss.spv");
  const auto chit = vk::ShaderModule::fromFile(device, dir / "observation.rchit.spv");
  const auto alphaTest = vk::ShaderModule::fromFile(device, dir / "alpha_test.rahit.spv");
  rt::RtPipelineBuilder b;
  b.addRaygen(raygen);
  b.addMiss(miss);  // miss 0: the primary ray leaves the scene
  b.addTriangleHitGroup(&chit, &alphaTest);
  m_rtPipeline = b.build(device, m_layout, "gbuffer (ray traced)");
  m_sbt = rt::ShaderBindingTable(device, m_rtPipeline, rt::SbtRecords::onePerGroup(m_rtPipeline),
                                 "gbuffer (ray traced)");
}

void GbufferPass::execute(FrameContext& ctx) {
  if (m_rayTraced) {
    ctx.cmd.bindPipeline(m_rtPipeline.pipeline());
    ctx.cmd.bindDescriptorSet(m_rtPipeline.pipeline(), 0, m_sceneSet.set());
    ctx.cmd.bindDescriptorSet(m_rtPipeline.pipeline(), 1, m_rtSet);
    m_sbt.cmdTraceRays(ctx.cmd, ctx.settings.width, ctx.settings.height);
    return;
  }
  const VkExtent2D extent{ctx.settings.width, ctx.settings.height};
  VkClearValue zero{};
  VkClearValue noMaterial{};
  noMaterial.color = {{0.0f, 0.0f, 0.0f, -1.0f}};  // w: material index / class -1 = background
  VkClearValue far{};
  far.depthStencil = {1.0f, 0};
  const vk::RenderingAttachment colors[] = {
      vk::attachment(m_position, zero), vk::attachment(m_normal, noMaterial),
      vk::attachment(m_albedo, zero),   vk::attachment(m_material, noMaterial),
      vk::attachment(m_motion, zero),   vk::attachment(m_coat, zero)};
  static_assert(std::size(colors) == kColorCount);
  const vk::RenderingAttachment depth = vk::attachment(m_depth, far);
  vk::cmdBeginRendering(ctx.cmd, std::span(colors, m_hasCoat ? kColorCount : kCoatIndex), &depth,
                        extent);
  ctx.cmd.bindPipeline(m_pipeline);
  ctx.cmd.bindDescriptorSet(m_pipeline, 0, m_sceneSet.set());
  vk::cmdSetViewport(ctx.cmd, extent);
  const formats::Package& p = ctx.scene.package();
  uint32_t firstGeometry = 0;
  std::vector<uint32_t> meshFirstGeometry;
  for (const auto& m : p.meshes) {
    meshFirstGeometry.push_back(firstGeometry);
    firstGeometry += static_cast<uint32_t>(m.geometries.size());
  }
  // Opaque geometries first, then the alpha-tested ones with their discarding pipeline.
  const auto draw = [&](bool alphaTested) {
    for (uint32_t i = 0; i < p.instances.size(); ++i) {
      const uint32_t mesh = p.instances[i].mesh;
      for (uint32_t g = 0; g < p.meshes[mesh].geometries.size(); ++g) {
        if (formats::alphaTested(p, p.meshes[mesh].geometries[g]) != alphaTested) continue;
        const shader::GbufferPush push{i, meshFirstGeometry[mesh] + g};
        ctx.cmd.pushConstants(m_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT,
                              push);
        vk::cmdDraw(ctx.cmd, p.meshes[mesh].geometries[g].indexCount);
      }
    }
  };
  draw(false);
  if (m_alphaPipeline.handle()) {
    ctx.cmd.bindPipeline(m_alphaPipeline);
    ctx.cmd.bindDescriptorSet(m_alphaPipeline, 0, m_sceneSet.set());
    draw(true);
  }
  vk::cmdEndRendering(ctx.cmd);
}

}  // namespace caustics::passes
