// Assembles one glTF 2.0 document (tinygltf::Model): materials with the KHR_materials_* extensions
// the baker reads, meshes packed into a single external buffer, KHR_lights_punctual lights and
// perspective cameras on their own nodes. Everything is appended in call order and every JSON key
// is emitted by tinygltf in sorted order, so equal calls give equal bytes.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <string>

#include <tiny_gltf.h>
#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "caustics/scenes/mesh.h"

namespace caustics::scenes {

struct Material {
  std::string name;
  glm::dvec4 baseColor{1.0, 1.0, 1.0, 1.0};
  double metallic = 0.0;
  double roughness = 1.0;
  bool doubleSided = false;
  std::optional<double> transmission;  // KHR_materials_transmission
  std::optional<double> ior;           // KHR_materials_ior
  struct Volume {                      // KHR_materials_volume
    double thickness = 0.0;            // mesh-space thickness; > 0 marks a volume, not a thin wall
    std::optional<glm::dvec3> attenuationColor;
    std::optional<double> attenuationDistance;  // absent: infinite (no absorption)
  };
  std::optional<Volume> volume;
  struct Specular {  // KHR_materials_specular (dielectric F0 scale and tint)
    double factor = 1.0;
    glm::dvec3 color{1.0, 1.0, 1.0};
  };
  std::optional<Specular> specular;
  // Emission: emissiveFactor, and KHR_materials_emissive_strength where the strength is not 1
  // (radiance = factor * strength, W/(sr m^2): the baker makes the surface an area light).
  glm::dvec3 emissive{0.0, 0.0, 0.0};
  double emissiveStrength = 1.0;
};

// A rigid placement: translate * rotate * scale.
struct Placement {
  glm::dvec3 translation{0.0};
  glm::dquat rotation{1.0, 0.0, 0.0, 0.0};
  glm::dvec3 scale{1.0};
};

struct SceneStats {
  size_t triangles = 0;  // over all mesh nodes (instances counted once each)
  size_t vertices = 0;
  size_t lights = 0;
  size_t cameras = 0;
};

// The sun's angular diameter (0.53 degrees) and a clear sky for the outdoor scenes.
inline constexpr double kSunAngularDiameter = 0.0093;
inline const glm::dvec3 kSkyColor{0.55, 0.7, 1.0};
inline constexpr double kSkyRadiance = 0.2;

class GltfBuilder {
 public:
  // `sceneName` names the scene and the buffer file: the buffer's uri is "<sceneName>.bin".
  explicit GltfBuilder(std::string sceneName);

  int addMaterial(const Material& material);
  // One mesh with one triangle primitive (POSITION, NORMAL, TEXCOORD_0, uint32 indices). Checks
  // the data (finite, unit normals, indices in range) and throws std::logic_error on a bug.
  int addMesh(const std::string& name, const MeshData& mesh, int material);
  int addMeshNode(const std::string& name, int mesh, const Placement& placement = {});

  // Lights (glTF units: candela for point and spot, lux for directional). `direction` is where
  // the light travels; the node's -Z axis is turned onto it.
  void addPointLight(const std::string& name, const glm::dvec3& position, const glm::dvec3& color,
                     double intensity, double range = 0.0);
  void addSpotLight(const std::string& name, const glm::dvec3& position,
                    const glm::dvec3& direction, const glm::dvec3& color, double intensity,
                    double innerConeAngle, double outerConeAngle, double range = 0.0);
  // angularDiameter (radians, 0: a delta direction) goes to the light's extras (the sun: 0.0093).
  void addDirectionalLight(const std::string& name, const glm::dvec3& direction,
                           const glm::dvec3& color, double intensity, double angularDiameter = 0.0);
  // The scene's environment (scenes[0].extras.caustics.environment, docs/gltf-import.md): a
  // constant radiance color * intensity (W/(sr m^2)) seen by every ray that leaves the scene.
  void setEnvironment(const glm::dvec3& color, double intensity);
  // A perspective camera at `position` looking at `target` (glTF cameras look down -Z, +Y up).
  void addCamera(const std::string& name, const glm::dvec3& position, const glm::dvec3& target,
                 double yfov, double znear, double zfar, const glm::dvec3& up = {0.0, 1.0, 0.0});

  const SceneStats& stats() const { return m_stats; }
  // Moves the document out: the single buffer, scene 0 with every node, extensionsUsed.
  tinygltf::Model finish() &&;

 private:
  int addAccessor(const void* data, size_t byteLength, size_t count, int componentType, int type,
                  int target, const std::vector<double>& minValues,
                  const std::vector<double>& maxValues);
  int addNode(tinygltf::Node node);

  std::string m_sceneName;
  tinygltf::Model m_model;
  tinygltf::Value m_sceneExtras;
  std::set<std::string> m_extensionsUsed;
  std::vector<size_t> m_meshTriangles;
  std::vector<size_t> m_meshVertices;
  SceneStats m_stats;
};

// The rotation taking -Z onto `forward` with +Y as close to `up` as possible (a look-at frame).
glm::dquat lookRotation(const glm::dvec3& forward, const glm::dvec3& up);

}  // namespace caustics::scenes
