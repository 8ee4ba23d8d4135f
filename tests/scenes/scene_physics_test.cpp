// The caustics each scene is built for, checked against the analytic estimates scenes/README.md
// quotes: ball-lens focus, the ring's catacaustic cusp, the pool's focusing depth, and which
// atrium light sees glass/metal (and which must be culled).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "gltf_util.h"

namespace caustics::scenes {
namespace {

namespace fs = std::filesystem;
using test::loadGltf;
using test::readAccessor;

const fs::path kCheckedIn = fs::path(CAUSTICS_SOURCE_DIR) / "scenes";

tinygltf::Model loadScene(const std::string& name) {
  return loadGltf(kCheckedIn / name / (name + ".gltf"));
}

const tinygltf::Node& nodeNamed(const tinygltf::Model& m, const std::string& name) {
  for (const tinygltf::Node& n : m.nodes) {
    if (n.name == name) return n;
  }
  throw std::runtime_error("no node named " + name);
}

test::WorldLight lightNamed(const tinygltf::Model& m, const std::string& name) {
  for (const test::WorldLight& l : test::worldLights(m)) {
    if (l.name == name) return l;
  }
  throw std::runtime_error("no light named " + name);
}

std::vector<glm::vec3> nodePositions(const tinygltf::Model& m, const tinygltf::Node& n) {
  const tinygltf::Primitive& p = m.meshes.at(static_cast<size_t>(n.mesh)).primitives.at(0);
  return readAccessor<glm::vec3>(m, p.attributes.at("POSITION"));
}

std::optional<glm::dvec3> refract(const glm::dvec3& d, const glm::dvec3& n, double eta) {
  const double c = -glm::dot(d, n);
  const double k = 1.0 - eta * eta * (1.0 - c * c);
  if (k < 0.0) return std::nullopt;
  return glm::normalize(eta * d + (eta * c - std::sqrt(k)) * n);
}

// Distance to the near (sign -1) or far (+1) intersection with a sphere; nullopt on a miss.
std::optional<double> sphereHit(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& c,
                                double r, double sign) {
  const glm::dvec3 oc = o - c;
  const double b = glm::dot(oc, d);
  const double disc = b * b - (glm::dot(oc, oc) - r * r);
  if (disc < 0.0) return std::nullopt;
  return -b + sign * std::sqrt(disc);
}

// --- glass_sphere: ball-lens focus ------------------------------------------------------------

struct BallLens {
  glm::dvec3 centre;
  double radius;
  glm::dvec3 light;
  double ior;
};

BallLens glassSphere() {
  const tinygltf::Model m = loadScene("glass_sphere");
  const tinygltf::Node& n = nodeNamed(m, "glass_sphere");
  BallLens b;
  b.centre = glm::dvec3(n.translation[0], n.translation[1], n.translation[2]);
  const tinygltf::Primitive& p = m.meshes.at(static_cast<size_t>(n.mesh)).primitives[0];
  b.radius = m.accessors.at(static_cast<size_t>(p.attributes.at("POSITION"))).maxValues[0];
  b.light = lightNamed(m, "key").position;
  b.ior = m.materials.at(static_cast<size_t>(p.material))
              .extensions.at("KHR_materials_ior")
              .Get("ior")
              .GetNumberAsDouble();
  return b;
}

// Where a ray from the light leaving in direction d lands on the floor (y = 0) after refracting
// through the sphere; nullopt if it misses the sphere.
std::optional<glm::dvec3> traceBallLens(const BallLens& b, const glm::dvec3& d) {
  const auto t0 = sphereHit(b.light, d, b.centre, b.radius, -1.0);
  if (!t0) return std::nullopt;
  const glm::dvec3 p0 = b.light + *t0 * d;
  const auto d1 = refract(d, glm::normalize(p0 - b.centre), 1.0 / b.ior);
  if (!d1) return std::nullopt;
  const glm::dvec3 p1 = p0 + *sphereHit(p0, *d1, b.centre, b.radius, 1.0) * *d1;
  const auto d2 = refract(*d1, -glm::normalize(p1 - b.centre), b.ior);
  if (!d2 || d2->y >= 0.0) return std::nullopt;
  return p1 + (-p1.y / d2->y) * *d2;
}

// README: paraxial ball lens, f = n R / (2 (n - 1)) from the centre, imaging 1/s + 1/s' = 1/f.
TEST(GlassSphere, ParaxialFocusLiesOnTheFloorAtTheDocumentedPoint) {
  const BallLens b = glassSphere();
  ASSERT_EQ(b.radius, 0.25);
  ASSERT_EQ(b.ior, 1.5);
  const double f = b.ior * b.radius / (2.0 * (b.ior - 1.0));
  EXPECT_DOUBLE_EQ(f, 0.375);
  const double s = glm::length(b.centre - b.light);
  const double image = f * s / (s - f);
  const glm::dvec3 axis = glm::normalize(b.centre - b.light);
  const double toFloor = b.centre.y / -axis.y;
  const glm::dvec3 spot = b.centre + toFloor * axis;
  // The documented spot (README): (-1/12, 0, 0); the image 9 mm above the floor along the axis.
  EXPECT_NEAR(spot.x, -1.0 / 12.0, 1e-12);
  EXPECT_NEAR(spot.z, 0.0, 1e-12);
  EXPECT_NEAR(image, 0.4977, 1e-4);
  EXPECT_NEAR(toFloor - image, 0.0092, 1e-4);

  // Exact refraction of near-axis rays: they converge on the spot (within 2 mm).
  const glm::dvec3 u = glm::normalize(glm::cross(axis, glm::dvec3(0.0, 0.0, 1.0)));
  const glm::dvec3 w = glm::cross(axis, u);
  const double maxAngle = 0.05 * std::asin(b.radius / s);  // impact parameter < 5% of R
  for (int i = 1; i <= 16; ++i) {
    const double a = maxAngle * i / 16.0;
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 8.0;
      const glm::dvec3 d =
          glm::normalize(axis + std::tan(a) * (std::cos(phi) * u + std::sin(phi) * w));
      const auto q = traceBallLens(b, d);
      ASSERT_TRUE(q.has_value());
      EXPECT_LT(glm::length(*q - spot), 0.002) << "angle " << a;
    }
  }
}

TEST(GlassSphere, BrightestFloorSpotIsOnTheAxis) {
  const BallLens b = glassSphere();
  const glm::dvec3 axis = glm::normalize(b.centre - b.light);
  const glm::dvec3 spot = b.centre + (b.centre.y / -axis.y) * axis;
  const double s = glm::length(b.centre - b.light);
  const double cosMax = std::cos(std::asin(b.radius / s));
  const glm::dvec3 u = glm::normalize(glm::cross(axis, glm::dvec3(0.0, 0.0, 1.0)));
  const glm::dvec3 w = glm::cross(axis, u);
  // Uniform in solid angle over the cone subtending the sphere.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::vector<glm::dvec3> hits;
  const int rays = 40000;
  for (int i = 0; i < rays; ++i) {
    const double ct = 1.0 - uni(rng) * (1.0 - cosMax);
    const double st = std::sqrt(1.0 - ct * ct);
    const double phi = 2.0 * std::numbers::pi * uni(rng);
    const auto q = traceBallLens(b, ct * axis + st * (std::cos(phi) * u + std::sin(phi) * w));
    if (q) hits.push_back(*q);
  }
  ASSERT_GT(hits.size(), static_cast<size_t>(0.99 * rays));
  auto within = [&](const glm::dvec3& c, double r) {
    return std::count_if(hits.begin(), hits.end(),
                         [&](const glm::dvec3& h) { return glm::length(h - c) < r; });
  };
  // README: ~16% of the transmitted flux within 1 cm of the spot (spherical aberration spreads
  // the rest into a halo), i.e. irradiance ~180x the direct light's.
  const double central = static_cast<double>(within(spot, 0.01)) / hits.size();
  EXPECT_GT(central, 0.13);
  EXPECT_LT(central, 0.20);
  for (const double r : {0.02, 0.04, 0.08}) {
    for (int k = 0; k < 8; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / 8.0;
      const glm::dvec3 c = spot + r * glm::dvec3(std::cos(phi), 0.0, std::sin(phi));
      EXPECT_LT(within(c, 0.01), within(spot, 0.01) / 2) << "offset " << r;
    }
  }
}

// --- metal_ring: catacaustic cusp -------------------------------------------------------------

TEST(MetalRing, CuspOfTheCatacausticMatchesTheMirrorEquation) {
  const tinygltf::Model m = loadScene("metal_ring");
  const std::vector<glm::vec3> ring = nodePositions(m, nodeNamed(m, "ring"));
  double inner = std::numeric_limits<double>::infinity();
  double height = 0.0;
  for (const glm::vec3& p : ring) {
    inner = std::min(inner, std::hypot(double(p.x), double(p.z)));
    height = std::max(height, double(p.y));
  }
  EXPECT_NEAR(inner, 0.30, 1e-6);
  EXPECT_NEAR(height, 0.10, 1e-6);
  const test::WorldLight spot = lightNamed(m, "spot");
  // The light's horizontal offset from the ring axis, along -x.
  const double D = std::hypot(spot.position.x, spot.position.z);
  const double H = spot.position.y;
  EXPECT_NEAR(spot.position.z, 0.0, 1e-12);
  ASSERT_LT(spot.position.x, 0.0);

  // Concave mirror of radius R seen from u = D + R: 1/u + 1/v = 2/R (README).
  const double R = inner;
  const double u = D + R;
  const double v = R * u / (2.0 * u - R);
  const double cuspX = R - v;  // on the far side of the centre
  EXPECT_NEAR(cuspX, 0.1412, 1e-4);

  // Exact 2D reflection of rays from the projected source near the axis: they cross the axis at
  // the cusp as the angle goes to zero.
  for (const double angle : {1e-3, 3e-3}) {
    const glm::dvec2 o(-D, 0.0);
    const glm::dvec2 d(std::cos(angle), std::sin(angle));
    // Far intersection with the circle |p| = R.
    const double b = glm::dot(o, d);
    const double t = -b + std::sqrt(b * b - (glm::dot(o, o) - R * R));
    const glm::dvec2 p = o + t * d;
    const glm::dvec2 n = -p / R;  // the inner wall faces the axis
    const glm::dvec2 r = d - 2.0 * glm::dot(d, n) * n;
    const double crossX = p.x - p.y * r.x / r.y;
    EXPECT_NEAR(crossX, cuspX, 5e-4) << "angle " << angle;
  }

  // The rays that land on the cusp leave the far wall at z* = H v / (u + v) (same descent slope
  // before and after the vertical mirror), inside the wall, and clear the near rim on the way in.
  const double zStar = H * v / (u + v);
  EXPECT_GT(zStar, 0.0);
  EXPECT_LT(zStar, height);
  const double atNearWall = zStar + (H - zStar) * (2.0 * R) / u;
  EXPECT_GT(atNearWall, height);
  // The spot's cone holds the whole ring.
  for (const glm::vec3& p : ring) {
    const double a =
        std::acos(glm::dot(glm::normalize(glm::dvec3(p) - spot.position), spot.direction));
    ASSERT_LT(a, spot.innerCone);
  }
}

// --- pool: the waves focus above the floor ----------------------------------------------------

TEST(Pool, WaterEnclosesTheBasinAndTheWavesFocusAboveTheFloor) {
  const tinygltf::Model m = loadScene("pool");
  const tinygltf::Node& waterNode = nodeNamed(m, "water");
  const std::vector<glm::vec3> water = nodePositions(m, waterNode);
  const std::vector<glm::vec3> basin = nodePositions(m, nodeNamed(m, "basin"));
  glm::vec3 wlo(INFINITY), whi(-INFINITY), blo(INFINITY), bhi(-INFINITY);
  for (const glm::vec3& p : water) {
    wlo = glm::min(wlo, p);
    whi = glm::max(whi, p);
  }
  for (const glm::vec3& p : basin) {
    blo = glm::min(blo, p);
    bhi = glm::max(bhi, p);
  }
  // The basin's floor and walls lie inside the water (no coincident water/tile faces).
  EXPECT_LT(wlo.x, blo.x);
  EXPECT_GT(whi.x, bhi.x);
  EXPECT_LT(wlo.z, blo.z);
  EXPECT_GT(whi.z, bhi.z);
  EXPECT_LT(wlo.y, blo.y);
  EXPECT_LT(whi.y, 0.0f) << "water above the deck";

  // The top surface: vertices with upward normals. Its curvature kappa focuses refracted sun
  // light at n / ((n - 1) kappa) below the surface; the strongest crests must focus within the
  // water depth, so the caustic network forms on (or just above) the floor.
  const tinygltf::Primitive& p = m.meshes.at(static_cast<size_t>(waterNode.mesh)).primitives[0];
  const std::vector<glm::vec3> normals = readAccessor<glm::vec3>(m, p.attributes.at("NORMAL"));
  const double n = m.materials.at(static_cast<size_t>(p.material))
                       .extensions.at("KHR_materials_ior")
                       .Get("ior")
                       .GetNumberAsDouble();
  EXPECT_EQ(n, 1.33);
  // The top grid is row-major (x fastest): find its row length from the first row's z.
  size_t rowLength = 0;
  while (rowLength < water.size() && water[rowLength].z == water[0].z &&
         normals[rowLength].y > 0.5f) {
    ++rowLength;
  }
  ASSERT_GT(rowLength, 100u);
  const double dx = double(water[1].x) - double(water[0].x);
  double meanHeight = 0.0;
  size_t topCount = 0;
  for (size_t i = 0; i < water.size(); ++i) {
    if (normals[i].y > 0.5f) {
      meanHeight += double(water[i].y);
      ++topCount;
    }
  }
  meanHeight /= static_cast<double>(topCount);
  ASSERT_EQ(topCount % rowLength, 0u);
  const size_t rows = topCount / rowLength;
  const double dz = double(water[rowLength].z) - double(water[0].z);
  auto h = [&](size_t i, size_t j) { return double(water[j * rowLength + i].y); };
  // Crests focus: the largest eigenvalue of -Hessian(h) (central differences) is the strongest
  // principal curvature (slopes are small enough for the small-slope curvature).
  double maxCurvature = 0.0;
  for (size_t j = 1; j + 1 < rows; ++j) {
    for (size_t i = 1; i + 1 < rowLength; ++i) {
      const double hxx = (h(i - 1, j) - 2.0 * h(i, j) + h(i + 1, j)) / (dx * dx);
      const double hzz = (h(i, j - 1) - 2.0 * h(i, j) + h(i, j + 1)) / (dz * dz);
      const double hxz =
          (h(i + 1, j + 1) - h(i + 1, j - 1) - h(i - 1, j + 1) + h(i - 1, j - 1)) / (4.0 * dx * dz);
      const double trace = -(hxx + hzz);
      const double det = hxx * hzz - hxz * hxz;
      const double largest = 0.5 * trace + std::sqrt(std::max(0.0, 0.25 * trace * trace - det));
      maxCurvature = std::max(maxCurvature, largest);
    }
  }
  const double depth = meanHeight - double(blo.y);
  const double focal = n / ((n - 1.0) * maxCurvature);
  EXPECT_LT(focal, depth) << "max curvature " << maxCurvature;
  EXPECT_GT(focal, 0.2 * depth) << "waves so steep the caustics form just under the surface";

  // Sunlight reaches the pool floor's centre through the water surface only.
  const std::vector<test::WorldTriangle> tris = test::worldTriangles(m);
  const test::WorldLight sun = lightNamed(m, "sun");
  const glm::dvec3 floorCentre(0.0, double(blo.y) + 1e-4, 0.0);
  const test::Hit up = test::castRay(tris, floorCentre, -sun.direction);
  ASSERT_NE(up.triangle, nullptr);
  EXPECT_EQ(m.nodes.at(static_cast<size_t>(up.triangle->node)).name, "water");
  const glm::dvec3 out = floorCentre - (up.t + 1e-4) * sun.direction;
  EXPECT_EQ(test::castRay(tris, out, -sun.direction).triangle, nullptr) << "sun blocked";
}

// --- atrium: which lights see glass and metal -------------------------------------------------

class Atrium : public ::testing::Test {
 protected:
  // Loaded once for the suite: the brute-force ray casts below share the triangle list.
  static void SetUpTestSuite() {
    s_model = std::make_unique<tinygltf::Model>(loadScene("atrium"));
    s_tris = std::make_unique<std::vector<test::WorldTriangle>>(test::worldTriangles(*s_model));
  }
  static void TearDownTestSuite() {
    s_tris.reset();
    s_model.reset();
  }
  static bool specular(int material) {
    const tinygltf::Material& m = s_model->materials.at(static_cast<size_t>(material));
    return m.extensions.count("KHR_materials_transmission") ||
           m.pbrMetallicRoughness.metallicFactor >= 0.9;
  }
  static std::string nodeName(const test::Hit& h) {
    return s_model->nodes.at(static_cast<size_t>(h.triangle->node)).name;
  }
  static glm::dvec3 nodeCentre(const std::string& name) {
    const tinygltf::Node& n = nodeNamed(*s_model, name);
    return {n.translation[0], n.translation[1], n.translation[2]};
  }
  static inline std::unique_ptr<tinygltf::Model> s_model;
  static inline std::unique_ptr<std::vector<test::WorldTriangle>> s_tris;
};

TEST_F(Atrium, SideRoomLightIsEnclosedAndSeesNoSpecularSurface) {
  const test::WorldLight l = lightNamed(*s_model, "side_room_light");
  for (const glm::dvec3& d : test::sphereDirections(300)) {
    const test::Hit h = test::castRay(*s_tris, l.position, d);
    ASSERT_NE(h.triangle, nullptr) << "a ray escapes the side room";
    EXPECT_EQ(nodeName(h), "side_room");
    EXPECT_FALSE(specular(h.triangle->material));
  }
}

TEST_F(Atrium, KeyLightAndSpotSeeGlassAndMetal) {
  const test::WorldLight key = lightNamed(*s_model, "glass_key");
  for (const char* glass : {"glass_sphere_large", "glass_sphere_medium", "glass_sphere_small"}) {
    const glm::dvec3 d = glm::normalize(nodeCentre(glass) - key.position);
    const test::Hit h = test::castRay(*s_tris, key.position, d);
    ASSERT_NE(h.triangle, nullptr);
    EXPECT_EQ(nodeName(h), glass);
  }
  const test::WorldLight spot = lightNamed(*s_model, "metal_spot");
  EXPECT_EQ(spot.type, "spot");
  for (const char* metal : {"chrome_sphere", "brass_ring"}) {
    glm::dvec3 target = nodeCentre(metal);
    if (std::string(metal) == "brass_ring") target += glm::dvec3(0.0, 0.2, 0.415);  // its wall
    const glm::dvec3 d = glm::normalize(target - spot.position);
    EXPECT_LT(std::acos(glm::dot(d, spot.direction)), spot.innerCone) << metal;
    const test::Hit h = test::castRay(*s_tris, spot.position, d);
    ASSERT_NE(h.triangle, nullptr);
    EXPECT_EQ(nodeName(h), metal);
  }
}

TEST_F(Atrium, SunReachesEverySpecularObjectThroughTheOpenRoof) {
  const test::WorldLight sun = lightNamed(*s_model, "sun");
  EXPECT_EQ(sun.type, "directional");
  for (const char* name : {"glass_sphere_large", "glass_sphere_medium", "glass_sphere_small",
                           "glass_block", "chrome_sphere", "brass_ring"}) {
    const glm::dvec3 c = nodeCentre(name);
    // Cast from the object's centre toward the sun; the first hit must be the object itself
    // (its own shell) and nothing after it.
    const test::Hit self = test::castRay(*s_tris, c + glm::dvec3(0.0, 0.05, 0.0), -sun.direction);
    if (self.triangle) {
      EXPECT_EQ(nodeName(self), name);
      const glm::dvec3 out = c + glm::dvec3(0.0, 0.05, 0.0) - (self.t + 1e-4) * sun.direction;
      const test::Hit beyond = test::castRay(*s_tris, out, -sun.direction);
      EXPECT_EQ(beyond.triangle, nullptr) << name << " is shaded by " << nodeName(beyond);
    }
  }
}

}  // namespace
}  // namespace caustics::scenes
