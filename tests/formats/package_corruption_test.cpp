// The reader against damaged and forged packages: every failure is a PackageError that names the
// right section (and, where checked, the exact byte offset).
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "caustics/formats/package_io.h"
#include "package_test_util.h"

namespace caustics::formats {
namespace {

using testing::findSection;
using testing::getU32;
using testing::makeRichPackage;
using testing::putU32;
using testing::putU64;
using testing::putU8;
using testing::resealChecksums;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
// The version-3 tail of a material record: alphaMode (1), alphaCutoff, clearcoat,
// clearcoatRoughness (12), 3 clearcoat image indices (12), clearcoatNormalScale, dispersion (8),
// 8 texture transforms of 5 floats (160).
constexpr uint64_t kMaterialV3Bytes = 1 + 12 + 12 + 8 + 160;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Decodes and returns the PackageError; fails the test when decoding succeeds or throws anything
// else.
PackageError expectRejected(std::span<const uint8_t> bytes, const std::string& name = "bad.cbk") {
  try {
    decodePackage(bytes, name);
  } catch (const PackageError& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a PackageError: " << e.what();
    return PackageError(name, "?", 0, "wrong exception");
  }
  ADD_FAILURE() << "decoded without error";
  return PackageError(name, "?", 0, "no exception");
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

uint64_t sectionOffset(std::span<const uint8_t> bytes, SectionType type) {
  return findSection(bytes, type).offset;
}

// --- damage anywhere in the file ---------------------------------------------------------------

TEST(PackageCorruption, EveryTruncationIsRejected) {
  const std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  for (size_t n = 0; n < bytes.size(); ++n) {
    SCOPED_TRACE("truncated to " + std::to_string(n) + " of " + std::to_string(bytes.size()));
    const PackageError e = expectRejected(std::span<const uint8_t>(bytes.data(), n));
    EXPECT_EQ(e.section(), "header");
  }
}

TEST(PackageCorruption, TruncationWithAForgedHeaderIsRejected) {
  // Harder than plain truncation: the header's file size and all checksums agree with the cut.
  const std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  for (size_t n = kHeaderBytes; n < bytes.size(); ++n) {
    SCOPED_TRACE("truncated to " + std::to_string(n));
    std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + static_cast<ptrdiff_t>(n));
    putU64(cut, 16, n);
    resealChecksums(cut);
    expectRejected(cut);
  }
}

TEST(PackageCorruption, EveryBitFlipIsRejected) {
  // Every byte is either checked exactly (header fields, padding) or covered by a checksum.
  const std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  size_t rejected = 0;
  for (size_t i = 0; i < bytes.size(); ++i)
    for (int bit = 0; bit < 8; ++bit) {
      std::vector<uint8_t> flipped = bytes;
      flipped[i] ^= static_cast<uint8_t>(1u << bit);
      try {
        decodePackage(flipped);
        ADD_FAILURE() << "flip of bit " << bit << " of byte " << i << " was accepted";
      } catch (const PackageError&) {
        ++rejected;
      }
    }
  EXPECT_EQ(rejected, bytes.size() * 8);
}

TEST(PackageCorruption, ChecksumMismatchNamesTheSection) {
  std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  const uint64_t lights = sectionOffset(bytes, SectionType::Lights);
  bytes[lights + 20] ^= 0x40;
  const PackageError e = expectRejected(bytes, "scene.cbk");
  EXPECT_EQ(e.file(), "scene.cbk");
  EXPECT_EQ(e.section(), "lights");
  EXPECT_EQ(e.offset(), lights);
  EXPECT_TRUE(contains(e.what(), "scene.cbk: section 'lights' at offset 0x")) << e.what();
  EXPECT_TRUE(contains(e.what(), "checksum")) << e.what();
}

// --- header ------------------------------------------------------------------------------------

TEST(PackageHeader, VersionMismatchNamesBothVersions) {
  std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  putU32(bytes, 8, kFormatVersion + 1);
  const PackageError e = expectRejected(bytes);
  EXPECT_EQ(e.section(), "header");
  EXPECT_EQ(e.offset(), 8u);
  const std::string msg = e.what();
  EXPECT_TRUE(contains(msg, "version " + std::to_string(kFormatVersion + 1))) << msg;
  EXPECT_TRUE(contains(msg, "version " + std::to_string(kFormatVersion))) << msg;
  EXPECT_TRUE(contains(msg, "re-bake")) << msg;
}

TEST(PackageHeader, BadMagicAndSizeAreRejected) {
  const std::vector<uint8_t> good = encodePackage(makeRichPackage());
  std::vector<uint8_t> bytes = good;
  bytes[3] = 'X';
  PackageError e = expectRejected(bytes);
  EXPECT_EQ(e.offset(), 3u);
  EXPECT_TRUE(contains(e.what(), "magic")) << e.what();

  bytes = good;
  bytes.push_back(0);  // one byte of padding after a valid file
  e = expectRejected(bytes);
  EXPECT_EQ(e.offset(), 16u);
  EXPECT_TRUE(contains(e.what(), std::to_string(good.size()))) << e.what();

  bytes = good;
  putU32(bytes, 12, 1000000);  // a section count whose table cannot exist
  e = expectRejected(bytes);
  EXPECT_EQ(e.section(), "header");
}

// --- section table -----------------------------------------------------------------------------

std::vector<uint8_t> withTableEdit(const std::function<void(std::vector<uint8_t>&)>& edit) {
  std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  edit(bytes);
  resealChecksums(bytes);
  return bytes;
}

uint64_t entryAt(size_t i) {
  return kHeaderBytes + i * kSectionEntryBytes;
}

TEST(PackageTable, StructuralDamageIsNamed) {
  struct Case {
    const char* name;
    std::function<void(std::vector<uint8_t>&)> edit;
    const char* message;
  };
  const std::vector<Case> cases = {
      {"unknown type", [](auto& b) { putU32(b, entryAt(3), 99); }, "unknown section type 99"},
      {"zero type", [](auto& b) { putU32(b, entryAt(0), 0); }, "unknown section type 0"},
      {"duplicate", [](auto& b) { putU32(b, entryAt(5), 2); }, "duplicate 'materials'"},
      {"missing", [](auto& b) { putU32(b, 12, 11); }, "no 'cameras' section"},
      {"reserved", [](auto& b) { putU32(b, entryAt(2) + 4, 1); }, "reserved field"},
      {"misaligned",
       [](auto& b) { putU64(b, entryAt(4) + 8, testing::getU64(b, entryAt(4) + 8) + 4); },
       "not 8-byte aligned"},
      {"inside table", [](auto& b) { putU64(b, entryAt(4) + 8, 32); }, "inside the header"},
      {"past end",
       [](auto& b) { putU64(b, entryAt(6) + 16, std::numeric_limits<uint64_t>::max()); },
       "runs past the end"},
      {"overlap", [](auto& b) { putU64(b, entryAt(3) + 8, testing::getU64(b, entryAt(2) + 8)); },
       "overlaps 'lights'"},
      {"out of order",
       [](auto& b) {
         for (uint64_t k = 0; k < kSectionEntryBytes; ++k)
           std::swap(b[entryAt(1) + k], b[entryAt(2) + k]);
       },
       "sections are stored in type order"},
      {"gap",
       [](auto& b) {
         // Cameras start 8 bytes late: the file grows, the gap is zero, but it is not canonical.
         const uint64_t at = testing::getU64(b, entryAt(11) + 8);
         b.insert(b.begin() + static_cast<ptrdiff_t>(at), 8, 0);
         putU64(b, entryAt(11) + 8, at + 8);
         putU64(b, 16, b.size());
       },
       "sections are packed"},
      {"trailing",
       [](auto& b) {
         b.insert(b.end(), 8, 0);
         putU64(b, 16, b.size());
       },
       "bytes after the last section"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const PackageError e = expectRejected(withTableEdit(c.edit));
    EXPECT_TRUE(contains(e.what(), c.message)) << e.what();
  }
}

TEST(PackageTable, NonZeroPaddingIsRejected) {
  std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  // Find a padding byte: between the end of one section and the aligned start of the next.
  uint64_t padding = 0;
  for (size_t i = 0; i + 1 < kSectionTypes.size() && padding == 0; ++i) {
    const testing::SectionSpan s = findSection(bytes, kSectionTypes[i]);
    if ((s.offset + s.size) % 8 != 0) padding = s.offset + s.size;
  }
  ASSERT_NE(padding, 0u) << "the sample has no padding between sections";
  bytes[padding] = 0xAA;
  const PackageError e = expectRejected(bytes);
  EXPECT_EQ(e.offset(), padding);
  EXPECT_TRUE(contains(e.what(), "padding")) << e.what();
}

// --- section contents (re-encoded, so all checksums are right) ----------------------------------

struct FieldCase {
  const char* name;
  std::function<void(Package&)> mutate;
  const char* section;
  const char* message;
};

TEST(PackageValidation, BadFieldsAreRejectedInTheirSection) {
  const std::vector<FieldCase> cases = {
      // floats
      {"NaN intensity", [](Package& p) { p.lights[0].intensity = kNaN; }, "lights",
       "light 0 'bulb': intensity is NaN"},
      {"Inf vertex", [](Package& p) { p.vertices[3].position[1] = kInf; }, "vertices",
       "vertex 3: position is +Inf"},
      {"-Inf uv", [](Package& p) { p.vertices[0].uv[0] = -kInf; }, "vertices", "uv is -Inf"},
      {"NaN view matrix", [](Package& p) { p.lightViews[1].view[5] = kNaN; }, "light_views",
       "light view 1: view is NaN"},
      {"NaN camera", [](Package& p) { p.cameras[1].transform[2] = kNaN; }, "cameras",
       "camera 1 'closeup': transform is NaN"},
      {"NaN bounds", [](Package& p) { p.specularInstances[0].boundsMax[2] = kNaN; },
       "specular_instances", "boundsMax is NaN"},
      // ranges
      {"ior < 1", [](Package& p) { p.materials[1].params.ior = 0.5f; }, "materials",
       "material 1 'glass': ior 0.5 is below 1"},
      {"roughness > 1", [](Package& p) { p.materials[0].params.roughness = 1.5f; }, "materials",
       "roughness 1.5 is outside [0, 1]"},
      {"metallic < 0", [](Package& p) { p.materials[0].params.metallic = -0.25f; }, "materials",
       "metallic -0.25 is outside [0, 1]"},
      {"transmission > 1", [](Package& p) { p.materials[1].params.transmission = 2.0f; },
       "materials", "transmission 2 is outside"},
      {"base colour > 1", [](Package& p) { p.materials[2].params.baseColor[3] = 1.01f; },
       "materials", "baseColor 1.00999999 is outside"},
      {"reason bits", [](Package& p) { p.materials[0].reasons |= 1u << 12; }, "materials",
       "unknown bits 0x1000"},
      {"image index", [](Package& p) { p.materials[0].params.normalImage = -2; }, "materials",
       "normalImage -2 is below -1"},
      // version 3: alpha, clearcoat, dispersion, texture transforms
      {"alpha mode 3",
       [](Package& p) { p.materials[0].params.alphaMode = static_cast<AlphaMode>(3); }, "materials",
       "material 0 'floor': alphaMode 3 is not one of 0 opaque, 1 mask, 2 blend"},
      {"alpha cutoff > 1", [](Package& p) { p.materials[0].params.alphaCutoff = 1.5f; },
       "materials", "material 0 'floor': alphaCutoff 1.5 is outside [0, 1]"},
      {"alpha cutoff < 0", [](Package& p) { p.materials[2].params.alphaCutoff = -0.5f; },
       "materials", "material 2 'lacquered gold': alphaCutoff -0.5 is outside [0, 1]"},
      {"NaN alpha cutoff", [](Package& p) { p.materials[1].params.alphaCutoff = kNaN; },
       "materials", "material 1 'glass': alphaCutoff is NaN"},
      {"clearcoat > 1", [](Package& p) { p.materials[2].params.clearcoat = 1.25f; }, "materials",
       "material 2 'lacquered gold': clearcoat 1.25 is outside [0, 1]"},
      {"clearcoat < 0", [](Package& p) { p.materials[0].params.clearcoat = -0.25f; }, "materials",
       "clearcoat -0.25 is outside [0, 1]"},
      {"clearcoat roughness > 1",
       [](Package& p) { p.materials[2].params.clearcoatRoughness = 2.0f; }, "materials",
       "material 2 'lacquered gold': clearcoatRoughness 2 is outside [0, 1]"},
      {"clearcoat image", [](Package& p) { p.materials[2].params.clearcoatImage = -2; },
       "materials", "clearcoatImage -2 is below -1"},
      {"clearcoat roughness image",
       [](Package& p) { p.materials[2].params.clearcoatRoughnessImage = -7; }, "materials",
       "clearcoatRoughnessImage -7 is below -1"},
      {"clearcoat normal image",
       [](Package& p) { p.materials[1].params.clearcoatNormalImage = -3; }, "materials",
       "material 1 'glass': clearcoatNormalImage -3 is below -1"},
      {"Inf clearcoat normal scale",
       [](Package& p) { p.materials[2].params.clearcoatNormalScale = kInf; }, "materials",
       "clearcoatNormalScale is +Inf"},
      {"negative dispersion", [](Package& p) { p.materials[1].params.dispersion = -0.1f; },
       "materials", "material 1 'glass': dispersion -0.100000001 is below 0"},
      {"NaN dispersion", [](Package& p) { p.materials[1].params.dispersion = kNaN; }, "materials",
       "dispersion is NaN"},
      {"NaN transform offset",
       [](Package& p) { p.materials[0].params.textureTransforms[kSlotBaseColor].offset[1] = kNaN; },
       "materials", "material 0 'floor': textureTransforms[baseColor].offset is NaN"},
      {"Inf transform rotation",
       [](Package& p) {
         p.materials[1].params.textureTransforms[kSlotTransmission].rotation = kInf;
       },
       "materials", "material 1 'glass': textureTransforms[transmission].rotation is +Inf"},
      {"-Inf transform scale",
       [](Package& p) {
         p.materials[2].params.textureTransforms[kSlotClearcoatNormal].scale[0] = -kInf;
       },
       "materials", "textureTransforms[clearcoatNormal].scale is -Inf"},
      {"NaN scale of an unused slot",
       [](Package& p) { p.materials[0].params.textureTransforms[kSlotEmissive].scale[1] = kNaN; },
       "materials", "textureTransforms[emissive].scale is NaN"},
      {"clearcoat reason bit beyond the known ones",
       [](Package& p) { p.materials[2].reasons |= kReasonClearcoat << 1; }, "materials",
       "unknown bits 0x100"},
      {"negative intensity", [](Package& p) { p.lights[1].intensity = -1.0f; }, "lights",
       "intensity -1 is below 0"},
      {"flux share > 1", [](Package& p) { p.lights[2].specularFluxShare = 1.5f; }, "lights",
       "specularFluxShare 1.5 is outside [0, 1]"},
      {"negative range", [](Package& p) { p.lights[0].range = -2.0f; }, "lights",
       "range -2 is below 0"},
      {"spot cone", [](Package& p) { p.lights[1].innerConeAngle = 0.7f; }, "lights",
       "0 <= inner < outer <= pi/2"},
      {"spot cone > pi/2", [](Package& p) { p.lights[1].outerConeAngle = 1.6f; }, "lights",
       "0 <= inner < outer <= pi/2"},
      {"direction not unit",
       [](Package& p) {
         p.lights[2].direction = {0.0f, -2.0f, 0.0f};
       },
       "lights", "direction has length 2, not 1"},
      {"culled without reason", [](Package& p) { p.lights[3].cullReason = CullReason::None; },
       "lights", "culled is true but cullReason is none"},
      {"reason without culled", [](Package& p) { p.lights[4].culled = false; }, "lights",
       "culled is false but cullReason is no_specular_visible"},
      {"resolution not 2^k", [](Package& p) { p.textureArrays[1].resolution = 300; },
       "texture_arrays", "resolution 300 is not a power of two in [1, 16384]"},
      {"resolution too big", [](Package& p) { p.textureArrays[1].resolution = 32768; },
       "texture_arrays", "resolution 32768 is not a power of two"},
      {"zero layers", [](Package& p) { p.textureArrays[0].layers = 0; }, "texture_arrays",
       "layers is 0"},
      {"yfov", [](Package& p) { p.cameras[0].yfov = 4.0f; }, "cameras", "yfov 4 is outside"},
      {"znear", [](Package& p) { p.cameras[0].znear = 0.0f; }, "cameras", "znear 0"},
      {"zfar", [](Package& p) { p.cameras[1].zfar = 0.05f; }, "cameras", "zfar 0.05"},
      {"camera not affine", [](Package& p) { p.cameras[0].transform[3] = 0.5f; }, "cameras",
       "last row is (0.5, 0, 0, 1)"},
      {"instance not affine", [](Package& p) { p.instances[1].transform[15] = 2.0f; }, "instances",
       "not (0, 0, 0, 1)"},
      {"inverted bounds", [](Package& p) { p.meshes[0].geometries[0].boundsMin[0] = 5.0f; },
       "meshes", "mesh 0 'box': geometry 0: boundsMin[0] 5 > boundsMax[0] 1"},
      // enums
      {"light type", [](Package& p) { p.lights[0].type = static_cast<LightType>(7); }, "lights",
       "type 7 is not one of"},
      {"cull reason", [](Package& p) { p.lights[3].cullReason = static_cast<CullReason>(4); },
       "lights", "cullReason 4 is not one of"},
      {"light type 4", [](Package& p) { p.lights[6].type = static_cast<LightType>(4); }, "lights",
       "type 4 is not one of 0 point, 1 spot, 2 directional, 3 area"},
      {"material class", [](Package& p) { p.materials[1].cls = static_cast<MaterialClass>(3); },
       "materials", "class 3 is not one of"},
      {"projection", [](Package& p) { p.lightViews[2].projection = static_cast<Projection>(2); },
       "light_views", "projection 2 is not one of"},
      {"specular class",
       [](Package& p) { p.specularInstances[1].cls = static_cast<MaterialClass>(200); },
       "specular_instances", "class 200 is not one of"},
      {"diffuse specular instance",
       [](Package& p) { p.specularInstances[1].cls = MaterialClass::Diffuse; },
       "specular_instances", "class is diffuse"},
      // cross references
      {"view -> light", [](Package& p) { p.lightViews[0].light = 7; }, "light_views",
       "light 7 >= light count 7"},
      {"view -> culled light", [](Package& p) { p.lightViews[0].light = 4; }, "light_views",
       "light 4 'culled: occluded' is culled (no_specular_visible)"},
      {"view -> array", [](Package& p) { p.lightViews[1].textureArray = 2; }, "light_views",
       "textureArray 2 >= texture array count 2"},
      {"view -> layer", [](Package& p) { p.lightViews[2].layer = 1; }, "light_views",
       "layer 1 >= texture array 1's layer count 1"},
      {"view resolution", [](Package& p) { p.lightViews[2].resolution = 512; }, "light_views",
       "resolution 512 != texture array 1's resolution 256"},
      {"view -> specular instance",
       [](Package& p) {
         p.lightViews[3].instances = {0, 2};
       },
       "light_views", "specular instance 2 >= specular instance count 2"},
      {"two views, one layer", [](Package& p) { p.lightViews[3].layer = 1; }, "light_views",
       "texture array 0 layer 1 is already used by light view 1"},
      {"specular -> instance", [](Package& p) { p.specularInstances[0].instance = 3; },
       "specular_instances", "instance 3 >= instance count 3"},
      {"specular duplicate", [](Package& p) { p.specularInstances[1].instance = 0; },
       "specular_instances", "instance 0 is already specular instance 0"},
      {"instance -> mesh", [](Package& p) { p.instances[2].mesh = 2; }, "instances",
       "instance 2 'ground': mesh 2 >= mesh count 2"},
      {"geometry -> material", [](Package& p) { p.meshes[1].geometries[0].material = 3; }, "meshes",
       "mesh 1 'floor': geometry 0: material 3 >= material count 3"},
      {"vertex range", [](Package& p) { p.meshes[1].geometries[0].vertexCount = 5; }, "meshes",
       "vertices [7, +5) run past the vertex count 11"},
      {"index range", [](Package& p) { p.meshes[1].geometries[0].indexCount = 9; }, "meshes",
       "indices [9, +9) run past the index count 15"},
      {"index multiple of 3",
       [](Package& p) {
         p.indices.push_back(0);
         p.meshes[1].geometries[0].indexCount = 7;
       },
       "meshes", "indexCount 7 is not a multiple of 3"},
      {"overlapping index ranges", [](Package& p) { p.meshes[1].geometries[0].firstIndex = 6; },
       "meshes", "overlap those of mesh 0 geometry 1"},
      {"index >= vertexCount", [](Package& p) { p.indices[7] = 3; }, "indices",
       "index 7 (mesh 0 geometry 1) is 3, not below the geometry's vertexCount 3"},
      {"AS count", [](Package& p) { p.asInstances.pop_back(); }, "as_instances",
       "2 AS instances for 3 instances"},
      {"AS reference", [](Package& p) { p.asInstances[2].accelerationStructureReference = 0; },
       "as_instances", "accelerationStructureReference 0 != instance 2's mesh 1"},
      {"AS transposed",
       [](Package& p) {
         std::swap(p.asInstances[1].transform[0][2], p.asInstances[1].transform[2][0]);
       },
       "as_instances", "transform[0][2]"},
      {"AS mask", [](Package& p) { p.asInstances[0].mask = 0x80; }, "as_instances",
       "mask 0x80 has bits other than"},
      {"AS flags", [](Package& p) { p.asInstances[0].flags = 0x10; }, "as_instances",
       "flags 0x10 has unknown bits"},
      // version 2: directional angular diameter, area lights, the environment
      {"NaN angular diameter", [](Package& p) { p.lights[2].angularDiameter = kNaN; }, "lights",
       "light 2 'sun': angularDiameter is NaN"},
      {"angular diameter pi/2", [](Package& p) { p.lights[2].angularDiameter = 1.57079637f; },
       "lights", "angularDiameter 1.57079637 is outside [0, pi/2)"},
      {"negative angular diameter", [](Package& p) { p.lights[2].angularDiameter = -0.01f; },
       "lights", "angularDiameter -0.00999999978 is outside [0, pi/2)"},
      {"angular diameter on a spot", [](Package& p) { p.lights[1].angularDiameter = 0.01f; },
       "lights", "light 1 'spot': angularDiameter 0.00999999978 on a spot light"},
      {"negative area", [](Package& p) { p.lights[6].area = -1.0f; }, "lights",
       "light 6 'box.1 emitter 1': area -1 is below 0"},
      {"zero area", [](Package& p) { p.lights[6].area = 0.0f; }, "lights",
       "area 0 of an area light is not positive"},
      {"negative radius", [](Package& p) { p.lights[6].radius = -0.5f; }, "lights",
       "radius -0.5 is below 0"},
      {"Inf radius", [](Package& p) { p.lights[6].radius = kInf; }, "lights", "radius is +Inf"},
      {"negative area colour", [](Package& p) { p.lights[6].color[2] = -0.1f; }, "lights",
       "color -0.100000001 is below 0"},
      {"area direction not unit",
       [](Package& p) {
         p.lights[6].direction = {0.0f, 0.0f, 0.0f};
       },
       "lights", "light 6 'box.1 emitter 1': direction has length 0, not 1"},
      {"emitter instance", [](Package& p) { p.lights[6].emitterInstance = 3; }, "lights",
       "emitterInstance 3 >= instance count 3"},
      {"emitter geometry", [](Package& p) { p.lights[6].emitterGeometry = 2; }, "lights",
       "emitterGeometry 2 >= geometry count 2 of instance 1 'box.1' (mesh 0 'box')"},
      {"emitter geometry of another mesh",
       [](Package& p) {
         p.lights[6].emitterInstance = 2;  // "ground": one geometry
       },
       "lights", "emitterGeometry 1 >= geometry count 1 of instance 2 'ground' (mesh 1 'floor')"},
      {"area fields on a point light", [](Package& p) { p.lights[0].area = 1.0f; }, "lights",
       "light 0 'bulb': a point light has area-light fields"},
      {"two-sided directional", [](Package& p) { p.lights[2].twoSided = true; }, "lights",
       "a directional light has area-light fields"},
      {"emitter of a spot", [](Package& p) { p.lights[1].emitterGeometry = 1; }, "lights",
       "a spot light has area-light fields"},
      {"negative environment colour", [](Package& p) { p.environment.color[0] = -1.0f; },
       "environment", "color -1 is below 0"},
      {"NaN environment intensity", [](Package& p) { p.environment.intensity = kNaN; },
       "environment", "intensity is NaN"},
      {"negative environment intensity", [](Package& p) { p.environment.intensity = -2.0f; },
       "environment", "intensity -2 is below 0"},
      {"negative ambient", [](Package& p) { p.environment.ambient = -0.03f; }, "environment",
       "ambient -0.0299999993 is below 0"},
      {"Inf ambient", [](Package& p) { p.environment.ambient = kInf; }, "environment",
       "ambient is +Inf"},
      {"absolute image", [](Package& p) { p.environment.image = "/skies/noon.hdr"; }, "environment",
       "image path '/skies/noon.hdr' is absolute"},
      {"drive-letter image", [](Package& p) { p.environment.image = "C:/skies/noon.hdr"; },
       "environment", "image path 'C:/skies/noon.hdr' is absolute"},
      {"UNC image", [](Package& p) { p.environment.image = "\\\\server\\noon.hdr"; }, "environment",
       "is absolute"},
      {"NUL in image", [](Package& p) { p.environment.image = std::string("sky\0.hdr", 8); },
       "environment", "image path contains a NUL byte"},
      {"source combined hash", [](Package& p) { p.source.combinedHash ^= 1; }, "source_identity",
       "does not match"},
      {"source empty path",
       [](Package& p) {
         p.source.files[1].path.clear();
         p.source.combinedHash = combinedSourceHash(p.source.files);
       },
       "source_identity", "source file 1: path is empty"},
  };
  for (const FieldCase& c : cases) {
    SCOPED_TRACE(c.name);
    Package pkg = makeRichPackage();
    c.mutate(pkg);
    const PackageError e = expectRejected(encodePackage(pkg));
    EXPECT_EQ(e.section(), c.section) << e.what();
    EXPECT_TRUE(contains(e.what(), c.message)) << e.what();
  }
}

// Offsets in the rich sample, from docs/package-format.md: the lights section is the count, then
// light 0 "bulb": name (4 + 4), type (1), color (12), intensity (4), range, inner, outer (12),
// position (12), direction (12), angularDiameter (4), emitterInstance (4), emitterGeometry (4),
// area (4), radius (4), twoSided (1), culled (1) ...
constexpr uint64_t kBulbIntensity = 4 + 8 + 1 + 12;
constexpr uint64_t kBulbEmitterGeometry = kBulbIntensity + 4 * 4 + 12 + 12 + 4 + 4;
constexpr uint64_t kBulbCulled = kBulbEmitterGeometry + 4 + 4 + 4 + 1;

TEST(PackageValidation, ErrorOffsetIsTheFieldsByte) {
  Package pkg = makeRichPackage();
  pkg.lights[0].intensity = kNaN;
  const std::vector<uint8_t> bytes = encodePackage(pkg);
  const uint64_t lights = sectionOffset(bytes, SectionType::Lights);
  ASSERT_TRUE(std::isnan(std::bit_cast<float>(getU32(bytes, lights + kBulbIntensity))));
  const PackageError e = expectRejected(bytes, "scene.cbk");
  EXPECT_EQ(e.offset(), lights + kBulbIntensity);
  char expected[192];
  std::snprintf(expected, sizeof expected,
                "scene.cbk: section 'lights' at offset 0x%llx: light 0 'bulb': intensity is NaN",
                static_cast<unsigned long long>(lights + kBulbIntensity));
  EXPECT_EQ(std::string(e.what()), expected);

  // The bulk sections compute offsets rather than tracking a cursor: check them too.
  Package inf = makeRichPackage();
  inf.vertices[3].normal[1] = kInf;
  const std::vector<uint8_t> infBytes = encodePackage(inf);
  const PackageError ve = expectRejected(infBytes);
  EXPECT_EQ(ve.offset(), sectionOffset(infBytes, SectionType::Vertices) + 4 + 3 * 32 + 16);
  EXPECT_TRUE(contains(ve.what(), "vertex 3: normal is +Inf")) << ve.what();

  Package badIndex = makeRichPackage();
  badIndex.indices[7] = 100;
  const std::vector<uint8_t> indexBytes = encodePackage(badIndex);
  const PackageError ie = expectRejected(indexBytes);
  EXPECT_EQ(ie.section(), "indices");
  EXPECT_EQ(ie.offset(), sectionOffset(indexBytes, SectionType::Indices) + 4 + 7 * 4);

  // Version 3: material 0's baseColor transform offset[1], after the 33 bytes of alphaMode ...
  // dispersion and offset[0].
  Package slot = makeRichPackage();
  slot.materials[0].params.textureTransforms[kSlotBaseColor].offset[1] = kNaN;
  const std::vector<uint8_t> slotBytes = encodePackage(slot);
  const uint64_t slotAt = sectionOffset(slotBytes, SectionType::Materials) + 4 + 4 + 5 + 1 + 4 +
                          21 * 4 + 1 + 20 + 1 + 12 + 12 + 8 + 4;
  ASSERT_TRUE(std::isnan(std::bit_cast<float>(getU32(slotBytes, slotAt))));
  const PackageError te = expectRejected(slotBytes, "scene.cbk");
  EXPECT_EQ(te.offset(), slotAt);
  std::snprintf(expected, sizeof expected,
                "scene.cbk: section 'materials' at offset 0x%llx: material 0 'floor': "
                "textureTransforms[baseColor].offset is NaN",
                static_cast<unsigned long long>(slotAt));
  EXPECT_EQ(std::string(te.what()), expected);

  // Version 2: a stale area field of a point light, and the environment's last field.
  Package stale = makeRichPackage();
  stale.lights[0].emitterGeometry = 5;
  const std::vector<uint8_t> staleBytes = encodePackage(stale);
  const uint64_t staleAt = sectionOffset(staleBytes, SectionType::Lights) + kBulbEmitterGeometry;
  ASSERT_EQ(getU32(staleBytes, staleAt), 5u);
  const PackageError se = expectRejected(staleBytes);
  EXPECT_EQ(se.offset(), staleAt);

  Package dim = makeRichPackage();
  dim.environment.ambient = -1.0f;
  const std::vector<uint8_t> dimBytes = encodePackage(dim);
  const PackageError de = expectRejected(dimBytes, "scene.cbk");
  const uint64_t ambientAt =
      sectionOffset(dimBytes, SectionType::Environment) + 12 + 4 + 4 + dim.environment.image.size();
  EXPECT_EQ(de.offset(), ambientAt);
  std::snprintf(expected, sizeof expected,
                "scene.cbk: section 'environment' at offset 0x%llx: ambient -1 is below 0",
                static_cast<unsigned long long>(ambientAt));
  EXPECT_EQ(std::string(de.what()), expected);
}

TEST(PackageValidation, BadBoolsAreRejected) {
  // A C++ bool cannot hold 2, so these are patched into the bytes and the checksums re-sealed.
  const std::vector<uint8_t> good = encodePackage(makeRichPackage());
  {
    std::vector<uint8_t> bytes = good;
    const uint64_t at = sectionOffset(bytes, SectionType::Lights) + kBulbCulled;
    ASSERT_EQ(bytes[at], 0) << "the test's offset of light 0's culled flag is wrong";
    putU8(bytes, at, 2);
    ASSERT_TRUE(resealChecksums(bytes));
    const PackageError e = expectRejected(bytes);
    EXPECT_EQ(e.section(), "lights");
    EXPECT_EQ(e.offset(), at);
    EXPECT_TRUE(contains(e.what(), "culled is 2, not a bool")) << e.what();
  }
  {
    std::vector<uint8_t> bytes = good;
    const uint64_t at = sectionOffset(bytes, SectionType::Lights) + kBulbCulled - 1;
    ASSERT_EQ(bytes[at], 0) << "the test's offset of light 0's twoSided flag is wrong";
    putU8(bytes, at, 3);
    ASSERT_TRUE(resealChecksums(bytes));
    const PackageError e = expectRejected(bytes);
    EXPECT_EQ(e.offset(), at);
    EXPECT_TRUE(contains(e.what(), "light 0 'bulb': twoSided is 3, not a bool")) << e.what();
  }
  {
    // Material 1 "glass" has doubleSided = true: name, class, reasons and 21 floats precede it;
    // material 0 "floor" is 312 bytes (4 + 5 name, 1, 4, 84, 1, 20 image indices, and the 193
    // bytes of version 3: alphaMode, 3 floats, 3 image indices, 2 floats, 8 x 5 floats).
    std::vector<uint8_t> bytes = good;
    const uint64_t materials = sectionOffset(bytes, SectionType::Materials);
    const uint64_t material1 = materials + 4 + (4 + 5 + 1 + 4 + 21 * 4 + 1 + 20 + kMaterialV3Bytes);
    const uint64_t at = material1 + 4 + 5 + 1 + 4 + 21 * 4;
    ASSERT_EQ(bytes[at], 1) << "the test's offset of material 1's doubleSided is wrong";
    putU8(bytes, at, 0xFF);
    ASSERT_TRUE(resealChecksums(bytes));
    const PackageError e = expectRejected(bytes);
    EXPECT_EQ(e.section(), "materials");
    EXPECT_TRUE(contains(e.what(), "material 1 'glass': doubleSided is 255")) << e.what();
  }
  {
    // The alphaMode byte follows doubleSided and the 5 image indices; 0xFF is no AlphaMode.
    std::vector<uint8_t> bytes = good;
    const uint64_t materials = sectionOffset(bytes, SectionType::Materials);
    const uint64_t at = materials + 4 + 4 + 5 + 1 + 4 + 21 * 4 + 1 + 20;
    ASSERT_EQ(bytes[at], 1) << "the test's offset of material 0's alphaMode (mask) is wrong";
    putU8(bytes, at, 0xFF);
    ASSERT_TRUE(resealChecksums(bytes));
    const PackageError e = expectRejected(bytes, "leaf.cbk");
    EXPECT_EQ(e.section(), "materials");
    EXPECT_EQ(e.offset(), at);
    EXPECT_TRUE(contains(e.what(), "leaf.cbk: section 'materials' at offset")) << e.what();
    EXPECT_TRUE(contains(e.what(), "material 0 'floor': alphaMode 255 is not one of")) << e.what();
  }
}

TEST(PackageValidation, TrailingBytesInASectionAreRejected) {
  // Claim one light fewer: the last light's bytes are left over inside the section.
  std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  const uint64_t lights = sectionOffset(bytes, SectionType::Lights);
  putU32(bytes, lights, getU32(bytes, lights) - 1);
  resealChecksums(bytes);
  const PackageError e = expectRejected(bytes);
  EXPECT_EQ(e.section(), "lights");
  EXPECT_TRUE(contains(e.what(), "trailing bytes after the last record")) << e.what();
}

TEST(PackageValidation, OverlongStringLengthIsRejected) {
  std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  const uint64_t lights = sectionOffset(bytes, SectionType::Lights);
  putU32(bytes, lights + 4, kMaxStringBytes + 1);
  resealChecksums(bytes);
  const PackageError e = expectRejected(bytes);
  EXPECT_EQ(e.offset(), lights + 4);
  EXPECT_TRUE(contains(e.what(), "name length 65537 exceeds")) << e.what();
}

TEST(PackageValidation, HugeCountsAreRejectedBeforeReserving) {
  // Every section's first count forged to 2^32 - 1 (the source identity starts with a string, so
  // its file count is patched instead; the environment is one record without a count).
  // formats_alloc_test checks that nothing large is allocated.
  for (SectionType type : kSectionTypes) {
    if (type == SectionType::Environment) continue;
    SCOPED_TRACE(toString(type));
    std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
    uint64_t at = sectionOffset(bytes, type);
    if (type == SectionType::SourceIdentity) at += 4 + getU32(bytes, at);
    putU32(bytes, at, 0xFFFFFFFFu);
    resealChecksums(bytes);
    const PackageError e = expectRejected(bytes);
    EXPECT_EQ(e.section(), toString(type));
    EXPECT_EQ(e.offset(), at);
    EXPECT_TRUE(contains(e.what(), "count 4294967295 needs at least")) << e.what();
  }
}

}  // namespace
}  // namespace caustics::formats
