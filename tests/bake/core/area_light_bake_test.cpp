// The pipeline with emissive geometry and a scene environment: area lights carry the package's
// instance and geometry indices (after cleanup dropped a mesh and a geometry), the environment
// image is stored relative to the glTF, and the report lists both.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "caustics/bake/baker.h"
#include "caustics/formats/package_io.h"
#include "test_gltf.h"

namespace caustics::bake {
namespace {

using nlohmann::json;
using test::GltfBuilder;
namespace fs = std::filesystem;

// A square of half-size h in the XY plane whose front (counter-clockwise) face looks down -z.
json squareFacingMinusZ(GltfBuilder& b, float h, int material) {
  const int pos = b.addVec3({{-h, -h, 0}, {h, -h, 0}, {h, h, 0}, {-h, h, 0}});
  return GltfBuilder::primitive(pos, b.addIndices16({0, 2, 1, 0, 3, 2}), test::kTriangles,
                                material);
}

json degenerateTriangle(GltfBuilder& b, int material) {
  return GltfBuilder::primitive(b.addVec3({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}), -1, test::kTriangles,
                                material);
}

// A closed octahedron of radius 1, outward-facing.
json octahedron(GltfBuilder& b, int material) {
  const int pos = b.addVec3({{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}});
  const int idx =
      b.addIndices16({0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5});
  return GltfBuilder::primitive(pos, idx, test::kTriangles, material);
}

fs::path writeScene(const test::TempDir& dir) {
  fs::create_directories(dir / "sky");
  test::writeFile(dir / "sky" / "noon.hdr", std::string("#?RADIANCE\n"));
  GltfBuilder b;
  b.json()["extensionsUsed"] = {"KHR_materials_transmission", "KHR_materials_emissive_strength"};
  const int glass = b.addMaterial(
      {{"name", "glass"},
       {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}},
       {"extensions", {{"KHR_materials_transmission", {{"transmissionFactor", 1.0}}}}}});
  const int paint = b.addMaterial(
      {{"name", "paint"},
       {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}}});
  const int lamp = b.addMaterial(
      {{"name", "lamp"},
       {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}}},
       {"emissiveFactor", {1.0, 0.9, 0.8}},
       {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 5.0}}}}}});
  const int junk = b.addMesh("junk", {degenerateTriangle(b, paint)});
  const int ball = b.addMesh("ball", {octahedron(b, glass)});
  // Geometry 0 is degenerate and removed by cleanup: the emitter becomes geometry 1 of 2.
  const int fixture =
      b.addMesh("fixture", {degenerateTriangle(b, paint), squareFacingMinusZ(b, 0.5f, paint),
                            squareFacingMinusZ(b, 0.25f, lamp)});
  const int n0 = b.addNode({{"name", "junk"}, {"mesh", junk}});
  const int n1 = b.addNode({{"name", "ball"}, {"mesh", ball}});
  const int n2 = b.addNode({{"name", "fixture"}, {"mesh", fixture}, {"translation", {0, 0, 3}}});
  // A sun with the disc of extras.angularDiameter, pointing down -y (rotated from -z).
  b.json()["extensionsUsed"].push_back("KHR_lights_punctual");
  b.json()["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
      {{{"name", "sun"}, {"type", "directional"}, {"extras", {{"angularDiameter", 0.02}}}}});
  json sunNode = {{"name", "sun"}, {"rotation", {-0.70710678, 0, 0, 0.70710678}}};
  sunNode["extensions"]["KHR_lights_punctual"]["light"] = 0;
  const int n3 = b.addNode(sunNode);
  b.setScene({n0, n1, n2, n3});
  b.json()["scenes"][0]["extras"]["caustics"] = {
      {"environment",
       {{"color", {0.2, 0.3, 0.4}}, {"intensity", 2.0}, {"image", "../sky/noon.hdr"}}},
      {"ambient", 0.03}};
  fs::create_directories(dir / "scene");
  return b.writeGltf(dir / "scene", "lamp");
}

TEST(BakerAreaLights, EmitterIndicesAreThePackagesAndTheReportListsThem) {
  test::TempDir dir;
  BakeOptions o;
  o.input = writeScene(dir);
  o.visibility.samples = 8192;
  const BakeResult r = bakeScene(o);
  const formats::Package p = formats::decodePackage(formats::encodePackage(r.package));

  // The junk instance is gone: ball is instance 0, fixture instance 1.
  ASSERT_EQ(p.instances.size(), 2u);
  EXPECT_EQ(p.instances[1].name, "fixture");
  // The glTF's sun first, with its disc; then the area light the baker made.
  ASSERT_EQ(p.lights.size(), 2u);
  EXPECT_EQ(p.lights[0].type, formats::LightType::Directional);
  EXPECT_NEAR(p.lights[0].angularDiameter, 0.02f, 1e-9f);
  EXPECT_NEAR(r.report.at("lights").at(0).at("angular_diameter").get<double>(), 0.02, 1e-7);
  const formats::LightRecord& l = p.lights[1];
  EXPECT_EQ(l.type, formats::LightType::Area);
  EXPECT_EQ(l.name, "fixture emitter 1");
  EXPECT_EQ(l.emitterInstance, 1u);
  ASSERT_EQ(p.meshes[p.instances[1].mesh].geometries.size(), 2u);
  EXPECT_EQ(l.emitterGeometry, 1u);
  const formats::MaterialRecord& m =
      p.materials[p.meshes[p.instances[1].mesh].geometries[l.emitterGeometry].material];
  EXPECT_EQ(m.name, "lamp");
  EXPECT_EQ(l.color, (formats::Vec3{1.0f, 0.9f, 0.8f}));
  EXPECT_EQ(l.intensity, 5.0f);
  EXPECT_NEAR(l.area, 0.25f, 1e-6f);
  EXPECT_NEAR(l.position[2], 3.0f, 1e-6f);
  EXPECT_NEAR(l.direction[2], -1.0f, 1e-6f);
  EXPECT_NEAR(l.radius, 0.25f * std::sqrt(2.0f), 1e-6f);
  EXPECT_FALSE(l.twoSided);
  EXPECT_FALSE(l.culled) << formats::toString(l.cullReason);
  uint32_t views = 0;
  for (const formats::LightViewRecord& v : p.lightViews) {
    views += v.light == 1 ? 1u : 0u;
    EXPECT_GT(v.rayBudget, 0u);
  }
  EXPECT_GE(views, 1u);

  const json& entry = r.report.at("lights").at(1);
  EXPECT_EQ(entry.at("type"), "area");
  EXPECT_NEAR(entry.at("area").get<double>(), 0.25, 1e-6);
  EXPECT_EQ(entry.at("views").get<uint32_t>(), views);
  EXPECT_EQ(entry.at("emitter").at("instance_name"), "fixture");
  EXPECT_EQ(entry.at("emitter").at("geometry"), 1);
  // Power = pi L A per channel, L = factor * strength.
  const double pi = std::numbers::pi;
  EXPECT_NEAR(entry.at("power").at(0).get<double>(), pi * 5.0 * 0.25, 1e-4);
  EXPECT_NEAR(entry.at("power").at(1).get<double>(), pi * 4.5 * 0.25, 1e-4);

  // The environment: relative to the glTF's folder, and part of the source identity.
  EXPECT_EQ(p.environment.image, "../sky/noon.hdr");
  EXPECT_EQ(p.environment.color, (formats::Vec3{0.2f, 0.3f, 0.4f}));
  EXPECT_EQ(p.environment.intensity, 2.0f);
  EXPECT_NEAR(p.environment.ambient, 0.03f, 1e-7f);
  EXPECT_EQ(p.source.files.back().path, "../sky/noon.hdr");
  EXPECT_EQ(formats::checkSourceCurrent(p.source, dir / "scene"), "");
  const json& env = r.report.at("environment");
  EXPECT_EQ(env.at("image"), "../sky/noon.hdr");
  EXPECT_NEAR(env.at("ambient").get<double>(), 0.03, 1e-7);
  const std::string summary = reportSummary(r.report);
  EXPECT_NE(summary.find("lights     2 (1 area, 0 culled)"), std::string::npos) << summary;
  EXPECT_NE(summary.find("environment ../sky/noon.hdr (0.2"), std::string::npos) << summary;
  EXPECT_NE(summary.find("(non-physical fill)"), std::string::npos) << summary;
  // Editing the sky makes the package stale.
  test::writeFile(dir / "sky" / "noon.hdr", std::string("#?RADIANCE\nchanged\n"));
  EXPECT_NE(formats::checkSourceCurrent(p.source, dir / "scene"), "");
}

TEST(BakerAreaLights, ShippedScenesHaveNoEnvironmentOrAmbientByDefault) {
  BakeOptions o;
  o.input = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
  o.visibility.samples = 1024;
  const BakeResult r = bakeScene(o);
  EXPECT_EQ(r.package.environment, formats::EnvironmentRecord{});
  EXPECT_EQ(r.report.at("environment").at("ambient").get<double>(), 0.0);
  EXPECT_NE(reportSummary(r.report).find("environment none, ambient 0\n"), std::string::npos);
}

}  // namespace
}  // namespace caustics::bake
