#include "caustics/scene/gpu_scene.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>

#include <glm/gtc/type_ptr.hpp>

#include "caustics/formats/package_io.h"
#include "caustics/formats/texture_transform.h"
#include "caustics/image/image.h"
#include "caustics/rt/blas.h"
#include "caustics/rt/tlas.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/transfer.h"
#include "gltf_images.h"
#include "shared/material.h"

namespace caustics::scene {
namespace {

glm::vec3 toVec3(const formats::Vec3& v) {
  return {v[0], v[1], v[2]};
}
glm::vec4 toVec4(const formats::Vec4& v) {
  return {v[0], v[1], v[2], v[3]};
}
glm::mat4 toMat4(const formats::Mat4& m) {
  return glm::make_mat4(m.data());
}

// Every read use of the scene's (read-only) buffers: one barrier after the upload covers all of
// them, so passes need no barriers for scene data.
constexpr vk::ResourceState kSceneRead{
    VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT |
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_RAY_TRACING_SHADER_BIT_KHR |
        VK_PIPELINE_STAGE_2_ACCELERATION_STRUCTURE_BUILD_BIT_KHR,
    VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT, VK_IMAGE_LAYOUT_UNDEFINED};

// The batch keeps a pointer to the destination: `dst` must stay where it is until the submit.
template <class T>
void makeBuffer(vk::Buffer& dst, vk::Device& device, vk::StagingBatch& batch,
                const std::vector<T>& items, VkBufferUsageFlags usage, const std::string& name) {
  vk::BufferDesc d;
  // Never 0 bytes: empty sections (no lights) still bind a valid buffer.
  d.size = std::max<VkDeviceSize>(sizeof(T) * items.size(), 16);
  d.usage = usage | VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  d.name = name;
  dst = vk::Buffer(device, d);
  if (!items.empty()) {
    batch.upload(dst, std::as_bytes(std::span(items.data(), items.size())));
  }
}

}  // namespace

formats::Package loadPackage(const std::filesystem::path& gltfPath,
                             const std::filesystem::path& packagePath) {
  if (!std::filesystem::exists(gltfPath)) {
    throw std::runtime_error(gltfPath.string() + ": glTF file not found");
  }
  if (!std::filesystem::exists(packagePath)) {
    throw std::runtime_error(packagePath.string() + ": package file not found");
  }
  formats::Package p = formats::readPackage(packagePath);
  if (!p.source.files.empty() &&
      std::filesystem::path(p.source.files.front().path).filename() != gltfPath.filename()) {
    throw std::runtime_error("package " + packagePath.string() + " was baked from '" +
                             p.source.files.front().path + "', not from " + gltfPath.string());
  }
  const std::string stale = formats::checkSourceCurrent(p.source, gltfPath.parent_path());
  if (!stale.empty()) {
    throw std::runtime_error("package " + packagePath.string() + " is stale: " + stale +
                             " (re-bake it with caustics-bake)");
  }
  return p;
}

shader::GpuMaterial toGpuMaterial(const formats::MaterialRecord& m,
                                  const std::vector<int32_t>& imageToTexture) {
  const formats::MaterialParams& p = m.params;
  auto texture = [&](int32_t image) {
    return image >= 0 && static_cast<size_t>(image) < imageToTexture.size()
               ? imageToTexture[static_cast<size_t>(image)]
               : -1;
  };
  shader::GpuMaterial g{};
  g.baseColor = toVec4(p.baseColor);
  g.metallic = p.metallic;
  g.roughness = p.roughness;
  g.transmission = p.transmission;
  g.ior = p.ior;
  g.specularColor = toVec3(p.specularColor);
  g.specularFactor = p.specularFactor;
  g.attenuationColor = toVec3(p.attenuationColor);
  g.attenuationDistance = p.attenuationDistance;
  g.emissive = toVec3(p.emissive) * p.emissiveStrength;
  g.thickness = p.thickness;
  g.baseColorTexture = texture(p.baseColorImage);
  g.metallicRoughnessTexture = texture(p.metallicRoughnessImage);
  g.normalTexture = texture(p.normalImage);
  g.transmissionTexture = texture(p.transmissionImage);
  g.emissiveTexture = -1;  // sRGB: set by the caller from its sRGB map
  g.materialClass = static_cast<uint32_t>(m.cls);
  g.doubleSided = p.doubleSided ? 1u : 0u;
  g.normalScale = 1.0f;  // the glTF's factor is applied by the caller (not in the package)
  g.alphaMode = static_cast<uint32_t>(p.alphaMode);
  g.alphaCutoff = p.alphaCutoff;
  g.clearcoat = p.clearcoat;
  g.clearcoatRoughness = p.clearcoatRoughness;
  g.clearcoatTexture = texture(p.clearcoatImage);
  g.clearcoatRoughnessTexture = texture(p.clearcoatRoughnessImage);
  g.clearcoatNormalTexture = texture(p.clearcoatNormalImage);
  g.clearcoatNormalScale = p.clearcoatNormalScale;
  g.dispersion = p.dispersion;
  // KHR_texture_transform as two rows of [M | offset] (formats::textureTransformRows).
  for (uint32_t s = 0; s < formats::kTextureSlotCount; ++s) {
    const formats::TextureTransformRows rows =
        formats::textureTransformRows(p.textureTransforms[s]);
    g.uvRow0[s] = glm::vec3(glm::dvec3(rows.row0[0], rows.row0[1], rows.row0[2]));
    g.uvRow1[s] = glm::vec3(glm::dvec3(rows.row1[0], rows.row1[1], rows.row1[2]));
  }
  return g;
}
static_assert(shader::kTextureSlotCount == formats::kTextureSlotCount &&
                  shader::kSlotBaseColor == formats::kSlotBaseColor &&
                  shader::kSlotMetallicRoughness == formats::kSlotMetallicRoughness &&
                  shader::kSlotNormal == formats::kSlotNormal &&
                  shader::kSlotTransmission == formats::kSlotTransmission &&
                  shader::kSlotEmissive == formats::kSlotEmissive &&
                  shader::kSlotClearcoat == formats::kSlotClearcoat &&
                  shader::kSlotClearcoatRoughness == formats::kSlotClearcoatRoughness &&
                  shader::kSlotClearcoatNormal == formats::kSlotClearcoatNormal,
              "shared/scene_types.h's texture slots are formats::TextureSlot");
static_assert(shader::kAlphaOpaque == uint32_t(formats::AlphaMode::Opaque) &&
                  shader::kAlphaMask == uint32_t(formats::AlphaMode::Mask) &&
                  shader::kAlphaBlend == uint32_t(formats::AlphaMode::Blend),
              "shared/scene_types.h's alpha modes are formats::AlphaMode");

shader::GpuLight toGpuLight(const formats::LightRecord& l) {
  shader::GpuLight g{};
  g.position = toVec3(l.position);
  g.type = static_cast<uint32_t>(l.type);
  const glm::vec3 d = toVec3(l.direction);
  g.direction = glm::length(d) > 0.0f ? glm::normalize(d) : glm::vec3(0, 0, -1);
  g.range = l.range;
  g.intensity = toVec3(l.color) * l.intensity;
  if (l.type == formats::LightType::Spot) {
    g.cosInnerCone = std::cos(l.innerConeAngle);
    g.cosOuterCone = std::cos(l.outerConeAngle);
  } else {
    // No cone: spotFalloff is never evaluated for point/directional lights.
    g.cosInnerCone = 1.0f;
    g.cosOuterCone = -1.0f;
  }
  g.culled = l.culled ? 1u : 0u;
  // A directional source's angular radius: half its diameter.
  g.cosSourceRadius = l.type == formats::LightType::Directional && l.angularDiameter > 0.0f
                          ? std::cos(0.5f * l.angularDiameter)
                          : 1.0f;
  g.twoSided = l.twoSided ? 1u : 0u;
  g.area = l.area;
  g.radius = l.radius;
  return g;
}

shader::GpuLightView toGpuLightView(const formats::LightViewRecord& v) {
  shader::GpuLightView g{};
  g.view = toMat4(v.view);
  g.proj = toMat4(v.proj);
  g.viewInverse = glm::inverse(g.view);
  g.light = v.light;
  g.projection = static_cast<uint32_t>(v.projection);
  g.resolution = v.resolution;
  g.textureArray = v.textureArray;
  g.layer = v.layer;
  g.rayBudget = v.rayBudget;
  return g;
}

std::vector<shader::GpuGeometry> toGpuGeometries(const formats::Package& p) {
  std::vector<shader::GpuGeometry> out;
  for (const auto& mesh : p.meshes) {
    for (const auto& g : mesh.geometries) {
      out.push_back({g.firstVertex, g.firstIndex, g.indexCount, g.material});
    }
  }
  return out;
}

std::vector<shader::GpuInstance> toGpuInstances(const formats::Package& p) {
  std::vector<uint32_t> firstGeometry(p.meshes.size() + 1, 0);
  for (size_t m = 0; m < p.meshes.size(); ++m) {
    firstGeometry[m + 1] = firstGeometry[m] + static_cast<uint32_t>(p.meshes[m].geometries.size());
  }
  std::vector<shader::GpuInstance> out;
  for (size_t i = 0; i < p.instances.size(); ++i) {
    const formats::InstanceRecord& r = p.instances[i];
    if (r.mesh >= p.meshes.size()) {
      throw std::runtime_error("instance " + std::to_string(i) + " ('" + r.name +
                               "') references mesh " + std::to_string(r.mesh) + " of " +
                               std::to_string(p.meshes.size()));
    }
    shader::GpuInstance g{};
    g.objectToWorld = toMat4(r.transform);
    g.normalToWorld = glm::transpose(glm::inverse(g.objectToWorld));
    g.mesh = r.mesh;
    g.firstGeometry = firstGeometry[r.mesh];
    g.geometryCount = static_cast<uint32_t>(p.meshes[r.mesh].geometries.size());
    g.mask = i < p.asInstances.size() ? p.asInstances[i].mask : 0xFFu;
    out.push_back(g);
  }
  return out;
}

struct GpuScene::Impl {
  explicit Impl(vk::Device& device) : tlas(device, "scene") {}
  rt::TlasBuilder tlas;
  vk::Sampler sampler, environmentSampler;
};

GpuScene::GpuScene(vk::Device& device, formats::Package package,
                   const std::filesystem::path& gltfPath)
    : m_device(&device), m_package(std::move(package)), m_impl(std::make_unique<Impl>(device)) {
  const formats::Package& p = m_package;
  if (p.asInstances.size() != p.instances.size()) {
    throw std::runtime_error("package: " + std::to_string(p.asInstances.size()) +
                             " AS instances for " + std::to_string(p.instances.size()) +
                             " instances");
  }

  // Textures: one per (glTF image, colour space) the materials use; base colour is sRGB-encoded
  // (glTF 2.0 §3.9.2), every other map is linear.
  std::map<std::pair<int32_t, bool>, int32_t> textureOf;
  std::vector<std::pair<int32_t, bool>> wanted;
  for (const auto& m : p.materials) {
    const std::pair<int32_t, bool> uses[] = {{m.params.baseColorImage, true},
                                             {m.params.metallicRoughnessImage, false},
                                             {m.params.normalImage, false},
                                             {m.params.transmissionImage, false},
                                             {m.params.emissiveImage, true},
                                             {m.params.clearcoatImage, false},
                                             {m.params.clearcoatRoughnessImage, false},
                                             {m.params.clearcoatNormalImage, false}};
    for (const auto& u : uses) {
      if (u.first >= 0 && !textureOf.count(u)) {
        textureOf[u] = static_cast<int32_t>(wanted.size());
        wanted.push_back(u);
      }
    }
  }
  vk::StagingBatch batch(device);
  std::vector<std::vector<uint8_t>> texels;
  std::unique_ptr<GltfImageSource> images;
  if (!wanted.empty()) images = std::make_unique<GltfImageSource>(gltfPath);
  for (const auto& [image, srgb] : wanted) {
    DecodedImage decoded = images->decode(image);
    vk::ImageDesc d;
    d.format = srgb ? VK_FORMAT_R8G8B8A8_SRGB : VK_FORMAT_R8G8B8A8_UNORM;
    d.width = decoded.width;
    d.height = decoded.height;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    d.name = "image " + std::to_string(image) + (srgb ? " (sRGB)" : "");
    m_textures.push_back(std::make_unique<vk::Image>(device, d));
    texels.push_back(std::move(decoded.rgba));
  }
  if (m_textures.empty()) {
    vk::ImageDesc d;
    d.format = VK_FORMAT_R8G8B8A8_UNORM;
    d.width = d.height = 1;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    d.name = "white (no textures)";
    m_textures.push_back(std::make_unique<vk::Image>(device, d));
    texels.push_back({255, 255, 255, 255});
  }
  for (size_t i = 0; i < m_textures.size(); ++i) {
    batch.upload(*m_textures[i], std::as_bytes(std::span(texels[i])), vk::state::kShaderSampled);
  }

  // The material's per-slot lookup wants image -> texture for its colour space.
  std::vector<shader::GpuMaterial> materials;
  for (const auto& m : p.materials) {
    int32_t maxImage = -1;
    for (const auto& [key, t] : textureOf)
      maxImage = std::max(maxImage, key.first);
    std::vector<int32_t> srgbMap(static_cast<size_t>(maxImage + 1), -1);
    std::vector<int32_t> linearMap(static_cast<size_t>(maxImage + 1), -1);
    for (const auto& [key, t] : textureOf) {
      (key.second ? srgbMap : linearMap)[static_cast<size_t>(key.first)] = t;
    }
    shader::GpuMaterial g = toGpuMaterial(m, linearMap);
    g.baseColorTexture =
        m.params.baseColorImage >= 0 ? srgbMap[static_cast<size_t>(m.params.baseColorImage)] : -1;
    g.emissiveTexture =
        m.params.emissiveImage >= 0 ? srgbMap[static_cast<size_t>(m.params.emissiveImage)] : -1;
    if (images && m.params.normalImage >= 0) {
      g.normalScale = images->normalScale(materials.size(), m.name);
    }
    materials.push_back(g);
  }

  std::vector<shader::GpuVertex> vertices;
  vertices.reserve(p.vertices.size());
  for (const auto& v : p.vertices) {
    vertices.push_back({toVec3(v.position), v.uv[0], toVec3(v.normal), v.uv[1]});
  }
  // Emitters: a textured emissive material's triangles get their texture's mean (the decoded
  // sRGB texels, nearest, repeating: glTF's default wrap).
  std::map<int32_t, size_t> decodedOf;
  for (size_t i = 0; i < wanted.size(); ++i)
    if (wanted[i].second) decodedOf[wanted[i].first] = i;
  const EmissionTexel texel = [&](uint32_t material, glm::vec2 uvIn) {
    const int32_t image = p.materials[material].params.emissiveImage;
    const shader::GpuMaterial& gm = materials[material];
    const glm::vec2 uv = shader::transformUv(gm.uvRow0[shader::kSlotEmissive],
                                             gm.uvRow1[shader::kSlotEmissive], uvIn);
    const auto it = decodedOf.find(image);
    if (it == decodedOf.end()) return glm::vec3(1.0f);
    const vk::ImageDesc& d = m_textures[it->second]->desc();
    const std::vector<uint8_t>& rgba = texels[it->second];
    const auto wrap = [](float x, uint32_t n) {
      const float f = x - std::floor(x);
      return std::min(uint32_t(f * float(n)), n - 1);
    };
    const size_t o = (size_t(wrap(uv.y, d.height)) * d.width + wrap(uv.x, d.width)) * 4;
    const auto srgb = [](uint8_t v) {  // sRGB -> linear (IEC 61966-2-1)
      const float c = float(v) / 255.0f;
      return c <= 0.04045f ? c / 12.92f : std::pow((c + 0.055f) / 1.055f, 2.4f);
    };
    return glm::vec3(srgb(rgba[o]), srgb(rgba[o + 1]), srgb(rgba[o + 2]));
  };
  const EmitterTable emitterTable = buildEmitters(p, texel);
  std::vector<shader::GpuLight> lights;
  for (size_t i = 0; i < p.lights.size(); ++i) {
    shader::GpuLight g = toGpuLight(p.lights[i]);
    g.firstEmitter = emitterTable.firstEmitter[i];
    g.emitterCount = emitterTable.emitterCount[i];
    if (p.lights[i].type == formats::LightType::Area) g.area = emitterTable.weightedArea[i];
    lights.push_back(g);
  }

  // The environment (docs/runtime.md, "Environment"): the map, if any, relative to the glTF's
  // folder (an absolute path stays as it is: render-time overrides give one).
  const formats::EnvironmentRecord& env = p.environment;
  std::vector<float> envBuffer;
  {
    shader::GpuEnvironment& h = m_environmentHeader;
    std::vector<float> mapTexels = {0.0f, 0.0f, 0.0f, 1.0f};
    uint32_t mapWidth = 1, mapHeight = 1;
    EnvironmentTables tables;
    if (!env.image.empty()) {
      const std::filesystem::path path = gltfPath.parent_path() / env.image;
      const image::RgbImage map = image::readRadianceImage(path);
      tables = buildEnvironmentTables(map.width, map.height, map.rgb);
      mapWidth = map.width;
      mapHeight = map.height;
      mapTexels.assign(size_t(mapWidth) * mapHeight * 4, 1.0f);
      for (size_t i = 0; i < size_t(mapWidth) * mapHeight; ++i)
        for (size_t c = 0; c < 3; ++c)
          mapTexels[i * 4 + c] = map.rgb[i * 3 + c];
      h.hasMap = 1u;
      h.width = mapWidth;
      h.height = mapHeight;
    }
    m_mapIntegral = tables.integral;
    h.emitterCount = static_cast<uint32_t>(emitterTable.emitters.size());
    h.emitterPower = emitterTable.totalPower;
    envBuffer.resize(sizeof(shader::GpuEnvironment) / sizeof(float));
    envBuffer.insert(envBuffer.end(), tables.tables.begin(), tables.tables.end());
    vk::ImageDesc d;
    d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    d.width = mapWidth;
    d.height = mapHeight;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    d.name = env.image.empty() ? "environment (none)" : "environment '" + env.image + "'";
    m_environmentMap = std::make_unique<vk::Image>(device, d);
    batch.upload(*m_environmentMap, std::as_bytes(std::span(mapTexels)), vk::state::kShaderSampled);
    setEnvironmentHeader(m_environmentHeader, env.color, env.intensity, env.ambient, m_mapIntegral);
    std::memcpy(envBuffer.data(), &m_environmentHeader, sizeof(shader::GpuEnvironment));
  }
  std::vector<shader::GpuLightView> views;
  for (const auto& v : p.lightViews)
    views.push_back(toGpuLightView(v));
  const std::vector<shader::GpuInstance> instances = toGpuInstances(p);

  const VkBufferUsageFlags asInput =
      VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR;
  makeBuffer(m_vertices, device, batch, vertices, asInput, "vertices");
  makeBuffer(m_indices, device, batch, p.indices, asInput, "indices");
  makeBuffer(m_geometries, device, batch, toGpuGeometries(p), 0, "geometries");
  makeBuffer(m_instances, device, batch, instances, 0, "instances");
  makeBuffer(m_materials, device, batch, materials, 0, "materials");
  makeBuffer(m_lights, device, batch, lights, 0, "lights");
  makeBuffer(m_lightViews, device, batch, views, 0, "light views");
  makeBuffer(m_emitters, device, batch, emitterTable.emitters, 0, "emitters");
  makeBuffer(m_environment, device, batch, envBuffer, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
             "environment");
  batch.submitAndWait();

  // One BLAS per mesh, its geometries as BLAS geometries (geometry index = gl_GeometryIndexEXT).
  // An empty geometry (no triangle: a package not from our baker, which drops them) is built
  // with no primitive, keeping the numbering: accepted rather than rejected, as it is harmless.
  // Vertices are Morton-ordered by the baker (lavapipe's builder needs spatial order).
  std::vector<rt::BlasDesc> descs;
  for (size_t m = 0; m < p.meshes.size(); ++m) {
    rt::BlasDesc d;
    d.name = "mesh " + std::to_string(m) + " '" + p.meshes[m].name + "'";
    for (const auto& g : p.meshes[m].geometries) {
      rt::TriangleGeometry t;
      // Indices are relative to the geometry's first vertex of the shared vertex buffer.
      t.vertexAddress = m_vertices.address();
      t.vertexStride = sizeof(shader::GpuVertex);
      t.vertexCount = g.firstVertex + g.vertexCount;
      t.indexAddress = m_indices.address() + VkDeviceAddress(g.firstIndex) * sizeof(uint32_t);
      t.indexCount = g.indexCount;
      t.firstVertex = g.firstVertex;
      // Alpha-tested (MASK) and blended (BLEND) materials run the any-hit alpha test
      // (common/alpha_test.glsl); every other geometry stays opaque: no any-hit invocation.
      t.opaque = !formats::alphaTested(p, g);
      d.triangles.push_back(t);
    }
    descs.push_back(std::move(d));
  }
  rt::BlasBuilder blases(device);
  for (auto& d : descs)
    blases.add(std::move(d));
  blases.finalize();

  // Custom index = instance index (GpuInstance lookup); one hit record for everything: the passes
  // trace with sbtRecordStride 0 and read per-geometry data from the buffers.
  std::vector<formats::AsInstanceRecord> records = p.asInstances;
  for (size_t i = 0; i < records.size(); ++i) {
    records[i].instanceCustomIndex = static_cast<uint32_t>(i);
    records[i].instanceShaderBindingTableRecordOffset = 0;
  }
  device.submitOnce(
      [&](vk::CommandBuffer& cmd) {
        cmd.transition(m_vertices, vk::state::kAsBuildInput);
        cmd.transition(m_indices, vk::state::kAsBuildInput);
        blases.cmdBuild(cmd);
      },
      "scene BLAS");
  m_impl->tlas.setInstances(records, blases.addresses());
  m_impl->tlas.finalize();
  device.submitOnce(
      [&](vk::CommandBuffer& cmd) {
        m_impl->tlas.cmdBuild(cmd);
        for (vk::Buffer* b : {&m_vertices, &m_indices, &m_geometries, &m_instances, &m_materials,
                              &m_lights, &m_lightViews, &m_emitters, &m_environment}) {
          cmd.transition(*b, kSceneRead);
        }
        cmd.flushBarriers();
      },
      "scene TLAS");
  m_blases = blases.take();

  // World bounds of the instances (the geometries' object bounds, transformed).
  bool first = true;
  for (size_t i = 0; i < p.instances.size(); ++i) {
    const glm::mat4 m = toMat4(p.instances[i].transform);
    for (const auto& g : p.meshes[p.instances[i].mesh].geometries) {
      if (g.indexCount == 0) continue;  // an empty geometry (BLAS: no primitive) has no bounds
      for (int c = 0; c < 8; ++c) {
        const glm::vec3 local((c & 1) ? g.boundsMax[0] : g.boundsMin[0],
                              (c & 2) ? g.boundsMax[1] : g.boundsMin[1],
                              (c & 4) ? g.boundsMax[2] : g.boundsMin[2]);
        const glm::vec3 w = glm::vec3(m * glm::vec4(local, 1.0f));
        m_boundsMin = first ? w : glm::min(m_boundsMin, w);
        m_boundsMax = first ? w : glm::max(m_boundsMax, w);
        first = false;
      }
    }
  }

  vk::SamplerDesc s;
  s.name = "scene textures";
  s.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  if (device.caps().samplerAnisotropy) s.maxAnisotropy = 8.0f;
  m_impl->sampler = vk::Sampler(device, s);
  vk::SamplerDesc es;
  es.name = "environment";
  es.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  es.addressModeV = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE;  // u repeats (the seam), v clamps
  m_impl->environmentSampler = vk::Sampler(device, es);
}

void setEnvironmentHeader(shader::GpuEnvironment& h, const formats::Vec3& color, float intensity,
                          float ambient, float mapIntegral) {
  h.radiance = glm::vec3(color[0], color[1], color[2]) * intensity;
  h.ambient = ambient;
  h.integral = mapIntegral;
  // A black environment (or a black map) lights nothing: no environment rays at all.
  const bool black = !(std::max(h.radiance.x, std::max(h.radiance.y, h.radiance.z)) > 0.0f) ||
                     (h.hasMap != 0u && !(mapIntegral > 0.0f));
  h.enabled = black ? 0u : 1u;
}

void GpuScene::setEnvironmentLevels(const formats::Vec3& color, float intensity, float ambient) {
  setEnvironmentHeader(m_environmentHeader, color, intensity, ambient, m_mapIntegral);
  m_package.environment.color = color;
  m_package.environment.intensity = intensity;
  m_package.environment.ambient = ambient;
  vk::StagingBatch batch(*m_device);
  batch.upload(m_environment, std::as_bytes(std::span(&m_environmentHeader, size_t(1))));
  batch.submitAndWait();
}

VkSampler GpuScene::environmentSampler() const {
  return m_impl->environmentSampler.handle();
}

GpuScene::~GpuScene() = default;

const vk::AccelerationStructure& GpuScene::tlas() const {
  return m_impl->tlas.tlas();
}

VkSampler GpuScene::sampler() const {
  return m_impl->sampler.handle();
}

bool GpuScene::hasSpecular() const {
  return std::any_of(
      m_package.materials.begin(), m_package.materials.end(),
      [](const formats::MaterialRecord& m) { return m.cls != formats::MaterialClass::Diffuse; });
}

uint32_t GpuScene::keptLightCount() const {
  return static_cast<uint32_t>(
      std::count_if(m_package.lights.begin(), m_package.lights.end(),
                    [](const formats::LightRecord& l) { return !l.culled; }));
}

bool GpuScene::hasSampledLight() const {
  if (m_environmentHeader.enabled != 0u) return true;
  return std::any_of(m_package.lights.begin(), m_package.lights.end(),
                     [](const formats::LightRecord& l) {
                       const shader::GpuLight g = toGpuLight(l);
                       return g.type == shader::kLightArea ||
                              (g.type == shader::kLightDirectional && g.cosSourceRadius < 1.0f);
                     });
}

}  // namespace caustics::scene
