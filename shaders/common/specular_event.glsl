// One specular event of a path, shared by the light paths of caustic_trace
// (caustic_trace_body.glsl) and the camera paths of photon_map (photon_map.rgen.glsl), so both
// follow the same rules (method.md, "Illumination caustics" / "Mixed caustics"): the micro normal
// (GGX VNDF for rough-but-specular lobes), then reflect or refract chosen by Fresnel, then Russian
// roulette. What differs between the two paths stays at the call site: a light path carries flux, a
// camera path importance with its ray cone (which needs the returned lobe and eta). Include after
// shared/scene_types.h, shared/optics.h and common/material.glsl, and after the includer defines
// `float rnd()` (its path's random stream), `float maxComponent(vec3)` and `const uint kNoMedium`.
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
// shading normal on the incoming side; coatNf: the clear coat's normal on the incoming side (its
// own normal map at the G-buffer point, common/gbuffer.glsl; nf at ray hits, where no normal map
// applies: docs/materials.md); front: entering by the geometric normal (closed glass, outward
// oriented); events: specular events before this one; weight0: the path's starting weight (roulette
// scale). Updates d (unit direction), weight (flux or importance) and medium (the glass the path is
// in). A micro normal for a lobe of GGX roughness `roughness` around nf seen from -d (VNDF
// sampling, Heitz 2018), nf itself for a smooth lobe.
vec3 sampleMicroNormal(vec3 nf, vec3 d, float roughness) {
  if (roughness <= 1e-3) return nf;
  Basis b = makeBasis(nf);
  vec3 ve = toLocal(b, -d);
  if (ve.z <= 0.0) return nf;
  return toWorld(b, sampleGgxVndf(ve, roughness * roughness, rnd(), rnd()));
}

// One lobe of a specular event: where the path goes and the factor its weight takes.
struct SpecularLobe {
  vec3 d;          // unit direction
  vec3 weight;     // the path's weight is multiplied by it (the lobe's reflectance/transmittance)
  float eta;       // n_i / n_t: 1 for reflections and thin walls
  uint refracted;  // 1: through the surface (into or out of the material's volume unless thin)
  uint thin;       // 1: a thin wall (the direction and the medium are kept)
};
const uint kMaxSpecularLobes = 3u;

// The lobes of one specular event (the interface rule, shared/interface.h), each with its weight:
// the clear coat's reflection (KHR_materials_clearcoat) when the coat's roughness <= cutoff, and
// the base's reflection and transmission when the base's roughness <= cutoff; rougher lobes are
// not traced (their light is the diffuse base's or lost, docs/materials.md). The coat passes
// 1 - coatReflectance to the base whatever its roughness. A rough lobe gets one GGX micro normal
// (the coat's and the base's are drawn separately; none for a smooth one); a lobe whose direction
// leaves through the wrong side of the macro surface, or a refraction past the critical angle,
// has weight 0 and is left out. lambda: the path's wavelength (nm), 0 until it meets a dispersive
// volume (KHR_materials_dispersion, shared/spectral.h): there it draws one and rgbWeights(lambda)
// multiplies pathWeight; every dispersive interface after refracts by n(lambda).
uint specularLobes(GpuMaterial m, MaterialSample s, vec3 nf, vec3 coatNf, bool front, float cutoff,
                   vec3 d, inout float lambda, inout vec3 pathWeight,
                   out SpecularLobe lobes[kMaxSpecularLobes]) {
  uint count = 0u;
  float cosN = dot(-d, nf);
  if (cosN <= 0.0) return 0u;
  // Dispersion applies to volumes only (never thin walls, as the extension says).
  if (isDispersive(m)) {
    if (lambda == 0.0) {
      lambda = sampleWavelength(rnd());
      pathWeight *= rgbWeights(lambda);
    }
  }
  m.ior = volumeIor(m, lambda);
  // The coat's share is taken at its own normal (a coat normal seen from behind reflects nothing).
  float coatAll = coatReflectance(s.clearcoat, max(dot(-d, coatNf), 0.0));
  if (coatAll > 0.0 && s.clearcoatRoughness <= cutoff) {
    vec3 mn = sampleMicroNormal(coatNf, d, s.clearcoatRoughness);
    float cosI = dot(-d, mn);
    vec3 r = reflectDirection(d, mn);
    // The reflection must leave on the camera's side of the macro surface (nf, the base's side).
    if (cosI > 0.0 && dot(r, nf) > 0.0) {
      lobes[count] = SpecularLobe(r, vec3(coatReflectance(s.clearcoat, cosI)), 1.0, 0u, 0u);
      count++;
    }
  }
  if (s.roughness <= cutoff && coatAll < 1.0) {
    vec3 mn = sampleMicroNormal(nf, d, s.roughness);
    float cosI = dot(-d, mn);
    if (cosI > 0.0) {
      InterfaceLobes l =
          interfaceLobes(s.baseColor, s.metallic, s.transmission, m.ior, m.specularFactor,
                         m.specularColor, m.thickness, front, cosI);
      vec3 r = reflectDirection(d, mn);
      if (luminance709(l.reflect) > 0.0 && dot(r, nf) > 0.0) {
        lobes[count] = SpecularLobe(r, l.reflect * (1.0 - coatAll), 1.0, 0u, 0u);
        count++;
      }
      vec3 t = l.thin != 0u ? d : refractDirection(d, mn, l.eta);
      // t = 0: total internal reflection (F = 1 already; this guards rounding).
      if (luminance709(l.transmit) > 0.0 && t != vec3(0.0) && dot(t, nf) < 0.0) {
        lobes[count] = SpecularLobe(normalize(t), l.transmit * (1.0 - coatAll),
                                    l.thin != 0u ? 1.0 : l.eta, 1u, l.thin);
        count++;
      }
    }
  }
  return count;
}

// The summed luminance of the lobes (their choice probabilities' normalizer).
float lobesLuminance(SpecularLobe lobes[kMaxSpecularLobes], uint count) {
  float total = 0.0;
  for (uint k = 0u; k < count; ++k)
    total += luminance709(lobes[k].weight);
  return total;
}

// The lobe that u in [0, 1) picks with probability lum(w_k) / total (total > 0).
uint chooseLobe(SpecularLobe lobes[kMaxSpecularLobes], uint count, float total, float u) {
  u *= total;
  uint k = 0u;
  for (; k + 1u < count; ++k) {
    float w = luminance709(lobes[k].weight);
    if (u < w) break;
    u -= w;
  }
  return k;
}

// One specular event with one lobe chosen (light and photon paths; observation past its split
// budget): lobe k with probability lum(w_k) / sum lum(w), the weight divided by it (unbiased),
// then Russian roulette after the first bounce. Updates d, weight and medium (the volume the path
// is in: entered through a non-thin refraction from the front, left from the back).
uint specularEvent(GpuMaterial m, MaterialSample s, uint mat, vec3 nf, vec3 coatNf, bool front,
                   float specularRoughness, uint events, vec3 weight0, inout vec3 d,
                   inout vec3 weight, inout uint medium, inout float lambda, out float eta) {
  eta = 1.0;
  SpecularLobe lobes[kMaxSpecularLobes];
  uint n = specularLobes(m, s, nf, coatNf, front, specularRoughness, d, lambda, weight, lobes);
  float total = lobesLuminance(lobes, n);
  if (total <= 0.0) return kSpecularAbsorbed;
  SpecularLobe l = lobes[chooseLobe(lobes, n, total, rnd())];
  weight *= l.weight * (total / luminance709(l.weight));
  d = l.d;
  uint lobe = kSpecularReflected;
  if (l.refracted != 0u) {
    lobe = kSpecularRefracted;
    eta = l.eta;
    if (l.thin == 0u) medium = front ? mat : kNoMedium;
  }
  // Russian roulette after the first bounce (an absorption event, method.md).
  if (events >= 1u) {
    float q = min(1.0, maxComponent(weight) / max(maxComponent(weight0), 1e-30));
    if (rnd() >= q) return kSpecularAbsorbed;
    weight /= q;
  }
  return lobe;
}

#endif  // CAUSTICS_COMMON_SPECULAR_EVENT_GLSL
