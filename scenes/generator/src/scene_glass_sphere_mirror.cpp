// glass_sphere_mirror: glass_sphere's ball lens and light beside a flat vertical mirror, so the
// camera sees the focused caustic both directly and in the mirror (a mixed caustic, L S+ D S+ E).
// scenes/README.md gives where the focus and its mirror image land.
#include "scene_catalog.h"

namespace caustics::scenes::detail {

namespace {

constexpr double kRadius = 0.25;
constexpr glm::dvec3 kCentre{0.0, 0.5, 0.0};
constexpr glm::dvec3 kLight{0.25, 2.0, 0.0};
constexpr double kFloorHalf = 2.0;
constexpr double kMirrorZ = -0.8;  // the mirror plane z = -0.8, facing +z

}  // namespace

GeneratedScene buildGlassSphereMirror() {
  GltfBuilder b("glass_sphere_mirror");
  const int floorMaterial = b.addMaterial(diffuse("floor", {0.8, 0.8, 0.8}));
  const int glassMaterial = b.addMaterial(clearGlass("glass", 2.0 * kRadius));
  const int mirrorMaterial = b.addMaterial(polishedMetal("mirror", {0.9, 0.9, 0.9}, 0.0));

  const MeshData floor =
      makeGrid({-kFloorHalf, 0.0, kFloorHalf}, {2.0 * kFloorHalf, 0.0, 0.0},
               {0.0, 0.0, -2.0 * kFloorHalf}, 8, 8, glm::dvec2(2.0 * kFloorHalf));
  b.addMeshNode("floor", b.addMesh("floor", floor, floorMaterial));
  b.addMeshNode("glass_sphere",
                b.addMesh("glass_sphere", makeUvSphere(kRadius, 128, 64), glassMaterial),
                {kCentre});
  // 2.4 x 1.2 m, standing 1 mm above the floor (no coincident edges).
  const MeshData mirror = makeGrid({-1.2, 0.001, kMirrorZ}, {2.4, 0.0, 0.0}, {0.0, 1.2, 0.0}, 4, 2);
  b.addMeshNode("mirror", b.addMesh("mirror", mirror, mirrorMaterial));

  b.addPointLight("key", kLight, {1.0, 1.0, 1.0}, 10.0);
  b.addCamera("main", {0.9, 1.0, 1.6}, {-0.1, 0.25, -0.4}, 0.8, 0.05, 50.0);
  return finishScene("glass_sphere_mirror", std::move(b));
}

}  // namespace caustics::scenes::detail
