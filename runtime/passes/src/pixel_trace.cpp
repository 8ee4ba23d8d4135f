#include "caustics/passes/render_passes.h"

#include <algorithm>
#include <iterator>

#include "caustics/rt/rt_pipeline.h"
#include "caustics/scene/gpu_scene.h"
#include "caustics/vk/device.h"
#include "shared/caustics.h"
#include "shared/render_passes.h"

namespace caustics::passes {
namespace {
const char* const kGbufferInputs[] = {res::kPosition, res::kNormal, res::kAlbedo, res::kMaterial,
                                      res::kCoat};
const uint32_t kGbufferBindings[] = {shader::kPassBindingPosition, shader::kPassBindingNormal,
                                     shader::kPassBindingAlbedo, shader::kPassBindingMaterial,
                                     shader::kPassBindingCoat};
static_assert(std::size(kGbufferInputs) == std::size(kGbufferBindings));
}  // namespace

PixelTracePass::PixelTracePass(std::string name, std::string output, std::string raygen,
                               bool observation, std::string sampledOutput)
    : m_name(std::move(name)),
      m_output(std::move(output)),
      m_sampledOutput(std::move(sampledOutput)),
      m_raygen(std::move(raygen)),
      m_observation(observation) {}

PassIo PixelTracePass::io() const {
  PassIo io;
  io.inputs.push_back({res::kCamera, ResourceKind::Buffer, vk::state::kRayTracingRead, false});
  for (const char* n : kGbufferInputs) {
    io.inputs.push_back({n, ResourceKind::Image, vk::state::kRayTracingRead, false});
  }
  io.outputs.push_back({m_output, ResourceKind::Image, vk::state::kRayTracingReadWrite, false});
  if (!m_sampledOutput.empty()) {
    io.outputs.push_back(
        {m_sampledOutput, ResourceKind::Image, vk::state::kRayTracingReadWrite, false});
    io.outputs.push_back(
        {res::kDirectSampledWords, ResourceKind::Buffer, vk::state::kRayTracingReadWrite, false});
  }
  return io;
}

void PixelTracePass::setScene(scene::GpuScene& scene, FrameResources& resources,
                              const FrameSettings& settings) {
  using namespace shader;
  vk::Device& device = scene.device();
  m_image = makeFrameImage(device, settings.width, settings.height, m_output);
  resources.set(m_output, m_image);
  if (!m_sampledOutput.empty()) {
    m_sampledImage = makeFrameImage(device, settings.width, settings.height, m_sampledOutput);
    resources.set(m_sampledOutput, m_sampledImage);
    vk::BufferDesc b;
    b.size = VkDeviceSize(settings.width) * settings.height * shader::kCausticWordsPerPixel *
             sizeof(uint32_t);
    b.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    b.name = res::kDirectSampledWords;
    m_sampledWords = vk::Buffer(device, b);
    resources.set(res::kDirectSampledWords, m_sampledWords);
  }

  m_sceneSet = SceneSet(device, scene, resources.buffer(res::kCamera));
  const VkShaderStageFlags rgen = VK_SHADER_STAGE_RAYGEN_BIT_KHR;
  const VkDescriptorType img = VK_DESCRIPTOR_TYPE_STORAGE_IMAGE;
  std::vector<vk::DescriptorBinding> bindings = {
      {kPassBindingPosition, img, 1, rgen, false, false, "position"},
      {kPassBindingNormal, img, 1, rgen, false, false, "normal"},
      {kPassBindingAlbedo, img, 1, rgen, false, false, "albedo"},
      {kPassBindingMaterial, img, 1, rgen, false, false, "material"},
      {kPassBindingCoat, img, 1, rgen, false, false, "coat"},
      {kPassBindingOutput, img, 1, rgen, false, false, "output"}};
  if (!m_sampledOutput.empty()) {
    bindings.push_back({kPassBindingSampled, img, 1, rgen, false, false, "sampled"});
    bindings.push_back({kPassBindingSampledWords, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1, rgen, false,
                        false, "sampled words"});
  }
  m_setLayout = vk::DescriptorSetLayout(device, bindings, m_name);
  const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&m_setLayout, 1}};
  m_pool = vk::DescriptorPool(device, sets, m_name);
  m_set = m_pool.allocate(m_setLayout, 0, m_name);
  vk::DescriptorWriter w(m_setLayout);
  for (size_t i = 0; i < std::size(kGbufferInputs); ++i) {
    w.image(kGbufferBindings[i], resources.image(kGbufferInputs[i]), VK_IMAGE_LAYOUT_GENERAL);
  }
  w.image(kPassBindingOutput, m_image, VK_IMAGE_LAYOUT_GENERAL);
  if (!m_sampledOutput.empty()) {
    w.image(kPassBindingSampled, m_sampledImage, VK_IMAGE_LAYOUT_GENERAL);
    w.buffer(kPassBindingSampledWords, m_sampledWords);
  }
  w.update(device, m_set);

  const VkDescriptorSetLayout layouts[] = {m_sceneSet.layout().handle(), m_setLayout.handle()};
  const VkPushConstantRange push{rgen, 0, sizeof(TracePush)};
  m_layout = vk::PipelineLayout(device, layouts, std::span(&push, 1), m_name);

  const std::filesystem::path dir = spirvDir() / "passes";
  const auto raygen = vk::ShaderModule::fromFile(device, dir / (m_raygen + ".rgen.spv"));
  const auto shadowMiss = vk::ShaderModule::fromFile(device, dir / "shadow.rmiss.spv");
  rt::RtPipelineBuilder b;
  b.addRaygen(raygen);
  b.addMiss(shadowMiss);  // miss 0: shadow rays (common/lighting.glsl)
  // Observation paths and shading's camera rays (emissive textures) find surfaces: miss 1 and
  // the closest hit report them (common/payload.glsl); shadow rays skip the closest hit.
  const auto miss = vk::ShaderModule::fromFile(device, dir / "observation.rmiss.spv");
  const auto chit = vk::ShaderModule::fromFile(device, dir / "observation.rchit.spv");
  // MASK / BLEND geometries (non-opaque) run the alpha test (common/alpha_test.glsl).
  const auto alphaTest = vk::ShaderModule::fromFile(device, dir / "alpha_test.rahit.spv");
  b.addMiss(miss);  // miss 1: the path leaves the scene
  b.addTriangleHitGroup(&chit, &alphaTest);
  m_pipeline = b.build(device, m_layout, m_name);
  m_sbt =
      rt::ShaderBindingTable(device, m_pipeline, rt::SbtRecords::onePerGroup(m_pipeline), m_name);
}

void PixelTracePass::execute(FrameContext& ctx) {
  const shader::TracePush push{ctx.settings.seed, ctx.settings.frame, ctx.settings.observationDepth,
                               static_cast<uint32_t>(ctx.scene.package().lights.size()),
                               std::max(ctx.settings.observationRayBudget, 1u)};
  ctx.cmd.bindPipeline(m_pipeline.pipeline());
  ctx.cmd.bindDescriptorSet(m_pipeline.pipeline(), 0, m_sceneSet.set());
  ctx.cmd.bindDescriptorSet(m_pipeline.pipeline(), 1, m_set);
  ctx.cmd.pushConstants(m_layout, VK_SHADER_STAGE_RAYGEN_BIT_KHR, push);
  m_sbt.cmdTraceRays(ctx.cmd, ctx.settings.width, ctx.settings.height);
  // Upper bound of rays (the shader returns early on background / diffuse pixels).
  const double pixels = double(ctx.settings.width) * ctx.settings.height;
  const double lights = double(push.lightCount);
  m_stats["rays_traced_max"] =
      m_observation
          ? pixels * (double(push.rayBudget) + shader::kObservationMaxBranches * push.maxDepth) *
                (1.0 + lights)
          : pixels * lights;
}

std::unique_ptr<Pass> makeShadingPass() {
  return std::make_unique<PixelTracePass>("shading", res::kDirect, "shading", false,
                                          res::kDirectSampled);
}

std::unique_ptr<Pass> makeObservationPass() {
  return std::make_unique<PixelTracePass>("observation", res::kObservation, "observation", true);
}

}  // namespace caustics::passes
