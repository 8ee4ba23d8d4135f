#include "caustic_harness.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <glm/gtc/matrix_transform.hpp>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "caustics/bake/baker.h"
#include "caustics/image/image.h"
#include "caustics/rt/rt_pipeline.h"
#include "caustics/rt/sbt.h"
#include "caustics/vk/descriptors.h"
#include "caustics/vk/device.h"
#include "caustics/vk/pipeline.h"
#include "caustics/vk/transfer.h"
#include "shared/caustics.h"

namespace caustics::test {

TestMesh makeQuad(glm::vec3 corner, glm::vec3 edgeU, glm::vec3 edgeV, glm::vec3 normal,
                  uint32_t material) {
  TestMesh m;
  m.positions = {corner, corner + edgeU, corner + edgeU + edgeV, corner + edgeV};
  m.normals.assign(4, glm::normalize(normal));
  m.material = material;
  const bool ccw = glm::dot(glm::cross(edgeU, edgeV), normal) > 0.0f;
  m.indices =
      ccw ? std::vector<uint32_t>{0, 1, 2, 0, 2, 3} : std::vector<uint32_t>{0, 2, 1, 0, 3, 2};
  return m;
}

TestMesh makeSphere(glm::vec3 centre, float radius, uint32_t rings, uint32_t segments,
                    uint32_t material) {
  TestMesh m;
  m.material = material;
  for (uint32_t r = 0; r <= rings; ++r) {
    const float theta = 3.14159265f * float(r) / float(rings);
    for (uint32_t s = 0; s <= segments; ++s) {
      const float phi = 2.0f * 3.14159265f * float(s) / float(segments);
      const glm::vec3 n(std::sin(theta) * std::cos(phi), std::cos(theta),
                        std::sin(theta) * std::sin(phi));
      m.positions.push_back(centre + radius * n);
      m.normals.push_back(n);
    }
  }
  for (uint32_t r = 0; r < rings; ++r) {
    for (uint32_t s = 0; s < segments; ++s) {
      const uint32_t a = r * (segments + 1) + s, b = a + segments + 1;
      // Counter-clockwise seen from outside (theta grows downward, phi toward +z).
      if (r > 0) m.indices.insert(m.indices.end(), {a, a + 1, b});
      if (r + 1 < rings) m.indices.insert(m.indices.end(), {a + 1, b + 1, b});
    }
  }
  return m;
}

TestMaterial solidGlass() {
  TestMaterial m(glm::vec4(1.0f), 0.0f, 0.0f);
  m.extra = {{"extensions",
              {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
               {"KHR_materials_volume", {{"thicknessFactor", 1.0}}},
               {"KHR_materials_ior", {{"ior", 1.5}}}}}};
  return m;
}

TestMesh makeDisc(glm::vec3 centre, float radius, glm::vec3 normal, uint32_t segments,
                  uint32_t material) {
  TestMesh m;
  m.material = material;
  const glm::vec3 n = glm::normalize(normal);
  const glm::vec3 t = glm::normalize(std::abs(n.y) < 0.9f ? glm::cross(n, glm::vec3(0, 1, 0))
                                                          : glm::cross(n, glm::vec3(1, 0, 0)));
  const glm::vec3 b = glm::cross(n, t);  // (t, b, n) right-handed: t -> b is counter-clockwise
  m.positions.push_back(centre);
  m.normals.push_back(n);
  for (uint32_t i = 0; i < segments; ++i) {
    const float phi = 2.0f * 3.14159265f * float(i) / float(segments);
    m.positions.push_back(centre + radius * (std::cos(phi) * t + std::sin(phi) * b));
    m.normals.push_back(n);
  }
  for (uint32_t i = 0; i < segments; ++i)
    m.indices.insert(m.indices.end(), {0u, 1u + i, 1u + (i + 1) % segments});
  return m;
}

std::filesystem::path writeGltf(const std::filesystem::path& dir, const std::string& name,
                                const std::vector<TestMesh>& meshes,
                                const std::vector<TestMaterial>& materials,
                                const std::vector<TestPointLight>& lights,
                                const std::vector<TestDirectionalLight>& directional,
                                const nlohmann::json& sceneExtras) {
  using nlohmann::json;
  std::filesystem::create_directories(dir);
  std::vector<uint8_t> bin;
  json views = json::array(), accessors = json::array(), jmeshes = json::array(),
       nodes = json::array(), sceneNodes = json::array();
  auto addView = [&](const void* data, size_t bytes) {
    const size_t offset = bin.size();
    bin.resize(offset + bytes);
    std::memcpy(bin.data() + offset, data, bytes);
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bytes}});
    return views.size() - 1;
  };
  for (const TestMesh& m : meshes) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : m.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    std::vector<glm::vec2> uv = m.uvs;
    uv.resize(m.positions.size(), glm::vec2(0.0f));
    const size_t n = m.positions.size();
    accessors.push_back({{"bufferView", addView(m.positions.data(), n * 12)},
                         {"componentType", 5126},
                         {"count", n},
                         {"type", "VEC3"},
                         {"min", {lo.x, lo.y, lo.z}},
                         {"max", {hi.x, hi.y, hi.z}}});
    accessors.push_back({{"bufferView", addView(m.normals.data(), n * 12)},
                         {"componentType", 5126},
                         {"count", n},
                         {"type", "VEC3"}});
    accessors.push_back({{"bufferView", addView(uv.data(), n * 8)},
                         {"componentType", 5126},
                         {"count", n},
                         {"type", "VEC2"}});
    accessors.push_back({{"bufferView", addView(m.indices.data(), m.indices.size() * 4)},
                         {"componentType", 5125},
                         {"count", m.indices.size()},
                         {"type", "SCALAR"}});
    const size_t a = accessors.size() - 4;
    jmeshes.push_back(
        {{"primitives",
          {{{"attributes", {{"POSITION", a}, {"NORMAL", a + 1}, {"TEXCOORD_0", a + 2}}},
            {"indices", a + 3},
            {"material", m.material}}}}});
    sceneNodes.push_back(nodes.size());
    nodes.push_back({{"mesh", jmeshes.size() - 1}});
  }
  json jlights = json::array();
  for (size_t i = 0; i < lights.size(); ++i) {
    jlights.push_back(
        {{"type", "point"}, {"color", {1.0, 1.0, 1.0}}, {"intensity", lights[i].intensity}});
    sceneNodes.push_back(nodes.size());
    const glm::vec3 p = lights[i].position;
    nodes.push_back({{"translation", {p.x, p.y, p.z}},
                     {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
  }
  for (const TestDirectionalLight& l : directional) {
    // glTF directional lights shine along the node's local -z: rotate -z onto the direction
    // (half-way quaternion; the direction must not be +z).
    const glm::vec3 from(0.0f, 0.0f, -1.0f), to = glm::normalize(l.direction);
    const glm::vec3 axis = glm::cross(from, to);
    const glm::vec4 q = glm::normalize(glm::vec4(axis, 1.0f + glm::dot(from, to)));
    sceneNodes.push_back(nodes.size());
    nodes.push_back({{"rotation", {q.x, q.y, q.z, q.w}},
                     {"extensions", {{"KHR_lights_punctual", {{"light", jlights.size()}}}}}});
    json jl = {{"type", "directional"}, {"color", {1.0, 1.0, 1.0}}, {"intensity", l.intensity}};
    if (l.angularDiameter > 0.0f) jl["extras"] = {{"angularDiameter", l.angularDiameter}};
    jlights.push_back(jl);
  }
  json jmaterials = json::array(), images = json::array(), textures = json::array();
  for (const TestMaterial& m : materials) {
    json pbr = {{"baseColorFactor", {m.baseColor.r, m.baseColor.g, m.baseColor.b, m.baseColor.a}},
                {"metallicFactor", m.metallic},
                {"roughnessFactor", m.roughness}};
    if (!m.baseColorTexture.empty()) {
      pbr["baseColorTexture"] = {{"index", textures.size()}};
      textures.push_back({{"source", images.size()}});
      images.push_back({{"uri", m.baseColorTexture}});
    }
    json jm = {{"pbrMetallicRoughness", pbr}};
    for (const auto& [k, v] : m.extra.items())
      jm[k] = v;
    jmaterials.push_back(jm);
  }
  json doc = {{"asset", {{"version", "2.0"}}},
              {"extensionsUsed", {"KHR_lights_punctual"}},
              {"extensions", {{"KHR_lights_punctual", {{"lights", jlights}}}}},
              {"scene", 0},
              {"scenes", {{{"nodes", sceneNodes}}}},
              {"nodes", nodes},
              {"meshes", jmeshes},
              {"materials", jmaterials},
              {"buffers", {{{"uri", name + ".bin"}, {"byteLength", bin.size()}}}},
              {"bufferViews", views},
              {"accessors", accessors}};
  if (!sceneExtras.is_null()) doc["scenes"][0]["extras"] = sceneExtras;
  std::vector<std::string> used = {"KHR_lights_punctual"};
  for (const auto& jm : jmaterials)
    if (jm.contains("extensions"))
      for (const auto& [k, v] : jm["extensions"].items())
        if (std::find(used.begin(), used.end(), k) == used.end()) used.push_back(k);
  doc["extensionsUsed"] = used;
  if (!images.empty()) {
    doc["images"] = images;
    doc["textures"] = textures;
  }
  const auto gltf = dir / (name + ".gltf");
  std::ofstream(dir / (name + ".bin"), std::ios::binary)
      .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
  std::ofstream(gltf) << doc.dump(1);
  return gltf;
}

formats::Package bake(const std::filesystem::path& gltf) {
  bake::BakeOptions o;
  o.input = gltf;
  return bake::bakeScene(o).package;
}

shader::GpuCamera makeCamera(glm::vec3 position, glm::vec3 target, glm::vec3 up, float yfov,
                             uint32_t width, uint32_t height) {
  shader::GpuCamera c{};
  c.aspect = float(width) / float(height);
  c.view = glm::lookAtRH(position, target, up);
  c.proj = glm::perspectiveRH_ZO(yfov, c.aspect, 0.05f, 100.0f);
  c.proj[1][1] *= -1.0f;  // Vulkan: NDC y down, image row 0 at the top
  c.viewInverse = glm::inverse(c.view);
  c.projInverse = glm::inverse(c.proj);
  c.viewProj = c.proj * c.view;
  c.position = position;
  c.tanHalfFovY = std::tan(0.5f * yfov);
  c.resolution = glm::vec2(float(width), float(height));
  return c;
}

// The ray-traced stand-in for the G-buffer pass (positions only).
struct CausticHarness::GbufferPipeline {
  vk::DescriptorSetLayout setLayout;
  vk::PipelineLayout layout;
  rt::RtPipeline pipeline;
  rt::ShaderBindingTable sbt;
  vk::DescriptorPool pool;
};

CausticHarness::CausticHarness(vk::Device& device, formats::Package package,
                               const std::filesystem::path& gltf, const shader::GpuCamera& camera,
                               const passes::FrameSettings& settings,
                               const passes::CausticOptions& options)
    : m_device(&device), m_camera(camera), m_settings(settings) {
  m_scene = std::make_unique<scene::GpuScene>(device, std::move(package), gltf);
  m_fixedPoint = passes::causticsFixedPoint(device, options);

  vk::BufferDesc cb;
  cb.size = sizeof(shader::GpuCamera);
  cb.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT;
  cb.name = "camera";
  m_cameraBuffer = vk::Buffer(device, cb);
  vk::uploadBuffer(device, m_cameraBuffer, std::span<const shader::GpuCamera>(&m_camera, 1));
  vk::ImageDesc id;
  id.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  id.width = settings.width;
  id.height = settings.height;
  id.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  id.name = "gbuffer.position";
  m_position = vk::Image(device, id);
  m_resources.set(passes::res::kCamera, m_cameraBuffer);
  m_resources.set(passes::res::kPosition, m_position);

  // G-buffer positions by primary rays.
  {
    constexpr VkShaderStageFlags kStages = VK_SHADER_STAGE_RAYGEN_BIT_KHR |
                                           VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR |
                                           VK_SHADER_STAGE_MISS_BIT_KHR;
    GbufferPipeline g;
    auto b = [&](uint32_t i, VkDescriptorType t, const char* n) {
      return vk::DescriptorBinding{i, t, 1, kStages, false, false, n};
    };
    g.setLayout = vk::DescriptorSetLayout(
        device,
        {b(0, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, "tlas"),
         b(1, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "vertices"),
         b(2, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "indices"),
         b(3, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "geometries"),
         b(4, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "instances"),
         b(5, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "materials"),
         b(8, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, "camera"),
         b(9, VK_DESCRIPTOR_TYPE_STORAGE_IMAGE, "position"),
         {shader::kCausticBindingTextures, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
          m_scene->textureCount(), kStages, true, false, "textures"}},
        "test gbuffer");
    const VkPushConstantRange range{kStages, 0, sizeof(shader::CausticPush)};
    const VkDescriptorSetLayout h = g.setLayout.handle();
    g.layout = vk::PipelineLayout(device, std::span(&h, 1), std::span(&range, 1), "test gbuffer");
    const std::string dir = CAUSTICS_SPIRV_DIR;
    const auto rgen = vk::ShaderModule::fromFile(device, dir + "/tests/caustics_gbuffer.rgen.spv");
    const auto miss = vk::ShaderModule::fromFile(device, dir + "/passes/caustic.rmiss.spv");
    const auto chit = vk::ShaderModule::fromFile(device, dir + "/passes/caustic.rchit.spv");
    rt::RtPipelineBuilder builder;
    builder.addRaygen(rgen);
    builder.addMiss(miss);
    builder.addTriangleHitGroup(&chit);
    g.pipeline = builder.build(device, g.layout, "test gbuffer");
    g.sbt = rt::ShaderBindingTable(device, g.pipeline, rt::SbtRecords::onePerGroup(g.pipeline),
                                   "test gbuffer");
    const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&g.setLayout, 1}};
    g.pool = vk::DescriptorPool(device, sets, "test gbuffer");
    VkDescriptorSet set = g.pool.allocate(g.setLayout, 0, "test gbuffer");
    vk::DescriptorWriter w(g.setLayout);
    w.accelerationStructure(0, m_scene->tlas())
        .buffer(1, m_scene->vertices())
        .buffer(2, m_scene->indices())
        .buffer(3, m_scene->geometries())
        .buffer(4, m_scene->instances())
        .buffer(5, m_scene->materials())
        .buffer(8, m_cameraBuffer)
        .image(9, m_position, VK_IMAGE_LAYOUT_GENERAL);
    for (uint32_t i = 0; i < m_scene->textureCount(); ++i) {
      w.image(shader::kCausticBindingTextures, m_scene->texture(i),
              VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, m_scene->sampler(), i);
    }
    w.update(device, set);
    device.submitOnce([&](vk::CommandBuffer& cmd) {
      cmd.transition(m_cameraBuffer, vk::state::kRayTracingRead);
      cmd.transition(m_position, vk::state::kRayTracingReadWrite);
      cmd.bindPipeline(g.pipeline.pipeline());
      cmd.bindDescriptorSet(g.pipeline.pipeline(), 0, set);
      g.sbt.cmdTraceRays(cmd, settings.width, settings.height);
    });
    vk::StagingBatch batch(device);
    const size_t idx = batch.download(m_position);
    batch.submitAndWait();
    const auto bytes = batch.readback(idx);
    m_positions.resize(size_t(settings.width) * settings.height);
    std::memcpy(m_positions.data(), bytes.data(), m_positions.size() * sizeof(glm::vec4));
  }

  passes::addCausticPasses(m_graph, options);
  m_graph.setScene(*m_scene, m_resources, settings);
}

CausticHarness::~CausticHarness() = default;

std::vector<glm::vec3> CausticHarness::frame(const passes::FrameSettings& settings) {
  m_device->submitOnce([&](vk::CommandBuffer& cmd) {
    passes::FrameContext ctx{*m_device, cmd, *m_scene, m_resources, settings, m_camera};
    m_ran = m_graph.execute(ctx, nullptr);
  });
  m_words =
      vk::readBufferAs<uint32_t>(*m_device, m_resources.buffer(passes::res::kCausticsIllumination));
  return passes::decodeCaustics(m_words, m_fixedPoint);
}

std::vector<glm::vec3> CausticHarness::accumulate(passes::FrameSettings settings, uint32_t frames) {
  std::vector<glm::vec3> sum;
  for (uint32_t f = 0; f < frames; ++f) {
    settings.frame = f;
    const auto one = frame(settings);
    if (sum.empty()) sum.assign(one.size(), glm::vec3(0.0f));
    for (size_t i = 0; i < one.size(); ++i)
      sum[i] += one[i];
  }
  for (auto& v : sum)
    v /= float(frames);
  return sum;
}

std::map<std::string, double> CausticHarness::stats() const {
  for (const auto& p : m_graph.passes()) {
    if (p->name() == "caustic_trace") return p->stats();
  }
  throw std::runtime_error("no caustic_trace pass in the graph");
}

uint32_t CausticHarness::lightMapDraws() const {
  for (const auto& p : m_graph.passes()) {
    if (auto* maps = dynamic_cast<const passes::LightMapsPass*>(p.get()))
      return maps->drawsRecorded();
  }
  throw std::runtime_error("no light_maps pass in the graph");
}

std::vector<glm::vec4> CausticHarness::lightMapPositions(uint32_t layer, uint32_t array) {
  vk::Image& img = m_resources.image(passes::lightMapName("lm_position", array));
  vk::StagingBatch batch(*m_device);
  const size_t idx = batch.download(img);
  batch.submitAndWait();
  const auto bytes = batch.readback(idx);
  const size_t texels = size_t(img.desc().width) * img.desc().height;
  std::vector<glm::vec4> out(texels);
  std::memcpy(out.data(), bytes.data() + layer * texels * sizeof(glm::vec4),
              texels * sizeof(glm::vec4));
  return out;
}

void writePng(const std::filesystem::path& path, uint32_t width, uint32_t height,
              const std::vector<glm::vec3>& rgb, float exposure) {
  image::Layer layer = image::makeLayer("", {"R", "G", "B"}, width, height);
  for (size_t i = 0; i < rgb.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      layer.pixels[3 * i + size_t(c)] = rgb[i][c];
  }
  image::ToneMap tm;
  tm.exposure = exposure;
  image::writePng(path, width, height, layer, tm);
}

}  // namespace caustics::test
