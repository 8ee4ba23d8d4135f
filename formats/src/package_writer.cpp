// encodePackage: the Package, field by field, into the layout of docs/package-format.md.
//
// The writer only refuses what the encoding cannot hold (over-long strings, over-long vectors).
// Semantic validation is the reader's alone, so there is a single definition of "valid";
// writePackage decodes its own output before it writes anything.
#include <bit>
#include <limits>
#include <stdexcept>
#include <string>

#include "byte_order.h"
#include "caustics/formats/package_io.h"

namespace caustics::formats {
namespace {

using detail::appendU32;
using detail::appendU64;

class ByteWriter {
 public:
  explicit ByteWriter(size_t reserveBytes) { m_out.reserve(reserveBytes); }

  void u8(uint8_t v) { m_out.push_back(v); }
  void u32(uint32_t v) { appendU32(m_out, v); }
  void u64(uint64_t v) { appendU64(m_out, v); }
  void i32(int32_t v) { u32(static_cast<uint32_t>(v)); }
  void f32(float v) { u32(std::bit_cast<uint32_t>(v)); }
  void boolean(bool v) { u8(v ? 1 : 0); }
  template <size_t N>
  void floats(const std::array<float, N>& v) {
    for (float f : v)
      f32(f);
  }

  // `what` names the object for the error ("material 3 name").
  void str(const std::string& s, const std::string& what) {
    if (s.size() > kMaxStringBytes)
      throw std::length_error("encodePackage: " + what + " is " + std::to_string(s.size()) +
                              " bytes, more than the " + std::to_string(kMaxStringBytes) +
                              " a package string holds");
    u32(static_cast<uint32_t>(s.size()));
    m_out.insert(m_out.end(), s.begin(), s.end());
  }

  void count(size_t n, const std::string& what) {
    if (n > std::numeric_limits<uint32_t>::max())
      throw std::length_error("encodePackage: " + std::to_string(n) + " " + what +
                              ", more than the 2^32-1 a package vector holds");
    u32(static_cast<uint32_t>(n));
  }

  void padTo(uint64_t alignment) {
    while (m_out.size() % alignment != 0)
      m_out.push_back(0);
  }
  void zeros(size_t n) { m_out.resize(m_out.size() + n, 0); }
  // Appends `n` bytes for the caller to fill (bulk arrays: no per-byte capacity checks).
  uint8_t* grow(size_t n) {
    const size_t old = m_out.size();
    m_out.resize(old + n);
    return m_out.data() + old;
  }
  size_t size() const { return m_out.size(); }
  std::vector<uint8_t>& bytes() { return m_out; }

 private:
  std::vector<uint8_t> m_out;
};

std::string indexed(const char* kind, size_t i, const char* field) {
  return std::string(kind) + " " + std::to_string(i) + " " + field;
}

void encodeSource(ByteWriter& w, const SourceIdentity& s) {
  w.str(s.gltfPath, "source identity glTF path");
  w.count(s.files.size(), "source files");
  for (size_t i = 0; i < s.files.size(); ++i) {
    w.str(s.files[i].path, indexed("source file", i, "path"));
    w.u64(s.files[i].size);
    w.u64(s.files[i].hash);
  }
  w.u64(s.combinedHash);
  w.str(s.bakerVersion, "source identity baker version");
}

void encodeMaterials(ByteWriter& w, const std::vector<MaterialRecord>& materials) {
  w.count(materials.size(), "materials");
  for (size_t i = 0; i < materials.size(); ++i) {
    const MaterialRecord& m = materials[i];
    const MaterialParams& p = m.params;
    w.str(m.name, indexed("material", i, "name"));
    w.u8(static_cast<uint8_t>(m.cls));
    w.u32(m.reasons);
    w.floats(p.baseColor);
    w.f32(p.metallic);
    w.f32(p.roughness);
    w.f32(p.transmission);
    w.f32(p.ior);
    w.f32(p.specularFactor);
    w.floats(p.specularColor);
    w.f32(p.thickness);
    w.f32(p.attenuationDistance);
    w.floats(p.attenuationColor);
    w.floats(p.emissive);
    w.f32(p.emissiveStrength);
    w.boolean(p.doubleSided);
    w.i32(p.baseColorImage);
    w.i32(p.metallicRoughnessImage);
    w.i32(p.normalImage);
    w.i32(p.transmissionImage);
    w.i32(p.emissiveImage);
    // Version 3: alpha, KHR_materials_clearcoat, KHR_materials_dispersion, KHR_texture_transform.
    w.u8(static_cast<uint8_t>(p.alphaMode));
    w.f32(p.alphaCutoff);
    w.f32(p.clearcoat);
    w.f32(p.clearcoatRoughness);
    w.i32(p.clearcoatImage);
    w.i32(p.clearcoatRoughnessImage);
    w.i32(p.clearcoatNormalImage);
    w.f32(p.clearcoatNormalScale);
    w.f32(p.dispersion);
    for (const TextureTransform& t : p.textureTransforms) {
      w.floats(t.offset);
      w.f32(t.rotation);
      w.floats(t.scale);
    }
  }
}

void encodeLights(ByteWriter& w, const std::vector<LightRecord>& lights) {
  w.count(lights.size(), "lights");
  for (size_t i = 0; i < lights.size(); ++i) {
    const LightRecord& l = lights[i];
    w.str(l.name, indexed("light", i, "name"));
    w.u8(static_cast<uint8_t>(l.type));
    w.floats(l.color);
    w.f32(l.intensity);
    w.f32(l.range);
    w.f32(l.innerConeAngle);
    w.f32(l.outerConeAngle);
    w.floats(l.position);
    w.floats(l.direction);
    w.f32(l.angularDiameter);
    w.u32(l.emitterInstance);
    w.u32(l.emitterGeometry);
    w.f32(l.area);
    w.f32(l.radius);
    w.boolean(l.twoSided);
    w.boolean(l.culled);
    w.u8(static_cast<uint8_t>(l.cullReason));
    w.f32(l.specularFluxShare);
    w.u32(l.visibleSpecularInstances);
  }
}

void encodeTextureArrays(ByteWriter& w, const std::vector<TextureArrayRecord>& arrays) {
  w.count(arrays.size(), "texture arrays");
  for (const TextureArrayRecord& a : arrays) {
    w.u32(a.resolution);
    w.u32(a.layers);
  }
}

void encodeLightViews(ByteWriter& w, const std::vector<LightViewRecord>& views) {
  w.count(views.size(), "light views");
  for (size_t i = 0; i < views.size(); ++i) {
    const LightViewRecord& v = views[i];
    w.u32(v.light);
    w.u8(static_cast<uint8_t>(v.projection));
    w.floats(v.view);
    w.floats(v.proj);
    w.u32(v.resolution);
    w.u32(v.textureArray);
    w.u32(v.layer);
    w.u32(v.rayBudget);
    w.count(v.instances.size(), indexed("light view", i, "specular instance indices"));
    for (uint32_t s : v.instances)
      w.u32(s);
  }
}

void encodeSpecularInstances(ByteWriter& w, const std::vector<SpecularInstanceRecord>& specular) {
  w.count(specular.size(), "specular instances");
  for (const SpecularInstanceRecord& s : specular) {
    w.u32(s.instance);
    w.floats(s.boundsMin);
    w.floats(s.boundsMax);
    w.u8(static_cast<uint8_t>(s.cls));
  }
}

void encodeInstances(ByteWriter& w, const std::vector<InstanceRecord>& instances) {
  w.count(instances.size(), "instances");
  for (size_t i = 0; i < instances.size(); ++i) {
    w.str(instances[i].name, indexed("instance", i, "name"));
    w.u32(instances[i].mesh);
    w.floats(instances[i].transform);
  }
}

// Byte for byte the 64-byte VkAccelerationStructureInstanceKHR / D3D12_RAYTRACING_INSTANCE_DESC
// on a little-endian host (tests/formats/as_instance_layout_test.cpp checks it), so the runtime
// can upload the section after patching the references.
void encodeAsInstances(ByteWriter& w, const std::vector<AsInstanceRecord>& asInstances) {
  w.count(asInstances.size(), "AS instances");
  for (const AsInstanceRecord& a : asInstances) {
    for (const auto& row : a.transform)
      for (float f : row)
        w.f32(f);
    w.u32((a.instanceCustomIndex & detail::kLow24) | uint32_t(a.mask) << 24);
    w.u32((a.instanceShaderBindingTableRecordOffset & detail::kLow24) | uint32_t(a.flags) << 24);
    w.u64(a.accelerationStructureReference);
  }
}

void encodeMeshes(ByteWriter& w, const std::vector<MeshRecord>& meshes) {
  w.count(meshes.size(), "meshes");
  for (size_t i = 0; i < meshes.size(); ++i) {
    const MeshRecord& m = meshes[i];
    w.str(m.name, indexed("mesh", i, "name"));
    w.count(m.geometries.size(), indexed("mesh", i, "geometries"));
    for (const GeometryRecord& g : m.geometries) {
      w.u32(g.material);
      w.u32(g.firstVertex);
      w.u32(g.vertexCount);
      w.u32(g.firstIndex);
      w.u32(g.indexCount);
      w.floats(g.boundsMin);
      w.floats(g.boundsMax);
      w.boolean(g.closed);
    }
  }
}

void encodeVertices(ByteWriter& w, const std::vector<Vertex>& vertices) {
  w.count(vertices.size(), "vertices");
  for (const Vertex& v : vertices) {
    w.floats(v.position);
    w.floats(v.normal);
    w.floats(v.uv);
  }
}

void encodeIndices(ByteWriter& w, const std::vector<uint32_t>& indices) {
  w.count(indices.size(), "indices");
  for (uint32_t i : indices)
    w.u32(i);
}

void encodeCameras(ByteWriter& w, const std::vector<CameraRecord>& cameras) {
  w.count(cameras.size(), "cameras");
  for (size_t i = 0; i < cameras.size(); ++i) {
    const CameraRecord& c = cameras[i];
    w.str(c.name, indexed("camera", i, "name"));
    w.floats(c.transform);
    w.f32(c.yfov);
    w.f32(c.aspect);
    w.f32(c.znear);
    w.f32(c.zfar);
  }
}

// One record, no count: the scene has exactly one environment (all zero: none).
void encodeEnvironment(ByteWriter& w, const EnvironmentRecord& e) {
  w.floats(e.color);
  w.f32(e.intensity);
  w.str(e.image, "environment image path");
  w.f32(e.ambient);
}

void encodeSection(ByteWriter& w, const Package& pkg, SectionType type) {
  switch (type) {
    case SectionType::SourceIdentity:
      return encodeSource(w, pkg.source);
    case SectionType::Materials:
      return encodeMaterials(w, pkg.materials);
    case SectionType::Lights:
      return encodeLights(w, pkg.lights);
    case SectionType::TextureArrays:
      return encodeTextureArrays(w, pkg.textureArrays);
    case SectionType::LightViews:
      return encodeLightViews(w, pkg.lightViews);
    case SectionType::SpecularInstances:
      return encodeSpecularInstances(w, pkg.specularInstances);
    case SectionType::Instances:
      return encodeInstances(w, pkg.instances);
    case SectionType::AsInstances:
      return encodeAsInstances(w, pkg.asInstances);
    case SectionType::Meshes:
      return encodeMeshes(w, pkg.meshes);
    case SectionType::Vertices:
      return encodeVertices(w, pkg.vertices);
    case SectionType::Indices:
      return encodeIndices(w, pkg.indices);
    case SectionType::Cameras:
      return encodeCameras(w, pkg.cameras);
    case SectionType::Environment:
      return encodeEnvironment(w, pkg.environment);
  }
  throw std::logic_error("encodePackage: no encoder for section type " +
                         std::to_string(static_cast<uint32_t>(type)));
}

// An upper bound for the bulk of the file, so the big sections append without reallocating.
size_t estimateBytes(const Package& pkg) {
  size_t n = 64 * 1024 + pkg.vertices.size() * 32 + pkg.indices.size() * 4 +
             pkg.asInstances.size() * 64 + pkg.instances.size() * 128 + pkg.materials.size() * 384 +
             pkg.lights.size() * 128 + pkg.lightViews.size() * 192;
  for (const LightViewRecord& v : pkg.lightViews)
    n += v.instances.size() * 4;
  for (const MeshRecord& m : pkg.meshes)
    n += 64 + m.name.size() + m.geometries.size() * 48;
  return n;
}

}  // namespace

std::vector<uint8_t> encodePackage(const Package& pkg) {
  constexpr size_t kSectionCount = kSectionTypes.size();
  const uint64_t tableEnd = kHeaderBytes + kSectionCount * kSectionEntryBytes;

  ByteWriter w(estimateBytes(pkg));
  w.zeros(tableEnd);  // header and table, filled in once the sections' places are known
  std::array<uint64_t, kSectionCount> offsets{}, sizes{};
  for (size_t i = 0; i < kSectionCount; ++i) {
    w.padTo(kSectionAlignment);
    offsets[i] = w.size();
    encodeSection(w, pkg, kSectionTypes[i]);
    sizes[i] = w.size() - offsets[i];
  }

  std::vector<uint8_t>& bytes = w.bytes();
  const std::span<const uint8_t> all(bytes);
  for (size_t i = 0; i < kSectionCount; ++i) {
    uint8_t* entry = bytes.data() + kHeaderBytes + i * kSectionEntryBytes;
    detail::storeU32(entry + 0, static_cast<uint32_t>(kSectionTypes[i]));
    detail::storeU32(entry + 4, 0);  // reserved
    detail::storeU64(entry + 8, offsets[i]);
    detail::storeU64(entry + 16, sizes[i]);
    detail::storeU64(entry + 24, hashBytes(all.subspan(offsets[i], sizes[i])));
  }

  uint8_t* header = bytes.data();
  for (size_t i = 0; i < kMagic.size(); ++i)
    header[i] = static_cast<uint8_t>(kMagic[i]);
  detail::storeU32(header + 8, kFormatVersion);
  detail::storeU32(header + 12, static_cast<uint32_t>(kSectionCount));
  detail::storeU64(header + 16, bytes.size());
  detail::storeU64(header + 24, hashBytes(all.subspan(kHeaderBytes, tableEnd - kHeaderBytes)));
  return std::move(bytes);
}

}  // namespace caustics::formats
