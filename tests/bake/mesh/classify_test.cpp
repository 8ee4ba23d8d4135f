#include "caustics/bake/classify.h"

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

TEST(Classify, TexturesFlagThatTheyCanLowerTheFactors) {
  Material m = material(1.0f, 0.0f);
  m.params.metallicRoughnessImage = 0;
  EXPECT_CLASS(classify(m), MaterialClass::Specular, kReasonMetal | kReasonTextureScaled);
  m = material(0.0f, 0.8f);
  m.params.metallicRoughnessImage = 2;
  EXPECT_CLASS(classify(m), MaterialClass::Diffuse, kReasonRough | kReasonTextureScaled);
  // Both factors 0: the texture cannot change anything.
  m = material(0.0f, 0.0f);
  m.params.metallicRoughnessImage = 2;
  EXPECT_CLASS(classify(m), MaterialClass::Mixed, kReasonDielectricSpecular | kReasonDiffuseBase);
  m = material(0.0f, 0.0f, 1.0f);
  m.params.transmissionImage = 1;
  EXPECT_CLASS(classify(m), MaterialClass::Specular, kReasonTransmissive | kReasonTextureScaled);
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

}  // namespace
}  // namespace caustics::bake
