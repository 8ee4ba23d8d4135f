// Encoding and decoding of well-formed packages: round trips, determinism, the container layout,
// enum names and the hashes.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <set>
#include <string>

#include "caustics/formats/package_io.h"
#include "package_test_util.h"

namespace caustics::formats {
namespace {

using testing::findSection;
using testing::getU32;
using testing::getU64;
using testing::makeEmptyPackage;
using testing::makeRichPackage;

// A tripwire for fields added to package.h without a codec (several people edit that header).
// When one fires: serialize the new field in formats/src/package_writer.cpp and
// package_reader.cpp (with its validation rule), document it in docs/package-format.md, bump
// kFormatVersion, regenerate tests/formats/corpus/, then update the size here. Sizes are those of
// libstdc++ on x86-64 (std::string is 32 bytes, std::vector 24).
#if defined(__GLIBCXX__) && defined(__x86_64__)
#define CAUSTICS_RECORD_SIZE(T, n) \
  static_assert(sizeof(T) == (n), #T " changed: update the package codec (see above)")
CAUSTICS_RECORD_SIZE(MaterialParams, 304);
CAUSTICS_RECORD_SIZE(MaterialRecord, 344);
CAUSTICS_RECORD_SIZE(LightRecord, 120);
CAUSTICS_RECORD_SIZE(TextureArrayRecord, 8);
CAUSTICS_RECORD_SIZE(LightViewRecord, 184);
CAUSTICS_RECORD_SIZE(SpecularInstanceRecord, 32);
CAUSTICS_RECORD_SIZE(InstanceRecord, 104);
CAUSTICS_RECORD_SIZE(AsInstanceRecord, 64);
CAUSTICS_RECORD_SIZE(GeometryRecord, 48);
CAUSTICS_RECORD_SIZE(MeshRecord, 56);
CAUSTICS_RECORD_SIZE(Vertex, 32);
CAUSTICS_RECORD_SIZE(CameraRecord, 112);
CAUSTICS_RECORD_SIZE(SourceFile, 48);
CAUSTICS_RECORD_SIZE(SourceIdentity, 96);
CAUSTICS_RECORD_SIZE(EnvironmentRecord, 56);
CAUSTICS_RECORD_SIZE(Package, 416);
#undef CAUSTICS_RECORD_SIZE
#endif

// Field-by-field comparison with a message per differing record (operator== alone would only say
// "the packages differ").
void expectSamePackage(const Package& a, const Package& b) {
  EXPECT_EQ(a.source, b.source);
  ASSERT_EQ(a.materials.size(), b.materials.size());
  for (size_t i = 0; i < a.materials.size(); ++i) {
    EXPECT_EQ(a.materials[i].name, b.materials[i].name) << "material " << i;
    EXPECT_EQ(a.materials[i].cls, b.materials[i].cls) << "material " << i;
    EXPECT_EQ(a.materials[i].reasons, b.materials[i].reasons) << "material " << i;
    EXPECT_EQ(a.materials[i].params, b.materials[i].params) << "material " << i;
  }
  ASSERT_EQ(a.lights.size(), b.lights.size());
  for (size_t i = 0; i < a.lights.size(); ++i)
    EXPECT_EQ(a.lights[i], b.lights[i]) << "light " << i;
  EXPECT_EQ(a.textureArrays, b.textureArrays);
  ASSERT_EQ(a.lightViews.size(), b.lightViews.size());
  for (size_t i = 0; i < a.lightViews.size(); ++i)
    EXPECT_EQ(a.lightViews[i], b.lightViews[i]) << "light view " << i;
  EXPECT_EQ(a.specularInstances, b.specularInstances);
  EXPECT_EQ(a.instances, b.instances);
  ASSERT_EQ(a.asInstances.size(), b.asInstances.size());
  for (size_t i = 0; i < a.asInstances.size(); ++i) {
    const AsInstanceRecord& x = a.asInstances[i];
    const AsInstanceRecord& y = b.asInstances[i];
    EXPECT_EQ(0, std::memcmp(x.transform, y.transform, sizeof x.transform)) << "AS instance " << i;
    EXPECT_EQ(x.instanceCustomIndex, y.instanceCustomIndex) << "AS instance " << i;
    EXPECT_EQ(x.mask, y.mask) << "AS instance " << i;
    EXPECT_EQ(x.instanceShaderBindingTableRecordOffset, y.instanceShaderBindingTableRecordOffset)
        << "AS instance " << i;
    EXPECT_EQ(x.flags, y.flags) << "AS instance " << i;
    EXPECT_EQ(x.accelerationStructureReference, y.accelerationStructureReference)
        << "AS instance " << i;
  }
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i)
    EXPECT_EQ(a.meshes[i], b.meshes[i]) << "mesh " << i;
  EXPECT_EQ(a.vertices, b.vertices);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.cameras, b.cameras);
  EXPECT_EQ(a.environment, b.environment);
  EXPECT_TRUE(a == b) << "operator== disagrees with the field-by-field comparison";
}

TEST(PackageRoundTrip, RichPackageSurvivesFieldByField) {
  const Package pkg = makeRichPackage();
  // The sample must really exercise every section and every enum value.
  EXPECT_FALSE(pkg.source.files.empty());
  EXPECT_FALSE(pkg.materials.empty());
  EXPECT_FALSE(pkg.lights.empty());
  EXPECT_FALSE(pkg.textureArrays.empty());
  EXPECT_FALSE(pkg.lightViews.empty());
  EXPECT_FALSE(pkg.specularInstances.empty());
  EXPECT_FALSE(pkg.instances.empty());
  EXPECT_FALSE(pkg.asInstances.empty());
  EXPECT_FALSE(pkg.meshes.empty());
  EXPECT_FALSE(pkg.vertices.empty());
  EXPECT_FALSE(pkg.indices.empty());
  EXPECT_FALSE(pkg.cameras.empty());
  EXPECT_FALSE(pkg.environment.image.empty());
  EXPECT_GT(pkg.environment.ambient, 0.0f);
  std::set<int> classes, lightTypes, cullReasons, projections, alphaModes;
  for (const MaterialRecord& m : pkg.materials)
    classes.insert(int(m.cls));
  for (const MaterialRecord& m : pkg.materials)
    alphaModes.insert(int(m.params.alphaMode));
  for (const SpecularInstanceRecord& s : pkg.specularInstances)
    classes.insert(int(s.cls));
  for (const LightRecord& l : pkg.lights)
    lightTypes.insert(int(l.type));
  for (const LightRecord& l : pkg.lights)
    cullReasons.insert(int(l.cullReason));
  for (const LightViewRecord& v : pkg.lightViews)
    projections.insert(int(v.projection));
  EXPECT_EQ(classes.size(), 3u);
  EXPECT_EQ(lightTypes.size(), 4u);
  EXPECT_EQ(cullReasons.size(), 4u);
  EXPECT_EQ(projections.size(), 2u);
  EXPECT_EQ(alphaModes.size(), 3u);
  uint32_t allReasons = 0;
  for (const MaterialRecord& m : pkg.materials)
    allReasons |= m.reasons;
  EXPECT_EQ(allReasons, kAllMaterialReasons) << "every MaterialReason bit";

  const std::vector<uint8_t> bytes = encodePackage(pkg);
  const Package back = decodePackage(bytes, "rich.cbk");
  expectSamePackage(pkg, back);
}

TEST(PackageRoundTrip, EmptyPackageStillHasEverySection) {
  const Package pkg = makeEmptyPackage();
  const std::vector<uint8_t> bytes = encodePackage(pkg);
  for (SectionType type : kSectionTypes) {
    const testing::SectionSpan s = findSection(bytes, type);
    if (type == SectionType::SourceIdentity) {
      // empty path (4), file count (4), combined hash (8), empty baker version (4)
      EXPECT_EQ(s.size, 20u);
    } else if (type == SectionType::Environment) {
      // One record, no count: color (12), intensity (4), empty image path (4), ambient (4).
      EXPECT_EQ(s.size, 24u);
    } else {
      EXPECT_EQ(s.size, 4u) << toString(type) << ": just the count";
      EXPECT_EQ(getU32(bytes, s.offset), 0u) << toString(type);
    }
  }
  expectSamePackage(pkg, decodePackage(bytes));
}

TEST(PackageRoundTrip, AreaLightsAngularDiameterAndEnvironmentSurvive) {
  // The version-2 fields, each set to a value no default has, read back exactly.
  Package pkg = makeRichPackage();
  LightRecord& panel = pkg.lights[6];
  ASSERT_EQ(panel.type, LightType::Area);
  panel.emitterInstance = 2;  // "ground": mesh 1 has one geometry
  panel.emitterGeometry = 0;
  panel.area = 100.0f;
  panel.radius = 7.0710678f;
  panel.twoSided = false;
  pkg.lights[2].angularDiameter = 1.5f;  // just below pi/2
  pkg.environment = {{0.0f, 2.5f, 1e-6f}, 0.0f, "sky/equirect.exr", 1.0f};
  const Package back = decodePackage(encodePackage(pkg));
  EXPECT_EQ(back.lights[6], panel);
  EXPECT_EQ(back.lights[6].emitterInstance, 2u);
  EXPECT_EQ(back.lights[6].area, 100.0f);
  EXPECT_FALSE(back.lights[6].twoSided);
  EXPECT_EQ(back.lights[2].angularDiameter, 1.5f);
  EXPECT_EQ(back.environment.color[1], 2.5f);
  EXPECT_EQ(back.environment.intensity, 0.0f);
  EXPECT_EQ(back.environment.image, "sky/equirect.exr");
  EXPECT_EQ(back.environment.ambient, 1.0f);

  // The default environment is "none": black, no image, no ambient.
  const Package empty = decodePackage(encodePackage(makeEmptyPackage()));
  EXPECT_EQ(empty.environment, EnvironmentRecord{});
  EXPECT_EQ(empty.environment.color, (Vec3{0, 0, 0}));
  EXPECT_EQ(empty.environment.ambient, 0.0f);
}

TEST(PackageRoundTrip, AlphaClearcoatDispersionAndTextureTransformsSurvive) {
  // The version-3 material fields, each set to a value no default and no other field has, on a
  // material whose other fields keep their defaults: a field read into the wrong member, or two
  // fields swapped, cannot round-trip.
  Package pkg = makeRichPackage();
  MaterialParams& p = pkg.materials[0].params;
  p = MaterialParams{};
  p.alphaMode = AlphaMode::Mask;
  p.alphaCutoff = 0.125f;
  p.clearcoat = 0.875f;
  p.clearcoatRoughness = 0.0625f;
  p.clearcoatImage = 7;
  p.clearcoatRoughnessImage = 8;
  p.clearcoatNormalImage = 9;
  p.clearcoatNormalScale = 2.5f;
  p.dispersion = 0.4375f;
  for (uint32_t slot = 0; slot < kTextureSlotCount; ++slot) {
    const float k = static_cast<float>(slot + 1);
    p.textureTransforms[slot] = {{k, -k}, 0.1f * k, {10.0f + k, -20.0f - k}};
  }
  const Package back = decodePackage(encodePackage(pkg));
  const MaterialParams& q = back.materials[0].params;
  EXPECT_EQ(q, p);
  EXPECT_EQ(q.alphaMode, AlphaMode::Mask);
  EXPECT_EQ(q.alphaCutoff, 0.125f);
  EXPECT_EQ(q.clearcoat, 0.875f);
  EXPECT_EQ(q.clearcoatRoughness, 0.0625f);
  EXPECT_EQ(q.clearcoatImage, 7);
  EXPECT_EQ(q.clearcoatRoughnessImage, 8);
  EXPECT_EQ(q.clearcoatNormalImage, 9);
  EXPECT_EQ(q.clearcoatNormalScale, 2.5f);
  EXPECT_EQ(q.dispersion, 0.4375f);
  for (uint32_t slot = 0; slot < kTextureSlotCount; ++slot) {
    SCOPED_TRACE(toString(static_cast<TextureSlot>(slot)));
    const float k = static_cast<float>(slot + 1);
    EXPECT_EQ(q.textureTransforms[slot].offset, (std::array<float, 2>{k, -k}));
    EXPECT_EQ(q.textureTransforms[slot].rotation, 0.1f * k);
    EXPECT_EQ(q.textureTransforms[slot].scale, (std::array<float, 2>{10.0f + k, -20.0f - k}));
  }
  // The defaults read back as the defaults: identity transforms, opaque, no coat.
  pkg.materials[0].params = MaterialParams{};
  const MaterialParams d = decodePackage(encodePackage(pkg)).materials[0].params;
  EXPECT_EQ(d.alphaMode, AlphaMode::Opaque);
  EXPECT_EQ(d.alphaCutoff, 0.5f);
  EXPECT_EQ(d.clearcoat, 0.0f);
  EXPECT_EQ(d.clearcoatNormalScale, 1.0f);
  EXPECT_EQ(d.textureTransforms[kSlotClearcoatNormal], TextureTransform{});
  EXPECT_EQ(d.textureTransforms[kSlotBaseColor].scale, (std::array<float, 2>{1.0f, 1.0f}));
}

TEST(PackageEncode, MaterialRecordIsDocumentedSize) {
  // docs/package-format.md: 307 bytes per material plus its name; the version-3 fields follow
  // emissiveImage in the documented order (alphaMode is the byte right after it).
  Package pkg = makeEmptyPackage();
  MaterialRecord m;
  m.name = "abc";
  m.params.alphaMode = AlphaMode::Blend;
  m.params.alphaCutoff = 0.25f;
  m.params.textureTransforms[kSlotClearcoatNormal].scale = {3.0f, 4.0f};
  pkg.materials = {m};
  const std::vector<uint8_t> bytes = encodePackage(pkg);
  const testing::SectionSpan s = findSection(bytes, SectionType::Materials);
  EXPECT_EQ(s.size, 4u + 307u + 3u);
  const uint64_t afterEmissive = s.offset + 4 + (4 + 3) + 1 + 4 + 21 * 4 + 1 + 5 * 4;
  EXPECT_EQ(bytes[afterEmissive], 2u) << "alphaMode (blend)";
  EXPECT_EQ(std::bit_cast<float>(getU32(bytes, afterEmissive + 1)), 0.25f) << "alphaCutoff";
  // The last float of the record is the clearcoat normal slot's scale[1].
  EXPECT_EQ(std::bit_cast<float>(getU32(bytes, s.offset + s.size - 4)), 4.0f);
}

TEST(PackageRoundTrip, FloatsAreBitExact) {
  Package pkg = makeRichPackage();
  const float denormal = std::bit_cast<float>(0x00000001u);
  pkg.vertices[0].position = {-0.0f, denormal, -denormal};
  pkg.vertices[0].uv = {123456.789f, -1e-30f};
  const Package back = decodePackage(encodePackage(pkg));
  for (size_t k = 0; k < 3; ++k)
    EXPECT_EQ(std::bit_cast<uint32_t>(back.vertices[0].position[k]),
              std::bit_cast<uint32_t>(pkg.vertices[0].position[k]));
  EXPECT_EQ(std::bit_cast<uint32_t>(back.vertices[0].uv[1]), std::bit_cast<uint32_t>(-1e-30f));
}

TEST(PackageEncode, IsDeterministic) {
  const Package pkg = makeRichPackage();
  const std::vector<uint8_t> a = encodePackage(pkg);
  const std::vector<uint8_t> b = encodePackage(makeRichPackage());
  EXPECT_EQ(a, b);
  // Canonical: decoding and re-encoding gives the same bytes.
  EXPECT_EQ(encodePackage(decodePackage(a)), a);
}

TEST(PackageEncode, HeaderAndTableFollowTheDocumentedLayout) {
  const std::vector<uint8_t> bytes = encodePackage(makeRichPackage());
  ASSERT_GE(bytes.size(), kHeaderBytes + kSectionTypes.size() * kSectionEntryBytes);
  EXPECT_EQ(0, std::memcmp(bytes.data(), kMagic.data(), kMagic.size()));
  EXPECT_EQ(getU32(bytes, 8), kFormatVersion);
  EXPECT_EQ(getU32(bytes, 12), kSectionTypes.size());
  EXPECT_EQ(getU64(bytes, 16), bytes.size());
  const uint64_t tableBytes = kSectionTypes.size() * kSectionEntryBytes;
  EXPECT_EQ(getU64(bytes, 24),
            hashBytes(std::span<const uint8_t>(bytes).subspan(kHeaderBytes, tableBytes)));

  uint64_t expectedOffset = kHeaderBytes + tableBytes;
  for (size_t i = 0; i < kSectionTypes.size(); ++i) {
    const uint64_t entry = kHeaderBytes + i * kSectionEntryBytes;
    EXPECT_EQ(getU32(bytes, entry), static_cast<uint32_t>(kSectionTypes[i])) << "entry " << i;
    EXPECT_EQ(getU32(bytes, entry + 4), 0u) << "reserved, entry " << i;
    const uint64_t offset = getU64(bytes, entry + 8);
    const uint64_t size = getU64(bytes, entry + 16);
    EXPECT_EQ(offset % 8, 0u) << toString(kSectionTypes[i]);
    expectedOffset = (expectedOffset + 7) / 8 * 8;
    EXPECT_EQ(offset, expectedOffset) << toString(kSectionTypes[i]);
    EXPECT_EQ(getU64(bytes, entry + 24),
              hashBytes(std::span<const uint8_t>(bytes).subspan(offset, size)))
        << toString(kSectionTypes[i]);
    expectedOffset = offset + size;
  }
  EXPECT_EQ(expectedOffset, bytes.size()) << "the last section ends the file";
}

TEST(PackageEncode, IndicesAreLittleEndianU32s) {
  Package pkg = makeRichPackage();
  pkg.indices[0] = 0;  // still valid
  const std::vector<uint8_t> bytes = encodePackage(pkg);
  const testing::SectionSpan s = findSection(bytes, SectionType::Indices);
  ASSERT_EQ(s.size, 4 + 4 * pkg.indices.size());
  EXPECT_EQ(getU32(bytes, s.offset), pkg.indices.size());
  for (size_t i = 0; i < pkg.indices.size(); ++i) {
    const uint64_t at = s.offset + 4 + 4 * i;
    EXPECT_EQ(bytes[at] | bytes[at + 1] << 8 | bytes[at + 2] << 16 | uint32_t(bytes[at + 3]) << 24,
              pkg.indices[i]);
  }
}

TEST(PackageEncode, StringLimitIsEnforcedBothWays) {
  Package pkg = makeRichPackage();
  pkg.materials[0].name.assign(kMaxStringBytes, 'x');
  EXPECT_EQ(decodePackage(encodePackage(pkg)).materials[0].name.size(), kMaxStringBytes);
  pkg.materials[0].name.push_back('y');
  try {
    encodePackage(pkg);
    FAIL() << "a " << pkg.materials[0].name.size() << "-byte name was encoded";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("material 0 name"), std::string::npos) << e.what();
  }
}

TEST(PackageEnums, ToStringNamesEveryValue) {
  std::set<std::string> sections;
  for (SectionType t : kSectionTypes)
    sections.insert(toString(t));
  EXPECT_EQ(sections.size(), kSectionTypes.size());
  EXPECT_EQ(sections.count("unknown"), 0u);
  EXPECT_STREQ(toString(SectionType::Lights), "lights");
  EXPECT_STREQ(toString(static_cast<SectionType>(99)), "unknown");

  EXPECT_STREQ(toString(MaterialClass::Diffuse), "diffuse");
  EXPECT_STREQ(toString(MaterialClass::Specular), "specular");
  EXPECT_STREQ(toString(MaterialClass::Mixed), "mixed");
  EXPECT_STREQ(toString(static_cast<MaterialClass>(3)), "unknown");
  EXPECT_STREQ(toString(AlphaMode::Opaque), "opaque");
  EXPECT_STREQ(toString(AlphaMode::Mask), "mask");
  EXPECT_STREQ(toString(AlphaMode::Blend), "blend");
  EXPECT_STREQ(toString(static_cast<AlphaMode>(3)), "unknown");
  std::set<std::string> slots;
  for (uint32_t slot = 0; slot < kTextureSlotCount; ++slot)
    slots.insert(toString(static_cast<TextureSlot>(slot)));
  EXPECT_EQ(slots.size(), size_t(kTextureSlotCount));
  EXPECT_EQ(slots.count("unknown"), 0u);
  EXPECT_STREQ(toString(kSlotBaseColor), "baseColor");
  EXPECT_STREQ(toString(kSlotClearcoatNormal), "clearcoatNormal");
  EXPECT_STREQ(toString(kTextureSlotCount), "unknown");
  EXPECT_STREQ(toString(LightType::Point), "point");
  EXPECT_STREQ(toString(LightType::Spot), "spot");
  EXPECT_STREQ(toString(LightType::Directional), "directional");
  EXPECT_STREQ(toString(LightType::Area), "area");
  EXPECT_STREQ(toString(static_cast<LightType>(4)), "unknown");
  EXPECT_STREQ(toString(SectionType::Environment), "environment");
  EXPECT_STREQ(toString(CullReason::None), "none");
  EXPECT_STREQ(toString(CullReason::NoSpecularInScene), "no_specular_in_scene");
  EXPECT_STREQ(toString(CullReason::NoSpecularVisible), "no_specular_visible");
  EXPECT_STREQ(toString(CullReason::ZeroIntensity), "zero_intensity");
  EXPECT_STREQ(toString(static_cast<CullReason>(4)), "unknown");
  EXPECT_STREQ(toString(Projection::Perspective), "perspective");
  EXPECT_STREQ(toString(Projection::Orthographic), "orthographic");
  EXPECT_STREQ(toString(static_cast<Projection>(2)), "unknown");
}

TEST(PackageHash, IsXxh3WithSeed) {
  // XXH3-64 of the empty input with seed 0 (the reference value from xxHash's test vectors).
  EXPECT_EQ(hashBytes({}), 0x2D06800538D394C2ull);
  const std::vector<uint8_t> data = {1, 2, 3};
  EXPECT_NE(hashBytes(data), hashBytes(data, 1));
  EXPECT_EQ(hashBytes(data, 7), hashBytes(data, 7));
}

TEST(PackageHash, CombinedSourceHashCoversPathSizeHashInOrder) {
  const std::vector<SourceFile> files = {{"a.gltf", 10, 0x1111}, {"b.bin", 20, 0x2222}};
  // The documented byte string: per file u32 path length, path, u64 size, u64 hash.
  std::vector<uint8_t> expected;
  auto put = [&](uint64_t v, int n) {
    for (int i = 0; i < n; ++i)
      expected.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  for (const SourceFile& f : files) {
    put(f.path.size(), 4);
    expected.insert(expected.end(), f.path.begin(), f.path.end());
    put(f.size, 8);
    put(f.hash, 8);
  }
  EXPECT_EQ(combinedSourceHash(files), hashBytes(expected));
  EXPECT_NE(combinedSourceHash(files), combinedSourceHash({files[1], files[0]})) << "order";
  std::vector<SourceFile> other = files;
  other[1].size = 21;
  EXPECT_NE(combinedSourceHash(files), combinedSourceHash(other)) << "size";
  // The length prefix separates paths that concatenate to the same bytes.
  EXPECT_NE(combinedSourceHash({{"ab", 0, 0}, {"c", 0, 0}}),
            combinedSourceHash({{"a", 0, 0}, {"bc", 0, 0}}));
}

}  // namespace
}  // namespace caustics::formats
