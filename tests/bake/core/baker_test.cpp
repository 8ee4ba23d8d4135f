// The bake pipeline end to end on shipped scenes: package contents, culling, determinism,
// report keys, dependency files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "caustics/bake/baker.h"
#include "caustics/formats/package_io.h"

namespace caustics::bake {
namespace {

std::filesystem::path scenePath(const std::string& name) {
  return std::filesystem::path(CAUSTICS_SOURCE_DIR) / "scenes" / name / (name + ".gltf");
}

BakeResult bakeShipped(const std::string& name, uint32_t samples = 8192) {
  BakeOptions o;
  o.input = scenePath(name);
  o.visibility.samples = samples;
  return bakeScene(o);
}

const formats::LightRecord* findLight(const formats::Package& p, formats::LightType t) {
  for (const auto& l : p.lights)
    if (l.type == t) return &l;
  return nullptr;
}

TEST(Baker, GlassSphereKeepsItsLightAndCoversTheSphere) {
  BakeResult r = bakeShipped("glass_sphere");
  const formats::Package& p = r.package;
  ASSERT_EQ(p.lights.size(), 1u);
  EXPECT_FALSE(p.lights[0].culled);
  EXPECT_GT(p.lights[0].specularFluxShare, 0.0f);
  ASSERT_FALSE(p.lightViews.empty());
  // The sphere is the only specular instance and every view of the light covers it.
  ASSERT_EQ(p.specularInstances.size(), 1u);
  for (const auto& v : p.lightViews) {
    EXPECT_EQ(v.light, 0u);
    EXPECT_EQ(v.instances, std::vector<uint32_t>{0});
    EXPECT_GT(v.rayBudget, 0u);
  }
  int specular = 0;
  for (const auto& m : p.materials)
    specular += m.cls == formats::MaterialClass::Specular;
  EXPECT_EQ(specular, 1);
}

TEST(Baker, AtriumCullsTheLightThatSeesNoSpecularSurface) {
  BakeResult r = bakeShipped("atrium");
  const formats::Package& p = r.package;
  ASSERT_EQ(p.lights.size(), 4u);
  int culled = 0;
  for (const auto& l : p.lights) {
    if (l.culled) {
      ++culled;
      EXPECT_EQ(l.cullReason, formats::CullReason::NoSpecularVisible) << l.name;
      for (const auto& v : p.lightViews)
        EXPECT_NE(p.lights[v.light].name, l.name);
    }
  }
  EXPECT_EQ(culled, 1);
  const formats::LightRecord* sun = findLight(p, formats::LightType::Directional);
  ASSERT_NE(sun, nullptr);
  EXPECT_FALSE(sun->culled);
  bool sunHasOrtho = false;
  for (const auto& v : p.lightViews)
    if (&p.lights[v.light] == sun) sunHasOrtho |= v.projection == formats::Projection::Orthographic;
  EXPECT_TRUE(sunHasOrtho);
  uint64_t triangles = r.report.at("scene").at("triangles").get<uint64_t>();
  EXPECT_GE(triangles, 100000u);
}

TEST(Baker, SameInputsGiveByteIdenticalPackages) {
  BakeResult a = bakeShipped("cornell_box");
  BakeResult b = bakeShipped("cornell_box");
  EXPECT_EQ(formats::encodePackage(a.package), formats::encodePackage(b.package));
}

TEST(Baker, PackageSurvivesTheStrictReader) {
  BakeResult r = bakeShipped("pool");
  std::vector<uint8_t> bytes = formats::encodePackage(r.package);
  formats::Package back = formats::decodePackage(bytes, "pool.cbk");
  EXPECT_EQ(back.vertices.size(), r.package.vertices.size());
  EXPECT_EQ(back.indices, r.package.indices);
  EXPECT_EQ(back.lightViews.size(), r.package.lightViews.size());
  EXPECT_EQ(back.source.combinedHash, r.package.source.combinedHash);
  // The package is current for its own sources.
  EXPECT_EQ(formats::checkSourceCurrent(back.source, scenePath("pool").parent_path()), "");
}

TEST(Baker, ReportHasTheDocumentedKeys) {
  BakeResult r = bakeShipped("metal_ring");
  for (const char* key : {"scene", "materials", "lights", "layouts", "meshes", "timings_ms"})
    EXPECT_TRUE(r.report.contains(key)) << key;
  for (const auto& m : r.report.at("materials")) {
    EXPECT_TRUE(m.contains("name"));
    EXPECT_TRUE(m.contains("class"));
  }
  for (const auto& l : r.report.at("lights")) {
    EXPECT_TRUE(l.contains("type"));
    EXPECT_TRUE(l.contains("culled"));
    EXPECT_TRUE(l.contains("reason"));
  }
  const std::string summary = reportSummary(r.report);
  EXPECT_NE(summary.find("specular"), std::string::npos);
}

TEST(Baker, AsInstancesMatchInstances) {
  BakeResult r = bakeShipped("cornell_box");
  const formats::Package& p = r.package;
  ASSERT_EQ(p.asInstances.size(), p.instances.size());
  for (size_t i = 0; i < p.instances.size(); ++i) {
    const auto& as = p.asInstances[i];
    const auto& m = p.instances[i].transform;
    EXPECT_EQ(as.accelerationStructureReference, p.instances[i].mesh);
    EXPECT_EQ(as.instanceCustomIndex, i);
    EXPECT_NE(as.mask, 0u);
    // Row-major 3x4 against column-major 4x4.
    for (int row = 0; row < 3; ++row)
      for (int c = 0; c < 4; ++c)
        EXPECT_EQ(as.transform[row][c], m[static_cast<size_t>(c * 4 + row)]);
  }
}

TEST(Depfile, EscapesLikeMake) {
  std::string text = depfileText("out dir/a.cbk", {"x/a b.gltf", "x/$c#.bin"});
  EXPECT_EQ(text, "out\\ dir/a.cbk: \\\n  x/a\\ b.gltf \\\n  x/$$c\\#.bin\n");
}

}  // namespace
}  // namespace caustics::bake

namespace caustics::bake {
namespace {

// A rig given relative to the working directory is recorded relative to the glTF's folder, so the
// package is current when checked from there.
TEST(Baker, RelativeRigPathStaysCurrent) {
  const std::filesystem::path cwd = std::filesystem::current_path();
  std::filesystem::current_path(CAUSTICS_SOURCE_DIR);
  BakeOptions o;
  o.input = "scenes/glass_sphere/glass_sphere.gltf";
  o.rig = "scenes/rigs/LightsPunctualLamp.rig.json";  // any valid rig
  o.visibility.samples = 1024;
  BakeResult r = bakeScene(o);
  std::filesystem::current_path(cwd);
  ASSERT_EQ(r.package.source.files.back().path, "../rigs/LightsPunctualLamp.rig.json");
  EXPECT_EQ(
      formats::checkSourceCurrent(
          r.package.source, std::filesystem::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere"),
      "");
}

}  // namespace
}  // namespace caustics::bake
