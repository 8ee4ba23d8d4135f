// The baker's scene IR: what the glTF importer and the rig produce and every later bake step
// (mesh cleanup, classification, visibility, layouts, packaging) reads or refines.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/formats/package.h"

namespace caustics::bake {

// One triangle list with one material (a glTF primitive after triangulation).
struct Geometry {
  uint32_t material = 0;  // index into Scene::materials
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // empty: to be computed by mesh cleanup
  std::vector<glm::vec2> uvs;      // empty or one per position
  std::vector<uint32_t> indices;   // triangle list, a multiple of 3
  // Filled by mesh cleanup:
  bool closed = false;
};

struct Mesh {
  std::string name;  // glTF mesh name, or "mesh <i>"
  std::vector<Geometry> geometries;
};

struct Instance {
  std::string name;  // the node's name, or "node <i>"
  uint32_t mesh = 0;
  glm::mat4 transform{1.0f};  // object -> world
};

// One channel of a decoded image, row-major from the top row (glTF: uv (0, 0) is the image's
// upper-left corner), as 16-bit values: texel / 65535 is the value (8-bit v is stored as 257 v,
// so v / 255 is exact).
struct TexelChannel {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint16_t> texels;
};

// glTF sampler wrap modes (glTF 2.0, "Samplers").
enum class Wrap : uint8_t { Repeat, ClampToEdge, MirroredRepeat };

// The alpha channel of a Mask or Blend material's base-colour texture, for the baker's
// alpha-tested shadow rays (docs/bake-visibility.md, "Alpha"). The image is decoded once and
// shared by every material that samples it; the texture transform is the material's
// params.textureTransforms[kSlotBaseColor].
struct AlphaTexture {
  std::shared_ptr<const TexelChannel> alpha;
  Wrap wrapS = Wrap::Repeat;
  Wrap wrapT = Wrap::Repeat;
};

struct Material {
  std::string name;
  formats::MaterialParams params;
  // [min, max] a parameter takes over the surface: its factor times the range of the texel
  // values its texture holds (glTF: metallicRoughnessTexture G = roughness, B = metallic;
  // KHR_materials_transmission: transmissionTexture R; KHR_materials_clearcoat:
  // clearcoatTexture R, clearcoatRoughnessTexture G). Empty: no decodable texture, the factor
  // holds everywhere. Set by the importer; classification reads them (docs/materials.md).
  std::optional<glm::vec2> roughnessRange;
  std::optional<glm::vec2> metallicRange;
  std::optional<glm::vec2> transmissionRange;
  std::optional<glm::vec2> clearcoatRange;
  std::optional<glm::vec2> clearcoatRoughnessRange;
  glm::vec2 roughnessBounds() const { return roughnessRange.value_or(glm::vec2(params.roughness)); }
  glm::vec2 metallicBounds() const { return metallicRange.value_or(glm::vec2(params.metallic)); }
  glm::vec2 transmissionBounds() const {
    return transmissionRange.value_or(glm::vec2(params.transmission));
  }
  glm::vec2 clearcoatBounds() const { return clearcoatRange.value_or(glm::vec2(params.clearcoat)); }
  glm::vec2 clearcoatRoughnessBounds() const {
    return clearcoatRoughnessRange.value_or(glm::vec2(params.clearcoatRoughness));
  }
  // Mask and Blend materials with a decodable base-colour texture that has an alpha channel;
  // empty otherwise (the alpha is then params.baseColor[3] everywhere).
  std::optional<AlphaTexture> alphaTexture;
  // Filled by classification:
  formats::MaterialClass cls = formats::MaterialClass::Diffuse;
  uint32_t reasons = 0;
};

struct Light {
  std::string name;
  formats::LightType type = formats::LightType::Point;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
  float range = 0.0f;
  float innerConeAngle = 0.0f;
  float outerConeAngle = 0.7853982f;
  glm::vec3 position{0.0f};
  glm::vec3 direction{0.0f, 0.0f, -1.0f};
  // Directional: full angular diameter, radians (formats::LightRecord::angularDiameter).
  float angularDiameter = 0.0f;
  // Area lights (formats::LightType::Area, made by the baker from emissive geometries after mesh
  // cleanup): the emitting geometry and its world-space area, centroid (position), mean normal
  // (direction), radius around the centroid and sidedness.
  uint32_t emitterInstance = 0;
  uint32_t emitterGeometry = 0;
  float area = 0.0f;
  float radius = 0.0f;
  bool twoSided = false;
};

// Light from no object of the scene (formats::EnvironmentRecord): a constant or equirectangular
// environment and the non-physical ambient fill, both off by default.
struct Environment {
  glm::vec3 color{0.0f};
  float intensity = 1.0f;
  std::filesystem::path image;  // absolute or relative to the working directory; empty: constant
  float ambient = 0.0f;
};

struct Camera {
  std::string name;
  glm::mat4 transform{1.0f};  // camera -> world
  float yfov = 0.8f;
  float aspect = 0.0f;
  float znear = 0.05f;
  float zfar = 0.0f;
};

struct Scene {
  std::filesystem::path gltfPath;
  // Every file the scene was built from, the glTF first (for source identity and --depfile).
  std::vector<std::filesystem::path> sourceFiles;
  std::vector<Material> materials;
  std::vector<Mesh> meshes;
  std::vector<Instance> instances;
  std::vector<Light> lights;
  std::vector<Camera> cameras;
  Environment environment;
  std::vector<std::string> warnings;  // human-readable, each naming its object
};

}  // namespace caustics::bake
