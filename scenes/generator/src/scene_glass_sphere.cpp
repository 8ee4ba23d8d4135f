// glass_sphere: a ball lens over a diffuse floor, lit by one point light. scenes/README.md derives
// where the focused caustic lands (paraxial ball-lens imaging).
#include "scene_catalog.h"

#include <cmath>
#include <numbers>

namespace caustics::scenes::detail {

namespace {

constexpr double kRadius = 0.25;
constexpr glm::dvec3 kCentre{0.0, 0.5, 0.0};
constexpr glm::dvec3 kLight{0.25, 2.0, 0.0};
constexpr double kFloorHalf = 2.0;

}  // namespace

GeneratedScene buildGlassSphere(const GeneratorOptions& options) {
  GltfBuilder b("glass_sphere");
  const int floorMaterial = b.addMaterial(diffuse("floor", {0.8, 0.8, 0.8}));
  const int glassMaterial = b.addMaterial(clearGlass("glass", 2.0 * kRadius));

  const MeshData floor =
      makeGrid({-kFloorHalf, 0.0, kFloorHalf}, {2.0 * kFloorHalf, 0.0, 0.0},
               {0.0, 0.0, -2.0 * kFloorHalf}, 8, 8, glm::dvec2(2.0 * kFloorHalf));
  b.addMeshNode("floor", b.addMesh("floor", floor, floorMaterial));
  b.addMeshNode("glass_sphere",
                b.addMesh("glass_sphere", makeUvSphere(kRadius, 128, 64), glassMaterial),
                {kCentre});

  // 10 cd at 2 m: E = 2.5 lux on the floor below, a white floor's radiance 0.8 * 2.5 / pi = 0.64.
  constexpr double kIntensity = 10.0;
  if (options.glassSphereAreaLight > 0.0) {
    // The variant: an emissive disc at the light's place facing the sphere, radiance
    // I / A (A the 48-gon's area) so that its on-axis intensity L A equals the point light's.
    const double r = options.glassSphereAreaLight;
    Material lamp = diffuse("lamp", {0.0, 0.0, 0.0});
    lamp.emissive = {1.0, 1.0, 1.0};
    constexpr int kSegments = 48;
    const double area = 0.5 * kSegments * r * r * std::sin(2.0 * std::numbers::pi / kSegments);
    lamp.emissiveStrength = kIntensity / area;
    const int lampMaterial = b.addMaterial(lamp);
    b.addMeshNode("lamp", b.addMesh("lamp", makeDisc(r, kSegments), lampMaterial),
                  {kLight, lookRotation(kCentre - kLight, {1.0, 0.0, 0.0})});
  } else {
    b.addPointLight("key", kLight, {1.0, 1.0, 1.0}, kIntensity);
  }
  b.addCamera("main", {1.5, 1.1, 1.5}, {0.0, 0.3, 0.0}, 0.7, 0.05, 50.0);
  return finishScene("glass_sphere", std::move(b));
}

}  // namespace caustics::scenes::detail
