// cornell_box: a 1 m Cornell-style box (red left wall, green right wall, white floor, ceiling and
// back, open front) with a glass sphere and a mirror cube, lit by a point light under the ceiling.
#include <numbers>

#include <glm/gtc/quaternion.hpp>

#include "scene_catalog.h"

namespace caustics::scenes::detail {

namespace {

constexpr double kSphereRadius = 0.18;
constexpr double kCubeHalf = 0.14;
// Objects float 1 mm above the floor so no face is coplanar with it.
constexpr double kClearance = 0.001;

// A wall: origin + s * u + t * v, facing cross(u, v) (into the box).
MeshData wall(const glm::dvec3& origin, const glm::dvec3& u, const glm::dvec3& v) {
  return makeGrid(origin, u, v, 4, 4);
}

}  // namespace

GeneratedScene buildCornellBox() {
  GltfBuilder b("cornell_box");
  // The classic box's reflectances.
  const int white = b.addMaterial(diffuse("white", {0.73, 0.73, 0.73}));
  const int red = b.addMaterial(diffuse("red", {0.63, 0.065, 0.05}));
  const int green = b.addMaterial(diffuse("green", {0.14, 0.45, 0.091}));
  const int glass = b.addMaterial(clearGlass("glass", 2.0 * kSphereRadius));
  const int mirror = b.addMaterial(polishedMetal("mirror", {0.95, 0.95, 0.95}, 0.0));

  // Interior x in [-0.5, 0.5], y in [0, 1], z in [-0.5, 0.5]; the front (z = +0.5) is open.
  MeshData whiteWalls = wall({-0.5, 0.0, 0.5}, {1.0, 0.0, 0.0}, {0.0, 0.0, -1.0});  // floor
  whiteWalls.append(wall({-0.5, 1.0, -0.5}, {1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}));     // ceiling
  whiteWalls.append(wall({-0.5, 0.0, -0.5}, {1.0, 0.0, 0.0}, {0.0, 1.0, 0.0}));     // back
  b.addMeshNode("white_walls", b.addMesh("white_walls", whiteWalls, white));
  b.addMeshNode(
      "red_wall",
      b.addMesh("red_wall", wall({-0.5, 0.0, 0.5}, {0.0, 0.0, -1.0}, {0.0, 1.0, 0.0}), red));
  b.addMeshNode(
      "green_wall",
      b.addMesh("green_wall", wall({0.5, 0.0, -0.5}, {0.0, 0.0, 1.0}, {0.0, 1.0, 0.0}), green));

  b.addMeshNode("glass_sphere",
                b.addMesh("glass_sphere", makeUvSphere(kSphereRadius, 96, 48), glass),
                {{-0.2, kSphereRadius + kClearance, -0.1}});
  const double yaw = 25.0 * std::numbers::pi / 180.0;
  b.addMeshNode(
      "mirror_cube", b.addMesh("mirror_cube", makeBox(glm::dvec3(kCubeHalf)), mirror),
      {{0.2, kCubeHalf + kClearance, 0.05}, glm::angleAxis(yaw, glm::dvec3(0.0, 1.0, 0.0))});

  // 2 cd at 0.9 m: E = 2.5 lux at the floor's centre, radiance 0.73 * 2.5 / pi = 0.57.
  b.addPointLight("ceiling_light", {0.0, 0.9, 0.0}, {1.0, 1.0, 1.0}, 2.0);
  b.addCamera("main", {0.0, 0.5, 1.95}, {0.0, 0.5, 0.0}, 0.7, 0.05, 20.0);
  return finishScene("cornell_box", std::move(b));
}

}  // namespace caustics::scenes::detail
