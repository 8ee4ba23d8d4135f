// The pipeline with the glTF material model of format version 3: a smooth clearcoat keeps the
// light of a rough floor (classification -> culling), a masked card's cut-out lets a light see a
// mirror (import of the base colour's alpha and texture transform -> cleanup -> Embree), and the
// package and the report carry the new fields.
#include <gtest/gtest.h>

#include <algorithm>

#include "caustics/bake/baker.h"
#include "caustics/formats/package_io.h"
#include "test_gltf.h"

namespace caustics::bake {
namespace {

using nlohmann::json;
using test::GltfBuilder;
namespace fs = std::filesystem;

// A square of half-size h at height z of the XY plane, counter-clockwise seen from +z, with
// TEXCOORD_0 u = x / (2h) + 0.5, v = 0.5 - y / (2h) (glTF's v points down the image).
json square(GltfBuilder& b, float h, float z, int material) {
  const int pos = b.addVec3({{-h, -h, z}, {h, -h, z}, {h, h, z}, {-h, h, z}});
  const int uv = b.addVec2({{0, 1}, {1, 1}, {1, 0}, {0, 0}});
  json p =
      GltfBuilder::primitive(pos, b.addIndices16({0, 1, 2, 0, 2, 3}), test::kTriangles, material);
  p["attributes"]["TEXCOORD_0"] = uv;
  return p;
}

void addPointLight(GltfBuilder& b, float z) {
  b.json()["extensionsUsed"].push_back("KHR_lights_punctual");
  b.json()["extensions"]["KHR_lights_punctual"]["lights"] =
      json::array({{{"name", "key"}, {"type", "point"}, {"intensity", 10.0}}});
  json node = {{"name", "key"}, {"translation", {0, 0, z}}};
  node["extensions"]["KHR_lights_punctual"]["light"] = 0;
  b.json()["scenes"][0]["nodes"].push_back(b.addNode(node));
}

BakeResult bake(const fs::path& gltf) {
  BakeOptions o;
  o.input = gltf;
  o.visibility.samples = 4096;
  return bakeScene(o);
}

// A rough floor under a point light; with `coat`, lacquered (clearcoat 1, roughness 0).
fs::path lacqueredFloor(const test::TempDir& dir, bool coat) {
  test::writeFile(dir / "wood.png", test::encodePng(1, 1, 3, 8, {150, 100, 60}));
  GltfBuilder b;
  json& j = b.json();
  j["extensionsUsed"] = {"KHR_materials_clearcoat", "KHR_texture_transform",
                         "KHR_materials_dispersion"};
  j["extensionsRequired"] = {"KHR_materials_clearcoat", "KHR_texture_transform"};
  j["images"] = json::array({{{"uri", "wood.png"}}});
  j["textures"] = json::array({{{"source", 0}}});
  json wood = {
      {"name", "wood"},
      {"alphaMode", "MASK"},
      {"alphaCutoff", 0.25},
      {"pbrMetallicRoughness",
       {{"metallicFactor", 0.0},
        {"roughnessFactor", 0.8},
        {"baseColorTexture",
         {{"index", 0},
          {"extensions", {{"KHR_texture_transform", {{"scale", {4, 4}}, {"rotation", 0.5}}}}}}}}},
      {"extensions", {{"KHR_materials_dispersion", {{"dispersion", 0.2}}}}}};
  if (coat) {
    wood["extensions"]["KHR_materials_clearcoat"] = {{"clearcoatFactor", 1.0},
                                                     {"clearcoatRoughnessFactor", 0.0}};
  }
  const int mat = b.addMaterial(wood);
  b.setScene(
      {b.addNode({{"name", "floor"}, {"mesh", b.addMesh("floor", {square(b, 2, 0, mat)})}})});
  addPointLight(b, 3.0f);
  return b.writeGltf(dir.path(), coat ? "lacquered" : "bare");
}

TEST(BakerMaterials, ASmoothClearcoatKeepsTheLightOfARoughFloor) {
  test::TempDir dir;
  const BakeResult bare = bake(lacqueredFloor(dir, false));
  ASSERT_EQ(bare.package.materials.size(), 1u);
  EXPECT_EQ(bare.package.materials[0].cls, formats::MaterialClass::Diffuse);
  EXPECT_EQ(bare.package.lights.at(0).cullReason, formats::CullReason::NoSpecularInScene);

  const BakeResult coated = bake(lacqueredFloor(dir, true));
  const formats::MaterialRecord& m = coated.package.materials.at(0);
  EXPECT_EQ(m.cls, formats::MaterialClass::Mixed);
  EXPECT_EQ(m.reasons, formats::kReasonRough | formats::kReasonClearcoat);
  EXPECT_EQ(coated.package.lights.at(0).cullReason, formats::CullReason::None);
  EXPECT_GT(coated.package.lights[0].specularFluxShare, 0.0f);
  EXPECT_FALSE(coated.package.lightViews.empty());

  // The version-3 fields travel from the glTF into the package and survive the strict reader.
  const formats::Package back =
      formats::decodePackage(formats::encodePackage(coated.package), "lacquered.cbk");
  const formats::MaterialParams& p = back.materials.at(0).params;
  EXPECT_EQ(p.alphaMode, formats::AlphaMode::Mask);
  EXPECT_FLOAT_EQ(p.alphaCutoff, 0.25f);
  EXPECT_FLOAT_EQ(p.clearcoat, 1.0f);
  EXPECT_FLOAT_EQ(p.clearcoatRoughness, 0.0f);
  EXPECT_FLOAT_EQ(p.dispersion, 0.2f);
  EXPECT_FLOAT_EQ(p.textureTransforms[formats::kSlotBaseColor].scale[0], 4.0f);
  EXPECT_FLOAT_EQ(p.textureTransforms[formats::kSlotBaseColor].rotation, 0.5f);
  EXPECT_EQ(back.materials[0].reasons, m.reasons);

  const json& report = coated.report.at("materials").at(0);
  EXPECT_NE(std::find(report.at("reasons").begin(), report.at("reasons").end(), "clearcoat"),
            report.at("reasons").end())
      << report.dump();
  EXPECT_EQ(report.at("alpha_mode"), "mask");
  EXPECT_EQ(report.at("alpha_texture"), false) << "an RGB image has no alpha";
  EXPECT_TRUE(coated.warnings.empty()) << coated.warnings.front();
}

// mirror (z = 0, 1 x 1), a 2 x 2 card at z = 2 whose base colour alpha is 0 on texels 2..5 of 8
// (the middle metre, where every ray from the light to the mirror crosses), a light at z = 4.
fs::path mirrorBehindACard(const test::TempDir& dir, const char* alphaMode, const char* name,
                           const json& transform = nullptr) {
  std::vector<uint16_t> rgba;
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      const bool hole = x >= 2 && x <= 5 && y >= 2 && y <= 5;
      rgba.insert(rgba.end(), {200, 200, 200, uint16_t(hole ? 0 : 255)});
    }
  test::writeFile(dir / "card.png", test::encodePng(8, 8, 4, 8, rgba));
  GltfBuilder b;
  json& j = b.json();
  j["images"] = json::array({{{"uri", "card.png"}}});
  j["textures"] = json::array({{{"source", 0}}});
  const int mirror = b.addMaterial(
      {{"name", "mirror"},
       {"pbrMetallicRoughness", {{"metallicFactor", 1.0}, {"roughnessFactor", 0.0}}}});
  json texture = {{"index", 0}};
  if (!transform.is_null()) texture["extensions"]["KHR_texture_transform"] = transform;
  const int card = b.addMaterial(
      {{"name", "card"},
       {"alphaMode", alphaMode},
       {"pbrMetallicRoughness",
        {{"metallicFactor", 0.0}, {"roughnessFactor", 1.0}, {"baseColorTexture", texture}}}});
  b.setScene({b.addNode({{"mesh", b.addMesh("mirror", {square(b, 0.5f, 0, mirror)})}}),
              b.addNode({{"mesh", b.addMesh("card", {square(b, 1.0f, 2, card)})}})});
  addPointLight(b, 4.0f);
  return b.writeGltf(dir.path(), name);
}

TEST(BakerMaterials, ALightSeesTheMirrorThroughTheCutOutOfAMaskedCard) {
  test::TempDir dir;
  const BakeResult opaque = bake(mirrorBehindACard(dir, "OPAQUE", "opaque"));
  EXPECT_EQ(opaque.package.lights.at(0).cullReason, formats::CullReason::NoSpecularVisible);
  const BakeResult masked = bake(mirrorBehindACard(dir, "MASK", "masked"));
  EXPECT_EQ(masked.package.lights.at(0).cullReason, formats::CullReason::None);
  EXPECT_GT(masked.package.lights[0].specularFluxShare, 0.0f);
  EXPECT_EQ(masked.report.at("materials").at(1).at("alpha_texture"), true);
  const BakeResult blended = bake(mirrorBehindACard(dir, "BLEND", "blended"));
  EXPECT_EQ(blended.package.lights.at(0).cullReason, formats::CullReason::None);
  // A transform that moves the hole off the rays' crossing (uv + 0.5, REPEAT: the crossing
  // [0.375, 0.625] reads texels 7 and 0, both opaque) culls the light again.
  const BakeResult moved = bake(mirrorBehindACard(dir, "MASK", "moved", {{"offset", {0.5, 0.5}}}));
  EXPECT_EQ(moved.package.lights.at(0).cullReason, formats::CullReason::NoSpecularVisible);
}

}  // namespace
}  // namespace caustics::bake
