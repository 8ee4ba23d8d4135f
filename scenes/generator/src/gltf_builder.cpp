#include "caustics/scenes/gltf_builder.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <utility>

namespace caustics::scenes {

namespace {

using tinygltf::Value;

Value number(double v) {
  return Value(v);
}

Value vec3Value(const glm::dvec3& v) {
  return Value(Value::Array{number(v.x), number(v.y), number(v.z)});
}

bool isFinite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void checkFinite(const std::string& what, const glm::dvec3& v) {
  if (!(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z))) {
    throw std::logic_error(what + " is not finite");
  }
}

std::vector<double> toVector(const glm::dvec3& v) {
  return {v.x, v.y, v.z};
}

}  // namespace

glm::dquat lookRotation(const glm::dvec3& forward, const glm::dvec3& up) {
  const double len = glm::length(forward);
  if (!(len > 0.0)) throw std::logic_error("lookRotation: zero forward vector");
  const glm::dvec3 f = forward / len;
  glm::dvec3 right = glm::cross(f, up);
  if (glm::length(right) < 1e-9) throw std::logic_error("lookRotation: forward parallel to up");
  right = glm::normalize(right);
  const glm::dvec3 trueUp = glm::cross(right, f);
  // Columns are the images of local +X, +Y, +Z; glTF cameras and lights look down local -Z.
  glm::dquat q = glm::quat_cast(glm::dmat3(right, trueUp, -f));
  q = glm::normalize(q);
  if (q.w < 0.0) q = -q;  // one canonical sign, for stable output
  return q;
}

GltfBuilder::GltfBuilder(std::string sceneName) : m_sceneName(std::move(sceneName)) {
  m_model.asset.version = "2.0";
  m_model.asset.generator = "caustics-scenegen";
  m_model.buffers.emplace_back();
}

int GltfBuilder::addMaterial(const Material& m) {
  tinygltf::Material mat;
  mat.name = m.name;
  mat.pbrMetallicRoughness.baseColorFactor = {m.baseColor.r, m.baseColor.g, m.baseColor.b,
                                              m.baseColor.a};
  mat.pbrMetallicRoughness.metallicFactor = m.metallic;
  mat.pbrMetallicRoughness.roughnessFactor = m.roughness;
  mat.emissiveFactor = {m.emissive.x, m.emissive.y, m.emissive.z};
  if (m.emissiveStrength != 1.0) {
    mat.extensions["KHR_materials_emissive_strength"] =
        Value(Value::Object{{"emissiveStrength", number(m.emissiveStrength)}});
  }
  mat.doubleSided = m.doubleSided;
  if (m.transmission) {
    mat.extensions["KHR_materials_transmission"] =
        Value(Value::Object{{"transmissionFactor", number(*m.transmission)}});
  }
  if (m.ior) {
    mat.extensions["KHR_materials_ior"] = Value(Value::Object{{"ior", number(*m.ior)}});
  }
  if (m.volume) {
    Value::Object volume{{"thicknessFactor", number(m.volume->thickness)}};
    if (m.volume->attenuationColor) {
      volume["attenuationColor"] = vec3Value(*m.volume->attenuationColor);
    }
    if (m.volume->attenuationDistance) {
      volume["attenuationDistance"] = number(*m.volume->attenuationDistance);
    }
    mat.extensions["KHR_materials_volume"] = Value(std::move(volume));
  }
  if (m.specular) {
    mat.extensions["KHR_materials_specular"] =
        Value(Value::Object{{"specularFactor", number(m.specular->factor)},
                            {"specularColorFactor", vec3Value(m.specular->color)}});
  }
  for (const auto& [name, value] : mat.extensions)
    m_extensionsUsed.insert(name);
  m_model.materials.push_back(std::move(mat));
  return static_cast<int>(m_model.materials.size() - 1);
}

int GltfBuilder::addAccessor(const void* data, size_t byteLength, size_t count, int componentType,
                             int type, int target, const std::vector<double>& minValues,
                             const std::vector<double>& maxValues) {
  std::vector<unsigned char>& bytes = m_model.buffers[0].data;
  // Every component here is 4 bytes wide, so the buffer stays 4-byte aligned.
  const size_t offset = bytes.size();
  bytes.resize(offset + byteLength);
  std::memcpy(bytes.data() + offset, data, byteLength);

  tinygltf::BufferView view;
  view.buffer = 0;
  view.byteOffset = offset;
  view.byteLength = byteLength;
  view.target = target;
  m_model.bufferViews.push_back(view);

  tinygltf::Accessor accessor;
  accessor.bufferView = static_cast<int>(m_model.bufferViews.size() - 1);
  accessor.byteOffset = 0;
  accessor.componentType = componentType;
  accessor.count = count;
  accessor.type = type;
  accessor.minValues = minValues;
  accessor.maxValues = maxValues;
  m_model.accessors.push_back(std::move(accessor));
  return static_cast<int>(m_model.accessors.size() - 1);
}

int GltfBuilder::addMesh(const std::string& name, const MeshData& mesh, int material) {
  const size_t vertexCount = mesh.positions.size();
  auto fail = [&](const std::string& what) {
    throw std::logic_error("mesh '" + name + "' of scene '" + m_sceneName + "': " + what);
  };
  if (vertexCount == 0 || mesh.indices.empty()) fail("empty");
  if (mesh.normals.size() != vertexCount || mesh.uvs.size() != vertexCount) {
    fail("attribute counts differ (positions " + std::to_string(vertexCount) + ", normals " +
         std::to_string(mesh.normals.size()) + ", uvs " + std::to_string(mesh.uvs.size()) + ")");
  }
  if (mesh.indices.size() % 3 != 0) fail("index count not a multiple of 3");
  if (vertexCount > std::numeric_limits<uint32_t>::max()) fail("too many vertices");
  if (material < 0 || material >= static_cast<int>(m_model.materials.size())) {
    fail("material " + std::to_string(material) + " does not exist");
  }
  glm::vec3 lo(std::numeric_limits<float>::max());
  glm::vec3 hi(std::numeric_limits<float>::lowest());
  for (size_t i = 0; i < vertexCount; ++i) {
    const glm::vec3& p = mesh.positions[i];
    const glm::vec3& n = mesh.normals[i];
    if (!isFinite(p) || !isFinite(n) || !std::isfinite(mesh.uvs[i].x) ||
        !std::isfinite(mesh.uvs[i].y)) {
      fail("non-finite attribute at vertex " + std::to_string(i));
    }
    const double len = glm::length(glm::dvec3(n));
    if (std::abs(len - 1.0) > 1e-5) {
      fail("normal " + std::to_string(i) + " has length " + std::to_string(len));
    }
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  for (uint32_t index : mesh.indices) {
    if (index >= vertexCount) {
      fail("index " + std::to_string(index) + " >= vertex count " + std::to_string(vertexCount));
    }
  }

  tinygltf::Primitive primitive;
  primitive.mode = TINYGLTF_MODE_TRIANGLES;
  primitive.material = material;
  primitive.attributes["POSITION"] =
      addAccessor(mesh.positions.data(), vertexCount * sizeof(glm::vec3), vertexCount,
                  TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER,
                  {lo.x, lo.y, lo.z}, {hi.x, hi.y, hi.z});
  primitive.attributes["NORMAL"] = addAccessor(
      mesh.normals.data(), vertexCount * sizeof(glm::vec3), vertexCount,
      TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, TINYGLTF_TARGET_ARRAY_BUFFER, {}, {});
  primitive.attributes["TEXCOORD_0"] = addAccessor(
      mesh.uvs.data(), vertexCount * sizeof(glm::vec2), vertexCount, TINYGLTF_COMPONENT_TYPE_FLOAT,
      TINYGLTF_TYPE_VEC2, TINYGLTF_TARGET_ARRAY_BUFFER, {}, {});
  primitive.indices =
      addAccessor(mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t), mesh.indices.size(),
                  TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR,
                  TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER, {}, {});

  tinygltf::Mesh gltfMesh;
  gltfMesh.name = name;
  gltfMesh.primitives.push_back(std::move(primitive));
  m_model.meshes.push_back(std::move(gltfMesh));
  m_meshTriangles.push_back(mesh.triangleCount());
  m_meshVertices.push_back(vertexCount);
  return static_cast<int>(m_model.meshes.size() - 1);
}

int GltfBuilder::addNode(tinygltf::Node node) {
  m_model.nodes.push_back(std::move(node));
  return static_cast<int>(m_model.nodes.size() - 1);
}

int GltfBuilder::addMeshNode(const std::string& name, int mesh, const Placement& placement) {
  if (mesh < 0 || mesh >= static_cast<int>(m_model.meshes.size())) {
    throw std::logic_error("node '" + name + "': mesh " + std::to_string(mesh) + " does not exist");
  }
  checkFinite("node '" + name + "' translation", placement.translation);
  checkFinite("node '" + name + "' scale", placement.scale);
  tinygltf::Node node;
  node.name = name;
  node.mesh = mesh;
  if (placement.translation != glm::dvec3(0.0)) node.translation = toVector(placement.translation);
  const glm::dquat q = glm::normalize(placement.rotation);
  if (q != glm::dquat(1.0, 0.0, 0.0, 0.0)) node.rotation = {q.x, q.y, q.z, q.w};
  if (placement.scale != glm::dvec3(1.0)) node.scale = toVector(placement.scale);
  m_stats.triangles += m_meshTriangles[static_cast<size_t>(mesh)];
  m_stats.vertices += m_meshVertices[static_cast<size_t>(mesh)];
  return addNode(std::move(node));
}

namespace {

void checkLight(const std::string& name, const glm::dvec3& color, double intensity, double range) {
  checkFinite("light '" + name + "' color", color);
  if (!(intensity >= 0.0) || !std::isfinite(intensity)) {
    throw std::logic_error("light '" + name + "': intensity " + std::to_string(intensity));
  }
  if (!(range >= 0.0)) throw std::logic_error("light '" + name + "': range < 0");
}

// Any up vector not parallel to the direction will do for a light (its roll is irrelevant).
glm::dvec3 upFor(const glm::dvec3& direction) {
  const glm::dvec3 d = glm::normalize(direction);
  return std::abs(d.y) > 0.99 ? glm::dvec3(0.0, 0.0, -1.0) : glm::dvec3(0.0, 1.0, 0.0);
}

}  // namespace

void GltfBuilder::addPointLight(const std::string& name, const glm::dvec3& position,
                                const glm::dvec3& color, double intensity, double range) {
  checkLight(name, color, intensity, range);
  checkFinite("light '" + name + "' position", position);
  tinygltf::Light light;
  light.name = name;
  light.type = "point";
  light.color = toVector(color);
  light.intensity = intensity;
  light.range = range;
  m_model.lights.push_back(light);

  tinygltf::Node node;
  node.name = name;
  node.translation = toVector(position);
  node.extensions["KHR_lights_punctual"] =
      Value(Value::Object{{"light", Value(static_cast<int>(m_model.lights.size() - 1))}});
  m_extensionsUsed.insert("KHR_lights_punctual");
  ++m_stats.lights;
  addNode(std::move(node));
}

void GltfBuilder::addSpotLight(const std::string& name, const glm::dvec3& position,
                               const glm::dvec3& direction, const glm::dvec3& color,
                               double intensity, double innerConeAngle, double outerConeAngle,
                               double range) {
  checkLight(name, color, intensity, range);
  checkFinite("light '" + name + "' position", position);
  // KHR_lights_punctual: 0 <= inner < outer <= pi/2.
  if (!(innerConeAngle >= 0.0 && innerConeAngle < outerConeAngle &&
        outerConeAngle <= 0.5 * std::numbers::pi)) {
    throw std::logic_error("spot light '" + name + "': cone angles inner " +
                           std::to_string(innerConeAngle) + ", outer " +
                           std::to_string(outerConeAngle));
  }
  tinygltf::Light light;
  light.name = name;
  light.type = "spot";
  light.color = toVector(color);
  light.intensity = intensity;
  light.range = range;
  light.spot.innerConeAngle = innerConeAngle;
  light.spot.outerConeAngle = outerConeAngle;
  m_model.lights.push_back(light);

  tinygltf::Node node;
  node.name = name;
  node.translation = toVector(position);
  const glm::dquat q = lookRotation(direction, upFor(direction));
  node.rotation = {q.x, q.y, q.z, q.w};
  node.extensions["KHR_lights_punctual"] =
      Value(Value::Object{{"light", Value(static_cast<int>(m_model.lights.size() - 1))}});
  m_extensionsUsed.insert("KHR_lights_punctual");
  ++m_stats.lights;
  addNode(std::move(node));
}

void GltfBuilder::addDirectionalLight(const std::string& name, const glm::dvec3& direction,
                                      const glm::dvec3& color, double intensity,
                                      double angularDiameter) {
  checkLight(name, color, intensity, 0.0);
  if (!(angularDiameter >= 0.0 && angularDiameter < std::numbers::pi / 2)) {
    throw std::logic_error("light '" + name + "': angular diameter outside [0, pi/2)");
  }
  tinygltf::Light light;
  light.name = name;
  light.type = "directional";
  light.color = toVector(color);
  light.intensity = intensity;
  if (angularDiameter > 0.0) {
    light.extras = Value(Value::Object{{"angularDiameter", Value(angularDiameter)}});
  }
  m_model.lights.push_back(light);

  tinygltf::Node node;
  node.name = name;
  const glm::dquat q = lookRotation(direction, upFor(direction));
  node.rotation = {q.x, q.y, q.z, q.w};
  node.extensions["KHR_lights_punctual"] =
      Value(Value::Object{{"light", Value(static_cast<int>(m_model.lights.size() - 1))}});
  m_extensionsUsed.insert("KHR_lights_punctual");
  ++m_stats.lights;
  addNode(std::move(node));
}

void GltfBuilder::addCamera(const std::string& name, const glm::dvec3& position,
                            const glm::dvec3& target, double yfov, double znear, double zfar,
                            const glm::dvec3& up) {
  checkFinite("camera '" + name + "' position", position);
  if (!(yfov > 0.0 && yfov < std::numbers::pi && znear > 0.0 && zfar > znear)) {
    throw std::logic_error("camera '" + name + "': need 0 < yfov < pi and 0 < znear < zfar");
  }
  tinygltf::Camera camera;
  camera.name = name;
  camera.type = "perspective";
  camera.perspective.yfov = yfov;
  camera.perspective.znear = znear;
  camera.perspective.zfar = zfar;  // finite: glTF requires zfar > znear when present
  m_model.cameras.push_back(camera);

  tinygltf::Node node;
  node.name = name;
  node.camera = static_cast<int>(m_model.cameras.size() - 1);
  node.translation = toVector(position);
  const glm::dquat q = lookRotation(target - position, up);
  node.rotation = {q.x, q.y, q.z, q.w};
  ++m_stats.cameras;
  addNode(std::move(node));
}

void GltfBuilder::setEnvironment(const glm::dvec3& color, double intensity) {
  checkFinite("environment colour", color);
  if (!(intensity >= 0.0) || color.x < 0.0 || color.y < 0.0 || color.z < 0.0) {
    throw std::logic_error("environment: negative colour or intensity");
  }
  const Value::Array rgb = {Value(color.x), Value(color.y), Value(color.z)};
  m_sceneExtras = Value(Value::Object{
      {"caustics", Value(Value::Object{
                       {"environment", Value(Value::Object{{"color", Value(rgb)},
                                                           {"intensity", Value(intensity)}})}})}});
}

tinygltf::Model GltfBuilder::finish() && {
  m_model.buffers[0].uri = m_sceneName + ".bin";
  tinygltf::Scene scene;
  scene.name = m_sceneName;
  scene.extras = m_sceneExtras;
  for (size_t i = 0; i < m_model.nodes.size(); ++i)
    scene.nodes.push_back(static_cast<int>(i));
  m_model.scenes = {scene};
  m_model.defaultScene = 0;
  m_model.extensionsUsed.assign(m_extensionsUsed.begin(), m_extensionsUsed.end());
  return std::move(m_model);
}

}  // namespace caustics::scenes
