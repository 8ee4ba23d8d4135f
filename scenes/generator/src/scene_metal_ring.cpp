// metal_ring: a polished ring on a diffuse floor, lit by a low spot light from the side; its inner
// wall is a concave cylindrical mirror whose catacaustic (a nephroid for parallel light, tending
// to a cardioid as the source nears the rim) lands on the floor inside the ring.
#include <cmath>

#include "scene_catalog.h"

namespace caustics::scenes::detail {

namespace {

constexpr double kInnerRadius = 0.30;
constexpr double kOuterRadius = 0.32;
constexpr double kHeight = 0.10;
constexpr glm::dvec3 kSpotPosition{-2.4, 1.45, 0.0};
constexpr glm::dvec3 kSpotTarget{0.0, 0.0, 0.0};

}  // namespace

GeneratedScene buildMetalRing() {
  GltfBuilder b("metal_ring");
  const int floorMaterial = b.addMaterial(diffuse("floor", {0.8, 0.8, 0.8}));
  const int metalMaterial =
      b.addMaterial(polishedMetal("polished_steel", {0.95, 0.93, 0.88}, 0.02));

  const MeshData floor =
      makeGrid({-2.0, 0.0, 2.0}, {4.0, 0.0, 0.0}, {0.0, 0.0, -4.0}, 8, 8, glm::dvec2(4.0));
  b.addMeshNode("floor", b.addMesh("floor", floor, floorMaterial));
  // 512 segments: the mirror's facets are ~3.7 mm, far below the caustic's curvature scale. The
  // ring stands 1 mm above the floor so its underside is not coplanar with it.
  const MeshData ring = makeTube(kInnerRadius, kOuterRadius, kHeight, 512);
  b.addMeshNode("ring", b.addMesh("ring", ring, metalMaterial), {{0.0, 0.001, 0.0}});

  // Elevation 31 degrees at the ring's centre: low enough that the rays forming the cusp reflect
  // below the rim (README), high enough that the near wall shades only 0.16 m of the inside.
  // 45 cd over d^2 = 7.9 m^2 at incidence sin(31) = 0.52 gives E = 3.0 lux on the floor
  // (radiance 0.76 for albedo 0.8).
  b.addSpotLight("spot", kSpotPosition, kSpotTarget - kSpotPosition, {1.0, 1.0, 1.0}, 45.0, 0.15,
                 0.25);
  b.addCamera("main", {0.0, 1.6, 0.9}, {0.05, 0.0, 0.0}, 0.55, 0.05, 50.0);
  return finishScene("metal_ring", std::move(b));
}

}  // namespace caustics::scenes::detail
