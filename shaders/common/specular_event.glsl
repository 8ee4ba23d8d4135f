// One specular event of a path, shared by the light paths of caustic_trace
// (caustic_trace_body.glsl) and the camera paths of photon_map (photon_map.rgen.glsl), so both
// follow the same rules (method.md, "Illumination caustics" / "Mixed caustics"): the micro normal
// (GGX VNDF for rough-but-specular lobes), then reflect or refract chosen by Fresnel, then Russian
// roulette. What differs between the two paths stays at the call site: a light path carries flux, a
// camera path importance with its ray cone (which needs the returned lobe and eta). Include after
// shared/scene_types.h, shared/optics.h and common/material.glsl, and after the includer defines `float rnd()` (its
// path's random stream), `float maxComponent(vec3)` and `const uint kNoMedium`.
#ifndef CAUSTICS_COMMON_SPECULAR_EVENT_GLSL
#define CAUSTICS_COMMON_SPECULAR_EVENT_GLSL

#include "shared/interface.h"
#include "shared/spectral.h"

// What specularEvent did.
const uint kSpecularAbsorbed = 0u;   // the path ends (no lobe, lost to the roulette)
const uint kSpecularReflected = 1u;  // d is the reflected direction
const uint kSpecularRefracted = 2u;  // d is the refracted direction, eta = n_i / n_t

// m / mat: the surface's material and its index; s: the material at the hit (common/material.glsl
// evalMaterial: base colour, metallic, roughness and transmission with their textures); nf:
// shading normal
// on the incoming side; front: entering by the geometric normal (closed glass, outward oriented);
// events: specular events before this one; weight0: the path's starting weight (roulette scale).
// Updates d (unit direction), weight (flux or importance) and medium (the glass the path is in).
// A micro normal for a lobe of GGX roughness `roughness` around nf seen from -d (VNDF sampling,
// Heitz 2018), nf itself for a smooth lobe.
vec3 sampleMicroNormal(vec3 nf, vec3 d, float roughness) {
  if (roughness <= 1e-3) return nf;
  Basis b = makeBasis(nf);
  vec3 ve = toLocal(b, -d);
  if (ve.z <= 0.0) return nf;
  return toWorld(b, sampleGgxVndf(ve, roughness * roughness, rnd(), rnd()));
}

// lambda: the path's wavelength (nm), 0 until it meets a dispersive volume
// (KHR_materials_dispersion, shared/spectral.h): there it draws one, its weight rgbWeights(lambda)
// multiplies the path, and every dispersive interface after refracts by n(lambda).
uint specularEvent(GpuMaterial m, MaterialSample s, uint mat, vec3 nf, bool front,
                   float specularRoughness, uint events, vec3 weight0, inout vec3 d,
                   inout vec3 weight, inout uint medium, inout float lambda, out float eta) {
  eta = 1.0;
  float cosN = dot(-d, nf);
  if (cosN <= 0.0) return kSpecularAbsorbed;
  // Dispersion applies to volumes only (never thin walls, as the extension says).
  if (m.dispersion > 0.0 && m.thickness > 0.0) {
    if (lambda == 0.0) {
      lambda = sampleWavelength(rnd());
      weight *= rgbWeights(lambda);
      weight0 *= rgbWeights(lambda);  // the roulette's scale follows the path's new weight
    }
    m.ior = dispersionIor(m.ior, m.dispersion, lambda);
  }
  // The traced lobes: the clear coat's reflection (KHR_materials_clearcoat) when the coat is
  // smooth enough, and the base's reflection and transmission (shared/interface.h) when the base
  // is; rougher lobes are not traced (their light is the diffuse base's or lost, docs/materials.md).
  // The coat passes 1 - coatReflectance to the base whatever its roughness. One of {coat, base}
  // is chosen by its luminance at the macro normal nf; the chosen lobe's micro normal is then
  // sampled and its weight taken there, divided by the choice's probability (unbiased).
  float coatAll = coatReflectance(s.clearcoat, cosN);
  float wCoat = s.clearcoatRoughness <= specularRoughness ? coatAll : 0.0;
  float wBase = 0.0;
  if (s.roughness <= specularRoughness) {
    InterfaceLobes l0 = interfaceLobes(s.baseColor, s.metallic, s.transmission, m.ior,
                                       m.specularFactor, m.specularColor, m.thickness, front, cosN);
    wBase = (1.0 - coatAll) * (luminance709(l0.reflect) + luminance709(l0.transmit));
  }
  if (wCoat + wBase <= 0.0) return kSpecularAbsorbed;
  float pCoat = wCoat / (wCoat + wBase);
  uint lobe = kSpecularReflected;
  if (pCoat > 0.0 && rnd() < pCoat) {  // no draw without a coat: the stream stays as it was
    vec3 mn = sampleMicroNormal(nf, d, s.clearcoatRoughness);
    float cosI = dot(-d, mn);
    if (cosI <= 0.0) return kSpecularAbsorbed;
    weight *= coatReflectance(s.clearcoat, cosI) / pCoat;
    d = reflectDirection(d, mn);
  } else {
    vec3 mn = sampleMicroNormal(nf, d, s.roughness);
    float cosI = dot(-d, mn);
    if (cosI <= 0.0) return kSpecularAbsorbed;
    // The interface rule (shared/interface.h): reflection and transmission weights; one lobe is
    // chosen with probability proportional to its luminance and the weight divided by that
    // probability (what neither lobe takes, the diffuse base, is deposited by the caller).
    InterfaceLobes l = interfaceLobes(s.baseColor, s.metallic, s.transmission, m.ior,
                                      m.specularFactor, m.specularColor, m.thickness, front, cosI);
    float lr = luminance709(l.reflect), lt = luminance709(l.transmit);
    if (lr + lt <= 0.0) return kSpecularAbsorbed;
    vec3 t = l.thin != 0u ? d : refractDirection(d, mn, l.eta);
    if (t == vec3(0.0)) lt = 0.0;  // total internal reflection: F = 1 already; guard rounding
    float pReflect = lr / (lr + lt);
    float pBase = 1.0 - pCoat;
    if (rnd() < pReflect) {
      weight *= l.reflect * ((1.0 - coatAll) / (pReflect * pBase));
      d = reflectDirection(d, mn);
    } else {
      weight *= l.transmit * ((1.0 - coatAll) / ((1.0 - pReflect) * pBase));
      eta = l.eta;
      lobe = kSpecularRefracted;
      if (l.thin == 0u) {
        d = normalize(t);
        medium = front ? mat : kNoMedium;
      }
    }
  }
  if (dot(d, d) < 0.5) return kSpecularAbsorbed;
  // A rough lobe's micro normal can send the path through the macro surface: absorbed (the
  // masking term's share; smooth lobes never do).
  if ((dot(d, nf) > 0.0) != (lobe == kSpecularReflected)) return kSpecularAbsorbed;
  // Russian roulette after the first bounce (an absorption event, method.md).
  if (events >= 1u) {
    float q = min(1.0, maxComponent(weight) / max(maxComponent(weight0), 1e-30));
    if (rnd() >= q) return kSpecularAbsorbed;
    weight /= q;
  }
  return lobe;
}

#endif  // CAUSTICS_COMMON_SPECULAR_EVENT_GLSL
