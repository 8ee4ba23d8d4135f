// The baked package (.cbk): what the offline baker hands to the runtime.
//
// This header is the in-memory form. The on-disk encoding (little-endian, a section table with a
// checksum per section) lives in package_io.cpp and is documented in docs/package-format.md. Disk
// records are serialized field by field, never by memcpy of these structs, so the in-memory layout
// is free to change without a format bump; the on-disk layout is not.
//
// No Vulkan, Embree or OpenMesh in this module: both the baker and the runtime depend on it.
//
// Every record has a defaulted operator== (field by field; floats compare by value) for tests and
// for the baker's "did anything change" checks.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace caustics::formats {

// "CAUSTBK" + NUL.
inline constexpr std::array<char, 8> kMagic = {'C', 'A', 'U', 'S', 'T', 'B', 'K', '\0'};

// Bump kFormatVersion whenever the on-disk layout or the meaning of any field changes (a new
// section type, a new field, a changed enum value, a changed convention). Readers refuse every
// version but their own: a package is a build artefact, re-baking is cheap, silent
// misinterpretation is not.
// 2: area lights (LightType::Area and its emitter fields), directional angularDiameter, the
//    Environment section (ambient fill, constant or equirectangular environment).
// 3: materials carry alphaMode/alphaCutoff, KHR_texture_transform per texture slot,
//    KHR_materials_clearcoat and KHR_materials_dispersion; the kReasonClearcoat reason bit.
inline constexpr uint32_t kFormatVersion = 3;

using Vec3 = std::array<float, 3>;
using Vec4 = std::array<float, 4>;
// Column-major 4x4, as glTF and GLM store matrices: element (row r, column c) is m[c * 4 + r].
using Mat4 = std::array<float, 16>;

enum class SectionType : uint32_t {
  SourceIdentity = 1,
  Materials = 2,
  Lights = 3,
  TextureArrays = 4,
  LightViews = 5,
  SpecularInstances = 6,
  Instances = 7,
  AsInstances = 8,
  Meshes = 9,
  Vertices = 10,
  Indices = 11,
  Cameras = 12,
  Environment = 13,
};
const char* toString(SectionType t);

enum class MaterialClass : uint8_t { Diffuse = 0, Specular = 1, Mixed = 2 };
const char* toString(MaterialClass c);

// Why a material got its class: the parameter(s) that decided it (bit flags).
enum MaterialReason : uint32_t {
  kReasonRough = 1u << 0,               // roughness above the specular threshold
  kReasonMetal = 1u << 1,               // metallic above the metal threshold
  kReasonTransmissive = 1u << 2,        // transmission above the transmission threshold
  kReasonDielectricSpecular = 1u << 3,  // smooth dielectric with a visible specular layer
  kReasonDiffuseBase = 1u << 4,         // a non-negligible diffuse (base colour) part remains
  kReasonNoSpecular = 1u << 5,          // KHR_materials_specular turns the specular layer off
  kReasonTextureScaled = 1u << 6,       // a deciding parameter varies over a texture
  kReasonClearcoat = 1u << 7,           // a smooth KHR_materials_clearcoat layer reflects
};
// Every MaterialReason bit: the reader refuses any other (a new bit goes here too).
inline constexpr uint32_t kAllMaterialReasons =
    kReasonRough | kReasonMetal | kReasonTransmissive | kReasonDielectricSpecular |
    kReasonDiffuseBase | kReasonNoSpecular | kReasonTextureScaled | kReasonClearcoat;

// glTF alphaMode (glTF 2.0 §3.9.4): Opaque ignores alpha; Mask cuts the surface out where
// baseColor alpha (factor x texel) < alphaCutoff; Blend is a thin layer of coverage alpha
// (docs/materials.md: transmittance 1 - alpha, no bending).
enum class AlphaMode : uint8_t { Opaque = 0, Mask = 1, Blend = 2 };
const char* toString(AlphaMode m);

// The texture slots of a material, indexing MaterialParams::textureTransforms.
enum TextureSlot : uint32_t {
  kSlotBaseColor = 0,
  kSlotMetallicRoughness = 1,
  kSlotNormal = 2,
  kSlotTransmission = 3,
  kSlotEmissive = 4,
  kSlotClearcoat = 5,
  kSlotClearcoatRoughness = 6,
  kSlotClearcoatNormal = 7,
  kTextureSlotCount = 8,
};
// "baseColor", "metallicRoughness", ... (the glTF texture's name without "Texture").
const char* toString(TextureSlot s);

// KHR_texture_transform of one texture reference: uv' = T(offset) R(rotation) S(scale) uv, i.e.
// uv' = offset + [cos r, sin r; -sin r, cos r] (scale * uv), the matrix written by rows (rotation
// in radians, counter-clockwise in glTF's v-down uv space). That is the transpose of the GLSL
// listing in the extension's README, which is wrong (KhronosGroup/glTF#1563); the sample model
// TextureTransformTest, Babylon.js and Blender's importer agree on this one. The identity is the
// default. A texCoord override other than 0 is imported with a warning and sampled with
// TEXCOORD_0 (the package carries one uv set; docs/gltf-import.md).
struct TextureTransform {
  std::array<float, 2> offset{0, 0};
  float rotation = 0.0f;
  std::array<float, 2> scale{1, 1};

  friend bool operator==(const TextureTransform&, const TextureTransform&) = default;
};

struct MaterialParams {
  Vec4 baseColor{1, 1, 1, 1};
  float metallic = 1.0f;
  float roughness = 1.0f;
  float transmission = 0.0f;
  float ior = 1.5f;
  float specularFactor = 1.0f;
  Vec3 specularColor{1, 1, 1};
  float thickness = 0.0f;
  // 0 means +infinity (no absorption), as glTF's default.
  float attenuationDistance = 0.0f;
  Vec3 attenuationColor{1, 1, 1};
  Vec3 emissive{0, 0, 0};
  float emissiveStrength = 1.0f;
  bool doubleSided = false;
  // glTF image indices (-1 for none), all sampled with TEXCOORD_0 (the vertices' one uv set);
  // the runtime loads the images.
  int32_t baseColorImage = -1;
  int32_t metallicRoughnessImage = -1;
  int32_t normalImage = -1;
  int32_t transmissionImage = -1;
  // emissiveTexture (sRGB): the emitted radiance is emissive * emissiveStrength * its texel.
  int32_t emissiveImage = -1;
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;  // [0, 1]; read by Mask only
  // KHR_materials_clearcoat: a dielectric coat of IOR 1.5 over the base (docs/materials.md; a
  // smooth coat sets kReasonClearcoat). 0, 0 without the extension.
  float clearcoat = 0.0f;           // clearcoatFactor (x clearcoatTexture R)
  float clearcoatRoughness = 0.0f;  // clearcoatRoughnessFactor (x clearcoatRoughnessTexture G)
  int32_t clearcoatImage = -1;
  int32_t clearcoatRoughnessImage = -1;
  int32_t clearcoatNormalImage = -1;
  float clearcoatNormalScale = 1.0f;
  // KHR_materials_dispersion: 20 / V_d (Abbe number V_d); 0 = no dispersion. Volumes only.
  float dispersion = 0.0f;
  // KHR_texture_transform of each texture slot (TextureSlot).
  std::array<TextureTransform, kTextureSlotCount> textureTransforms{};

  friend bool operator==(const MaterialParams&, const MaterialParams&) = default;
};

struct MaterialRecord {
  std::string name;
  MaterialClass cls = MaterialClass::Diffuse;
  uint32_t reasons = 0;  // MaterialReason bits
  MaterialParams params;

  friend bool operator==(const MaterialRecord&, const MaterialRecord&) = default;
};

// Area: an emissive glTF geometry (emissiveFactor * KHR_materials_emissive_strength > 0), one
// light per (instance, geometry); it lights the scene directly and casts caustics.
enum class LightType : uint8_t { Point = 0, Spot = 1, Directional = 2, Area = 3 };
const char* toString(LightType t);

enum class CullReason : uint8_t {
  None = 0,               // kept
  NoSpecularInScene = 1,  // the scene has no specular or mixed material at all
  NoSpecularVisible = 2,  // every shadow ray to specular surfaces was occluded or out of range/cone
  ZeroIntensity = 3,      // the light emits nothing
};
const char* toString(CullReason r);

struct LightRecord {
  std::string name;
  LightType type = LightType::Point;
  Vec3 color{1, 1, 1};
  // glTF units: candela (lm/sr) for point and spot, lux (lm/m^2) for directional, read
  // radiometrically (W/sr, W/m^2). Area: color = emissiveFactor, intensity = emissiveStrength;
  // the emitted radiance is color * intensity (W/(sr m^2)), Lambertian.
  float intensity = 1.0f;
  float range = 0.0f;  // 0 means infinite, as glTF's default
  float innerConeAngle = 0.0f;
  float outerConeAngle = 0.7853982f;
  Vec3 position{0, 0, 0};  // world space; unused for directional; area: the area-weighted centroid
  Vec3 direction{0, 0, -1};  // world space, unit, the direction light travels; area: mean normal
  // Directional only: the source's full angular diameter in radians, [0, pi/2) (the sun: 0.0093);
  // 0 is a delta direction. Caustic rays and shadow rays sample directions within the cone.
  float angularDiameter = 0.0f;
  // Area only: the emitting triangles are geometry `emitterGeometry` of instance
  // `emitterInstance` (indices into instances and that instance's mesh's geometries); `area` their
  // world-space area (m^2), `radius` the largest distance of a vertex from `position`;
  // `twoSided`: the material is double-sided, so both faces emit (also set for an emitter whose
  // area-weighted normals cancel, e.g. a closed one, whose `direction` is then +y). Every other
  // type has all five at 0.
  uint32_t emitterInstance = 0;
  uint32_t emitterGeometry = 0;
  float area = 0.0f;
  float radius = 0.0f;
  bool twoSided = false;
  bool culled = false;
  CullReason cullReason = CullReason::None;
  // Share of the light's emitted flux that reaches specular surfaces unoccluded, in [0, 1].
  float specularFluxShare = 0.0f;
  uint32_t visibleSpecularInstances = 0;

  friend bool operator==(const LightRecord&, const LightRecord&) = default;
};

enum class Projection : uint8_t { Perspective = 0, Orthographic = 1 };
const char* toString(Projection p);

// One texture array of square light visibility maps, all of one resolution.
struct TextureArrayRecord {
  uint32_t resolution = 0;
  uint32_t layers = 0;

  friend bool operator==(const TextureArrayRecord&, const TextureArrayRecord&) = default;
};

// One view of a light: a layer of a texture array rendered from the light.
struct LightViewRecord {
  uint32_t light = 0;  // index into lights (never a culled one)
  Projection projection = Projection::Perspective;
  Mat4 view{};  // world -> light view space (right-handed, looking down -z)
  Mat4 proj{};  // view -> clip, Vulkan conventions (depth 0..1, y down in NDC is NOT flipped here)
  uint32_t resolution = 0;
  uint32_t textureArray = 0;
  uint32_t layer = 0;
  // The specular instances this view covers (indices into specularInstances).
  std::vector<uint32_t> instances;
  // Rays per frame this view gets at the runtime's default density, in proportion to the flux
  // that reaches specular surfaces through it.
  uint32_t rayBudget = 0;

  friend bool operator==(const LightViewRecord&, const LightViewRecord&) = default;
};

struct SpecularInstanceRecord {
  uint32_t instance = 0;  // index into instances
  Vec3 boundsMin{0, 0, 0};
  Vec3 boundsMax{0, 0, 0};
  MaterialClass cls = MaterialClass::Specular;

  friend bool operator==(const SpecularInstanceRecord&, const SpecularInstanceRecord&) = default;
};

struct InstanceRecord {
  std::string name;
  uint32_t mesh = 0;
  Mat4 transform{};  // object -> world, column-major

  friend bool operator==(const InstanceRecord&, const InstanceRecord&) = default;
};

// The 64-byte acceleration-structure instance shared by VkAccelerationStructureInstanceKHR and
// D3D12_RAYTRACING_INSTANCE_DESC (both checked in tests/formats/as_instance_layout_test.cpp).
// On disk accelerationStructureReference holds the mesh index; the runtime replaces it with the
// BLAS device address before upload.
struct AsInstanceRecord {
  float transform[3][4];  // row-major 3x4 object -> world
  uint32_t instanceCustomIndex : 24;
  uint32_t mask : 8;
  uint32_t instanceShaderBindingTableRecordOffset : 24;
  uint32_t flags : 8;
  uint64_t accelerationStructureReference;

  friend bool operator==(const AsInstanceRecord&, const AsInstanceRecord&) = default;
};
static_assert(sizeof(AsInstanceRecord) == 64, "AS instance records are 64 bytes");

// Instance mask bits used by the runtime's traversal.
enum InstanceMask : uint8_t {
  kMaskDiffuse = 1u << 0,
  kMaskSpecular = 1u << 1,
};

struct GeometryRecord {
  uint32_t material = 0;
  uint32_t firstVertex = 0;  // into vertices
  uint32_t vertexCount = 0;
  uint32_t firstIndex = 0;  // into indices; indices are relative to firstVertex
  uint32_t indexCount = 0;  // a multiple of 3
  Vec3 boundsMin{0, 0, 0};
  Vec3 boundsMax{0, 0, 0};
  bool closed = false;  // every edge has two faces, consistently oriented

  friend bool operator==(const GeometryRecord&, const GeometryRecord&) = default;
};

struct MeshRecord {
  std::string name;
  std::vector<GeometryRecord> geometries;

  friend bool operator==(const MeshRecord&, const MeshRecord&) = default;
};

struct Vertex {
  Vec3 position{0, 0, 0};
  Vec3 normal{0, 0, 1};
  std::array<float, 2> uv{0, 0};

  friend bool operator==(const Vertex&, const Vertex&) = default;
};

struct CameraRecord {
  std::string name;
  Mat4 transform{};     // camera -> world (the camera looks down its local -z)
  float yfov = 0.8f;    // radians, vertical
  float aspect = 0.0f;  // 0: use the image's
  float znear = 0.05f;
  float zfar = 0.0f;  // 0: infinite

  friend bool operator==(const CameraRecord&, const CameraRecord&) = default;
};

struct SourceFile {
  std::string path;  // relative to the glTF's folder, '/' separated
  uint64_t size = 0;
  uint64_t hash = 0;  // XXH3-64 of the file's bytes

  friend bool operator==(const SourceFile&, const SourceFile&) = default;
};

struct SourceIdentity {
  std::string gltfPath;           // as given to the baker
  std::vector<SourceFile> files;  // the glTF itself first, then buffers, images, then the rig
  uint64_t combinedHash = 0;      // XXH3-64 over the files' (path, size, hash) in order
  std::string bakerVersion;

  friend bool operator==(const SourceIdentity&, const SourceIdentity&) = default;
};

// Light that comes from no object of the scene (the Environment section; docs/rig-format.md).
// Every field defaults to "none": only the scene's own lights, the physically based answer.
struct EnvironmentRecord {
  // Radiance of the environment (W/(sr m^2), linear RGB): color * intensity, times the image's
  // texel where an image is given (an equirectangular EXR or Radiance HDR: +y up, u = 0.5 looking
  // down -z, as docs/runtime.md "Environment" defines).
  Vec3 color{0, 0, 0};
  float intensity = 1.0f;
  // The image's path relative to the glTF's folder, '/' separated ("" = constant); its bytes are
  // in the source identity.
  std::string image;
  // A NON-PHYSICAL fill term: every diffuse surface adds ambient * albedo (no visibility). Off (0)
  // by default; light no scene has (docs/runtime.md "Light").
  float ambient = 0.0f;

  friend bool operator==(const EnvironmentRecord&, const EnvironmentRecord&) = default;
};

struct Package {
  SourceIdentity source;
  std::vector<MaterialRecord> materials;
  std::vector<LightRecord> lights;
  std::vector<TextureArrayRecord> textureArrays;
  std::vector<LightViewRecord> lightViews;
  std::vector<SpecularInstanceRecord> specularInstances;
  std::vector<InstanceRecord> instances;
  std::vector<AsInstanceRecord> asInstances;  // one per instance, same order
  std::vector<MeshRecord> meshes;
  std::vector<Vertex> vertices;
  std::vector<uint32_t> indices;
  std::vector<CameraRecord> cameras;
  EnvironmentRecord environment;

  friend bool operator==(const Package&, const Package&) = default;
};

// Whether a geometry's material is alpha-tested (MASK or BLEND; an out-of-range material is not):
// the runtime builds it non-opaque (any-hit alpha test) and draws it with the G-buffer's
// discarding pipeline.
inline bool alphaTested(const Package& p, const GeometryRecord& g) {
  return g.material < p.materials.size() &&
         p.materials[g.material].params.alphaMode != AlphaMode::Opaque;
}

// Whether some material has a clear coat (clearcoat > 0): the G-buffer writes its coat image
// (gbuffer.coat) only then.
inline bool hasClearcoat(const Package& p) {
  for (const auto& m : p.materials)
    if (m.params.clearcoat > 0.0f) return true;
  return false;
}

}  // namespace caustics::formats
