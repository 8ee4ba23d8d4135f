// pool: a tiled basin filled with a closed, wave-displaced water volume under a directional sun;
// the waves focus sunlight into a caustic network on the pool floor.
#include "caustics/scenes/water.h"
#include "scene_catalog.h"

namespace caustics::scenes::detail {

namespace {

// Basin interior x in [-1.5, 1.5], z in [-1, 1], floor at y = -1, deck at y = 0.
constexpr double kHalfX = 1.5;
constexpr double kHalfZ = 1.0;
constexpr double kFloorY = -1.0;
// The water volume reaches 3 cm past the basin's walls and floor, so the walls and floor lie
// inside the water (a water/tile interface, not water/air/tile with a coincident face).
constexpr double kWaterOverlap = 0.03;
constexpr double kWaterLevel = -0.12;

MeshData deckRect(double x0, double x1, double z0, double z1) {
  return makeGrid({x0, 0.0, z1}, {x1 - x0, 0.0, 0.0}, {0.0, 0.0, -(z1 - z0)}, 2, 2,
                  glm::dvec2(x1 - x0, z1 - z0));
}

WaterVolumeParams poolWaterParams() {
  WaterVolumeParams w;
  w.xMin = -kHalfX - kWaterOverlap;
  w.xMax = kHalfX + kWaterOverlap;
  w.zMin = -kHalfZ - kWaterOverlap;
  w.zMax = kHalfZ + kWaterOverlap;
  w.bottomY = kFloorY - kWaterOverlap;
  w.meanY = kWaterLevel;
  // ~1.6 cm square cells: >= 14 cells per wavelength of the shortest wave.
  w.cellsX = 192;
  w.cellsZ = 128;
  // The strongest crests (largest principal curvature of the sum, ~7.1 1/m) focus refracted sun
  // light n / ((n - 1) kappa) = 0.57 m down; weaker ones deeper, so crests focusing at the floor
  // (0.88 m) are common and the network is sharp there (README). Slopes stay under 22 degrees.
  w.waves = {
      {0.012, 0.55, 0.35, 0.3},
      {0.010, 0.37, 1.31, 1.7},
      {0.008, 0.23, -0.70, 4.1},
      {0.004, 0.90, 2.27, 2.2},
  };
  return w;
}

}  // namespace

GeneratedScene buildPool() {
  GltfBuilder b("pool");
  const int tiles = b.addMaterial(diffuse("pool_tiles", {0.55, 0.75, 0.80}));
  const int deck = b.addMaterial(diffuse("deck", {0.75, 0.72, 0.65}));
  Material water;
  water.name = "water";
  water.metallic = 0.0;
  water.roughness = 0.0;
  water.transmission = 1.0;
  water.ior = 1.33;
  // Beer-Lambert: after 3 m the light keeps (0.80, 0.95, 0.92): a slight blue-green tint.
  water.volume = Material::Volume{-kFloorY, glm::dvec3(0.80, 0.95, 0.92), 3.0};
  water.specular = Material::Specular{};
  const int waterMaterial = b.addMaterial(water);

  const double depth = -kFloorY;
  MeshData basin = makeGrid({-kHalfX, kFloorY, kHalfZ}, {2.0 * kHalfX, 0.0, 0.0},
                            {0.0, 0.0, -2.0 * kHalfZ}, 12, 8, {6.0, 4.0});
  basin.append(makeGrid({-kHalfX, kFloorY, -kHalfZ}, {2.0 * kHalfX, 0.0, 0.0}, {0.0, depth, 0.0},
                        12, 4, {6.0, 2.0}));  // z = -1, facing +z
  basin.append(makeGrid({kHalfX, kFloorY, kHalfZ}, {-2.0 * kHalfX, 0.0, 0.0}, {0.0, depth, 0.0}, 12,
                        4, {6.0, 2.0}));  // z = +1, facing -z
  basin.append(makeGrid({-kHalfX, kFloorY, kHalfZ}, {0.0, 0.0, -2.0 * kHalfZ}, {0.0, depth, 0.0}, 8,
                        4, {4.0, 2.0}));  // x = -1.5, facing +x
  basin.append(makeGrid({kHalfX, kFloorY, -kHalfZ}, {0.0, 0.0, 2.0 * kHalfZ}, {0.0, depth, 0.0}, 8,
                        4, {4.0, 2.0}));  // x = +1.5, facing -x
  b.addMeshNode("basin", b.addMesh("basin", basin, tiles));

  MeshData deckMesh = deckRect(-3.5, 3.5, kHalfZ, 3.0);
  deckMesh.append(deckRect(-3.5, 3.5, -3.0, -kHalfZ));
  deckMesh.append(deckRect(-3.5, -kHalfX, -kHalfZ, kHalfZ));
  deckMesh.append(deckRect(kHalfX, 3.5, -kHalfZ, kHalfZ));
  b.addMeshNode("deck", b.addMesh("deck", deckMesh, deck));

  b.addMeshNode("water", b.addMesh("water", makeWaterVolume(poolWaterParams()), waterMaterial));

  // 3 lux at incidence cos = 0.94: deck radiance 0.75 * 3 * 0.94 / pi = 0.67.
  b.addDirectionalLight("sun", {0.3, -1.0, 0.2}, {1.0, 0.98, 0.95}, 3.0, kSunAngularDiameter);
  // Open to the sky: the sky's light is the scene's own, stated here (no constant in the
  // shaders): a clear blue sky of radiance 0.2 (about a sixth of the 3 lux sun on the ground).
  b.setEnvironment(kSkyColor, kSkyRadiance);
  b.addCamera("main", {3.4, 2.6, 3.0}, {0.0, -0.7, 0.0}, 0.75, 0.05, 50.0);
  b.addCamera("top", {0.0, 4.0, 0.0}, {0.0, -1.0, 0.0}, 0.6, 0.05, 50.0, {0.0, 0.0, -1.0});
  return finishScene("pool", std::move(b));
}

}  // namespace caustics::scenes::detail
