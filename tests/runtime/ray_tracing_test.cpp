// End-to-end ray tracing: BLASes (triangles and procedural AABBs), TLASes from baked instance
// records, an RT pipeline with triangle and procedural hit groups, an SBT with inline record
// data, and an orthographic grid of rays compared with a double-precision CPU reference.
//
// Ray (x, y) of the 32x32 grid starts at (-2 + (x + 0.5) / 8, -2 + (y + 0.5) / 8, 5) and travels
// along -z. The reference intersects the same world-space triangles (Moller-Trumbore) and spheres
// (the quadratic) in double precision; rays that pass within 1e-4 (barycentric) of a triangle
// edge or graze a sphere are "ambiguous" (either answer is right) and only counted.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "caustics/rt/blas.h"
#include "caustics/rt/morton.h"
#include "caustics/rt/rt_pipeline.h"
#include "caustics/rt/sbt.h"
#include "caustics/rt/tlas.h"
#include "caustics/vk/commands.h"
#include "caustics/vk/descriptors.h"
#include "caustics/vk/pipeline.h"
#include "caustics/vk/timer.h"
#include "caustics/vk/transfer.h"
#include "tests/trace_test.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

using shader::RecordData;
using shader::SphereRecord;
using shader::TraceHit;
using shader::TraceParams;

constexpr uint32_t kGrid = 32;
constexpr double kRelTolerance = 1e-4;
constexpr uint32_t kMissTag = 7;
constexpr uint32_t kHitTags[3] = {100, 200, 300};  // hit records 0, 1 (triangles), 2 (spheres)
constexpr uint32_t kFrontFace = 0xFE;              // gl_HitKindFrontFacingTriangleEXT
constexpr uint32_t kBackFace = 0xFF;               // gl_HitKindBackFacingTriangleEXT

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<uint32_t> indices;
};

// The unit quad [-1, 1]^2 at z = 0, counter-clockwise seen from +z (geometric normal +z).
Mesh quadMesh() {
  return {{{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}}, {0, 1, 2, 0, 2, 3}};
}

// A unit UV sphere, triangles wound so cross(v1 - v0, v2 - v0) points outward, in Morton order.
Mesh sphereMesh(int segments, int rings) {
  Mesh m;
  const double pi = 3.14159265358979323846;
  for (int i = 0; i <= rings; ++i) {
    const double theta = pi * i / rings;
    for (int j = 0; j <= segments; ++j) {
      const double phi = 2 * pi * j / segments;
      m.positions.emplace_back(float(std::sin(theta) * std::cos(phi)), float(std::cos(theta)),
                               float(std::sin(theta) * std::sin(phi)));
    }
  }
  auto vertex = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
  auto addTriangle = [&](uint32_t a, uint32_t b, uint32_t c) {
    const glm::vec3 n =
        glm::cross(m.positions[b] - m.positions[a], m.positions[c] - m.positions[a]);
    if (glm::length(n) < 1e-6f) return;  // degenerate at the poles
    const glm::vec3 centroid = (m.positions[a] + m.positions[b] + m.positions[c]) / 3.0f;
    if (glm::dot(n, centroid) < 0) std::swap(b, c);
    m.indices.insert(m.indices.end(), {a, b, c});
  };
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segments; ++j) {
      addTriangle(vertex(i, j), vertex(i + 1, j), vertex(i + 1, j + 1));
      addTriangle(vertex(i, j), vertex(i + 1, j + 1), vertex(i, j + 1));
    }
  }
  rt::mortonSortTriangles(m.positions, m.indices);
  return m;
}

// --- CPU reference -----------------------------------------------------------------------------

struct RefInstance {
  glm::dmat4 toWorld{1.0};
  const Mesh* mesh = nullptr;         // triangles, or
  std::vector<SphereRecord> spheres;  // procedural spheres (object space)
  uint32_t customIndex = 0;
  uint32_t sbtOffset = 0;
  uint8_t mask = 0xff;
};

struct RefHit {
  bool hit = false;
  bool ambiguous = false;
  double t = 0;
  uint32_t instance = 0;
  uint32_t primitive = 0;
  uint32_t hitKind = 0;
  glm::dvec3 normal{0};  // object-space sphere normal
};

RefHit referenceTrace(const std::vector<RefInstance>& scene, glm::dvec3 o, glm::dvec3 d,
                      double tMax, uint32_t cullMask) {
  RefHit best;
  best.t = tMax;
  const double kEdge = 1e-4;
  for (uint32_t inst = 0; inst < scene.size(); ++inst) {
    const RefInstance& ri = scene[inst];
    if ((ri.mask & cullMask) == 0) continue;
    if (ri.mesh) {
      const Mesh& m = *ri.mesh;
      for (uint32_t p = 0; p < m.indices.size() / 3; ++p) {
        glm::dvec3 v[3];
        for (int k = 0; k < 3; ++k) {
          v[k] = glm::dvec3(ri.toWorld *
                            glm::dvec4(glm::dvec3(m.positions[m.indices[3 * p + k]]), 1.0));
        }
        const glm::dvec3 e1 = v[1] - v[0], e2 = v[2] - v[0];
        const glm::dvec3 pv = glm::cross(d, e2);
        const double det = glm::dot(e1, pv);
        if (std::abs(det) < 1e-14) continue;
        const glm::dvec3 tv = o - v[0];
        const double u = glm::dot(tv, pv) / det;
        const glm::dvec3 qv = glm::cross(tv, e1);
        const double w = glm::dot(d, qv) / det;
        const double t = glm::dot(e2, qv) / det;
        if (t <= 0 || t > tMax) continue;
        const double margin = std::min({u, w, 1.0 - u - w});
        if (std::abs(margin) < kEdge) best.ambiguous = true;
        if (margin < 0 || t >= best.t) continue;
        best.hit = true;
        best.t = t;
        best.instance = inst;
        best.primitive = p;
        // Facing (Vulkan's rule, object space; our instance transforms keep orientation): a
        // triangle is front-facing when its geometric normal cross(e1, e2) points back along
        // the ray.
        best.hitKind = glm::dot(glm::cross(e1, e2), d) < 0 ? kFrontFace : kBackFace;
        best.normal = glm::dvec3(0);
      }
    }
    const double scale = glm::length(glm::dvec3(ri.toWorld[0]));  // uniform scale only
    for (uint32_t p = 0; p < ri.spheres.size(); ++p) {
      const glm::dvec3 c =
          glm::dvec3(ri.toWorld * glm::dvec4(glm::dvec3(ri.spheres[p].center), 1.0));
      const double r = double(ri.spheres[p].radius) * scale;
      const glm::dvec3 oc = o - c;
      const double a = glm::dot(d, d), b = glm::dot(oc, d), cc = glm::dot(oc, oc) - r * r;
      const double disc = b * b - a * cc;
      if (std::abs(disc) < 1e-3 * r * r * a) best.ambiguous = true;  // grazing ray
      if (disc < 0) continue;
      const double t = (-b - std::sqrt(disc)) / a;
      if (t <= 0 || t >= best.t) continue;
      best.hit = true;
      best.t = t;
      best.instance = inst;
      best.primitive = p;
      best.hitKind = 0;  // entering
      const glm::dvec3 objectHit =
          glm::dvec3(glm::inverse(ri.toWorld) * glm::dvec4(o + t * d, 1.0));
      best.normal = (objectHit - glm::dvec3(ri.spheres[p].center)) / double(ri.spheres[p].radius);
    }
  }
  return best;
}

struct CompareStats {
  uint32_t hits = 0, misses = 0, ambiguous = 0, frontFaces = 0, backFaces = 0, spheres = 0;
};

CompareStats compare(const std::vector<TraceHit>& gpu, const std::vector<RefInstance>& scene,
                     const TraceParams& params) {
  CompareStats s;
  for (uint32_t y = 0; y < kGrid; ++y) {
    for (uint32_t x = 0; x < kGrid; ++x) {
      const glm::dvec3 o =
          glm::dvec3(params.origin) +
          glm::dvec3((x + 0.5) * double(params.cellSize), (y + 0.5) * double(params.cellSize), 0);
      const RefHit ref = referenceTrace(scene, o, glm::dvec3(params.direction), double(params.tMax),
                                        params.cullMask);
      const TraceHit& g = gpu[y * kGrid + x];
      if (ref.ambiguous) {
        ++s.ambiguous;
        continue;
      }
      SCOPED_TRACE("ray (" + std::to_string(x) + ", " + std::to_string(y) + ")");
      if (!ref.hit) {
        ++s.misses;
        EXPECT_EQ(g.t, -1.0f);
        EXPECT_EQ(g.customIndex, shader::kTraceMissed);
        EXPECT_EQ(g.recordTag, kMissTag);
        continue;
      }
      ++s.hits;
      const RefInstance& ri = scene[ref.instance];
      if (g.customIndex == shader::kTraceMissed) {
        ADD_FAILURE() << "GPU missed, reference hit at t " << ref.t;
        continue;
      }
      EXPECT_NEAR(g.t, ref.t, kRelTolerance * ref.t);
      EXPECT_EQ(g.instanceId, ref.instance);
      EXPECT_EQ(g.customIndex, ri.customIndex);
      EXPECT_EQ(g.primitiveId, ref.primitive);
      EXPECT_EQ(g.geometryIndex, 0u);
      EXPECT_EQ(g.hitKind, ref.hitKind);
      EXPECT_EQ(g.recordTag, kHitTags[ri.sbtOffset]);
      if (ri.mesh) {
        s.frontFaces += ref.hitKind == kFrontFace;
        s.backFaces += ref.hitKind == kBackFace;
      } else {
        ++s.spheres;
        EXPECT_NEAR(g.normal.x, ref.normal.x, 1e-3);
        EXPECT_NEAR(g.normal.y, ref.normal.y, 1e-3);
        EXPECT_NEAR(g.normal.z, ref.normal.z, 1e-3);
      }
    }
  }
  return s;
}

std::vector<uint8_t> tagData(uint32_t tag) {
  RecordData d{tag};
  std::vector<uint8_t> bytes(sizeof(d));
  std::memcpy(bytes.data(), &d, sizeof(d));
  return bytes;
}

// --- fixture -----------------------------------------------------------------------------------

class RayTracingTest : public VulkanTest {
 protected:
  void SetUp() override {
    VulkanTest::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    vk::Device& dev = device();
    m_setLayout = vk::DescriptorSetLayout(
        dev,
        {{shader::kTraceBindingTlas, VK_DESCRIPTOR_TYPE_ACCELERATION_STRUCTURE_KHR, 1,
          VK_SHADER_STAGE_RAYGEN_BIT_KHR, false, false, "tlas"},
         {shader::kTraceBindingHits, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 1,
          VK_SHADER_STAGE_RAYGEN_BIT_KHR, false, false, "hits"}},
        "trace test");
    m_pushStages = VK_SHADER_STAGE_RAYGEN_BIT_KHR | VK_SHADER_STAGE_MISS_BIT_KHR |
                   VK_SHADER_STAGE_CLOSEST_HIT_BIT_KHR | VK_SHADER_STAGE_INTERSECTION_BIT_KHR;
    const VkPushConstantRange range{m_pushStages, 0, sizeof(TraceParams)};
    const VkDescriptorSetLayout setHandle = m_setLayout.handle();
    m_layout =
        vk::PipelineLayout(dev, std::span(&setHandle, 1), std::span(&range, 1), "trace test");

    const auto rgen = vk::ShaderModule::fromFile(dev, spirvPath("tests/trace.rgen.spv"));
    const auto miss = vk::ShaderModule::fromFile(dev, spirvPath("tests/trace.rmiss.spv"));
    const auto chit = vk::ShaderModule::fromFile(dev, spirvPath("tests/trace.rchit.spv"));
    const auto rint = vk::ShaderModule::fromFile(dev, spirvPath("tests/sphere.rint.spv"));
    const auto sphereChit = vk::ShaderModule::fromFile(dev, spirvPath("tests/sphere.rchit.spv"));
    rt::RtPipelineBuilder builder;
    builder.addRaygen(rgen);
    builder.addMiss(miss);
    const uint32_t triangles = builder.addTriangleHitGroup(&chit);
    const uint32_t spheres = builder.addProceduralHitGroup(rint, &sphereChit);
    m_pipeline = builder.build(dev, m_layout, "trace test");

    rt::SbtRecords records;
    records.raygen = {{0, {}}};
    records.miss = {{0, tagData(kMissTag)}};
    records.hit = {{triangles, tagData(kHitTags[0])},
                   {triangles, tagData(kHitTags[1])},
                   {spheres, tagData(kHitTags[2])}};
    m_sbt = rt::ShaderBindingTable(dev, m_pipeline, records, "trace test");

    const std::pair<const vk::DescriptorSetLayout*, uint32_t> sets[] = {{&m_setLayout, 8}};
    m_pool = vk::DescriptorPool(dev, sets, "trace test");
    vk::BufferDesc hits;
    hits.size = sizeof(TraceHit) * kGrid * kGrid;
    hits.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    hits.name = "trace hits";
    m_hits = vk::Buffer(dev, hits);
  }

  void TearDown() override {
    m_hits = vk::Buffer();
    m_pool = vk::DescriptorPool();
    m_sbt = rt::ShaderBindingTable();
    m_pipeline = rt::RtPipeline();
    m_layout = vk::PipelineLayout();
    m_setLayout = vk::DescriptorSetLayout();
    VulkanTest::TearDown();
  }

  static TraceParams gridParams(uint32_t cullMask) {
    TraceParams p{};
    p.origin = {-2.0f, -2.0f, 5.0f};
    p.cellSize = 4.0f / kGrid;
    p.direction = {0.0f, 0.0f, -1.0f};
    p.tMax = 100.0f;
    p.size = {kGrid, kGrid};
    p.cullMask = cullMask;
    return p;
  }

  std::vector<TraceHit> trace(const vk::AccelerationStructure& tlas, const TraceParams& params,
                              double* ms = nullptr) {
    VkDescriptorSet set = m_pool.allocate(m_setLayout, 0, "trace");
    vk::DescriptorWriter(m_setLayout)
        .accelerationStructure(shader::kTraceBindingTlas, tlas)
        .buffer(shader::kTraceBindingHits, m_hits)
        .update(device(), set);
    vk::GpuTimer timer(device(), 1, "trace");
    device().submitOnce([&](vk::CommandBuffer& cmd) {
      timer.cmdReset(cmd);
      cmd.transition(m_hits, vk::state::kRayTracingReadWrite);
      cmd.bindPipeline(m_pipeline.pipeline());
      cmd.bindDescriptorSet(m_pipeline.pipeline(), 0, set);
      cmd.pushConstants(m_layout, m_pushStages, params);
      auto scope = timer.cmdScope(cmd, "trace");
      m_sbt.cmdTraceRays(cmd, kGrid, kGrid);
    });
    const auto times = timer.resolve();
    EXPECT_EQ(times.size(), 1u);
    EXPECT_EQ(times.at(0).name, "trace");
    EXPECT_GT(times.at(0).ms, 0.0) << "timestamps must measure the trace";
    EXPECT_LT(times.at(0).ms, 60000.0);
    if (ms) *ms = times.at(0).ms;
    return vk::readBufferAs<TraceHit>(device(), m_hits);
  }

  // Vertex/index buffers of a mesh, readable by AS builds.
  struct GpuMesh {
    vk::Buffer vertices, indices;
    uint32_t vertexCount = 0, indexCount = 0;
  };
  GpuMesh upload(const Mesh& mesh, const std::string& name) {
    GpuMesh g;
    vk::BufferDesc desc;
    desc.usage = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR |
                 VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    desc.size = mesh.positions.size() * sizeof(glm::vec3);
    desc.name = name + " vertices";
    g.vertices = vk::Buffer(device(), desc);
    vk::uploadBuffer(device(), g.vertices, std::span(mesh.positions));
    desc.size = mesh.indices.size() * sizeof(uint32_t);
    desc.name = name + " indices";
    g.indices = vk::Buffer(device(), desc);
    vk::uploadBuffer(device(), g.indices, std::span(mesh.indices));
    g.vertexCount = uint32_t(mesh.positions.size());
    g.indexCount = uint32_t(mesh.indices.size());
    return g;
  }
  static rt::BlasDesc triangleBlas(const GpuMesh& g, const std::string& name, bool compact) {
    rt::BlasDesc d;
    d.name = name;
    rt::TriangleGeometry t;
    t.vertexAddress = g.vertices.address();
    t.vertexCount = g.vertexCount;
    t.indexAddress = g.indices.address();
    t.indexCount = g.indexCount;
    d.triangles.push_back(t);
    d.allowCompaction = compact;
    return d;
  }

  VkShaderStageFlags m_pushStages = 0;
  vk::DescriptorSetLayout m_setLayout;
  vk::PipelineLayout m_layout;
  rt::RtPipeline m_pipeline;
  rt::ShaderBindingTable m_sbt;
  vk::DescriptorPool m_pool;
  vk::Buffer m_hits;
};

glm::dmat4 transform(glm::dvec3 translate, double rotateXDegrees, double scale) {
  glm::dmat4 m = glm::translate(glm::dmat4(1.0), translate);
  m = glm::rotate(m, glm::radians(rotateXDegrees), glm::dvec3(1, 0, 0));
  return glm::scale(m, glm::dvec3(scale));
}

// Triangles: a tilted quad, a sphere mesh in front of it and a small flipped quad (back faces),
// in one TLAS built from baked-style records (accelerationStructureReference = mesh index).
TEST_F(RayTracingTest, TrianglesMatchTheReference) {
  const Mesh quad = quadMesh();
  const Mesh sphere = sphereMesh(16, 10);
  GpuMesh gQuad = upload(quad, "quad");
  GpuMesh gSphere = upload(sphere, "sphere mesh");

  rt::BlasBuilder blases(device());
  blases.add(triangleBlas(gQuad, "quad", true));
  blases.add(triangleBlas(gSphere, "sphere mesh", true));
  blases.finalize();
  device().submitOnce([&](vk::CommandBuffer& cmd) {
    for (vk::Buffer* b : {&gQuad.vertices, &gQuad.indices, &gSphere.vertices, &gSphere.indices}) {
      cmd.transition(*b, vk::state::kAsBuildInput);
    }
    blases.cmdBuild(cmd);
  });
  device().submitOnce([&](vk::CommandBuffer& cmd) { blases.cmdCompact(cmd); });
  blases.releaseRetired();
  const rt::BlasStats stats = blases.stats();
  EXPECT_LE(stats.structureBytes, stats.uncompactedBytes);
  EXPECT_EQ(stats.primitives, quad.indices.size() / 3 + sphere.indices.size() / 3);

  std::vector<RefInstance> scene(3);
  scene[0] = {transform({0, 0, -3}, 25, 1.5), &quad, {}, 10, 0, formats::kMaskDiffuse};
  scene[1] = {transform({0.6, 0.3, -1}, 0, 0.6), &sphere, {}, 20, 1, formats::kMaskSpecular};
  scene[2] = {transform({-1.55, -1.55, -0.5}, 180, 0.35), &quad, {}, 30, 0, formats::kMaskDiffuse};
  const uint64_t meshOf[3] = {0, 1, 0};
  std::vector<formats::AsInstanceRecord> records;
  for (int i = 0; i < 3; ++i) {
    records.push_back(rt::makeInstance(glm::mat4(scene[i].toWorld), meshOf[i], scene[i].customIndex,
                                       scene[i].mask, scene[i].sbtOffset));
  }
  rt::TlasBuilder tlas(device(), "triangles");
  tlas.setInstances(records, blases.addresses());
  tlas.finalize(0, true);
  device().submitOnce([&](vk::CommandBuffer& cmd) { tlas.cmdBuild(cmd); });

  double ms = 0;
  const TraceParams all = gridParams(0xff);
  CompareStats s = compare(trace(tlas.tlas(), all, &ms), scene, all);
  std::printf("triangles: %u hits (%u front, %u back), %u misses, %u ambiguous, trace %.3f ms\n",
              s.hits, s.frontFaces, s.backFaces, s.misses, s.ambiguous, ms);
  EXPECT_GT(s.frontFaces, 300u);
  EXPECT_GT(s.backFaces, 4u);
  EXPECT_GT(s.misses, 100u);
  EXPECT_LT(s.ambiguous, kGrid * kGrid / 20);

  // Cull mask: only the diffuse-mask instances; the sphere mesh disappears.
  const TraceParams diffuseOnly = gridParams(formats::kMaskDiffuse);
  s = compare(trace(tlas.tlas(), diffuseOnly), scene, diffuseOnly);
  EXPECT_GT(s.hits, 300u);

  // Refit: move and re-tilt the big quad, update the TLAS in place.
  scene[0].toWorld = transform({0.2, 0, -2.5}, -15, 1.5);
  rt::toInstanceTransform(glm::mat4(scene[0].toWorld), tlas.instance(0).transform);
  device().submitOnce([&](vk::CommandBuffer& cmd) { tlas.cmdBuild(cmd, rt::BuildMode::Update); });
  s = compare(trace(tlas.tlas(), all), scene, all);
  EXPECT_GT(s.hits, 300u);
}

// Procedural spheres (AABBs + intersection shader) and a triangle quad behind them in the same
// TLAS: the layout the caustic pass uses to test photon spheres during its traversal.
TEST_F(RayTracingTest, ProceduralSpheresMatchTheReference) {
  const Mesh quad = quadMesh();
  GpuMesh gQuad = upload(quad, "quad");
  const std::vector<SphereRecord> spheres = {
      {{-0.8f, 0.0f, 0.0f}, 0.5f}, {{0.5f, 0.3f, 0.0f}, 0.4f}, {{0.0f, -0.9f, 0.2f}, 0.35f}};
  std::vector<VkAabbPositionsKHR> aabbs;
  for (const auto& s : spheres) {
    aabbs.push_back({s.center.x - s.radius, s.center.y - s.radius, s.center.z - s.radius,
                     s.center.x + s.radius, s.center.y + s.radius, s.center.z + s.radius});
  }
  vk::BufferDesc desc;
  desc.usage = VK_BUFFER_USAGE_ACCELERATION_STRUCTURE_BUILD_INPUT_READ_ONLY_BIT_KHR |
               VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  desc.size = aabbs.size() * sizeof(VkAabbPositionsKHR);
  desc.name = "sphere AABBs";
  vk::Buffer aabbBuffer(device(), desc);
  vk::uploadBuffer(device(), aabbBuffer, std::span(aabbs));
  desc.size = spheres.size() * sizeof(SphereRecord);
  desc.name = "sphere records";
  vk::Buffer sphereBuffer(device(), desc);
  vk::uploadBuffer(device(), sphereBuffer, std::span(spheres));

  rt::BlasBuilder blases(device());
  blases.add(triangleBlas(gQuad, "quad", false));
  rt::BlasDesc procedural;
  procedural.name = "spheres";
  procedural.aabbs.push_back({aabbBuffer.address(), uint32_t(aabbs.size())});
  blases.add(procedural);
  // A 1-byte budget puts every build in its own batch: the shared scratch is reused behind a
  // barrier.
  blases.finalize(1);
  EXPECT_EQ(blases.stats().batches, 2u);
  device().submitOnce([&](vk::CommandBuffer& cmd) {
    for (vk::Buffer* b : {&gQuad.vertices, &gQuad.indices, &aabbBuffer}) {
      cmd.transition(*b, vk::state::kAsBuildInput);
    }
    blases.cmdBuild(cmd);
  });

  std::vector<RefInstance> scene(2);
  scene[0] = {transform({0, 0, -4}, 0, 1.9), &quad, {}, 10, 0, formats::kMaskDiffuse};
  scene[1] = {transform({0.1, -0.2, -1}, 0, 1.25), nullptr, spheres, 40, 2, formats::kMaskSpecular};
  rt::TlasBuilder tlas(device(), "spheres");
  tlas.addInstance(rt::makeInstance(glm::mat4(scene[0].toWorld), blases.address(0), 10,
                                    formats::kMaskDiffuse, 0));
  tlas.addInstance(rt::makeInstance(glm::mat4(scene[1].toWorld), blases.address(1), 40,
                                    formats::kMaskSpecular, 2));
  tlas.finalize();
  device().submitOnce([&](vk::CommandBuffer& cmd) { tlas.cmdBuild(cmd); });

  TraceParams params = gridParams(0xff);
  params.spheres = sphereBuffer.address();
  double ms = 0;
  const CompareStats s = compare(trace(tlas.tlas(), params, &ms), scene, params);
  std::printf("spheres: %u hits (%u on spheres), %u misses, %u ambiguous, trace %.3f ms\n", s.hits,
              s.spheres, s.misses, s.ambiguous, ms);
  EXPECT_GT(s.spheres, 150u);
  EXPECT_GT(s.hits - s.spheres, 300u);  // the quad behind
  EXPECT_GT(s.misses, 50u);             // the outer ring of the grid misses the quad
  EXPECT_LT(s.ambiguous, kGrid * kGrid / 10);
}

// One BLAS of three geometries sharing one vertex buffer (the scene upload's layout): geometry 0
// at firstVertex 0, geometry 1 indexed at firstVertex 4, geometry 2 non-indexed at firstVertex 8.
// Each is an axis-aligned quad (two triangles, split along its (x0, y0)-(x1, y1) diagonal) at its
// own depth and quarter of the grid, so a builder that dropped firstVertex would put geometry 1 on
// top of geometry 0 (the right half would miss) and geometry 2 on geometry 0 too.
TEST_F(RayTracingTest, SharedVertexBufferWithFirstVertex) {
  struct Quad {
    float x0, y0, z;  // the quad spans [x0, x0 + w] x [y0, y0 + h] at depth z
    float w, h;
  };
  const Quad quads[3] = {{-2, -2, 0, 2, 4}, {0, 0, -1, 2, 2}, {0, -2, -2, 2, 2}};
  std::vector<glm::vec3> positions;
  auto corners = [](const Quad& q) {
    return std::vector<glm::vec3>{{q.x0, q.y0, q.z},
                                  {q.x0 + q.w, q.y0, q.z},
                                  {q.x0 + q.w, q.y0 + q.h, q.z},
                                  {q.x0, q.y0 + q.h, q.z}};
  };
  for (int g = 0; g < 2; ++g) {
    const auto c = corners(quads[g]);
    positions.insert(positions.end(), c.begin(), c.end());
  }
  const auto c2 = corners(quads[2]);
  positions.insert(positions.end(), {c2[0], c2[1], c2[2], c2[0], c2[2], c2[3]});
  ASSERT_EQ(positions.size(), 14u);
  const std::vector<uint32_t> indices = {0, 1, 2, 0, 2, 3};  // relative to firstVertex

  Mesh shared{positions, indices};
  GpuMesh gpu = upload(shared, "shared");
  rt::BlasDesc d;
  d.name = "shared vertices";
  for (uint32_t g = 0; g < 3; ++g) {
    rt::TriangleGeometry t;
    t.vertexAddress = gpu.vertices.address();
    t.vertexStride = sizeof(glm::vec3);
    t.firstVertex = g * 4;
    t.vertexCount = g < 2 ? t.firstVertex + 4 : 14;  // readable from vertexAddress
    if (g < 2) {
      t.indexAddress = gpu.indices.address();
      t.indexCount = gpu.indexCount;
    }
    d.triangles.push_back(t);
  }
  rt::BlasBuilder blases(device());
  blases.add(d);
  blases.finalize();
  device().submitOnce([&](vk::CommandBuffer& cmd) {
    cmd.transition(gpu.vertices, vk::state::kAsBuildInput);
    cmd.transition(gpu.indices, vk::state::kAsBuildInput);
    blases.cmdBuild(cmd);
  });
  EXPECT_EQ(blases.stats().primitives, 6u);
  rt::TlasBuilder tlas(device(), "shared vertices");
  tlas.addInstance(rt::makeInstance(glm::mat4(1.0f), blases.address(0), 5, 0xff, 0));
  tlas.finalize();
  device().submitOnce([&](vk::CommandBuffer& cmd) { tlas.cmdBuild(cmd); });

  const TraceParams params = gridParams(0xff);
  const std::vector<TraceHit> hits = trace(tlas.tlas(), params);
  uint32_t checked[3] = {0, 0, 0};
  for (uint32_t y = 0; y < kGrid; ++y) {
    for (uint32_t x = 0; x < kGrid; ++x) {
      const float px = params.origin.x + (x + 0.5f) * params.cellSize;
      const float py = params.origin.y + (y + 0.5f) * params.cellSize;
      const uint32_t g = px < 0 ? 0 : (py >= 0 ? 1 : 2);
      const Quad& q = quads[g];
      // Local coordinates in [0, 1]^2; triangle 0 = (0,0),(1,0),(1,1) lies below the diagonal.
      const float u = (px - q.x0) / q.w, v = (py - q.y0) / q.h;
      if (std::abs(u - v) < 1e-3f) continue;  // on the shared diagonal: either triangle
      const uint32_t primitive = v < u ? 0 : 1;
      const TraceHit& h = hits[y * kGrid + x];
      SCOPED_TRACE("ray (" + std::to_string(x) + ", " + std::to_string(y) + "), geometry " +
                   std::to_string(g));
      ASSERT_NE(h.customIndex, shader::kTraceMissed) << "the ray missed every geometry";
      EXPECT_EQ(h.geometryIndex, g);
      EXPECT_EQ(h.primitiveId, primitive);
      EXPECT_NEAR(h.t, params.origin.z - q.z, 1e-4f);
      EXPECT_EQ(h.customIndex, 5u);
      ++checked[g];
    }
  }
  // 32 x 32 rays: 512 on geometry 0, 256 on each other, minus the diagonals.
  EXPECT_GT(checked[0], 450u);
  EXPECT_GT(checked[1], 200u);
  EXPECT_GT(checked[2], 200u);

  // firstVertex must leave vertices to read.
  rt::BlasBuilder bad(device());
  rt::BlasDesc past = d;
  past.name = "past the end";
  past.triangles[1].firstVertex = 8;
  try {
    bad.add(past);
    FAIL() << "must throw";
  } catch (const vk::VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "BLAS 'past the end' triangle geometry 1: firstVertex 8 is not below the vertex "
                  "count 8"),
              std::string::npos)
        << e.what();
  }
}

// Baked instances referencing a BLAS that does not exist are refused, naming the instance.
TEST_F(RayTracingTest, InstanceReferencesAreChecked) {
  rt::TlasBuilder tlas(device(), "bad");
  formats::AsInstanceRecord r = rt::makeInstance(glm::mat4(1.0f), 3, 0, 0xff, 0);
  const VkDeviceAddress addresses[2] = {0x1000, 0x2000};
  try {
    tlas.setInstances(std::span(&r, 1), addresses);
    FAIL() << "must throw";
  } catch (const vk::VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("instance 0 references BLAS 3 but only 2 exist"),
              std::string::npos)
        << e.what();
  }
  rt::BlasBuilder blases(device());
  rt::BlasDesc mixed;
  mixed.name = "mixed";
  mixed.triangles.push_back({});
  mixed.aabbs.push_back({});
  try {
    blases.add(mixed);
    FAIL() << "must throw";
  } catch (const vk::VulkanError& e) {
    EXPECT_NE(std::string(e.what()).find("BLAS 'mixed': needs either triangle geometries or AABB"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace caustics::test
