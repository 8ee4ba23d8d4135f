#include "caustics/bake/classify.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include "caustics/bake/error.h"

namespace caustics::bake {
namespace {

using formats::MaterialClass;
using formats::MaterialParams;

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

std::optional<std::string> outside01(const char* name, float v) {
  if (std::isfinite(v) && v >= 0.0f && v <= 1.0f) return std::nullopt;
  return std::string(name) + " " + formatNumber(v) + " is outside [0, 1]";
}

std::optional<std::string> thresholdError(const ClassifyThresholds& t) {
  if (auto e = outside01("specularRoughness", t.specularRoughness)) return e;
  if (auto e = outside01("metal", t.metal)) return e;
  if (auto e = outside01("transmission", t.transmission)) return e;
  if (auto e = outside01("diffuseWeight", t.diffuseWeight)) return e;
  return std::nullopt;
}

// The glTF ranges (core, KHR_materials_transmission, _ior, _specular). The importer clamps or
// rejects; this guards the decision logic against IR built elsewhere.
std::optional<std::string> paramError(const MaterialParams& p) {
  if (auto e = outside01("metallic", p.metallic)) return e;
  if (auto e = outside01("roughness", p.roughness)) return e;
  if (auto e = outside01("transmission", p.transmission)) return e;
  if (auto e = outside01("specularFactor", p.specularFactor)) return e;
  // KHR_materials_ior: ior >= 1, or exactly 0 (the specular-glossiness mode: ior = infinity).
  if (!(std::isfinite(p.ior) && (p.ior >= 1.0f || p.ior == 0.0f))) {
    return "ior " + formatNumber(p.ior) + " is neither 0 nor >= 1";
  }
  for (const float c : p.specularColor) {
    if (!(std::isfinite(c) && c >= 0.0f)) {
      return "specularColor component " + formatNumber(c) + " is negative or not finite";
    }
  }
  return std::nullopt;
}

struct Decision {
  MaterialClass cls;
  uint32_t reasons;
};

// docs/materials.md explains every rule and threshold.
Decision decide(const MaterialParams& p, const ClassifyThresholds& t) {
  // Textures multiply the factors, so the factors are the upper bounds the texels can reach.
  const bool textureScales =
      (p.metallicRoughnessImage >= 0 && (p.metallic > 0 || p.roughness > 0)) ||
      (p.transmissionImage >= 0 && p.transmission > 0);
  const uint32_t textured = textureScales ? formats::kReasonTextureScaled : 0u;

  if (p.roughness > t.specularRoughness) {
    return {MaterialClass::Diffuse, formats::kReasonRough | textured};
  }
  if (p.metallic >= t.metal) return {MaterialClass::Specular, formats::kReasonMetal | textured};
  if (p.transmission >= t.transmission) {
    return {MaterialClass::Specular, formats::kReasonTransmissive | textured};
  }
  const uint32_t present = (p.metallic > 0 ? formats::kReasonMetal : 0u) |
                           (p.transmission > 0 ? formats::kReasonTransmissive : 0u);
  // glTF: material = mix(dielectric, metal, metallic); KHR_materials_transmission puts
  // mix(diffuse, specular transmission, transmission) under the dielectric's specular layer, so
  // the diffuse base weighs (1 - metallic)(1 - transmission).
  const double diffuseWeight =
      (1.0 - static_cast<double>(p.metallic)) * (1.0 - static_cast<double>(p.transmission));
  if (diffuseWeight < static_cast<double>(t.diffuseWeight)) {
    return {MaterialClass::Specular, present | textured};
  }
  // KHR_materials_specular: the dielectric layer's F0 = min(F0(ior) * specularColor, 1) *
  // specularFactor, with F0(ior) = ((ior - 1) / (ior + 1))^2 (0.04 at ior 1.5, 1 at ior 0).
  // At ior 1 there is no interface and hence no reflection at all; we follow the physics there,
  // not the Schlick term's grazing reflection (F90 = specularFactor), which is an artefact.
  const double ior = p.ior;
  const double f0 = ((ior - 1.0) / (ior + 1.0)) * ((ior - 1.0) / (ior + 1.0));
  const double maxColor = std::max({p.specularColor[0], p.specularColor[1], p.specularColor[2]});
  const double dielectric = static_cast<double>(p.specularFactor) * std::min(1.0, f0 * maxColor);
  const uint32_t layer =
      dielectric > 0.0 ? formats::kReasonDielectricSpecular : formats::kReasonNoSpecular;
  // KHR_materials_specular leaves the metal lobe alone, and transmission is a specular lobe of
  // its own: either keeps the material mixed when the dielectric layer is off.
  const MaterialClass cls =
      dielectric > 0.0 || present != 0 ? MaterialClass::Mixed : MaterialClass::Diffuse;
  return {cls, formats::kReasonDiffuseBase | layer | present | textured};
}

}  // namespace

void classifyMaterial(Material& m, const ClassifyThresholds& t) {
  if (auto e = thresholdError(t)) throw std::invalid_argument("classification thresholds: " + *e);
  if (auto e = paramError(m.params))
    throw std::invalid_argument("material '" + m.name + "': " + *e);
  const Decision d = decide(m.params, t);
  m.cls = d.cls;
  m.reasons = d.reasons;
}

void classifyMaterials(Scene& scene, const ClassifyThresholds& t) {
  if (auto e = thresholdError(t)) throw BakeError(scene.gltfPath, "classification thresholds", *e);
  // Validate all first: a BakeError leaves every material as it was.
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (auto e = paramError(scene.materials[i].params)) {
      throw BakeError(scene.gltfPath,
                      "material " + std::to_string(i) + " '" + scene.materials[i].name + "'", *e);
    }
  }
  for (Material& m : scene.materials) {
    const Decision d = decide(m.params, t);
    m.cls = d.cls;
    m.reasons = d.reasons;
  }
}

}  // namespace caustics::bake
