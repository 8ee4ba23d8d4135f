// Texture ranges (docs/gltf-import.md, "Texture ranges"): the importer decodes the images that
// metallicRoughness and transmission textures use and stores factor x [min, max] of the channel
// the glTF spec assigns. Every test writes PNGs with known texels, so the answers are exact.
#include <gtest/gtest.h>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "test_gltf.h"

namespace caustics::bake {
namespace {

using namespace test;
using nlohmann::json;
namespace fs = std::filesystem;

// 3 x 2 RGB texels: R in [0, 255], G (roughness) in [20, 200], B (metallic) in [5, 250].
std::vector<uint8_t> ormPng() {
  return encodePng(3, 2, 3, 8,
                   {0, 20, 250, /**/ 255, 100, 5, /**/ 7, 200, 60,
                    /**/ 128, 50, 70, /**/ 9, 21, 249, /**/ 64, 199, 6});
}
// 2 x 2 RGB texels: R (transmission) in [51, 204]; G and B outside it, to catch a wrong channel.
std::vector<uint8_t> transmissionPng() {
  return encodePng(2, 2, 3, 8, {51, 0, 255, /**/ 204, 255, 0, /**/ 100, 0, 0, /**/ 150, 255, 255});
}

void expectRange(const std::optional<glm::vec2>& range, float lo, float hi, const char* what) {
  ASSERT_TRUE(range.has_value()) << what << ": no range";
  EXPECT_FLOAT_EQ(range->x, lo) << what << " min";
  EXPECT_FLOAT_EQ(range->y, hi) << what << " max";
}

// A scene with one triangle per material, so every material is used.
void addTriangles(GltfBuilder& b) {
  std::vector<int> nodes;
  for (size_t m = 0; m < b.json()["materials"].size(); ++m) {
    nodes.push_back(b.addNode({{"mesh", b.addTriangleMesh("tri", int(m))}}));
  }
  b.setScene(nodes);
}

json material(const std::string& name, double roughness, double metallic, int mrTexture) {
  json pbr = {{"roughnessFactor", roughness}, {"metallicFactor", metallic}};
  if (mrTexture >= 0) pbr["metallicRoughnessTexture"] = {{"index", mrTexture}};
  return {{"name", name}, {"pbrMetallicRoughness", pbr}};
}

TEST(TextureRange, ChannelRangesScaleTheFactorsPerTheGltfChannelAssignment) {
  TempDir dir;
  writeFile(dir / "orm.png", ormPng());
  writeFile(dir / "t.png", transmissionPng());
  GltfBuilder b;
  json& j = b.json();
  j["extensionsUsed"] = {"KHR_materials_transmission", "KHR_texture_transform"};
  j["images"] = json::array({{{"uri", "t.png"}}, {{"uri", "orm.png"}}});
  // Texture 2 reaches orm.png only through KHR_texture_basisu's source (no core source).
  j["textures"] = json::array({{{"source", 1}},
                               {{"source", 0}},
                               {{"extensions", {{"KHR_texture_basisu", {{"source", 1}}}}}}});
  b.addMaterial(material("half", 0.5, 0.8, 0));
  // Same image, other factors, a KHR_texture_transform (which changes where texels land, not
  // which values exist) and a transmission texture.
  json shared = material("shared", 1.0, 1.0, -1);
  shared["pbrMetallicRoughness"]["metallicRoughnessTexture"] = {
      {"index", 0},
      {"extensions", {{"KHR_texture_transform", {{"scale", {3, 3}}, {"offset", {0.5, 0}}}}}}};
  shared["extensions"] = {{"KHR_materials_transmission",
                           {{"transmissionFactor", 0.5}, {"transmissionTexture", {{"index", 1}}}}}};
  b.addMaterial(shared);
  b.addMaterial(material("basisu", 1.0, 0.0, 2));
  b.addMaterial(material("plain", 0.3, 0.2, -1));
  addTriangles(b);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "ranges"));
  ASSERT_EQ(scene.materials.size(), 4u);
  EXPECT_EQ(joinWarnings(scene).find("cannot be decoded"), std::string::npos)
      << joinWarnings(scene);

  const Material& half = scene.materials[0];
  expectRange(half.roughnessRange, 0.5f * (20.0f / 255), 0.5f * (200.0f / 255), "half roughness");
  expectRange(half.metallicRange, 0.8f * (5.0f / 255), 0.8f * (250.0f / 255), "half metallic");
  EXPECT_FALSE(half.transmissionRange) << "no transmission texture";
  // The factors stay what glTF says: the runtime multiplies per texel.
  EXPECT_FLOAT_EQ(half.params.roughness, 0.5f);

  const Material& shared2 = scene.materials[1];
  expectRange(shared2.roughnessRange, 20.0f / 255, 200.0f / 255, "shared roughness");
  expectRange(shared2.metallicRange, 5.0f / 255, 250.0f / 255, "shared metallic");
  expectRange(shared2.transmissionRange, 0.5f * 0.2f, 0.5f * 0.8f, "shared transmission (R)");

  const Material& basisu = scene.materials[2];
  expectRange(basisu.roughnessRange, 20.0f / 255, 200.0f / 255, "basisu roughness");
  expectRange(basisu.metallicRange, 0.0f, 0.0f, "basisu metallic: factor 0");

  const Material& plain = scene.materials[3];
  EXPECT_FALSE(plain.roughnessRange || plain.metallicRange || plain.transmissionRange);
  EXPECT_EQ(plain.roughnessBounds(), glm::vec2(0.3f, 0.3f)) << "no texture: [factor, factor]";
}

// External file, data: URI, bufferView of a .gltf's .bin, bufferView of a GLB's BIN chunk: one
// image, four containers, one answer.
TEST(TextureRange, ImagesFromFilesDataUrisAndBufferViewsGiveTheSameRange) {
  TempDir dir;
  const std::vector<uint8_t> png = ormPng();
  writeFile(dir / "orm.png", png);
  std::vector<Scene> scenes;
  for (const char* container : {"file", "data uri", "gltf bufferView", "glb bufferView"}) {
    SCOPED_TRACE(container);
    GltfBuilder b;
    json& j = b.json();
    const std::string c = container;
    if (c == "file") {
      j["images"] = json::array({{{"uri", "orm.png"}}});
    } else if (c == "data uri") {
      j["images"] = json::array({{{"uri", "data:image/png;base64," + base64(png)}}});
    } else {
      const int view = b.addView(png.data(), png.size());
      j["images"] = json::array({{{"bufferView", view}, {"mimeType", "image/png"}}});
    }
    j["textures"] = json::array({{{"source", 0}}});
    b.addMaterial(material("m", 1.0, 1.0, 0));
    addTriangles(b);
    const fs::path path = c == "glb bufferView"
                              ? b.writeGlb(dir.path(), "orm.glb")
                              : b.writeGltf(dir.path(), "orm_" + std::to_string(scenes.size()));
    scenes.push_back(importGltf(path));
    const Material& m = scenes.back().materials.at(0);
    expectRange(m.roughnessRange, 20.0f / 255, 200.0f / 255, "roughness");
    expectRange(m.metallicRange, 5.0f / 255, 250.0f / 255, "metallic");
    EXPECT_TRUE(scenes.back().warnings.empty()) << joinWarnings(scenes.back());
  }
}

TEST(TextureRange, GreyAndSixteenBitImagesKeepTheirValues) {
  TempDir dir;
  // Grey: sampled as RGB, the one value is R, G and B alike.
  writeFile(dir / "grey.png", encodePng(2, 2, 1, 8, {30, 90, 60, 45}));
  // Grey + alpha: alpha is not a colour channel.
  writeFile(dir / "ga.png", encodePng(2, 1, 2, 8, {100, 0, 110, 255}));
  // 16 bits: 1 / 65535 and 65534 / 65535 would round to 0 and 1 at 8 bits.
  writeFile(dir / "deep.png", encodePng(2, 1, 3, 16, {0, 1, 65535, 7, 65534, 300}));
  // RGBA: alpha ignored, B at 255 = exactly 1.
  writeFile(dir / "rgba.png", encodePng(1, 2, 4, 8, {0, 0, 255, 3, 255, 0, 255, 0}));
  GltfBuilder b;
  json& j = b.json();
  j["images"] = json::array(
      {{{"uri", "grey.png"}}, {{"uri", "ga.png"}}, {{"uri", "deep.png"}}, {{"uri", "rgba.png"}}});
  j["textures"] = json::array({{{"source", 0}}, {{"source", 1}}, {{"source", 2}}, {{"source", 3}}});
  for (int t = 0; t < 4; ++t)
    b.addMaterial(material("m" + std::to_string(t), 1.0, 1.0, t));
  addTriangles(b);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "formats"));
  ASSERT_EQ(scene.materials.size(), 4u);
  expectRange(scene.materials[0].roughnessRange, 30.0f / 255, 90.0f / 255, "grey roughness");
  expectRange(scene.materials[0].metallicRange, 30.0f / 255, 90.0f / 255, "grey metallic");
  expectRange(scene.materials[1].roughnessRange, 100.0f / 255, 110.0f / 255, "grey+alpha");
  expectRange(scene.materials[2].roughnessRange, 1.0f / 65535, 65534.0f / 65535, "16-bit G");
  expectRange(scene.materials[2].metallicRange, 300.0f / 65535, 65535.0f / 65535, "16-bit B");
  expectRange(scene.materials[3].roughnessRange, 0.0f, 0.0f, "RGBA G");
  expectRange(scene.materials[3].metallicRange, 1.0f, 1.0f, "RGBA B");
}

// The scan takes texels in blocks of 16: extremes in the first texel, inside a full block and in
// the last, partial block must all count, for every channel layout.
TEST(TextureRange, EveryTexelCountsWhereverItSits) {
  TempDir dir;
  constexpr uint32_t kW = 37, kH = 3;  // 111 texels: 6 full blocks of 16, then 15
  struct Case {
    int channels;
    uint32_t lowAt, highAt;  // texel indices of the extremes
  };
  const std::vector<Case> cases = {{1, 0, kW * kH - 1}, {2, 40, 100}, {3, kW * kH - 1, 0},
                                   {3, 17, 110},        {4, 95, 33},  {4, 0, 110}};
  GltfBuilder b;
  json& j = b.json();
  j["images"] = json::array();
  j["textures"] = json::array();
  for (size_t k = 0; k < cases.size(); ++k) {
    const Case& c = cases[k];
    std::vector<uint16_t> samples(size_t(kW) * kH * size_t(c.channels), 128);
    // G (the grey value for 1-2 channels) low at lowAt, high at highAt; B the other way round.
    const size_t g = c.channels >= 3 ? 1 : 0;
    samples[c.lowAt * size_t(c.channels) + g] = 3;
    samples[c.highAt * size_t(c.channels) + g] = 250;
    if (c.channels >= 3) {
      samples[c.highAt * size_t(c.channels) + 2] = 4;
      samples[c.lowAt * size_t(c.channels) + 2] = 251;
    }
    const std::string name = "img" + std::to_string(k) + ".png";
    writeFile(dir / name, encodePng(kW, kH, c.channels, 8, samples));
    j["images"].push_back({{"uri", name}});
    j["textures"].push_back({{"source", k}});
    b.addMaterial(material("m" + std::to_string(k), 1.0, 1.0, int(k)));
  }
  addTriangles(b);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "blocks"));
  for (size_t k = 0; k < cases.size(); ++k) {
    SCOPED_TRACE("channels " + std::to_string(cases[k].channels) + ", low at " +
                 std::to_string(cases[k].lowAt) + ", high at " + std::to_string(cases[k].highAt));
    const Material& m = scene.materials.at(k);
    expectRange(m.roughnessRange, 3.0f / 255, 250.0f / 255, "roughness");
    if (cases[k].channels >= 3) {
      expectRange(m.metallicRange, 4.0f / 255, 251.0f / 255, "metallic");
    } else {
      expectRange(m.metallicRange, 3.0f / 255, 250.0f / 255, "metallic = grey");
    }
  }
}

TEST(TextureRange, UndecodableTextureWarnsNamingMaterialAndImageAndKeepsTheFactor) {
  TempDir dir;
  writeFile(dir / "junk.png", std::string("this is not an image"));
  // A valid signature and IHDR (stb_image's header check passes) but no pixel data.
  std::vector<uint8_t> truncated = ormPng();
  truncated.resize(8 + 25);
  writeFile(dir / "cut.png", truncated);
  GltfBuilder b;
  json& j = b.json();
  j["extensionsUsed"] = {"KHR_materials_transmission"};
  j["images"] = json::array({{{"uri", "junk.png"}}, {{"name", "cut"}, {"uri", "cut.png"}}});
  j["textures"] = json::array({{{"source", 0}}, {{"source", 1}}});
  b.addMaterial(material("tile", 1.0, 0.0, 0));
  json glass = material("glass", 0.0, 0.0, -1);
  glass["extensions"] = {{"KHR_materials_transmission",
                          {{"transmissionFactor", 1.0}, {"transmissionTexture", {{"index", 1}}}}}};
  b.addMaterial(glass);
  addTriangles(b);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "bad"));
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(containsAll(w, {"material 0 'tile': metallicRoughnessTexture image 0 ('junk.png') "
                              "cannot be decoded",
                              "roughness and metallic are taken as their factors"}))
      << w;
  EXPECT_TRUE(containsAll(w, {"material 1 'glass': transmissionTexture image 1 'cut' ('cut.png') "
                              "cannot be decoded",
                              "transmission is taken as its factor"}))
      << w;
  const Material& tile = scene.materials.at(0);
  EXPECT_FALSE(tile.roughnessRange || tile.metallicRange);
  EXPECT_EQ(tile.roughnessBounds(), glm::vec2(1.0f, 1.0f));
  EXPECT_FALSE(scene.materials.at(1).transmissionRange);
  // Both images are still source files the runtime will try to load.
  EXPECT_EQ(scene.sourceFiles.size(), 4u);
}

TEST(TextureRange, ClearcoatTexturesGiveTheirRanges) {
  TempDir dir;
  // ormPng: R in [0, 255] (clearcoat), G in [20, 200] (clearcoat roughness).
  writeFile(dir / "orm.png", ormPng());
  writeFile(dir / "t.png", transmissionPng());
  GltfBuilder b;
  json& j = b.json();
  j["extensionsUsed"] = {"KHR_materials_clearcoat"};
  j["images"] = json::array({{{"uri", "orm.png"}}, {{"uri", "t.png"}}});
  j["textures"] = json::array({{{"source", 0}}, {{"source", 1}}});
  json coat = material("coat", 1.0, 0.0, -1);
  coat["extensions"] = {{"KHR_materials_clearcoat",
                         {{"clearcoatFactor", 0.5},
                          {"clearcoatTexture", {{"index", 1}}},
                          {"clearcoatRoughnessFactor", 0.25},
                          {"clearcoatRoughnessTexture", {{"index", 0}}}}}};
  b.addMaterial(coat);
  addTriangles(b);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "coat"));
  EXPECT_TRUE(scene.warnings.empty()) << joinWarnings(scene);
  const Material& m = scene.materials.at(0);
  // clearcoatTexture R (t.png: [51, 204]), clearcoatRoughnessTexture G (orm.png: [20, 200]).
  expectRange(m.clearcoatRange, 0.5f * (51.0f / 255), 0.5f * (204.0f / 255), "clearcoat (R)");
  expectRange(m.clearcoatRoughnessRange, 0.25f * (20.0f / 255), 0.25f * (200.0f / 255),
              "clearcoat roughness (G)");
  EXPECT_FALSE(m.roughnessRange) << "no metallicRoughnessTexture";
  EXPECT_EQ(m.clearcoatBounds(), *m.clearcoatRange);
}

TEST(TextureRange, MaskAndBlendBaseColourKeepTheAlphaChannel) {
  TempDir dir;
  // 2 x 2 RGBA: alpha 0, 51, 204, 255 in reading order (row 0 is the image's top).
  writeFile(dir / "leaf.png",
            encodePng(2, 2, 4, 8, {9, 9, 9, 0, 9, 9, 9, 51, 9, 9, 9, 204, 9, 9, 9, 255}));
  writeFile(dir / "rgb.png", encodePng(1, 1, 3, 8, {1, 2, 3}));
  writeFile(dir / "deep.png", encodePng(2, 1, 2, 16, {0, 1, 0, 65534}));  // grey + alpha, 16 bit
  writeFile(dir / "junk.png", std::string("not an image"));
  GltfBuilder b;
  json& j = b.json();
  j["images"] = json::array(
      {{{"uri", "leaf.png"}}, {{"uri", "rgb.png"}}, {{"uri", "deep.png"}}, {{"uri", "junk.png"}}});
  j["samplers"] = json::array({{{"wrapS", 33071}, {"wrapT", 33648}}});
  j["textures"] = json::array({{{"source", 0}, {"sampler", 0}},
                               {{"source", 1}},
                               {{"source", 2}},
                               {{"source", 3}},
                               {{"source", 0}}});
  auto base = [](const std::string& name, const char* mode, int texture) {
    return json{{"name", name},
                {"alphaMode", mode},
                {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", texture}}}}}};
  };
  b.addMaterial(base("mask", "MASK", 0));
  b.addMaterial(base("blend", "BLEND", 4));  // same image, default sampler
  b.addMaterial(base("opaque", "OPAQUE", 0));
  b.addMaterial(base("rgb", "MASK", 1));
  b.addMaterial(base("deep", "BLEND", 2));
  b.addMaterial(base("junk", "MASK", 3));
  addTriangles(b);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "alpha"));
  ASSERT_EQ(scene.materials.size(), 6u);

  const Material& mask = scene.materials[0];
  ASSERT_TRUE(mask.alphaTexture.has_value());
  ASSERT_TRUE(mask.alphaTexture->alpha);
  const TexelChannel& a = *mask.alphaTexture->alpha;
  EXPECT_EQ(a.width, 2u);
  EXPECT_EQ(a.height, 2u);
  EXPECT_EQ(a.texels, (std::vector<uint16_t>{0, 51 * 257, 204 * 257, 65535}));
  EXPECT_EQ(mask.alphaTexture->wrapS, Wrap::ClampToEdge);
  EXPECT_EQ(mask.alphaTexture->wrapT, Wrap::MirroredRepeat);

  const Material& blend = scene.materials[1];
  ASSERT_TRUE(blend.alphaTexture.has_value());
  EXPECT_EQ(blend.alphaTexture->alpha, mask.alphaTexture->alpha) << "decoded once, shared";
  EXPECT_EQ(blend.alphaTexture->wrapS, Wrap::Repeat);
  EXPECT_EQ(blend.alphaTexture->wrapT, Wrap::Repeat);

  EXPECT_FALSE(scene.materials[2].alphaTexture) << "opaque: alpha is ignored";
  EXPECT_FALSE(scene.materials[3].alphaTexture) << "RGB: alpha is 1";
  const Material& deep = scene.materials[4];
  ASSERT_TRUE(deep.alphaTexture.has_value());
  EXPECT_EQ(deep.alphaTexture->alpha->texels, (std::vector<uint16_t>{1, 65534}));

  EXPECT_FALSE(scene.materials[5].alphaTexture);
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(containsAll(w, {"material 5 'junk': baseColorTexture image 3 ('junk.png') cannot "
                              "be decoded",
                              "shadow rays read its alpha as 1"}))
      << w;
}

TEST(TextureRange, ImageBufferViewOutsideItsBufferIsAnError) {
  TempDir dir;
  const std::vector<uint8_t> png = ormPng();
  GltfBuilder b;
  json& j = b.json();
  const int view = b.addView(png.data(), png.size());
  j["images"] = json::array({{{"name", "orm"}, {"bufferView", view}}});
  j["textures"] = json::array({{{"source", 0}}});
  b.addMaterial(material("m", 1.0, 1.0, 0));
  addTriangles(b);
  // One byte past the end of the buffer (the view starts at 0).
  const size_t bufferBytes = b.bin().size();
  j["bufferViews"][size_t(view)]["byteLength"] = bufferBytes + 1;
  const fs::path path = b.writeGltf(dir.path(), "view");
  std::string err = "(no error)";
  try {
    importGltf(path);
  } catch (const BakeError& e) {
    err = e.what();
  }
  EXPECT_TRUE(containsAll(err, {"view.gltf", "image 0 'orm'",
                                "bufferView " + std::to_string(view) + " (bytes 0 to " +
                                    std::to_string(bufferBytes + 1) + ") lies outside buffer 0 (" +
                                    std::to_string(bufferBytes) + " bytes)"}))
      << err;
}

}  // namespace
}  // namespace caustics::bake
