// The interface rule (issue "One glTF material model in every pass", docs/materials.md): what
// happens where a path meets a specular or mixed surface, one definition for the caustic trace
// and the photon-map camera paths (common/specular_event.glsl) and observation
// (passes/observation.rgen.glsl), compiled as GLSL and as C++ (tests/shaders).
//
// The glTF metallic-roughness material with KHR_materials_transmission, _ior, _specular, _volume:
// - metal part (metallic): reflects F_Schlick(baseColor, cos) (glTF's conductor Fresnel);
// - dielectric part (1 - metallic): its specular layer reflects F * specularFactor *
//   specularColor with F the exact dielectric Fresnel at the IOR (not Schlick: they differ by up
//   to 20 % at 60 degrees); of the rest (1 - F), the share `transmission` is transmitted, tinted
//   by baseColor, and the remainder is the diffuse base (shaded elsewhere);
// - a thin wall (no KHR_materials_volume, thickness 0) transmits without bending: eta is taken as
//   entering (1 / ior) for F, the direction is kept, and no medium is entered: one Fresnel event
//   per wall crossing (the thin-wall model; a real pane's second interface and internal
//   reflections are folded into that one event);
// - a volume boundary refracts with eta = 1 / ior entering, ior leaving (Snell);
// - KHR_materials_clearcoat: a dielectric coat of IOR 1.5 over all of it reflects
//   clearcoat * F_c(cos) (coatReflectance) and passes 1 - clearcoat * F_c to the layers below.
#ifndef CAUSTICS_SHADERS_SHARED_INTERFACE_H
#define CAUSTICS_SHADERS_SHARED_INTERFACE_H

#include "shared/optics.h"

#ifdef __cplusplus
namespace caustics::shader {
#endif

// The two lobes of an interface: reflection and transmission weights (linear RGB, each <= 1),
// eta = n_incident / n_transmitted for the transmitted direction (1 for a thin wall: no bending).
struct InterfaceLobes {
  vec3 reflect;
  vec3 transmit;
  float eta;
  uint thin;  // 1: a thin wall (transmission keeps the direction and the medium)
};

// cosI: cosine between -d and the (micro) normal on the incident side; entering: the path enters
// the material's volume (by its geometric front).
CAUSTICS_FN InterfaceLobes interfaceLobes(vec3 baseColor, float metallic, float transmission,
                                          float ior, float specularFactor, vec3 specularColor,
                                          float thickness, bool entering, float cosI) {
  InterfaceLobes l;
  float n = max(ior, 1.0f);
  l.thin = thickness <= 0.0f ? 1u : 0u;
  l.eta = (entering || l.thin != 0u) ? 1.0f / n : n;
  float f = fresnelDielectric(cosI, l.eta);
  l.reflect = metallic * fresnelSchlick(baseColor, cosI) +
              (1.0f - metallic) * f * specularFactor * specularColor;
  l.transmit = (1.0f - metallic) * transmission * (1.0f - f) * baseColor;
  if (l.thin != 0u) l.eta = 1.0f;
  return l;
}

// The diffuse base's share at the same point (a mixed surface's Lambertian part, times
// baseColor): what the dielectric layer neither reflects nor transmits.
CAUSTICS_FN float interfaceDiffuse(float metallic, float transmission, float ior, float thickness,
                                   bool entering, float cosI) {
  float n = max(ior, 1.0f);
  float eta = (entering || thickness <= 0.0f) ? 1.0f / n : n;
  return (1.0f - metallic) * (1.0f - transmission) * (1.0f - fresnelDielectric(cosI, eta));
}

// KHR_materials_clearcoat's coat: IOR 1.5 (the extension's fixed value), reflectance
// clearcoat * F_c(cosI) with F_c the exact dielectric Fresnel from air (not the extension's
// Schlick with F0 = 0.04: the same at normal incidence, up to 20 % apart at 60 degrees), as every
// other dielectric interface here. The layers below receive 1 - clearcoat * F_c.
CAUSTICS_FN float coatReflectance(float clearcoat, float cosI) {
  return clearcoat > 0.0f ? clearcoat * fresnelDielectric(cosI, 1.0f / 1.5f) : 0.0f;
}

#ifdef __cplusplus
}  // namespace caustics::shader
#endif

#endif  // CAUSTICS_SHADERS_SHARED_INTERFACE_H
