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

// The glTF ranges (core, KHR_materials_transmission, _ior, _specular, _clearcoat). The importer
// clamps or rejects; this guards the decision logic against IR built elsewhere.
std::optional<std::string> paramError(const MaterialParams& p) {
  if (auto e = outside01("metallic", p.metallic)) return e;
  if (auto e = outside01("roughness", p.roughness)) return e;
  if (auto e = outside01("transmission", p.transmission)) return e;
  if (auto e = outside01("specularFactor", p.specularFactor)) return e;
  if (auto e = outside01("clearcoat", p.clearcoat)) return e;
  if (auto e = outside01("clearcoatRoughness", p.clearcoatRoughness)) return e;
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

// A texture multiplies its factor by texels in [0, 1], so a range lies in [0, factor].
std::optional<std::string> rangeError(const char* name, const std::optional<glm::vec2>& range,
                                      const char* factorName, float factor) {
  if (!range) return std::nullopt;
  const glm::vec2 r = *range;
  if (std::isfinite(r[0]) && std::isfinite(r[1]) && 0.0f <= r[0] && r[0] <= r[1] &&
      r[1] <= factor) {
    return std::nullopt;
  }
  return std::string(name) + " [" + formatNumber(r[0]) + ", " + formatNumber(r[1]) +
         "] is not an interval within [0, " + factorName + " " + formatNumber(factor) + "]";
}

std::optional<std::string> materialError(const Material& m) {
  const MaterialParams& p = m.params;
  if (auto e = paramError(p)) return e;
  if (auto e = rangeError("roughnessRange", m.roughnessRange, "roughness", p.roughness)) return e;
  if (auto e = rangeError("metallicRange", m.metallicRange, "metallic", p.metallic)) return e;
  if (auto e =
          rangeError("transmissionRange", m.transmissionRange, "transmission", p.transmission)) {
    return e;
  }
  if (auto e = rangeError("clearcoatRange", m.clearcoatRange, "clearcoat", p.clearcoat)) return e;
  if (auto e = rangeError("clearcoatRoughnessRange", m.clearcoatRoughnessRange,
                          "clearcoatRoughness", p.clearcoatRoughness)) {
    return e;
  }
  return std::nullopt;
}

struct Decision {
  MaterialClass cls;
  uint32_t reasons;
};

// Rules 2-5 of docs/materials.md for the surface's smooth part (roughness <= the threshold),
// from the metallic and transmission ranges [lo, hi] over it: a class without a diffuse part
// (Specular) must hold at the most diffuse texel (lo), a specular part exists if the most
// specular texel (hi) has one.
Decision decideSmooth(const MaterialParams& p, glm::vec2 metallic, glm::vec2 transmission,
                      const ClassifyThresholds& t) {
  if (metallic[0] >= t.metal) return {MaterialClass::Specular, formats::kReasonMetal};
  if (transmission[0] >= t.transmission) {
    return {MaterialClass::Specular, formats::kReasonTransmissive};
  }
  const uint32_t present = (metallic[1] > 0 ? formats::kReasonMetal : 0u) |
                           (transmission[1] > 0 ? formats::kReasonTransmissive : 0u);
  // glTF: material = mix(dielectric, metal, metallic); KHR_materials_transmission puts
  // mix(diffuse, specular transmission, transmission) under the dielectric's specular layer, so
  // the diffuse base weighs (1 - metallic)(1 - transmission), largest at the range minima.
  const double diffuseWeight =
      (1.0 - static_cast<double>(metallic[0])) * (1.0 - static_cast<double>(transmission[0]));
  if (diffuseWeight < static_cast<double>(t.diffuseWeight)) {
    return {MaterialClass::Specular, present};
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
  return {cls, formats::kReasonDiffuseBase | layer | present};
}

bool varies(glm::vec2 range) {
  return range[0] < range[1];
}

// Rules 1-5 for the base material (everything under the clearcoat).
Decision decideBase(const Material& m, const ClassifyThresholds& t) {
  const glm::vec2 roughness = m.roughnessBounds();
  const glm::vec2 metallic = m.metallicBounds();
  const glm::vec2 transmission = m.transmissionBounds();
  // Rule 1: every texel rough. Only roughness was read, so only its texture counts.
  if (roughness[0] > t.specularRoughness) {
    return {MaterialClass::Diffuse,
            formats::kReasonRough | (varies(roughness) ? formats::kReasonTextureScaled : 0u)};
  }
  Decision d = decideSmooth(m.params, metallic, transmission, t);
  if (varies(roughness) || varies(metallic) || varies(transmission)) {
    d.reasons |= formats::kReasonTextureScaled;
  }
  if (roughness[1] <= t.specularRoughness || d.cls == MaterialClass::Diffuse) {
    // Every texel smooth; or the smooth texels have no specular part either, and the rough
    // ones never do: Diffuse throughout.
    if (roughness[1] > t.specularRoughness) d.reasons |= formats::kReasonRough;
    return d;
  }
  // The range straddles the threshold: the smooth texels reflect or refract caustic paths, the
  // rough ones receive caustic light like any rough surface. Both at once is Mixed.
  return {MaterialClass::Mixed, d.reasons | formats::kReasonRough};
}

// docs/materials.md explains every rule and threshold.
Decision decide(const Material& m, const ClassifyThresholds& t) {
  Decision d = decideBase(m, t);
  // Rule 6, KHR_materials_clearcoat: a dielectric coat (ior 1.5, F0 0.04) weighted by
  // clearcoat over the whole base. Where it is smooth it is a mirror layer of its own, whatever
  // lies beneath: lacquered wood or car paint over a rough base throws reflective caustics, so
  // the material is at least Mixed. It exists if some texel has a coat (clearcoat hi > 0) and
  // some texel's coat is smooth (clearcoatRoughness lo <= the threshold); correlation is
  // ignored, as for the base.
  const glm::vec2 coat = m.clearcoatBounds();
  const glm::vec2 coatRoughness = m.clearcoatRoughnessBounds();
  if (coat[1] > 0.0f && coatRoughness[0] <= t.specularRoughness) {
    d.reasons |= formats::kReasonClearcoat;
    if (varies(coat) || varies(coatRoughness)) d.reasons |= formats::kReasonTextureScaled;
    // A Specular base stays Specular: the coat adds a reflection, never a diffuse part.
    if (d.cls == MaterialClass::Diffuse) d.cls = MaterialClass::Mixed;
  }
  return d;
}

}  // namespace

void classifyMaterial(Material& m, const ClassifyThresholds& t) {
  if (auto e = thresholdError(t)) throw std::invalid_argument("classification thresholds: " + *e);
  if (auto e = materialError(m)) throw std::invalid_argument("material '" + m.name + "': " + *e);
  const Decision d = decide(m, t);
  m.cls = d.cls;
  m.reasons = d.reasons;
}

void classifyMaterials(Scene& scene, const ClassifyThresholds& t) {
  if (auto e = thresholdError(t)) throw BakeError(scene.gltfPath, "classification thresholds", *e);
  // Validate all first: a BakeError leaves every material as it was.
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    if (auto e = materialError(scene.materials[i])) {
      throw BakeError(scene.gltfPath,
                      "material " + std::to_string(i) + " '" + scene.materials[i].name + "'", *e);
    }
  }
  for (Material& m : scene.materials) {
    const Decision d = decide(m, t);
    m.cls = d.cls;
    m.reasons = d.reasons;
  }
}

}  // namespace caustics::bake
