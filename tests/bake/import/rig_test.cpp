// applyRig: lights, camera and ground plane from the rig file, on scenes with known bounds.
#include <cmath>

#include <gtest/gtest.h>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "test_gltf.h"

namespace caustics::bake {
namespace {

using test::containsAll;
using test::TempDir;
namespace fs = std::filesystem;

constexpr float kEps = 1e-4f;

void expectVec3(const glm::vec3& a, const glm::vec3& b, float eps = kEps) {
  EXPECT_NEAR(a.x, b.x, eps) << "x";
  EXPECT_NEAR(a.y, b.y, eps) << "y";
  EXPECT_NEAR(a.z, b.z, eps) << "z";
}

// One triangle (0,0,0) (2,0,0) (0,4,0) instanced at x + 10: world bounds [10,12] x [0,4] x [0,0],
// so the bounding sphere has centre (11, 2, 0) and radius |(2, 4, 0)| / 2 = sqrt(5).
Scene modelScene() {
  Scene s;
  s.gltfPath = "model.gltf";
  s.sourceFiles = {"model.gltf"};
  Material m;
  m.name = "m";
  s.materials.push_back(m);
  Geometry g;
  g.positions = {{0, 0, 0}, {2, 0, 0}, {0, 4, 0}};
  g.indices = {0, 1, 2};
  Mesh mesh;
  mesh.name = "tri";
  mesh.geometries.push_back(g);
  s.meshes.push_back(mesh);
  Instance inst;
  inst.name = "tri";
  inst.transform = glm::mat4(1.0f);
  inst.transform[3] = glm::vec4(10, 0, 0, 1);
  s.instances.push_back(inst);
  Light lamp;
  lamp.name = "lamp";
  lamp.type = formats::LightType::Point;
  lamp.position = {1, 2, 3};
  lamp.intensity = 5;
  s.lights.push_back(lamp);
  Camera cam;
  cam.name = "gltf camera";
  s.cameras.push_back(cam);
  return s;
}

const float kRadius = std::sqrt(5.0f);
const glm::vec3 kCenter(11, 2, 0);

fs::path writeRig(const TempDir& dir, const std::string& text,
                  const std::string& name = "rig.json") {
  const fs::path p = dir / name;
  test::writeFile(p, text);
  return p;
}

// applyRig's error text, or "(no error)"; the scene must be unchanged on error.
std::string rigError(const TempDir& dir, const std::string& text) {
  Scene scene = modelScene();
  const fs::path rig = writeRig(dir, text);
  try {
    applyRig(scene, rig);
  } catch (const BakeError& e) {
    const Scene fresh = modelScene();
    EXPECT_EQ(scene.lights.size(), fresh.lights.size()) << "scene changed by a failing rig";
    EXPECT_EQ(scene.cameras.size(), fresh.cameras.size()) << "scene changed by a failing rig";
    EXPECT_EQ(scene.meshes.size(), fresh.meshes.size()) << "scene changed by a failing rig";
    EXPECT_EQ(scene.sourceFiles.size(), fresh.sourceFiles.size());
    const std::string what = e.what();
    EXPECT_TRUE(containsAll(what, {rig.string()})) << "message names the rig file: " << what;
    return what;
  }
  return "(no error)";
}

TEST(Rig, BoundsUnitsMapPositionsThroughTheBoundingSphere) {
  TempDir dir;
  Scene scene = modelScene();
  const fs::path rig = writeRig(dir, R"({
    "version": 1, "units": "bounds",
    "lights": [ { "name": "key", "type": "spot", "position": [0, 1, 0], "target": [0, 0, 0],
                  "range": 2, "intensity": 80, "outerConeAngle": 0.5 } ],
    "camera": { "position": [0, 0, 3], "target": [0, 0, 0], "znear": 0.1 }
  })");
  applyRig(scene, rig);
  ASSERT_EQ(scene.lights.size(), 2u);
  const Light& key = scene.lights[1];
  EXPECT_EQ(key.name, "key");
  EXPECT_EQ(key.type, formats::LightType::Spot);
  expectVec3(key.position, kCenter + glm::vec3(0, kRadius, 0));
  expectVec3(key.direction, {0, -1, 0});
  EXPECT_NEAR(key.range, 2 * kRadius, kEps) << "lengths scale with the radius";
  EXPECT_FLOAT_EQ(key.intensity, 80.0f) << "intensities are not scaled";
  EXPECT_FLOAT_EQ(key.outerConeAngle, 0.5f);
  ASSERT_EQ(scene.cameras.size(), 2u);
  const Camera& cam = scene.cameras[0];
  EXPECT_EQ(cam.name, "rig");
  expectVec3(glm::vec3(cam.transform[3]), kCenter + glm::vec3(0, 0, 3 * kRadius));
  expectVec3(glm::vec3(cam.transform * glm::vec4(0, 0, -1, 0)), {0, 0, -1});
  expectVec3(glm::vec3(cam.transform * glm::vec4(0, 1, 0, 0)), {0, 1, 0});
  EXPECT_NEAR(cam.znear, 0.1f * kRadius, kEps);
  EXPECT_FLOAT_EQ(cam.yfov, 0.7f);
  EXPECT_EQ(scene.cameras[1].name, "gltf camera") << "the scene's cameras follow the rig's";
  ASSERT_EQ(scene.sourceFiles.size(), 2u);
  EXPECT_EQ(scene.sourceFiles.back(), rig);
}

TEST(Rig, GroundPlaneLiesUnderTheModel) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1,
      "ground": { "offset": 0.5, "size": 3, "baseColor": [0.2, 0.3, 0.4], "roughness": 0.7 } })"));
  ASSERT_EQ(scene.meshes.size(), 2u);
  const Mesh& ground = scene.meshes[1];
  EXPECT_EQ(ground.name, "rig_ground");
  ASSERT_EQ(ground.geometries.size(), 1u);
  const Geometry& g = ground.geometries[0];
  ASSERT_EQ(g.indices.size(), 6u);
  ASSERT_EQ(g.normals.size(), g.positions.size());
  ASSERT_EQ(g.uvs.size(), g.positions.size());
  for (const glm::vec3& n : g.normals)
    expectVec3(n, {0, 1, 0});
  for (size_t t = 0; t < 2; ++t) {
    const glm::vec3 n = test::triangleNormal(g, t);
    EXPECT_GT(n.y, 0.0f) << "triangle " << t << " must wind counter-clockwise seen from +Y";
  }
  ASSERT_EQ(scene.instances.size(), 2u);
  const Instance& inst = scene.instances[1];
  EXPECT_EQ(inst.mesh, 1u);
  // y = minY - offset = 0 - 0.5, centred under the model's bounds (x = 11, z = 0).
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const glm::vec3& p : g.positions) {
    const glm::vec3 w(inst.transform * glm::vec4(p, 1));
    lo = glm::min(lo, w);
    hi = glm::max(hi, w);
  }
  expectVec3(lo, {8, -0.5f, -3});
  expectVec3(hi, {14, -0.5f, 3});
  const Material& m = scene.materials.at(g.material);
  EXPECT_EQ(m.name, "rig_ground");
  EXPECT_FLOAT_EQ(m.params.metallic, 0.0f);
  EXPECT_FLOAT_EQ(m.params.roughness, 0.7f);
  EXPECT_FLOAT_EQ(m.params.baseColor[1], 0.3f);
  EXPECT_FLOAT_EQ(m.params.transmission, 0.0f);
}

TEST(Rig, GroundSizeAndOffsetScaleInBoundsUnitsAndDefaultsApply) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1, "units": "bounds",
                                      "ground": { "offset": 0.1, "size": 2 } })"));
  const Geometry& g = scene.meshes.at(1).geometries.at(0);
  const Instance& inst = scene.instances.at(1);
  float minX = 1e9f;
  for (const glm::vec3& p : g.positions)
    minX = std::min(minX, (inst.transform * glm::vec4(p, 1)).x);
  EXPECT_NEAR(minX, 11 - 2 * kRadius, kEps);
  EXPECT_NEAR(inst.transform[3].y, -0.1f * kRadius, kEps);
  const Material& m = scene.materials.at(g.material);
  EXPECT_FLOAT_EQ(m.params.roughness, 1.0f);
  EXPECT_FLOAT_EQ(m.params.baseColor[0], 0.8f);
}

TEST(Rig, DisabledGroundAddsNothing) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1, "ground": { "enabled": false } })"));
  EXPECT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(scene.materials.size(), 1u);
}

TEST(Rig, LightWithASceneLightsNameOverridesOnlyTheGivenKeys) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1,
      "lights": [ { "name": "lamp", "intensity": 50, "color": [1, 0.5, 0] } ] })"));
  ASSERT_EQ(scene.lights.size(), 1u);
  const Light& l = scene.lights[0];
  EXPECT_FLOAT_EQ(l.intensity, 50.0f);
  expectVec3(l.color, {1, 0.5f, 0});
  expectVec3(l.position, {1, 2, 3});
  EXPECT_EQ(l.type, formats::LightType::Point);
}

TEST(Rig, ReplaceLightsDropsTheScenesLights) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1, "replaceLights": true,
      "lights": [ { "name": "sun", "type": "directional", "direction": [0, -2, 0], "intensity": 3 },
                  { "name": "fill", "type": "point", "position": [0, 5, 0] } ] })"));
  ASSERT_EQ(scene.lights.size(), 2u);
  EXPECT_EQ(scene.lights[0].name, "sun");
  expectVec3(scene.lights[0].direction, {0, -1, 0});
  EXPECT_EQ(scene.lights[1].name, "fill");
  expectVec3(scene.lights[1].position, {0, 5, 0});
}

TEST(Rig, DirectionalLightFromPositionAndTarget) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1,
      "lights": [ { "name": "sun", "type": "directional", "position": [0, 3, 4],
                    "target": [0, 0, 0] } ] })"));
  expectVec3(scene.lights.at(1).direction, {0, -0.6f, -0.8f});
  EXPECT_FLOAT_EQ(scene.lights.at(1).range, 0.0f);
}

TEST(Rig, RigCameraReplacesASceneCameraOfTheSameName) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1, "camera": { "name": "gltf camera",
      "position": [0, 0, 5], "target": [0, 0, 0], "yfov": 0.5 } })"));
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_FLOAT_EQ(scene.cameras[0].yfov, 0.5f);
}

TEST(Rig, CommentsAreAllowed) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, "{ // a rig\n \"version\": 1 /* nothing else */ }"));
  EXPECT_EQ(scene.sourceFiles.size(), 2u);
}

TEST(Rig, UnknownKeysAreRejectedNamingTheKey) {
  TempDir dir;
  std::string err = rigError(dir, R"({ "version": 1, "lihgts": [] })");
  EXPECT_TRUE(containsAll(err, {"lihgts", "unknown key"})) << err;
  err = rigError(dir, R"({ "version": 1, "lights": [ { "name": "lamp", "intensty": 3 } ] })");
  EXPECT_TRUE(containsAll(err, {"lights[0].intensty", "unknown key"})) << err;
  err = rigError(dir, R"({ "version": 1, "ground": { "colour": [1, 1, 1] } })");
  EXPECT_TRUE(containsAll(err, {"ground.colour", "unknown key"})) << err;
}

TEST(Rig, InvalidValuesAreRejectedNamingTheJsonPath) {
  TempDir dir;
  struct Case {
    const char* rig;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {R"({ "units": "world" })", {"version", "missing"}},
      {R"({ "version": 2 })", {"version", "not supported"}},
      {R"({ "version": 1.0 })", {"version", "not supported"}},
      {R"({ "version": 1, "units": "meters" })", {"units", "meters"}},
      {R"({ "version": 1, "lights": {} })", {"lights", "expected an array"}},
      {R"({ "version": 1, "lights": [ { "name": "new", "position": [0, 0, 0] } ] })",
       {"lights[0].type", "required"}},
      {R"({ "version": 1, "lights": [ { "type": "area", "position": [0, 0, 0] } ] })",
       {"lights[0].type", "area"}},
      {R"({ "version": 1, "lights": [ { "name": "a", "type": "point" } ] })",
       {"lights[0].position", "required"}},
      {R"({ "version": 1, "lights": [ { "name": "a", "type": "point", "position": [0, 0, 0] },
                                       { "name": "b", "type": "point", "position": [0, 0, 0] },
                                       { "name": "c", "type": "spot", "position": [0, 0, 0],
                                         "direction": [0, 0, 0] } ] })",
       {"lights[2].direction", "zero length"}},
      {R"({ "version": 1, "lights": [ { "name": "s", "type": "spot", "position": [0, 1, 0] } ] })",
       {"lights[0].direction", "needs 'direction' or 'target'"}},
      {R"({ "version": 1, "lights": [ { "name": "d", "type": "directional" } ] })",
       {"lights[0].direction", "needs 'direction' or 'target'"}},
      {R"({ "version": 1, "lights": [ { "name": "s", "type": "spot", "position": [0, 1, 0],
            "direction": [0, -1, 0], "innerConeAngle": 0.6, "outerConeAngle": 0.5 } ] })",
       {"lights[0].innerConeAngle", "must be < outerConeAngle"}},
      {R"({ "version": 1, "lights": [ { "name": "s", "type": "spot", "position": [0, 1, 0],
            "direction": [0, -1, 0], "outerConeAngle": 1.6 } ] })",
       {"lights[0].outerConeAngle", "outside"}},
      {R"({ "version": 1, "lights": [ { "name": "s", "type": "spot", "position": [0, 1, 0],
            "direction": [0, -1, 0], "innerConeAngle": -0.1 } ] })",
       {"lights[0].innerConeAngle", "outside"}},
      {R"({ "version": 1, "lights": [ { "name": "lamp", "intensity": "bright" } ] })",
       {"lights[0].intensity", "expected a number, got string"}},
      {R"({ "version": 1, "lights": [ { "name": "lamp", "intensity": 1e999 } ] })",
       {"JSON parse error", "number overflow"}},
      {R"({ "version": 1, "lights": [ { "name": "lamp", "intensity": -1 } ] })",
       {"lights[0].intensity", "outside"}},
      {R"({ "version": 1, "lights": [ { "name": "lamp", "color": [1, 2, 1] } ] })",
       {"lights[0].color[1]", "outside [0, 1]"}},
      {R"({ "version": 1, "lights": [ { "name": "lamp", "color": [1, 1] } ] })",
       {"lights[0].color", "3 numbers"}},
      {R"({ "version": 1, "lights": [ { "name": "lamp", "direction": [0, -1, 0],
                                         "target": [0, 0, 0] } ] })",
       {"lights[0]", "not both"}},
      {R"({ "version": 1, "lights": [
            { "name": "x", "type": "point", "position": [0, 0, 0] },
            { "name": "x", "type": "point", "position": [1, 0, 0] } ] })",
       {"lights[1].name", "'x'"}},
      {R"({ "version": 1, "camera": { "target": [0, 0, 0] } })", {"camera.position", "missing"}},
      {R"({ "version": 1, "camera": { "position": [0, 5, 0], "target": [0, 0, 0] } })",
       {"camera.up", "parallel"}},
      {R"({ "version": 1, "camera": { "position": [1, 1, 1], "target": [1, 1, 1] } })",
       {"camera.target", "equals"}},
      {R"({ "version": 1, "camera": { "position": [0, 0, 5], "target": [0, 0, 0],
                                      "yfov": 0 } })",
       {"camera.yfov", "outside"}},
      {R"({ "version": 1, "camera": { "position": [0, 0, 5], "target": [0, 0, 0],
                                      "znear": 1, "zfar": 0.5 } })",
       {"camera.zfar", "> znear"}},
      {R"({ "version": 1, "ground": { "size": 0 } })", {"ground.size", "outside"}},
      {R"({ "version": 1, "ground": { "enabled": 1 } })", {"ground.enabled", "expected a boolean"}},
      {R"({ "version": 1, "ground": { "roughness": 1.5 } })", {"ground.roughness", "outside"}},
      {R"([1, 2])", {"expected a JSON object"}},
      {R"({ "version": 1, )", {"JSON parse error"}},
  };
  for (const Case& c : cases) {
    const std::string err = rigError(dir, c.rig);
    EXPECT_TRUE(containsAll(err, c.expect)) << c.rig << "\n-> " << err;
  }
}

TEST(Rig, EnvironmentAndAmbientAreReadAndOverrideTheScenes) {
  TempDir dir;
  test::writeFile(dir / "studio.exr", std::string("v/1\x01"));
  Scene scene = modelScene();
  // As if the glTF's extras.caustics had given an environment and an ambient term.
  scene.environment.color = {0.1f, 0.1f, 0.1f};
  scene.environment.ambient = 0.5f;
  const fs::path rig = writeRig(dir, R"({ "version": 1,
      "environment": { "color": [0.25, 0.5, 1], "intensity": 3, "image": "studio.exr" } })");
  applyRig(scene, rig);
  expectVec3(scene.environment.color, {0.25f, 0.5f, 1.0f});
  EXPECT_EQ(scene.environment.intensity, 3.0f);
  EXPECT_EQ(scene.environment.image, dir / "studio.exr") << "relative to the rig file";
  EXPECT_EQ(scene.environment.ambient, 0.5f) << "the rig gave no ambient: the scene's stays";
  ASSERT_GE(scene.sourceFiles.size(), 2u);
  EXPECT_EQ(scene.sourceFiles[scene.sourceFiles.size() - 2], rig);
  EXPECT_EQ(scene.sourceFiles.back(), dir / "studio.exr") << "the image follows the rig";

  Scene other = modelScene();
  other.environment.color = {0.1f, 0.1f, 0.1f};
  applyRig(other,
           writeRig(dir, R"({ "version": 1, "environment": {}, "ambient": 0.03 })", "white.json"));
  expectVec3(other.environment.color, {1, 1, 1});  // given at all: white by default
  EXPECT_EQ(other.environment.intensity, 1.0f);
  EXPECT_TRUE(other.environment.image.empty());
  EXPECT_NEAR(other.environment.ambient, 0.03f, 1e-7f);

  Scene untouched = modelScene();
  applyRig(untouched, writeRig(dir, R"({ "version": 1 })", "none.json"));
  expectVec3(untouched.environment.color, {0, 0, 0});
  EXPECT_EQ(untouched.environment.ambient, 0.0f) << "ambient is off by default";
}

TEST(Rig, DirectionalAngularDiameter) {
  TempDir dir;
  Scene scene = modelScene();
  applyRig(scene, writeRig(dir, R"({ "version": 1, "lights": [
      { "name": "sun", "type": "directional", "direction": [0, -1, 0],
        "angularDiameter": 0.0093 } ] })"));
  ASSERT_EQ(scene.lights.size(), 2u);
  EXPECT_NEAR(scene.lights[1].angularDiameter, 0.0093f, 1e-9f);
  EXPECT_EQ(scene.lights[0].angularDiameter, 0.0f);

  // A scene light turned into a point light loses its disc.
  Scene sunny = modelScene();
  sunny.lights[0].type = formats::LightType::Directional;
  sunny.lights[0].angularDiameter = 0.01f;
  applyRig(sunny, writeRig(dir, R"({ "version": 1, "lights": [
      { "name": "lamp", "type": "point", "position": [0, 1, 0] } ] })",
                           "point.json"));
  EXPECT_EQ(sunny.lights[0].angularDiameter, 0.0f);
}

TEST(Rig, BadEnvironmentAmbientAndAngularDiameterAreRejectedNamingTheJsonPath) {
  TempDir dir;
  test::writeFile(dir / "sky.jpg", std::string("not a sky"));
  struct Case {
    const char* rig;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {R"({ "version": 1, "ambient": -0.5 })", {"ambient", "outside [0, inf)"}},
      {R"({ "version": 1, "ambient": "some" })", {"ambient", "expected a number"}},
      {R"({ "version": 1, "environment": [1, 1, 1] })", {"environment", "expected an object"}},
      {R"({ "version": 1, "environment": { "colour": [1, 1, 1] } })",
       {"environment.colour", "unknown key"}},
      {R"({ "version": 1, "environment": { "color": [1, -1, 1] } })",
       {"environment.color[1]", "outside"}},
      {R"({ "version": 1, "environment": { "color": [1, 1] } })",
       {"environment.color", "3 numbers"}},
      {R"({ "version": 1, "environment": { "intensity": -2 } })",
       {"environment.intensity", "outside"}},
      {R"({ "version": 1, "environment": { "image": "absent.hdr" } })",
       {"environment.image", "file not found", "absent.hdr"}},
      {R"({ "version": 1, "environment": { "image": "sky.jpg" } })",
       {"environment.image", "not an equirectangular .exr or .hdr"}},
      {R"({ "version": 1, "environment": { "image": "" } })", {"environment.image", "empty"}},
      {R"({ "version": 1, "environment": { "image": 3 } })",
       {"environment.image", "expected a string"}},
      {R"({ "version": 1, "lights": [ { "name": "lamp", "angularDiameter": 0.01 } ] })",
       {"lights[0].angularDiameter", "only a directional light", "point"}},
      {R"({ "version": 1, "lights": [ { "name": "s", "type": "spot", "position": [0, 1, 0],
            "direction": [0, -1, 0], "angularDiameter": 0.01 } ] })",
       {"lights[0].angularDiameter", "only a directional light", "spot"}},
      {R"({ "version": 1, "lights": [ { "name": "d", "type": "directional",
            "direction": [0, -1, 0], "angularDiameter": 1.5707963267948966 } ] })",
       {"lights[0].angularDiameter", "outside [0, 1.57079633)"}},
      {R"({ "version": 1, "lights": [ { "name": "d", "type": "directional",
            "direction": [0, -1, 0], "angularDiameter": -0.001 } ] })",
       {"lights[0].angularDiameter", "outside"}},
  };
  for (const Case& c : cases) {
    const std::string err = rigError(dir, c.rig);
    EXPECT_TRUE(containsAll(err, c.expect)) << c.rig << "\n-> " << err;
  }
}

TEST(Rig, BoundsUnitsNeedGeometry) {
  TempDir dir;
  Scene empty;
  const fs::path rig = writeRig(dir, R"({ "version": 1, "units": "bounds" })");
  try {
    applyRig(empty, rig);
    ADD_FAILURE() << "expected a BakeError";
  } catch (const BakeError& e) {
    EXPECT_TRUE(containsAll(e.what(), {"units", "no mesh instances"})) << e.what();
  }
}

TEST(Rig, MissingRigFileIsRejected) {
  TempDir dir;
  Scene scene = modelScene();
  EXPECT_THROW(applyRig(scene, dir / "absent.json"), BakeError);
}

}  // namespace
}  // namespace caustics::bake
