#include "package_test_util.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "caustics/formats/package_io.h"

namespace caustics::formats::testing {
namespace {

Mat4 translation(float x, float y, float z) {
  Mat4 m{};
  m[0] = m[5] = m[10] = m[15] = 1.0f;
  m[12] = x;
  m[13] = y;
  m[14] = z;
  return m;
}

// Uniform scale s and a rotation about +y by 90 degrees, then a translation: a non-trivial
// column-major transform whose 3x4 rows differ from its columns (catches transposition).
Mat4 rotatedScaled(float s, float x, float y, float z) {
  Mat4 m{};
  m[0] = 0.0f, m[1] = 0.0f, m[2] = -s;  // column 0: R * e_x * s
  m[4] = 0.0f, m[5] = s, m[6] = 0.0f;   // column 1
  m[8] = s, m[9] = 0.0f, m[10] = 0.0f;  // column 2
  m[12] = x, m[13] = y, m[14] = z, m[15] = 1.0f;
  return m;
}

Mat4 perspectiveish(float f) {
  Mat4 m{};
  m[0] = f;
  m[5] = f;
  m[10] = 0.0f;
  m[11] = -1.0f;
  m[14] = 0.05f;
  return m;
}

GeometryRecord geometry(const Package& pkg, uint32_t material, uint32_t firstVertex,
                        uint32_t vertexCount, uint32_t firstIndex, uint32_t indexCount,
                        bool closed) {
  GeometryRecord g;
  g.material = material;
  g.firstVertex = firstVertex;
  g.vertexCount = vertexCount;
  g.firstIndex = firstIndex;
  g.indexCount = indexCount;
  g.closed = closed;
  g.boundsMin = pkg.vertices[firstVertex].position;
  g.boundsMax = g.boundsMin;
  for (uint32_t v = firstVertex; v < firstVertex + vertexCount; ++v)
    for (size_t k = 0; k < 3; ++k) {
      g.boundsMin[k] = std::min(g.boundsMin[k], pkg.vertices[v].position[k]);
      g.boundsMax[k] = std::max(g.boundsMax[k], pkg.vertices[v].position[k]);
    }
  return g;
}

Vertex vertex(float x, float y, float z, float u, float v) {
  Vertex out;
  out.position = {x, y, z};
  out.normal = {0.0f, 1.0f, 0.0f};
  out.uv = {u, v};
  return out;
}

uint64_t readLE(std::span<const uint8_t> bytes, uint64_t offset, int n) {
  if (offset > bytes.size() || uint64_t(n) > bytes.size() - offset)
    throw std::out_of_range("read of " + std::to_string(n) + " bytes at " + std::to_string(offset) +
                            " past " + std::to_string(bytes.size()));
  uint64_t v = 0;
  for (int i = 0; i < n; ++i)
    v |= uint64_t(bytes[offset + i]) << (8 * i);
  return v;
}

void writeLE(std::vector<uint8_t>& bytes, uint64_t offset, uint64_t v, int n) {
  if (offset > bytes.size() || uint64_t(n) > bytes.size() - offset)
    throw std::out_of_range("write of " + std::to_string(n) + " bytes at " +
                            std::to_string(offset) + " past " + std::to_string(bytes.size()));
  for (int i = 0; i < n; ++i)
    bytes[offset + i] = static_cast<uint8_t>(v >> (8 * i));
}

}  // namespace

AsInstanceRecord asInstanceFor(const InstanceRecord& instance, uint32_t index, uint8_t mask) {
  AsInstanceRecord a{};
  for (size_t r = 0; r < 3; ++r)
    for (size_t c = 0; c < 4; ++c)
      a.transform[r][c] = instance.transform[c * 4 + r];
  a.instanceCustomIndex = index;
  a.mask = mask;
  a.instanceShaderBindingTableRecordOffset = index % 2;
  a.flags = 0x1;
  a.accelerationStructureReference = instance.mesh;
  return a;
}

Package makeRichPackage() {
  Package pkg;

  MaterialRecord floor;
  floor.name = "floor";
  floor.cls = MaterialClass::Diffuse;
  floor.reasons = kReasonRough | kReasonDiffuseBase;
  floor.params.baseColor = {0.8f, 0.7f, 0.6f, 1.0f};
  floor.params.metallic = 0.0f;
  floor.params.roughness = 0.9f;
  floor.params.baseColorImage = 0;
  floor.params.normalImage = 1;
  // Version 3: a leaf mask whose base colour texture repeats 4 times, turned a quarter.
  floor.params.alphaMode = AlphaMode::Mask;
  floor.params.alphaCutoff = 0.3f;
  floor.params.textureTransforms[kSlotBaseColor] = {{0.5f, -0.25f}, 1.5707964f, {4.0f, 4.0f}};
  floor.params.textureTransforms[kSlotNormal] = {{0.0f, 1.0f}, 0.0f, {1.0f, -1.0f}};
  MaterialRecord glass;
  glass.name = "glass";
  glass.cls = MaterialClass::Specular;
  glass.reasons = kReasonTransmissive | kReasonDielectricSpecular;
  glass.params.baseColor = {1.0f, 1.0f, 1.0f, 0.25f};
  glass.params.metallic = 0.0f;
  glass.params.roughness = 0.0f;
  glass.params.transmission = 1.0f;
  glass.params.ior = 1.52f;
  glass.params.thickness = 0.1f;
  glass.params.attenuationDistance = 2.5f;
  glass.params.attenuationColor = {0.9f, 1.0f, 0.95f};
  glass.params.doubleSided = true;
  glass.params.transmissionImage = 2;
  glass.params.emissiveImage = 3;
  glass.params.alphaMode = AlphaMode::Blend;
  glass.params.alphaCutoff = 1.0f;    // ignored by Blend, still in [0, 1]
  glass.params.dispersion = 0.3125f;  // 20 / V_d, V_d = 64 (a crown glass)
  glass.params.textureTransforms[kSlotTransmission] = {{-3.0f, 2.0f}, -0.5f, {0.0f, 1e-3f}};
  MaterialRecord lacquer;
  lacquer.name = "lacquered gold";  // a space, and a metal + diffuse mix
  lacquer.cls = MaterialClass::Mixed;
  lacquer.reasons = kReasonMetal | kReasonDiffuseBase | kReasonNoSpecular | kReasonTextureScaled |
                    kReasonClearcoat;
  lacquer.params.metallic = 0.5f;
  lacquer.params.roughness = 0.05f;
  lacquer.params.specularFactor = 0.5f;
  lacquer.params.specularColor = {1.5f, 1.2f, 0.4f};
  lacquer.params.emissive = {0.1f, 0.05f, 0.0f};
  lacquer.params.emissiveStrength = 3.0f;
  lacquer.params.metallicRoughnessImage = 3;
  lacquer.params.alphaCutoff = 0.0f;
  lacquer.params.clearcoat = 0.75f;
  lacquer.params.clearcoatRoughness = 0.04f;
  lacquer.params.clearcoatImage = 4;
  lacquer.params.clearcoatRoughnessImage = 5;
  lacquer.params.clearcoatNormalImage = 1;
  lacquer.params.clearcoatNormalScale = -0.5f;
  lacquer.params.textureTransforms[kSlotClearcoatNormal] = {{0.25f, 0.25f}, 3.0f, {2.0f, 0.5f}};
  pkg.materials = {floor, glass, lacquer};

  const float s = 1.0f / std::sqrt(2.0f);
  LightRecord bulb;
  bulb.name = "bulb";
  bulb.type = LightType::Point;
  bulb.color = {1.0f, 0.9f, 0.8f};
  bulb.intensity = 120.0f;
  bulb.range = 25.0f;
  bulb.position = {0.0f, 3.0f, 0.0f};
  bulb.specularFluxShare = 0.25f;
  bulb.visibleSpecularInstances = 2;
  LightRecord spot;
  spot.name = "spot";
  spot.type = LightType::Spot;
  spot.intensity = 800.0f;
  spot.innerConeAngle = 0.2f;
  spot.outerConeAngle = 0.6f;
  spot.position = {2.0f, 2.0f, 0.0f};
  spot.direction = {-s, -s, 0.0f};
  spot.specularFluxShare = 0.75f;
  spot.visibleSpecularInstances = 1;
  LightRecord sun;
  sun.name = "sun";
  sun.type = LightType::Directional;
  sun.intensity = 3.0f;
  sun.direction = {0.6f, -0.8f, 0.0f};
  sun.angularDiameter = 0.0093f;  // the sun's disc
  sun.specularFluxShare = 1.0f;
  sun.visibleSpecularInstances = 2;
  LightRecord nothingToSee = bulb;
  nothingToSee.name = "culled: no specular in scene";
  nothingToSee.culled = true;
  nothingToSee.cullReason = CullReason::NoSpecularInScene;
  nothingToSee.specularFluxShare = 0.0f;
  nothingToSee.visibleSpecularInstances = 0;
  LightRecord occluded = spot;
  occluded.name = "culled: occluded";
  occluded.culled = true;
  occluded.cullReason = CullReason::NoSpecularVisible;
  occluded.specularFluxShare = 0.0f;
  occluded.visibleSpecularInstances = 0;
  LightRecord dark = sun;
  dark.name = "culled: dark";
  dark.intensity = 0.0f;
  dark.culled = true;
  dark.cullReason = CullReason::ZeroIntensity;
  dark.specularFluxShare = 0.0f;
  dark.visibleSpecularInstances = 0;
  // The lacquered triangle of instance 1 (mesh 0 geometry 1, material 2 is emissive).
  LightRecord panel;
  panel.name = "box.1 emitter 1";
  panel.type = LightType::Area;
  panel.color = {0.1f, 0.05f, 0.0f};
  panel.intensity = 3.0f;
  panel.position = {2.1f, 0.4f, -0.9f};
  panel.direction = {0.0f, 0.0f, 1.0f};
  panel.emitterInstance = 1;
  panel.emitterGeometry = 1;
  panel.area = 0.125f;
  panel.radius = 0.4f;
  panel.twoSided = true;
  panel.specularFluxShare = 0.125f;
  panel.visibleSpecularInstances = 1;
  pkg.lights = {bulb, spot, sun, nothingToSee, occluded, dark, panel};

  pkg.textureArrays = {{512, 3}, {256, 1}};

  // Mesh 0 "box": a glass quad (4 vertices) and a lacquered triangle; mesh 1 "floor": a quad.
  pkg.vertices = {
      vertex(-1, 0, -1, 0, 0), vertex(1, 0, -1, 1, 0),   vertex(1, 1, -1, 1, 1),
      vertex(-1, 1, -1, 0, 1), vertex(0, 0, 1, 0.5f, 0), vertex(1, 0, 1, 1, 0),
      vertex(0, 1, 1, 0, 1),   vertex(-5, 0, -5, 0, 0),  vertex(5, 0, -5, 1, 0),
      vertex(5, 0, 5, 1, 1),   vertex(-5, 0, 5, 0, 1),
  };
  pkg.indices = {0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 1, 0, 2, 3};
  MeshRecord box;
  box.name = "box";
  box.geometries = {geometry(pkg, 1, 0, 4, 0, 6, true), geometry(pkg, 2, 4, 3, 6, 3, false)};
  MeshRecord floorMesh;
  floorMesh.name = "floor";
  floorMesh.geometries = {geometry(pkg, 0, 7, 4, 9, 6, false)};
  pkg.meshes = {box, floorMesh};

  pkg.instances = {{"box.0", 0, translation(0.0f, 0.5f, 0.0f)},
                   {"box.1", 0, rotatedScaled(0.5f, 2.0f, 0.25f, -1.0f)},
                   {"ground", 1, translation(0.0f, -0.001f, 0.0f)}};
  pkg.asInstances = {asInstanceFor(pkg.instances[0], 0, kMaskSpecular | kMaskDiffuse),
                     asInstanceFor(pkg.instances[1], 1, kMaskSpecular | kMaskDiffuse),
                     asInstanceFor(pkg.instances[2], 2, kMaskDiffuse)};

  pkg.specularInstances = {{0, {-1.0f, 0.5f, -1.0f}, {1.0f, 1.5f, 1.0f}, MaterialClass::Specular},
                           {1, {1.5f, 0.25f, -1.5f}, {2.5f, 0.75f, -0.5f}, MaterialClass::Mixed}};

  LightViewRecord v0;
  v0.light = 0;
  v0.projection = Projection::Perspective;
  v0.view = translation(0.0f, -3.0f, 0.0f);
  v0.proj = perspectiveish(1.5f);
  v0.resolution = 512;
  v0.textureArray = 0;
  v0.layer = 0;
  v0.instances = {0, 1};
  v0.rayBudget = 200000;
  LightViewRecord v1 = v0;
  v1.light = 1;
  v1.layer = 1;
  v1.instances = {0};
  v1.rayBudget = 60000;
  LightViewRecord v2;
  v2.light = 2;
  v2.projection = Projection::Orthographic;
  v2.view = rotatedScaled(1.0f, 0.0f, 0.0f, -10.0f);
  v2.proj = translation(0.0f, 0.0f, 0.5f);
  v2.proj[0] = 0.2f;
  v2.proj[5] = -0.2f;
  v2.proj[10] = -0.05f;
  v2.resolution = 256;
  v2.textureArray = 1;
  v2.layer = 0;
  v2.instances = {0, 1};
  v2.rayBudget = 65536;
  LightViewRecord v3 = v0;
  v3.light = 6;  // the area light
  v3.layer = 2;
  v3.instances = {1};
  v3.rayBudget = 1;
  pkg.lightViews = {v0, v1, v2, v3};

  CameraRecord rig;
  rig.name = "rig";
  rig.transform = translation(0.0f, 1.0f, 5.0f);
  rig.yfov = 0.7f;
  rig.znear = 0.01f;
  rig.zfar = 0.0f;
  CameraRecord closeup;
  closeup.name = "closeup";
  closeup.transform = rotatedScaled(1.0f, 3.0f, 1.0f, 0.0f);
  closeup.yfov = 0.4f;
  closeup.aspect = 16.0f / 9.0f;
  closeup.znear = 0.1f;
  closeup.zfar = 100.0f;
  pkg.cameras = {rig, closeup};

  pkg.source.gltfPath = "scenes/rich/rich.gltf";
  pkg.source.files = {{"rich.gltf", 1234, 0x0123456789abcdefull},
                      {"rich.bin", 56789, 0xfedcba9876543210ull},
                      {"../rigs/rich.rig.json", 321, 0x5555aaaa5555aaaaull}};
  pkg.source.combinedHash = combinedSourceHash(pkg.source.files);
  pkg.source.bakerVersion = "caustics-bake test";

  pkg.environment.color = {0.5f, 0.6f, 1.0f};
  pkg.environment.intensity = 2.0f;
  pkg.environment.image = "../skies/noon sky.hdr";  // a space and a parent folder
  pkg.environment.ambient = 0.03f;
  return pkg;
}

Package makeEmptyPackage() {
  Package pkg;
  pkg.source.combinedHash = combinedSourceHash(pkg.source.files);
  return pkg;
}

SectionSpan findSection(std::span<const uint8_t> bytes, SectionType type) {
  const uint64_t count = readLE(bytes, 12, 4);
  for (uint64_t i = 0; i < count; ++i) {
    const uint64_t entry = kHeaderBytes + i * kSectionEntryBytes;
    if (readLE(bytes, entry, 4) == static_cast<uint32_t>(type))
      return {readLE(bytes, entry + 8, 8), readLE(bytes, entry + 16, 8)};
  }
  throw std::runtime_error(std::string("no section '") + toString(type) + "' in the table");
}

bool resealChecksums(std::vector<uint8_t>& bytes) {
  if (bytes.size() < kHeaderBytes) return false;
  const uint64_t count = readLE(bytes, 12, 4);
  // Only tables that fit; the count is untrusted (do the arithmetic without overflow).
  if (count > (bytes.size() - kHeaderBytes) / kSectionEntryBytes) return false;
  const std::span<const uint8_t> all(bytes);
  for (uint64_t i = 0; i < count; ++i) {
    const uint64_t entry = kHeaderBytes + i * kSectionEntryBytes;
    const uint64_t offset = readLE(bytes, entry + 8, 8);
    const uint64_t size = readLE(bytes, entry + 16, 8);
    if (offset > bytes.size() || size > bytes.size() - offset) continue;
    writeLE(bytes, entry + 24, hashBytes(all.subspan(offset, size)), 8);
  }
  writeLE(bytes, 24, hashBytes(all.subspan(kHeaderBytes, count * kSectionEntryBytes)), 8);
  return true;
}

void putU8(std::vector<uint8_t>& bytes, uint64_t offset, uint8_t v) {
  writeLE(bytes, offset, v, 1);
}
void putU32(std::vector<uint8_t>& bytes, uint64_t offset, uint32_t v) {
  writeLE(bytes, offset, v, 4);
}
void putU64(std::vector<uint8_t>& bytes, uint64_t offset, uint64_t v) {
  writeLE(bytes, offset, v, 8);
}
void putF32(std::vector<uint8_t>& bytes, uint64_t offset, float v) {
  writeLE(bytes, offset, std::bit_cast<uint32_t>(v), 4);
}
uint32_t getU32(std::span<const uint8_t> bytes, uint64_t offset) {
  return static_cast<uint32_t>(readLE(bytes, offset, 4));
}
uint64_t getU64(std::span<const uint8_t> bytes, uint64_t offset) {
  return readLE(bytes, offset, 8);
}

}  // namespace caustics::formats::testing
