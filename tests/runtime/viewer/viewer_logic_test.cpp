// The viewer's logic without a window or GPU: camera controller (orbit/fly/zoom invariants),
// the light drag in the view plane, rig overrides for moved lights, package staleness.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "camera_controller.h"
#include "caustics/passes/renderer.h"
#include "caustics/formats/package_io.h"
#include "scene_source.h"

namespace fs = std::filesystem;
using caustics::viewer::BoundsFrame;
using caustics::viewer::CameraController;

namespace {

void expectNear(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol) << "x";
  EXPECT_NEAR(a.y, b.y, tol) << "y";
  EXPECT_NEAR(a.z, b.z, tol) << "z";
}

TEST(CameraController, LookAtRoundTrip) {
  CameraController c;
  const glm::vec3 eye(1.5f, 1.1f, 1.5f), target(0.0f, 0.4f, 0.0f);
  c.setLookAt(eye, target);
  expectNear(c.eye(), eye, 1e-5f);
  expectNear(c.target(), target, 1e-5f);
  EXPECT_NEAR(c.distance(), glm::length(target - eye), 1e-5f);
  // The camera -> world transform looks down -z at the target, +y roughly up, orthonormal.
  const glm::mat4 m = c.cameraToWorld();
  expectNear(glm::vec3(m[3]), eye, 1e-5f);
  expectNear(-glm::vec3(m[2]), glm::normalize(target - eye), 1e-5f);
  EXPECT_NEAR(glm::dot(glm::vec3(m[0]), glm::vec3(m[1])), 0.0f, 1e-5f);
  EXPECT_GT(m[1][1], 0.0f);
}

// The starting camera is the given transform bit for bit (the viewer renders caustics-render's
// camera exactly) until the first move, after which it is rebuilt from yaw and pitch.
TEST(CameraController, SetCameraToWorldIsExactUntilTheFirstMove) {
  CameraController c;
  const glm::mat4 m = caustics::passes::lookAtCameraToWorld({0.3f, 1.7f, 2.9f}, {0.1f, 0.2f, 0.0f});
  c.setCameraToWorld(m, 3.0f);
  const glm::mat4 got = c.cameraToWorld();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      EXPECT_EQ(got[i][j], m[i][j]) << i << "," << j;
  c.orbit(10.0f, 0.0f);
  const glm::mat4 moved = c.cameraToWorld();
  EXPECT_GT(glm::length(glm::vec3(moved[3]) - glm::vec3(m[3])), 1e-3f) << "the orbit moved the eye";
}

TEST(CameraController, OrbitKeepsTargetAndDistance) {
  CameraController c;
  c.setLookAt({0.0f, 1.0f, 3.0f}, {0.0f, 0.5f, 0.0f});
  const glm::vec3 eye0 = c.eye();
  const float d0 = c.distance();
  c.orbit(137.0f, -41.0f);
  expectNear(c.target(), {0.0f, 0.5f, 0.0f}, 1e-6f);
  EXPECT_NEAR(glm::length(c.eye() - c.target()), d0, 1e-4f);
  EXPECT_GT(glm::length(c.eye() - eye0), 0.1f) << "orbit did not move the eye";
  // A full turn in yaw (2 pi / radiansPerPixel pixels) comes back; pitch undone exactly.
  c.orbit(-137.0f, 41.0f);
  const float fullTurn = 2.0f * float(M_PI) / CameraController::kRadiansPerPixel;
  c.orbit(fullTurn, 0.0f);
  expectNear(c.eye(), eye0, 1e-3f);
}

TEST(CameraController, PitchClampedNeverFlips) {
  CameraController c;
  c.setLookAt({0.0f, 0.0f, 2.0f}, {0.0f, 0.0f, 0.0f});
  c.orbit(0.0f, -1e6f);  // far past the pole
  EXPECT_LE(std::abs(c.pitch()), CameraController::kMaxPitch + 1e-6f);
  EXPECT_GT(c.up().y, 0.0f) << "camera up flipped over the pole";
  c.look(0.0f, 1e6f);
  EXPECT_LE(std::abs(c.pitch()), CameraController::kMaxPitch + 1e-6f);
}

TEST(CameraController, LookKeepsEyeAndMoveTranslates) {
  CameraController c;
  c.setLookAt({1.0f, 2.0f, 3.0f}, {0.0f, 0.0f, 0.0f});
  const glm::vec3 eye0 = c.eye();
  c.look(55.0f, 20.0f);
  expectNear(c.eye(), eye0, 1e-4f);
  const glm::vec3 fwd = c.forward();
  c.move(1.0f, 0.0f, 0.0f, 0.5f);  // W for 0.5 units
  expectNear(c.eye(), eye0 + 0.5f * fwd, 1e-4f);
  c.move(0.0f, 0.0f, 1.0f, 0.25f);  // E: world up
  expectNear(c.eye(), eye0 + 0.5f * fwd + glm::vec3(0.0f, 0.25f, 0.0f), 1e-4f);
}

TEST(CameraController, ZoomScalesDistanceWithFloor) {
  CameraController c;
  c.setLookAt({0.0f, 0.0f, 10.0f}, {0.0f, 0.0f, 0.0f});
  c.zoom(1.0f);
  EXPECT_NEAR(c.distance(), 9.0f, 1e-4f);
  c.zoom(-2.0f);
  EXPECT_NEAR(c.distance(), 9.0f / 0.81f, 1e-3f);
  c.zoom(1000.0f, 0.5f);
  EXPECT_FLOAT_EQ(c.distance(), 0.5f);
  expectNear(c.target(), {0.0f, 0.0f, 0.0f}, 1e-6f);
}

TEST(DragInViewPlane, PixelsMatchPinholeProjection) {
  CameraController c;
  c.setLookAt({0.0f, 0.0f, 4.0f}, {0.0f, 0.0f, 0.0f});  // looking down -z, right = +x, up = +y
  const float tanHalf = std::tan(0.35f), height = 240.0f;
  // 24 pixels right and 12 up at depth 4: 2 * 4 * tan / 240 world units per pixel.
  const glm::vec3 q =
      caustics::viewer::dragInViewPlane({0, 0, 0}, c, 24.0f, -12.0f, tanHalf, height);
  const float perPixel = 2.0f * 4.0f * tanHalf / height;
  expectNear(q, {24.0f * perPixel, 12.0f * perPixel, 0.0f}, 1e-5f);
  // The point stays at its depth (in the view plane).
  EXPECT_NEAR(glm::dot(q - c.eye(), c.forward()), 4.0f, 1e-5f);
}

TEST(RigOverride, WorldUnitsAddAndReplace) {
  const nlohmann::json base = {
      {"version", 1}, {"lights", {{{"name", "key"}, {"type", "point"}, {"position", {0, 1, 0}}}}}};
  const auto rig = caustics::viewer::rigWithMovedLights(
      base, {{"key", {1.0f, 2.0f, 3.0f}}, {"fill", {-1.0f, 0.5f, 0.0f}}}, BoundsFrame{});
  ASSERT_EQ(rig["lights"].size(), 2u);
  EXPECT_EQ(rig["lights"][0]["name"], "key");
  EXPECT_EQ(rig["lights"][0]["type"], "point") << "other keys of the entry must stay";
  EXPECT_EQ(rig["lights"][0]["position"], nlohmann::json({1.0, 2.0, 3.0}));
  EXPECT_EQ(rig["lights"][1]["name"], "fill");
  EXPECT_EQ(rig["lights"][1]["position"], nlohmann::json({-1.0, 0.5, 0.0}));
  EXPECT_EQ(rig["lights"][1].size(), 2u) << "an override gives only name and position";
  // No base rig: a minimal valid one.
  const auto fresh = caustics::viewer::rigWithMovedLights(nullptr, {{"key", {0, 3, 0}}}, {});
  EXPECT_EQ(fresh["version"], 1);
  EXPECT_EQ(fresh["lights"].size(), 1u);
}

TEST(RigOverride, BoundsUnitsConvertWorldPositions) {
  const nlohmann::json base = {{"version", 1}, {"units", "bounds"}};
  BoundsFrame f;
  f.center = {1.0, 0.0, -2.0};
  f.radius = 4.0;
  const auto rig = caustics::viewer::rigWithMovedLights(base, {{"key", {5.0f, 2.0f, -2.0f}}}, f);
  // p = (world - center) / radius, so that the importer's center + p * radius gives it back.
  const auto& p = rig["lights"][0]["position"];
  EXPECT_DOUBLE_EQ(p[0].get<double>(), 1.0);
  EXPECT_DOUBLE_EQ(p[1].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(p[2].get<double>(), 0.0);
}

TEST(RigOverride, NamelessLightRefused) {
  EXPECT_THROW(caustics::viewer::rigWithMovedLights(nullptr, {{"", {0, 0, 0}}}, {}),
               std::invalid_argument);
}

TEST(PackageSource, StalenessAndRecordedRig) {
  const fs::path dir = fs::temp_directory_path() / ("viewer_logic_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path gltf = dir / "scene.gltf";
  const fs::path rig = dir / "scene.rig.json";
  std::ofstream(gltf) << "{}";
  std::ofstream(rig) << "{\"version\": 1}";
  caustics::formats::Package p;
  p.source.files.push_back(caustics::formats::describeSourceFile(dir, "scene.gltf"));
  p.source.files.push_back(caustics::formats::describeSourceFile(dir, "scene.rig.json"));
  p.source.combinedHash = caustics::formats::combinedSourceHash(p.source.files);
  EXPECT_EQ(caustics::viewer::packageStaleness(p, gltf), "");
  EXPECT_EQ(caustics::viewer::recordedRig(p, gltf), dir / "scene.rig.json");
  // Another glTF name: stale, naming the recorded one.
  EXPECT_NE(caustics::viewer::packageStaleness(p, dir / "other.gltf").find("scene.gltf"),
            std::string::npos);
  // A modified glTF: stale, naming the file.
  std::ofstream(gltf) << "{ }";
  const std::string why = caustics::viewer::packageStaleness(p, gltf);
  EXPECT_NE(why.find("scene.gltf"), std::string::npos) << why;
  p.source.files.pop_back();
  EXPECT_EQ(caustics::viewer::recordedRig(p, gltf), fs::path());
  fs::remove_all(dir);
}

}  // namespace
