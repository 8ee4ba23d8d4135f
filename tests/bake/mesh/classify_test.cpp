#include "caustics/bake/classify.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

#include "caustics/bake/error.h"

namespace caustics::bake {
namespace {

using formats::MaterialClass;
using namespace formats;  // kReason*

// glTF defaults except as given: metallic 1 and roughness 1 are glTF's defaults, so tests set
// what they mean explicitly.
Material material(float metallic, float roughness, float transmission = 0.0f, float ior = 1.5f) {
  Material m;
  m.name = "m";
  m.params.metallic = metallic;
  m.params.roughness = roughness;
  m.params.transmission = transmission;
  m.params.ior = ior;
  return m;
}

struct Result {
  MaterialClass cls;
  uint32_t reasons;
};
Result classify(Material m, const ClassifyThresholds& t = {}) {
  classifyMaterial(m, t);
  return {m.cls, m.reasons};
}

#define EXPECT_CLASS(result, expectedClass, expectedReasons)                       \
  do {                                                                             \
    const Result r_ = (result);                                                    \
    EXPECT_EQ(toStringForTest(r_.cls), toStringForTest(expectedClass));            \
    EXPECT_EQ(r_.reasons, static_cast<uint32_t>(expectedReasons))                  \
        << "got 0x" << std::hex << r_.reasons << ", want 0x" << (expectedReasons); \
  } while (0)

const char* toStringForTest(MaterialClass c) {
  switch (c) {
    case MaterialClass::Diffuse:
      return "Diffuse";
    case MaterialClass::Specular:
      return "Specular";
    case MaterialClass::Mixed:
      return "Mixed";
  }
  return "?";
}

TEST(Classify, RoughIsDiffuse) {
  EXPECT_CLASS(classify(material(1.0f, 0.5f)), MaterialClass::Diffuse, kReasonRough);
  EXPECT_CLASS(classify(material(0.0f, 1.0f)), MaterialClass::Diffuse, kReasonRough);
  // Rough glass too: a rough lobe spreads light, it makes no caustic.
  EXPECT_CLASS(classify(material(0.0f, 0.3f, 1.0f)), MaterialClass::Diffuse, kReasonRough);
}

TEST(Classify, SmoothMetalIsSpecular) {
  EXPECT_CLASS(classify(material(1.0f, 0.0f)), MaterialClass::Specular, kReasonMetal);
  EXPECT_CLASS(classify(material(0.95f, 0.05f)), MaterialClass::Specular, kReasonMetal);
}

TEST(Classify, GlassIsSpecular) {
  EXPECT_CLASS(classify(material(0.0f, 0.0f, 1.0f)), MaterialClass::Specular, kReasonTransmissive);
  EXPECT_CLASS(classify(material(0.0f, 0.0f, 1.0f, 2.42f)), MaterialClass::Specular,
               kReasonTransmissive);
}

TEST(Classify, SmoothPlasticIsMixed) {
  // A smooth dielectric: F0 = 0.04 specular layer over a full diffuse base.
  EXPECT_CLASS(classify(material(0.0f, 0.0f)), MaterialClass::Mixed,
               kReasonDielectricSpecular | kReasonDiffuseBase);
}

TEST(Classify, HalfMetalIsMixed) {
  EXPECT_CLASS(classify(material(0.5f, 0.05f)), MaterialClass::Mixed,
               kReasonMetal | kReasonDielectricSpecular | kReasonDiffuseBase);
  EXPECT_CLASS(classify(material(0.0f, 0.0f, 0.5f)), MaterialClass::Mixed,
               kReasonTransmissive | kReasonDielectricSpecular | kReasonDiffuseBase);
}

TEST(Classify, NegligibleDiffuseWeightIsSpecular) {
  // metallic 0.8, transmission 0.6: diffuse weight 0.2 * 0.4 = 0.08 < 0.1.
  EXPECT_CLASS(classify(material(0.8f, 0.0f, 0.6f)), MaterialClass::Specular,
               kReasonMetal | kReasonTransmissive);
}

TEST(Classify, KhrSpecularZeroIsDiffuse) {
  Material m = material(0.0f, 0.0f);
  m.params.specularFactor = 0.0f;
  EXPECT_CLASS(classify(m), MaterialClass::Diffuse, kReasonNoSpecular | kReasonDiffuseBase);
  m = material(0.0f, 0.0f);
  m.params.specularColor = {0, 0, 0};
  EXPECT_CLASS(classify(m), MaterialClass::Diffuse, kReasonNoSpecular | kReasonDiffuseBase);
  // One non-zero channel keeps the layer (max over channels, as KHR_materials_specular).
  m.params.specularColor = {0, 0, 0.5f};
  EXPECT_CLASS(classify(m), MaterialClass::Mixed, kReasonDielectricSpecular | kReasonDiffuseBase);
  // The extension leaves the metal lobe alone: a half metal stays mixed.
  m = material(0.5f, 0.0f);
  m.params.specularFactor = 0.0f;
  EXPECT_CLASS(classify(m), MaterialClass::Mixed,
               kReasonMetal | kReasonNoSpecular | kReasonDiffuseBase);
}

TEST(Classify, IorOneHasNoDielectricReflection) {
  EXPECT_CLASS(classify(material(0.0f, 0.0f, 0.0f, 1.0f)), MaterialClass::Diffuse,
               kReasonNoSpecular | kReasonDiffuseBase);
  // ior 0 is KHR_materials_ior's specular-glossiness mode: F0 = 1.
  EXPECT_CLASS(classify(material(0.0f, 0.0f, 0.0f, 0.0f)), MaterialClass::Mixed,
               kReasonDielectricSpecular | kReasonDiffuseBase);
  // Just above 1: a faint but real layer.
  EXPECT_CLASS(classify(material(0.0f, 0.0f, 0.0f, 1.01f)), MaterialClass::Mixed,
               kReasonDielectricSpecular | kReasonDiffuseBase);
}

TEST(Classify, ThresholdBoundaries) {
  const ClassifyThresholds t;  // 0.1, 0.9, 0.9, 0.1
  // roughness == threshold is still specular (<=), the next float above is rough.
  EXPECT_CLASS(classify(material(1.0f, t.specularRoughness), t), MaterialClass::Specular,
               kReasonMetal);
  EXPECT_CLASS(classify(material(1.0f, std::nextafter(t.specularRoughness, 1.0f)), t),
               MaterialClass::Diffuse, kReasonRough);
  // metallic == metal threshold: a conductor; just below: mixed.
  EXPECT_CLASS(classify(material(t.metal, 0.0f), t), MaterialClass::Specular, kReasonMetal);
  EXPECT_CLASS(classify(material(std::nextafter(t.metal, 0.0f), 0.0f), t), MaterialClass::Mixed,
               kReasonMetal | kReasonDielectricSpecular | kReasonDiffuseBase);
  EXPECT_CLASS(classify(material(0.0f, 0.0f, t.transmission), t), MaterialClass::Specular,
               kReasonTransmissive);
  EXPECT_CLASS(classify(material(0.0f, 0.0f, std::nextafter(t.transmission, 0.0f)), t),
               MaterialClass::Mixed,
               kReasonTransmissive | kReasonDielectricSpecular | kReasonDiffuseBase);
  // Diffuse weight exactly at the threshold is kept (not <): (1 - 0.5)(1 - 0.5) = 0.25.
  ClassifyThresholds wide;
  wide.diffuseWeight = 0.25f;
  EXPECT_CLASS(classify(material(0.5f, 0.0f, 0.5f), wide), MaterialClass::Mixed,
               kReasonMetal | kReasonTransmissive | kReasonDielectricSpecular | kReasonDiffuseBase);
  EXPECT_CLASS(classify(material(0.5f, 0.0f, std::nextafter(0.5f, 1.0f)), wide),
               MaterialClass::Specular, kReasonMetal | kReasonTransmissive);
}

// --- texture ranges (docs/materials.md, "Textures") ----------------------------------------

// A material whose textures give these [lo, hi] ranges (factor = hi, as an importer computes
// factor x texel range with a texel at 1).
Material textured(glm::vec2 roughness, glm::vec2 metallic = {0, 0}, glm::vec2 transmission = {0, 0},
                  float ior = 1.5f) {
  Material m = material(metallic[1], roughness[1], transmission[1], ior);
  m.roughnessRange = roughness;
  m.metallicRange = metallic;
  m.transmissionRange = transmission;
  return m;
}

TEST(Classify, RoughnessRangeEntirelyAboveTheThresholdIsDiffuse) {
  EXPECT_CLASS(classify(textured({0.2f, 0.9f}, {1, 1})), MaterialClass::Diffuse,
               kReasonRough | kReasonTextureScaled);
  // A uniform texture is no variation: the class is the factor's.
  EXPECT_CLASS(classify(textured({0.3f, 0.3f}, {1, 1})), MaterialClass::Diffuse, kReasonRough);
  // Rule 1 reads roughness only: a varying metallic texture on a rough surface changes nothing.
  EXPECT_CLASS(classify(textured({0.5f, 0.5f}, {0, 1})), MaterialClass::Diffuse, kReasonRough);
}

TEST(Classify, SmoothRangeUsesTheMinimaForSpecularAndTheMaximaForPresence) {
  // Every texel smooth and at least 0.9 metal: no diffuse part anywhere.
  EXPECT_CLASS(classify(textured({0.0f, 0.05f}, {0.95f, 1.0f})), MaterialClass::Specular,
               kReasonMetal | kReasonTextureScaled);
  // Texels at metallic 0.5 keep a diffuse base: Mixed.
  EXPECT_CLASS(
      classify(textured({0, 0}, {0.5f, 1.0f})), MaterialClass::Mixed,
      kReasonMetal | kReasonDielectricSpecular | kReasonDiffuseBase | kReasonTextureScaled);
  // A metal mask on a dielectric with its specular layer off: the metal texels still reflect.
  Material mask = textured({0, 0}, {0, 1});
  mask.params.specularFactor = 0.0f;
  EXPECT_CLASS(classify(mask), MaterialClass::Mixed,
               kReasonMetal | kReasonNoSpecular | kReasonDiffuseBase | kReasonTextureScaled);
  // The same mask but all texels 0 (a black texture): no metal part, dielectric off: Diffuse.
  mask.metallicRange = glm::vec2(0, 0);
  EXPECT_CLASS(classify(mask), MaterialClass::Diffuse, kReasonNoSpecular | kReasonDiffuseBase);
  // Transmission: every texel >= 0.9 is glass; a [0, 1] mask is glass on a diffuse base.
  EXPECT_CLASS(classify(textured({0, 0}, {0, 0}, {0.9f, 1.0f})), MaterialClass::Specular,
               kReasonTransmissive | kReasonTextureScaled);
  EXPECT_CLASS(
      classify(textured({0, 0}, {0, 0}, {0, 1})), MaterialClass::Mixed,
      kReasonTransmissive | kReasonDielectricSpecular | kReasonDiffuseBase | kReasonTextureScaled);
  // Diffuse weight at the range minima: (1 - 0.8)(1 - 0.6) = 0.08 < 0.1 even though the maxima
  // would give 0; the minima 0.5 and 0.5 give 0.25: a diffuse part.
  EXPECT_CLASS(classify(textured({0, 0}, {0.8f, 0.9f}, {0.6f, 0.7f})), MaterialClass::Specular,
               kReasonMetal | kReasonTransmissive | kReasonTextureScaled);
  EXPECT_CLASS(classify(textured({0, 0}, {0.5f, 0.9f}, {0.5f, 0.7f})), MaterialClass::Mixed,
               kReasonMetal | kReasonTransmissive | kReasonDielectricSpecular | kReasonDiffuseBase |
                   kReasonTextureScaled);
}

TEST(Classify, RoughnessRangeStraddlingTheThresholdIsMixed) {
  // TransmissionRoughnessTest's tiles: roughness factor 1, texture G from 0 to 1, transmission 1.
  EXPECT_CLASS(classify(textured({0, 1}, {0, 0}, {1, 1})), MaterialClass::Mixed,
               kReasonRough | kReasonTransmissive | kReasonTextureScaled);
  // ... and its mirror row: metallic 1.
  EXPECT_CLASS(classify(textured({0, 1}, {1, 1})), MaterialClass::Mixed,
               kReasonRough | kReasonMetal | kReasonTextureScaled);
  // A plastic with smooth patches: those reflect (F0 0.04), the rest is rough.
  EXPECT_CLASS(
      classify(textured({0.05f, 0.8f})), MaterialClass::Mixed,
      kReasonRough | kReasonDielectricSpecular | kReasonDiffuseBase | kReasonTextureScaled);
  // Smooth texels without any specular part (ior 1, no metal, no transmission): nothing on the
  // surface continues a caustic path, so it stays Diffuse.
  EXPECT_CLASS(classify(textured({0, 1}, {0, 0}, {0, 0}, 1.0f)), MaterialClass::Diffuse,
               kReasonRough | kReasonNoSpecular | kReasonDiffuseBase | kReasonTextureScaled);
}

TEST(Classify, RoughnessRangeThresholdBoundaries) {
  const ClassifyThresholds t;
  const float above = std::nextafter(t.specularRoughness, 1.0f);
  // hi == threshold: every texel specular (<=), not a straddle.
  EXPECT_CLASS(classify(textured({0, t.specularRoughness}, {1, 1}), t), MaterialClass::Specular,
               kReasonMetal | kReasonTextureScaled);
  // hi just above: a straddle.
  EXPECT_CLASS(classify(textured({0, above}, {1, 1}), t), MaterialClass::Mixed,
               kReasonRough | kReasonMetal | kReasonTextureScaled);
  // lo == threshold still has specular texels; lo just above has none.
  EXPECT_CLASS(classify(textured({t.specularRoughness, 1}, {1, 1}), t), MaterialClass::Mixed,
               kReasonRough | kReasonMetal | kReasonTextureScaled);
  EXPECT_CLASS(classify(textured({above, 1}, {1, 1}), t), MaterialClass::Diffuse,
               kReasonRough | kReasonTextureScaled);
  // metallic lo == the metal threshold: Specular; just below: Mixed.
  EXPECT_CLASS(classify(textured({0, 0}, {t.metal, 1}), t), MaterialClass::Specular,
               kReasonMetal | kReasonTextureScaled);
  EXPECT_CLASS(
      classify(textured({0, 0}, {std::nextafter(t.metal, 0.0f), 1}), t), MaterialClass::Mixed,
      kReasonMetal | kReasonDielectricSpecular | kReasonDiffuseBase | kReasonTextureScaled);
}

TEST(Classify, ImageIndicesAloneDoNotChangeTheClass) {
  // An image the importer could not decode leaves no range: the factors hold (the runtime
  // treats the image as missing), and nothing varies.
  Material m = material(0.0f, 0.8f);
  m.params.metallicRoughnessImage = 2;
  m.params.transmissionImage = 1;
  EXPECT_CLASS(classify(m), MaterialClass::Diffuse, kReasonRough);
  m = material(1.0f, 0.0f);
  m.params.metallicRoughnessImage = 0;
  EXPECT_CLASS(classify(m), MaterialClass::Specular, kReasonMetal);
}

TEST(Classify, RangesOutsideZeroToTheFactorAreErrors) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const glm::vec2 bad : {glm::vec2(0.5f, 0.2f), glm::vec2(-0.1f, 0.5f), glm::vec2(0.0f, 0.7f),
                              glm::vec2(nan, 0.5f)}) {
    Material m = material(0.0f, 0.6f);  // roughness factor 0.6: the range must lie in [0, 0.6]
    m.roughnessRange = bad;
    EXPECT_THROW(classify(m), std::invalid_argument) << bad.x << ", " << bad.y;
  }
  Scene scene;
  scene.gltfPath = "scene.gltf";
  scene.materials = {material(1.0f, 0.0f), material(0.5f, 0.0f)};
  scene.materials[1].name = "Masked";
  scene.materials[1].metallicRange = glm::vec2(0.0f, 1.0f);
  try {
    classifyMaterials(scene);
    ADD_FAILURE() << "no error for metallicRange [0, 1] with metallic 0.5";
  } catch (const BakeError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("scene.gltf: material 1 'Masked': metallicRange [0, 1] is not an "
                           "interval within [0, metallic 0.5]"),
              std::string::npos)
        << message;
  }
  EXPECT_EQ(scene.materials[0].reasons, 0u) << "validated before any change";
}

TEST(Classify, InvalidParametersAndThresholdsAreErrors) {
  Material m = material(1.5f, 0.0f);
  EXPECT_THROW(classify(m), std::invalid_argument);
  m = material(0.0f, std::numeric_limits<float>::quiet_NaN());
  EXPECT_THROW(classify(m), std::invalid_argument);
  m = material(0.0f, 0.0f, 0.0f, 0.5f);  // ior in (0, 1)
  EXPECT_THROW(classify(m), std::invalid_argument);
  m = material(0.0f, 0.0f);
  m.params.specularColor = {1, -1, 1};
  EXPECT_THROW(classify(m), std::invalid_argument);
  ClassifyThresholds t;
  t.metal = 2.0f;
  EXPECT_THROW(classify(material(1, 0), t), std::invalid_argument);

  Scene scene;
  scene.gltfPath = "scene.gltf";
  scene.materials = {material(1.0f, 0.0f), material(0.0f, 0.0f, -0.1f)};
  scene.materials[1].name = "Broken";
  try {
    classifyMaterials(scene);
    ADD_FAILURE() << "no error for transmission -0.1";
  } catch (const BakeError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("scene.gltf: material 1 'Broken': transmission -0.1 is outside [0, 1]"),
              std::string::npos)
        << message;
  }
  // Validated before any change: material 0 is untouched.
  EXPECT_EQ(scene.materials[0].reasons, 0u);
}

TEST(Classify, ClassifyMaterialsClassifiesEveryMaterial) {
  Scene scene;
  scene.materials = {material(1.0f, 0.0f), material(0.0f, 1.0f), material(0.0f, 0.0f)};
  classifyMaterials(scene);
  EXPECT_EQ(scene.materials[0].cls, MaterialClass::Specular);
  EXPECT_EQ(scene.materials[1].cls, MaterialClass::Diffuse);
  EXPECT_EQ(scene.materials[2].cls, MaterialClass::Mixed);
}

// --- KHR_materials_clearcoat, alphaMode, dispersion ---------------------------------------------

Material coated(Material m, float clearcoat, float clearcoatRoughness) {
  m.params.clearcoat = clearcoat;
  m.params.clearcoatRoughness = clearcoatRoughness;
  return m;
}

TEST(Classify, SmoothClearcoatMakesARoughOrDiffuseBaseMixed) {
  // Lacquered wood: a rough dielectric base (Diffuse alone) under a smooth coat.
  EXPECT_CLASS(classify(coated(material(0.0f, 0.8f), 1.0f, 0.0f)), MaterialClass::Mixed,
               kReasonRough | kReasonClearcoat);
  // Car paint: a rough metallic flake base, a faint coat still counts (any clearcoat > 0).
  EXPECT_CLASS(classify(coated(material(1.0f, 0.6f), 0.05f, 0.03f)), MaterialClass::Mixed,
               kReasonRough | kReasonClearcoat);
  // A coat over a base without any specular layer (ior 1, specular off): Mixed too.
  Material flat = coated(material(0.0f, 0.0f, 0.0f, 1.0f), 1.0f, 0.0f);
  EXPECT_CLASS(classify(flat), MaterialClass::Mixed,
               kReasonNoSpecular | kReasonDiffuseBase | kReasonClearcoat);
  // Controls: the same bases without the coat, with a rough coat, or a coat of weight 0.
  EXPECT_CLASS(classify(material(0.0f, 0.8f)), MaterialClass::Diffuse, kReasonRough);
  EXPECT_CLASS(classify(coated(material(0.0f, 0.8f), 1.0f, 0.5f)), MaterialClass::Diffuse,
               kReasonRough);
  EXPECT_CLASS(classify(coated(material(0.0f, 0.8f), 0.0f, 0.0f)), MaterialClass::Diffuse,
               kReasonRough);
}

TEST(Classify, ClearcoatKeepsSpecularAndMixedBasesAndAddsItsReason) {
  // A coat never adds a diffuse part: coated chrome stays Specular.
  EXPECT_CLASS(classify(coated(material(1.0f, 0.0f), 1.0f, 0.0f)), MaterialClass::Specular,
               kReasonMetal | kReasonClearcoat);
  EXPECT_CLASS(classify(coated(material(0.0f, 0.0f), 0.5f, 0.1f)), MaterialClass::Mixed,
               kReasonDielectricSpecular | kReasonDiffuseBase | kReasonClearcoat);
}

TEST(Classify, ClearcoatRoughnessUsesTheSpecularThreshold) {
  const ClassifyThresholds t;
  const float above = std::nextafter(t.specularRoughness, 1.0f);
  EXPECT_CLASS(classify(coated(material(0.0f, 1.0f), 1.0f, t.specularRoughness), t),
               MaterialClass::Mixed, kReasonRough | kReasonClearcoat);
  EXPECT_CLASS(classify(coated(material(0.0f, 1.0f), 1.0f, above), t), MaterialClass::Diffuse,
               kReasonRough);
  // A looser threshold admits the rougher coat.
  ClassifyThresholds loose;
  loose.specularRoughness = 0.3f;
  EXPECT_CLASS(classify(coated(material(0.0f, 1.0f), 1.0f, 0.25f), loose), MaterialClass::Mixed,
               kReasonRough | kReasonClearcoat);
}

TEST(Classify, ClearcoatTextureRangesDecideWhereTheCoatIs) {
  // ToyCar: clearcoatFactor 1 and a clearcoatTexture masking the body: some texels coated.
  Material body = coated(material(0.0f, 0.9f), 1.0f, 0.0f);
  body.clearcoatRange = glm::vec2(0.0f, 1.0f);
  EXPECT_CLASS(classify(body), MaterialClass::Mixed,
               kReasonRough | kReasonClearcoat | kReasonTextureScaled);
  // A black coat texture: no texel is coated.
  body.clearcoatRange = glm::vec2(0.0f, 0.0f);
  EXPECT_CLASS(classify(body), MaterialClass::Diffuse, kReasonRough);
  // Coat roughness from a texture: smooth somewhere is enough; rough everywhere is not.
  Material rough = coated(material(0.0f, 0.9f), 1.0f, 1.0f);
  rough.clearcoatRoughnessRange = glm::vec2(0.05f, 0.8f);
  EXPECT_CLASS(classify(rough), MaterialClass::Mixed,
               kReasonRough | kReasonClearcoat | kReasonTextureScaled);
  rough.clearcoatRoughnessRange = glm::vec2(0.2f, 0.8f);
  EXPECT_CLASS(classify(rough), MaterialClass::Diffuse, kReasonRough);
  // A uniform texture is no variation.
  rough.clearcoatRoughnessRange = glm::vec2(0.05f, 0.05f);
  EXPECT_CLASS(classify(rough), MaterialClass::Mixed, kReasonRough | kReasonClearcoat);
}

TEST(Classify, InvalidClearcoatIsAnError) {
  EXPECT_THROW(classify(coated(material(0.0f, 0.5f), 1.5f, 0.0f)), std::invalid_argument);
  EXPECT_THROW(classify(coated(material(0.0f, 0.5f), 1.0f, -0.1f)), std::invalid_argument);
  EXPECT_THROW(classify(coated(material(0.0f, 0.5f), std::numeric_limits<float>::quiet_NaN(), 0)),
               std::invalid_argument);
  Material m = coated(material(0.0f, 0.5f), 0.5f, 0.0f);
  m.clearcoatRange = glm::vec2(0.0f, 0.75f);  // above its factor 0.5
  EXPECT_THROW(classify(m), std::invalid_argument);
  Scene scene;
  scene.gltfPath = "coat.gltf";
  scene.materials = {coated(material(0.0f, 0.5f), 0.5f, 0.2f)};
  scene.materials[0].name = "Lacquer";
  scene.materials[0].clearcoatRoughnessRange = glm::vec2(0.1f, 0.3f);
  try {
    classifyMaterials(scene);
    ADD_FAILURE() << "no error for clearcoatRoughnessRange [0.1, 0.3] with factor 0.2";
  } catch (const BakeError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("coat.gltf: material 0 'Lacquer': clearcoatRoughnessRange [0.1, 0.3] "
                           "is not an interval within [0, clearcoatRoughness 0.2]"),
              std::string::npos)
        << message;
  }
}

TEST(Classify, AlphaModeAndDispersionDoNotChangeTheClass) {
  // Alpha decides where a surface is, not what it is: a masked or blended material keeps the
  // class of its opaque texels (docs/materials.md); dispersion only splits a refraction.
  for (const Material& base : {material(1.0f, 0.0f), material(0.0f, 0.0f, 1.0f),
                               material(0.0f, 0.0f), material(0.0f, 0.7f)}) {
    const Result reference = classify(base);
    Material m = base;
    m.params.alphaMode = formats::AlphaMode::Mask;
    m.params.alphaCutoff = 0.9f;
    m.params.baseColor[3] = 0.1f;
    EXPECT_CLASS(classify(m), reference.cls, reference.reasons);
    m.params.alphaMode = formats::AlphaMode::Blend;
    EXPECT_CLASS(classify(m), reference.cls, reference.reasons);
    m = base;
    m.params.dispersion = 0.5f;
    EXPECT_CLASS(classify(m), reference.cls, reference.reasons);
  }
}

}  // namespace
}  // namespace caustics::bake
