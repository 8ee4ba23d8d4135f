// atrium: a Sponza-like courtyard. Two storeys of round-arched colonnades on the long sides, a
// gallery floor and roof over the aisles, solid end walls, an open roof over the court, and glass
// and metal objects on the court floor. A closed side room behind the east end wall holds the one
// light that sees no specular surface (the baker must cull it). Tessellation scales so the scene
// has at least GeneratorOptions::atriumTriangles triangles.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "caustics/scenes/arcade.h"
#include "scene_catalog.h"

namespace caustics::scenes::detail {

namespace {

// Plan (metres): columns at x = -7, -5, ..., 7 on the lines z = +-2.5; end walls' inner faces at
// x = +-8; aisle walls' inner faces at z = +-4.5. The court (|z| < 2.25) is open to the sky.
constexpr int kColumnsPerRow = 8;
constexpr double kFirstColumnX = -7.0;
constexpr double kColumnPitch = 2.0;
constexpr double kColonnadeZ = 2.5;
constexpr double kEndWallX = 8.0;
constexpr double kAisleWallZ = 4.5;
constexpr double kWallThickness = 0.3;
constexpr double kWallHeight = 8.0;
constexpr double kBandDepth = 0.5;
constexpr double kBandHeight = 1.0;  // = half the pitch: the bay outline's corners sit at 45 deg
constexpr double kArchRadius = 0.7;
// Ground storey: columns 3.0 m, band 3.0..4.0, gallery slab 4.0..4.2.
constexpr double kGroundColumnHeight = 3.0;
constexpr double kGallerySlabTop = 4.2;
constexpr double kSlabThickness = 0.2;
// Upper storey: columns 2.4 m from the gallery floor, band 6.6..7.6, roof slab 7.6..7.8.
constexpr double kUpperColumnHeight = 2.4;
constexpr double kUpperScale = 0.8;  // upper columns are slimmer
constexpr double kParapetHeight = 0.9;
constexpr double kParapetThickness = 0.16;
// Objects float 1 mm above the floor so no face is coplanar with it.
constexpr double kClearance = 0.001;
// The closed side room beyond the east end wall: its 0.1 m shell backs onto the wall's outer face.
constexpr glm::dvec3 kRoomCentre{9.9, 1.5, 0.0};
constexpr glm::dvec3 kRoomHalf{1.5, 1.5, 2.0};
constexpr double kRoomShell = 0.1;

struct Detail {
  int columnSegments;
  int mouldingSteps;
  int shaftSteps;
  int capitalSteps;
  int arcSegments;
  int sphereSegments;
  int ringSegments;
};

int scaled(double base, double s, int minimum) {
  return std::max(minimum, static_cast<int>(std::lround(base * s)));
}

// Every count is non-decreasing in s, so the scene's triangle count is too (bisection relies on
// it). s = 0.75 is the coarsest level: 24 segments around a column.
constexpr double kMinDetail = 0.75;
Detail detailFor(double s) {
  Detail d{};
  d.columnSegments = scaled(32.0, s, 24);
  d.mouldingSteps = scaled(4.0, s, 3);
  d.shaftSteps = scaled(10.0, s, 4);
  d.capitalSteps = scaled(6.0, s, 3);
  d.arcSegments = 4 * scaled(12.0, s, 2);
  d.sphereSegments = scaled(96.0, s, 48);
  d.ringSegments = scaled(256.0, s, 64);
  return d;
}

// A Tuscan-like column of the given height, radii scaled by k: a round plinth and torus at the
// foot, a shaft with entasis (tapering by 15% with a slight swell), an echinus flaring to a round
// abacus. Creases separate the mouldings; the shaft and curves are smooth.
std::vector<ProfilePoint> columnProfile(double height, double k, const Detail& d) {
  std::vector<ProfilePoint> p;
  auto add = [&](double r, double y, bool crease) { p.push_back({r, y, crease, std::nullopt}); };
  const double plinthR = 0.36 * k;
  const double plinthH = 0.12 * k;
  add(0.0, 0.0, true);
  add(plinthR, 0.0, true);
  add(plinthR, plinthH, true);
  // Torus: a quarter circle of radius 0.06k around (0.30k, plinthH).
  const double torusR = 0.06 * k;
  for (int i = 1; i <= d.mouldingSteps; ++i) {
    const double a = 0.5 * std::numbers::pi * i / d.mouldingSteps;
    const bool last = i == d.mouldingSteps;
    add(last ? 0.30 * k : 0.30 * k + torusR * std::cos(a),
        last ? plinthH + torusR : plinthH + torusR * std::sin(a), last);
  }
  const double shaftBottom = plinthH + torusR;
  const double shaftTop = height - 0.40 * k;
  const double shaftR0 = 0.27 * k;
  const double shaftR1 = 0.85 * shaftR0;
  const double entasis = 0.012 * k;
  for (int i = 0; i <= d.shaftSteps; ++i) {
    const double t = static_cast<double>(i) / d.shaftSteps;
    const double r = shaftR0 + (shaftR1 - shaftR0) * t + entasis * std::sin(std::numbers::pi * t);
    add(r, lerpIndex(shaftBottom, shaftTop, i, d.shaftSteps), i == 0 || i == d.shaftSteps);
  }
  // Echinus: from the shaft's top radius out to 0.36k over 0.26k of height, a quarter ellipse.
  const double abacusBottom = height - 0.14 * k;
  const double echinusR = 0.36 * k;
  for (int i = 1; i <= d.capitalSteps; ++i) {
    const double a = 0.5 * std::numbers::pi * i / d.capitalSteps;
    const bool last = i == d.capitalSteps;
    add(last ? echinusR : shaftR1 + (echinusR - shaftR1) * (1.0 - std::cos(a)),
        last ? abacusBottom : shaftTop + (abacusBottom - shaftTop) * std::sin(a), last);
  }
  const double abacusR = 0.40 * k;
  add(abacusR, abacusBottom, true);
  add(abacusR, height, true);
  add(0.0, height, true);
  return p;
}

ArcadeBandParams bandParams(double springY, const Detail& d) {
  ArcadeBandParams a;
  a.xBegin = -kEndWallX;
  a.xEnd = kEndWallX;
  for (int i = 0; i < kColumnsPerRow; ++i)
    a.columnX.push_back(kFirstColumnX + kColumnPitch * i);
  a.archRadius = kArchRadius;
  a.springY = springY;
  a.topY = springY + kBandHeight;
  a.zCenter = 0.0;
  a.depth = kBandDepth;
  a.arcSegments = d.arcSegments;
  return a;
}

// The instanced architectural parts (one copy each, in local coordinates).
struct Parts {
  MeshData groundColumn;
  MeshData upperColumn;
  MeshData groundBand;
  MeshData upperBand;
};

Parts buildParts(const Detail& d) {
  Parts parts;
  parts.groundColumn =
      makeLathe(columnProfile(kGroundColumnHeight, 1.0, d), d.columnSegments, false);
  parts.upperColumn =
      makeLathe(columnProfile(kUpperColumnHeight, kUpperScale, d), d.columnSegments, false);
  parts.groundBand = makeArcadeBand(bandParams(kGroundColumnHeight, d));
  parts.upperBand = makeArcadeBand(bandParams(kGallerySlabTop + kUpperColumnHeight, d));
  return parts;
}

glm::dmat4 translation(const glm::dvec3& t) {
  return glm::translate(glm::dmat4(1.0), t);
}

MeshData box(const glm::dvec3& lo, const glm::dvec3& hi) {
  MeshData local = makeBox(0.5 * (hi - lo));
  MeshData placed;
  placed.append(local, translation(0.5 * (lo + hi)));
  return placed;
}

// Slabs and parapets of one side (sign = +1: the z > 0 side): detail-independent boxes.
MeshData sideBoxes(double sign) {
  MeshData m;
  auto zRange = [&](double a, double b, glm::dvec3 lo, glm::dvec3 hi) {
    lo.z = sign > 0 ? a : -b;
    hi.z = sign > 0 ? b : -a;
    m.append(box(lo, hi));
  };
  const double bandFront = kColonnadeZ - 0.5 * kBandDepth;
  const double gallery = kGroundColumnHeight + kBandHeight;
  zRange(bandFront, kAisleWallZ, {-kEndWallX, gallery, 0.0},
         {kEndWallX, gallery + kSlabThickness, 0.0});
  const double roof = kGallerySlabTop + kUpperColumnHeight + kBandHeight;
  zRange(bandFront, kAisleWallZ, {-kEndWallX, roof, 0.0}, {kEndWallX, roof + kSlabThickness, 0.0});
  // Parapets between the upper columns, clear of their plinths.
  const double clear = 0.36 * kUpperScale + 0.03;
  for (int i = 0; i + 1 < kColumnsPerRow; ++i) {
    const double x0 = kFirstColumnX + kColumnPitch * i + clear;
    const double x1 = kFirstColumnX + kColumnPitch * (i + 1) - clear;
    zRange(kColonnadeZ - 0.5 * kParapetThickness, kColonnadeZ + 0.5 * kParapetThickness,
           {x0, kGallerySlabTop, 0.0}, {x1, kGallerySlabTop + kParapetHeight, 0.0});
  }
  return m;
}

// One colonnade side: columns and bands of both storeys plus the side's slabs and parapets.
MeshData colonnade(const Parts& parts, double sign) {
  MeshData m;
  const double z = sign * kColonnadeZ;
  for (int i = 0; i < kColumnsPerRow; ++i) {
    const double x = kFirstColumnX + kColumnPitch * i;
    m.append(parts.groundColumn, translation({x, 0.0, z}));
    m.append(parts.upperColumn, translation({x, kGallerySlabTop, z}));
  }
  m.append(parts.groundBand, translation({0.0, 0.0, z}));
  m.append(parts.upperBand, translation({0.0, 0.0, z}));
  m.append(sideBoxes(sign));
  return m;
}

size_t colonnadeTriangles(const Parts& parts) {
  return kColumnsPerRow * (parts.groundColumn.triangleCount() + parts.upperColumn.triangleCount()) +
         parts.groundBand.triangleCount() + parts.upperBand.triangleCount() +
         sideBoxes(1.0).triangleCount();
}

MeshData walls() {
  MeshData m;
  const double t = kWallThickness;
  for (const double s : {-1.0, 1.0}) {
    const double z0 = s > 0 ? kAisleWallZ : -kAisleWallZ - t;
    m.append(box({-kEndWallX - t, 0.0, z0}, {kEndWallX + t, kWallHeight, z0 + t}));
    const double x0 = s > 0 ? kEndWallX : -kEndWallX - t;
    m.append(box({x0, 0.0, -kAisleWallZ}, {x0 + t, kWallHeight, kAisleWallZ}));
  }
  return m;
}

// A room with real walls: the inner surface faces in, a 0.1 m shell's outer surface faces out.
MeshData sideRoom() {
  MeshData m;
  m.append(makeInvertedBox(kRoomHalf), translation(kRoomCentre));
  m.append(makeBox(kRoomHalf + glm::dvec3(kRoomShell)), translation(kRoomCentre));
  const double crate = 0.3;
  m.append(makeBox(glm::dvec3(crate)),
           translation({kRoomCentre.x + 0.7, kRoomCentre.y - kRoomHalf.y + crate + kClearance,
                        kRoomCentre.z + 1.0}));
  return m;
}

struct GlassSphereSpec {
  const char* name;
  double radius;
  glm::dvec3 base;  // floor contact point
};
constexpr std::array<GlassSphereSpec, 3> kGlassSpheres = {{
    {"glass_sphere_large", 0.45, {-3.2, 0.0, -0.7}},
    {"glass_sphere_medium", 0.30, {-1.8, 0.0, 0.9}},
    {"glass_sphere_small", 0.18, {-0.6, 0.0, -0.2}},
}};
constexpr glm::dvec3 kBlockHalf{0.45, 0.25, 0.25};
constexpr glm::dvec3 kBlockBase{0.9, 0.0, 0.8};
constexpr double kChromeRadius = 0.5;
constexpr glm::dvec3 kChromeBase{2.6, 0.0, -0.9};
constexpr double kRingInner = 0.40;
constexpr double kRingOuter = 0.43;
// Tall enough that the reflected rays of a high source (the sun, ~62 deg; the spot, ~64 deg)
// reach their envelope before the floor: the cusp needs a wall height >= R tan(elevation) / 2.
constexpr double kRingHeight = 0.45;
constexpr glm::dvec3 kRingBase{4.4, 0.0, 0.6};

size_t uvSphereTriangles(int segments) {
  // Two pole fans of `segments` triangles and rings - 2 quad bands (rings = segments / 2).
  const size_t rings = static_cast<size_t>(segments / 2);
  return static_cast<size_t>(segments) * (2 * rings - 2);
}

size_t tubeTriangles(int segments) {
  return 8 * static_cast<size_t>(segments);
}

size_t fixedTriangles() {
  // Floor (32 x 18 grid), walls, the side room, the glass block.
  return 2 * 32 * 18 + walls().triangleCount() + sideRoom().triangleCount() + 12;
}

size_t countTriangles(double s) {
  const Detail d = detailFor(s);
  const Parts parts = buildParts(d);
  size_t n = fixedTriangles() + 2 * colonnadeTriangles(parts);
  n += (kGlassSpheres.size() + 1) * uvSphereTriangles(d.sphereSegments);  // + the chrome sphere
  n += tubeTriangles(d.ringSegments);
  return n;
}

// The smallest detail (to bisection precision) whose scene has >= target triangles.
double detailForTriangles(uint64_t target) {
  if (countTriangles(kMinDetail) >= target) return kMinDetail;
  double lo = kMinDetail;
  double hi = 1.0;
  while (countTriangles(hi) < target) {
    lo = hi;
    hi *= 2.0;
    if (hi > 64.0) {
      throw SceneError("--atrium-triangles " + std::to_string(target) + " is unreachable");
    }
  }
  for (int i = 0; i < 30; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (countTriangles(mid) >= target) {
      hi = mid;
    } else {
      lo = mid;
    }
  }
  return hi;
}

// Where the extra lights (beyond the 4 fixed ones) go: bay centres of the aisles, alternating
// sides and storeys; every further round of 28 shifts along x and rises 0.3 m.
glm::dvec3 extraLightPosition(int i) {
  const int bay = i % 7;
  const int side = (i / 7) % 2;
  const int storey = (i / 14) % 2;
  const int round = i / 28;
  const double x = kFirstColumnX + kColumnPitch * (bay + 0.5) + 0.5 * ((round % 3) - 1);
  const double y = (storey == 0 ? 2.4 : 6.0) + 0.3 * (round / 3);
  const double z = (side == 0 ? -1.0 : 1.0) * 3.5;
  return {x, y, z};
}

}  // namespace

GeneratedScene buildAtrium(const GeneratorOptions& options) {
  const double s = detailForTriangles(options.atriumTriangles);
  const Detail d = detailFor(s);
  const Parts parts = buildParts(d);

  GltfBuilder b("atrium");
  const int stone = b.addMaterial(diffuse("stone", {0.72, 0.66, 0.56}));
  const int plaster = b.addMaterial(diffuse("plaster", {0.78, 0.74, 0.66}));
  const int floorStone = b.addMaterial(diffuse("floor_stone", {0.55, 0.50, 0.45}));
  const int roomPlaster = b.addMaterial(diffuse("room_plaster", {0.80, 0.80, 0.80}));
  Material tinted = clearGlass("tinted_glass", 2.0 * kBlockHalf.z);
  // Beer-Lambert: 0.6 m of glass keeps (0.35, 0.75, 0.85) of the light (a teal tint).
  tinted.volume->attenuationColor = glm::dvec3(0.35, 0.75, 0.85);
  tinted.volume->attenuationDistance = 0.6;
  const int tintedGlass = b.addMaterial(tinted);
  const int chrome = b.addMaterial(polishedMetal("chrome", {0.90, 0.90, 0.90}, 0.0));
  const int brass = b.addMaterial(polishedMetal("brass", {0.91, 0.78, 0.42}, 0.03));

  b.addMeshNode("floor",
                b.addMesh("floor",
                          makeGrid({-kEndWallX, 0.0, kAisleWallZ}, {2.0 * kEndWallX, 0.0, 0.0},
                                   {0.0, 0.0, -2.0 * kAisleWallZ}, 32, 18,
                                   {2.0 * kEndWallX, 2.0 * kAisleWallZ}),
                          floorStone));
  b.addMeshNode("colonnade_north", b.addMesh("colonnade_north", colonnade(parts, -1.0), stone));
  b.addMeshNode("colonnade_south", b.addMesh("colonnade_south", colonnade(parts, 1.0), stone));
  b.addMeshNode("walls", b.addMesh("walls", walls(), plaster));
  b.addMeshNode("side_room", b.addMesh("side_room", sideRoom(), roomPlaster));

  for (const GlassSphereSpec& g : kGlassSpheres) {
    const int material = b.addMaterial(clearGlass(std::string(g.name), 2.0 * g.radius));
    const int mesh =
        b.addMesh(g.name, makeUvSphere(g.radius, d.sphereSegments, d.sphereSegments / 2), material);
    b.addMeshNode(g.name, mesh, {g.base + glm::dvec3(0.0, g.radius + kClearance, 0.0)});
  }
  b.addMeshNode("glass_block", b.addMesh("glass_block", makeBox(kBlockHalf), tintedGlass),
                {kBlockBase + glm::dvec3(0.0, kBlockHalf.y + kClearance, 0.0),
                 glm::angleAxis(30.0 * std::numbers::pi / 180.0, glm::dvec3(0.0, 1.0, 0.0))});
  b.addMeshNode(
      "chrome_sphere",
      b.addMesh("chrome_sphere",
                makeUvSphere(kChromeRadius, d.sphereSegments, d.sphereSegments / 2), chrome),
      {kChromeBase + glm::dvec3(0.0, kChromeRadius + kClearance, 0.0)});
  b.addMeshNode(
      "brass_ring",
      b.addMesh("brass_ring", makeTube(kRingInner, kRingOuter, kRingHeight, d.ringSegments), brass),
      {kRingBase + glm::dvec3(0.0, kClearance, 0.0)});

  // Sun through the open roof, mostly along the court's long axis so the 8 m colonnades shade
  // only the court's north edge. 3 lux at incidence 0.88: floor radiance 0.55 * 3 * 0.88 / pi.
  b.addDirectionalLight("sun", {0.45, -0.88, 0.12}, {1.0, 0.96, 0.88}, 3.0, kSunAngularDiameter);
  // Open to the sky: the sky's light is the scene's own, stated here (no constant in the
  // shaders): a clear blue sky of radiance 0.2 (about a sixth of the 3 lux sun on the ground).
  b.setEnvironment(kSkyColor, kSkyRadiance);
  // Sees the three glass spheres from 1.5..2 m: 10 cd, E ~ 2.5..4 lux around them.
  b.addPointLight("glass_key", {-2.4, 2.0, 0.3}, {1.0, 1.0, 1.0}, 10.0);
  // From under the south arcade onto the chrome sphere and the brass ring (3.5..4 m away).
  const glm::dvec3 spotPosition(3.6, 3.4, 2.0);
  b.addSpotLight("metal_spot", spotPosition, glm::dvec3(3.5, 0.3, -0.2) - spotPosition,
                 {1.0, 0.95, 0.9}, 50.0, 0.45, 0.6);
  // Inside the closed side room: it sees only diffuse plaster.
  b.addPointLight("side_room_light", kRoomCentre, {1.0, 0.9, 0.8}, 5.0);
  for (int i = 0; i + kAtriumBaseLights < options.atriumLights; ++i) {
    b.addPointLight("aisle_" + std::to_string(i), extraLightPosition(i), {1.0, 0.85, 0.7}, 4.0);
  }
  // Culled extras: on a ring inside the closed side room (which holds only diffuse plaster and a
  // crate), 0.6 m around its centre, so they too see no specular surface.
  for (int i = 0; i < options.atriumCulledLights; ++i) {
    const double a =
        2.0 * std::numbers::pi * (double(i) + 0.5) / double(options.atriumCulledLights);
    b.addPointLight("side_room_extra_" + std::to_string(i),
                    kRoomCentre + glm::dvec3(0.6 * std::cos(a), 0.4, 0.6 * std::sin(a)),
                    {1.0, 0.9, 0.8}, 5.0);
  }

  b.addCamera("overview", {-7.2, 1.7, 0.0}, {0.0, 1.4, 0.0}, 1.0, 0.05, 60.0);
  b.addCamera("objects", {-1.0, 2.2, 2.0}, {1.0, 0.3, -0.6}, 0.9, 0.05, 60.0);

  GeneratedScene scene = finishScene("atrium", std::move(b));
  if (scene.stats.triangles != countTriangles(s) ||
      scene.stats.triangles < options.atriumTriangles) {
    throw std::logic_error("atrium: built " + std::to_string(scene.stats.triangles) +
                           " triangles, counted " + std::to_string(countTriangles(s)) +
                           ", target " + std::to_string(options.atriumTriangles));
  }
  return scene;
}

}  // namespace caustics::scenes::detail
