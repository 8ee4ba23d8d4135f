#include "caustics/passes/render_passes.h"

#include <algorithm>

#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/raster.h"
#include "shared/render_passes.h"

namespace caustics::passes {
namespace {
// Motion is RG32F: 16-bit floats would quantize a 1000 px offset to 0.5 px. The denoiser reads it
// with texelFetch (sampling RG32F is mandatory; storage access to RG32F needs an extra feature).
constexpr VkFormat kColorFormats[] = {VK_FORMAT_R32G32B32A32_SFLOAT, VK_FORMAT_R16G16B16A16_SFLOAT,
                                      VK_FORMAT_R8G8B8A8_UNORM, VK_FORMAT_R16G16B16A16_SFLOAT,
                                      VK_FORMAT_R32G32_SFLOAT};
const char* const kColorNames[] = {res::kPosition, res::kNormal, res::kAlbedo, res::kMaterial,
                                   res::kMotion};
}  // namespace

PassIo GbufferPass::io() const {
  PassIo io;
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
  auto image = [&](VkFormat format, VkImageUsageFlags usage, const char* name) {
    vk::ImageDesc d;
    d.format = format;
    d.width = settings.width;
    d.height = settings.height;
    d.usage = usage | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    d.name = name;
    return vk::Image(device, d);
  };
  m_depth =
      image(VK_FORMAT_D32_SFLOAT,
            VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT, res::kDepth);
  vk::Image* colors[] = {&m_position, &m_normal, &m_albedo, &m_material, &m_motion};
  for (int i = 0; i < 5; ++i) {
    *colors[i] = image(kColorFormats[i],
                       VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT |
                           VK_IMAGE_USAGE_SAMPLED_BIT,
                       kColorNames[i]);
    resources.set(kColorNames[i], *colors[i]);
  }
  resources.set(res::kDepth, m_depth);

  m_sceneSet = SceneSet(device, scene, resources.buffer(res::kCamera));
  const VkDescriptorSetLayout sets[] = {m_sceneSet.layout().handle()};
  const VkPushConstantRange push{VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0,
                                 sizeof(shader::GbufferPush)};
  m_layout = vk::PipelineLayout(device, sets, std::span(&push, 1), "gbuffer");
  const auto vert = vk::ShaderModule::fromFile(device, spirvDir() / "passes/gbuffer.vert.spv");
  const auto frag = vk::ShaderModule::fromFile(device, spirvDir() / "passes/gbuffer.frag.spv");
  vk::GraphicsPipelineDesc desc;
  desc.colorFormats.assign(std::begin(kColorFormats), std::end(kColorFormats));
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

void GbufferPass::execute(FrameContext& ctx) {
  const VkExtent2D extent{ctx.settings.width, ctx.settings.height};
  VkClearValue zero{};
  VkClearValue noMaterial{};
  noMaterial.color = {{0.0f, 0.0f, 0.0f, -1.0f}};  // w: material index / class -1 = background
  VkClearValue far{};
  far.depthStencil = {1.0f, 0};
  const vk::RenderingAttachment colors[] = {
      vk::attachment(m_position, zero), vk::attachment(m_normal, noMaterial),
      vk::attachment(m_albedo, zero), vk::attachment(m_material, noMaterial),
      vk::attachment(m_motion, zero)};
  const vk::RenderingAttachment depth = vk::attachment(m_depth, far);
  vk::cmdBeginRendering(ctx.cmd, colors, &depth, extent);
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
