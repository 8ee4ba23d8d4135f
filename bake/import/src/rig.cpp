// applyRig: the rig file (docs/rig-format.md) adds lights, a camera and a ground plane to assets
// that ship without them. The rig is authored by us, so it is read strictly: unknown keys, wrong
// types, out-of-range values and missing required values are errors naming the JSON path. The
// whole rig is validated before the scene is touched.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "gltf_document.h"
#include "strict_json.h"

namespace caustics::bake {
namespace {

using detail::member;
using nlohmann::json;
namespace fs = std::filesystem;

std::string fmt(double v) {
  return detail::formatNumber(v);
}

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kRigVersion = 1;

// World-space bounds of every instance's vertices (the rig's "bounds" frame).
struct Bounds {
  glm::dvec3 min{std::numeric_limits<double>::max()};
  glm::dvec3 max{std::numeric_limits<double>::lowest()};
  bool valid = false;
  glm::dvec3 center() const { return (min + max) * 0.5; }
  double radius() const { return glm::length(max - min) * 0.5; }
};

Bounds sceneBounds(const Scene& scene) {
  Bounds b;
  for (const Instance& inst : scene.instances) {
    const glm::dmat4 m(inst.transform);
    for (const Geometry& g : scene.meshes.at(inst.mesh).geometries) {
      for (const glm::vec3& p : g.positions) {
        const glm::dvec3 w(m * glm::dvec4(glm::dvec3(p), 1.0));
        b.min = glm::min(b.min, w);
        b.max = glm::max(b.max, w);
        b.valid = true;
      }
    }
  }
  return b;
}

class RigReader {
 public:
  RigReader(const fs::path& file, const Scene& scene) : m_json(file), m_scene(scene) {}

  // Validates everything and builds the result; `scene` is only read.
  void read(const json& root) {
    if (!root.is_object()) {
      fail("", std::string("expected a JSON object, got ") + detail::jsonTypeName(root));
    }
    m_json.allowKeys(root, "",
                     {"version", "units", "replaceLights", "lights", "camera", "ground",
                      "environment", "ambient"});
    const json* version = m_json.find(root, "version");
    if (!version) fail("version", "required key is missing");
    if (!version->is_number_integer() || version->get<int64_t>() != kRigVersion) {
      fail("version",
           version->dump() + " is not supported (expected " + std::to_string(kRigVersion) + ")");
    }
    const std::string units = m_json.string(root, "", "units").value_or("world");
    if (units != "world" && units != "bounds") {
      fail("units", "'" + units + "' is not one of world, bounds");
    }
    m_bounds = sceneBounds(m_scene);
    if (units == "bounds") {
      if (!m_bounds.valid)
        fail("units", "'bounds' needs geometry, but the scene has no mesh instances");
      if (!(m_bounds.radius() > 0)) fail("units", "'bounds': the model's bounds have zero radius");
      m_center = m_bounds.center();
      m_scale = m_bounds.radius();
    }

    m_lights =
        m_json.boolean(root, "", "replaceLights", false) ? std::vector<Light>{} : m_scene.lights;
    m_cameras = m_scene.cameras;
    if (const json* lights = m_json.array(root, "", "lights")) {
      std::vector<std::string> names;
      for (size_t i = 0; i < lights->size(); ++i) {
        const std::string p = "lights[" + std::to_string(i) + "]";
        readLight((*lights)[i], p, i, names);
      }
    }
    if (const json* camera = m_json.object(root, "", "camera")) readCamera(*camera, "camera");
    if (const json* ground = m_json.object(root, "", "ground")) readGround(*ground, "ground");
    m_environment = detail::readEnvironmentKeys(m_json, root, "");
  }

  void commit(Scene& scene) {
    scene.lights = std::move(m_lights);
    scene.cameras = std::move(m_cameras);
    if (m_ground) {
      scene.materials.push_back(std::move(m_ground->material));
      m_ground->instance.mesh = uint32_t(scene.meshes.size());
      m_ground->mesh.geometries[0].material = uint32_t(scene.materials.size() - 1);
      scene.meshes.push_back(std::move(m_ground->mesh));
      scene.instances.push_back(std::move(m_ground->instance));
    }
    scene.sourceFiles.push_back(m_json.file());
    detail::applyEnvironmentKeys(m_environment, scene);  // after the rig: its image follows it
  }

 private:
  struct Ground {
    Mesh mesh;
    Material material;
    Instance instance;
  };

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    m_json.fail(path, what);
  }

  glm::dvec3 toWorld(const glm::dvec3& p) const { return m_center + p * m_scale; }

  static formats::LightType lightType(const std::string& s) {
    if (s == "point") return formats::LightType::Point;
    if (s == "spot") return formats::LightType::Spot;
    return formats::LightType::Directional;
  }

  // --- sections -------------------------------------------------------------------------------

  void readLight(const json& l, const std::string& p, size_t index,
                 std::vector<std::string>& names) {
    if (!l.is_object()) fail(p, std::string("expected an object, got ") + detail::jsonTypeName(l));
    m_json.allowKeys(l, p,
                     {"name", "type", "color", "intensity", "range", "position", "direction",
                      "target", "innerConeAngle", "outerConeAngle", "angularDiameter"});
    const std::string name =
        m_json.string(l, p, "name").value_or("rig light " + std::to_string(index));
    if (name.empty()) fail(member(p, "name"), "must not be empty");
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      fail(member(p, "name"), "'" + name + "' is used by an earlier rig light");
    }
    names.push_back(name);

    // A rig light whose name matches a scene light overrides the keys it gives; others are new.
    std::vector<Light*> targets;
    for (Light& existing : m_lights) {
      if (existing.name == name) targets.push_back(&existing);
    }
    Light fresh;
    fresh.name = name;
    const bool isNew = targets.empty();
    if (isNew) targets.push_back(&fresh);

    const json* typeJson = m_json.find(l, "type");
    if (typeJson) {
      const std::string t = m_json.string(l, p, "type").value_or(std::string());
      if (t != "point" && t != "spot" && t != "directional") {
        fail(member(p, "type"), "'" + t + "' is not one of point, spot, directional");
      }
    } else if (isNew) {
      fail(member(p, "type"), "required for a new light (no scene light is named '" + name + "')");
    }
    const auto color = m_json.vec3(l, p, "color", 0, 1);
    const auto intensity = m_json.number(l, p, "intensity", 0);
    const auto range = m_json.number(l, p, "range", 0);
    const auto position = m_json.vec3(l, p, "position");
    const auto direction = m_json.vec3(l, p, "direction");
    const auto target = m_json.vec3(l, p, "target");
    const auto inner = m_json.number(l, p, "innerConeAngle", 0, kPi / 2);
    const auto outer = m_json.number(l, p, "outerConeAngle", 0, kPi / 2, true);
    const auto angular = detail::angularDiameter(m_json, l, p);
    if (direction && target) fail(p, "give either 'direction' or 'target', not both");
    if (direction && glm::length(*direction) == 0) fail(member(p, "direction"), "has zero length");

    for (Light* light : targets) {
      Light& out = *light;
      if (typeJson) out.type = lightType(typeJson->get<std::string>());
      if (color) out.color = glm::vec3(*color);
      if (intensity) out.intensity = float(*intensity);
      if (range) out.range = float(*range * m_scale);
      if (position) out.position = glm::vec3(toWorld(*position));
      const bool needsPosition = out.type != formats::LightType::Directional;
      if (isNew && needsPosition && !position) {
        fail(member(p, "position"), "required for a new point or spot light");
      }
      if (direction) out.direction = glm::vec3(glm::normalize(*direction));
      if (target) {
        if (!position && isNew) {
          fail(member(p, "target"),
               "needs 'position' to derive the direction (or use 'direction')");
        }
        const glm::dvec3 d = toWorld(*target) - glm::dvec3(out.position);
        if (!(glm::length(d) > 0)) fail(member(p, "target"), "equals the light's position");
        out.direction = glm::vec3(glm::normalize(d));
      }
      if (isNew && out.type != formats::LightType::Point && !direction && !target) {
        fail(member(p, "direction"), "a spot or directional light needs 'direction' or 'target'");
      }
      if (inner) out.innerConeAngle = float(*inner);
      if (outer) out.outerConeAngle = float(*outer);
      if (out.type == formats::LightType::Spot && !(out.innerConeAngle < out.outerConeAngle)) {
        fail(member(p, inner ? "innerConeAngle" : "outerConeAngle"),
             "innerConeAngle " + fmt(double(out.innerConeAngle)) + " must be < outerConeAngle " +
                 fmt(double(out.outerConeAngle)));
      }
      if (out.type == formats::LightType::Directional) out.range = 0;
      if (angular) {
        if (out.type != formats::LightType::Directional) {
          fail(member(p, "angularDiameter"),
               "only a directional light has an angular diameter (this one is " +
                   std::string(formats::toString(out.type)) + ")");
        }
        out.angularDiameter = float(*angular);
      }
      if (out.type != formats::LightType::Directional) out.angularDiameter = 0.0f;
    }
    if (isNew) m_lights.push_back(std::move(fresh));
  }

  void readCamera(const json& c, const std::string& p) {
    m_json.allowKeys(c, p, {"name", "position", "target", "up", "yfov", "znear", "zfar"});
    const auto position = m_json.vec3(c, p, "position");
    const auto target = m_json.vec3(c, p, "target");
    if (!position) fail(member(p, "position"), "required key is missing");
    if (!target) fail(member(p, "target"), "required key is missing");
    const glm::dvec3 up = m_json.vec3(c, p, "up").value_or(glm::dvec3(0, 1, 0));
    const double yfov = m_json.number(c, p, "yfov", 0, kPi, true).value_or(0.7);
    if (yfov >= kPi) fail(member(p, "yfov"), fmt(yfov) + " is not < pi");
    const double znear = m_json.number(c, p, "znear", 0, kInf, true).value_or(0.01) * m_scale;
    const double zfar = m_json.number(c, p, "zfar", 0).value_or(0.0) * m_scale;
    if (zfar != 0 && !(zfar > znear)) {
      fail(member(p, "zfar"), "must be 0 (infinite) or > znear");
    }
    const glm::dvec3 eye = toWorld(*position);
    const glm::dvec3 at = toWorld(*target);
    if (!(glm::length(at - eye) > 0)) fail(member(p, "target"), "equals camera.position");
    // Camera -> world: the camera looks down its local -Z with +Y up (glTF camera convention).
    const glm::dvec3 z = glm::normalize(eye - at);
    const glm::dvec3 xRaw = glm::cross(up, z);
    if (!(glm::length(xRaw) > 1e-9 * std::max(1.0, glm::length(up)))) {
      fail(member(p, "up"), "is zero or parallel to the view direction");
    }
    const glm::dvec3 x = glm::normalize(xRaw);
    const glm::dvec3 y = glm::cross(z, x);
    Camera cam;
    cam.name = m_json.string(c, p, "name").value_or("rig");
    cam.transform = glm::mat4(
        glm::dmat4(glm::dvec4(x, 0), glm::dvec4(y, 0), glm::dvec4(z, 0), glm::dvec4(eye, 1)));
    cam.yfov = float(yfov);
    cam.aspect = 0.0f;
    cam.znear = float(znear);
    cam.zfar = float(zfar);
    // The rig camera becomes cameras[0]; a scene camera of the same name is replaced.
    std::vector<Camera> cameras;
    cameras.reserve(m_cameras.size() + 1);
    cameras.push_back(std::move(cam));
    for (Camera& e : m_cameras) {
      if (e.name != cameras.front().name) cameras.push_back(std::move(e));
    }
    m_cameras = std::move(cameras);
  }

  void readGround(const json& g, const std::string& p) {
    m_json.allowKeys(g, p, {"enabled", "offset", "size", "baseColor", "roughness"});
    const bool enabled = m_json.boolean(g, p, "enabled", true);
    const double offset = m_json.number(g, p, "offset").value_or(0.0) * m_scale;
    const double size = m_json.number(g, p, "size", 0, kInf, true).value_or(4.0) * m_scale;
    const glm::dvec3 color = m_json.vec3(g, p, "baseColor", 0, 1).value_or(glm::dvec3(0.8));
    const double roughness = m_json.number(g, p, "roughness", 0, 1).value_or(1.0);
    if (!enabled) return;
    for (const Mesh& m : m_scene.meshes) {
      if (m.name == "rig_ground") fail(p, "the scene already has a mesh named 'rig_ground'");
    }

    // Under the model: centred below its bounds, at y = minY - offset.
    const glm::dvec3 c = m_bounds.valid ? m_bounds.center() : glm::dvec3(0);
    const double y = (m_bounds.valid ? m_bounds.min.y : 0.0) - offset;
    const float s = float(size);

    Ground ground;
    ground.mesh.name = "rig_ground";
    Geometry geo;
    // Counter-clockwise seen from +Y, so the geometric normal is +Y.
    geo.positions = {{-s, 0, -s}, {-s, 0, s}, {s, 0, s}, {s, 0, -s}};
    geo.normals.assign(4, glm::vec3(0, 1, 0));
    geo.uvs = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};
    geo.indices = {0, 1, 2, 0, 2, 3};
    ground.mesh.geometries.push_back(std::move(geo));

    ground.material.name = "rig_ground";
    ground.material.params.baseColor = {float(color.x), float(color.y), float(color.z), 1.0f};
    ground.material.params.metallic = 0.0f;
    ground.material.params.roughness = float(roughness);

    ground.instance.name = "rig_ground";
    ground.instance.transform =
        glm::translate(glm::mat4(1.0f), glm::vec3(float(c.x), float(y), float(c.z)));
    m_ground = std::move(ground);
  }

  detail::StrictJson m_json;
  const Scene& m_scene;
  Bounds m_bounds;
  glm::dvec3 m_center{0.0};
  double m_scale = 1.0;
  std::vector<Light> m_lights;
  std::vector<Camera> m_cameras;
  std::optional<Ground> m_ground;
  detail::EnvironmentKeys m_environment;
};

}  // namespace

void applyRig(Scene& scene, const std::filesystem::path& rigPath) {
  std::ifstream in(rigPath, std::ios::binary);
  if (!in) throw BakeError(rigPath, "", "cannot open the rig file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw BakeError(rigPath, "", "read error");
  json root;
  try {
    // Comments are allowed: rigs are hand-written and documented inline.
    root = json::parse(text.str(), nullptr, true, /*ignore_comments=*/true);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e999
    throw BakeError(rigPath, "", std::string("JSON parse error: ") + e.what());
  }
  RigReader reader(rigPath, scene);
  reader.read(root);
  reader.commit(scene);
}

}  // namespace caustics::bake
