// One specular event of a path, shared by the light paths of caustic_trace
// (caustic_trace_body.glsl) and the camera paths of photon_map (photon_map.rgen.glsl), so both
// follow the same rules (method.md, "Illumination caustics" / "Mixed caustics"): the micro normal
// (GGX VNDF for rough-but-specular lobes), then reflect or refract chosen by Fresnel, then Russian
// roulette. What differs between the two paths stays at the call site: a light path carries flux, a
// camera path importance with its ray cone (which needs the returned lobe and eta). Include after
// shared/scene_types.h and shared/optics.h, and after the includer defines `float rnd()` (its
// path's random stream), `float maxComponent(vec3)` and `const uint kNoMedium`.
#ifndef CAUSTICS_COMMON_SPECULAR_EVENT_GLSL
#define CAUSTICS_COMMON_SPECULAR_EVENT_GLSL

#include "shared/interface.h"

// What specularEvent did.
const uint kSpecularAbsorbed = 0u;   // the path ends (no lobe, lost to the roulette)
const uint kSpecularReflected = 1u;  // d is the reflected direction
const uint kSpecularRefracted = 2u;  // d is the refracted direction, eta = n_i / n_t

// m / mat: the surface's material and its index; albedo: its textured base colour (every
// baseColor term of the glTF material); nf: shading normal
// on the incoming side; front: entering by the geometric normal (closed glass, outward oriented);
// events: specular events before this one; weight0: the path's starting weight (roulette scale).
// Updates d (unit direction), weight (flux or importance) and medium (the glass the path is in).
uint specularEvent(GpuMaterial m, uint mat, vec3 albedo, vec3 nf, bool front,
                   float specularRoughness, uint events, vec3 weight0, inout vec3 d,
                   inout vec3 weight, inout uint medium, out float eta) {
  eta = 1.0;
  vec3 mn = nf;
  if (m.roughness > 1e-3 && m.roughness <= specularRoughness) {
    Basis b = makeBasis(nf);
    vec3 ve = toLocal(b, -d);
    if (ve.z > 0.0) mn = toWorld(b, sampleGgxVndf(ve, m.roughness * m.roughness, rnd(), rnd()));
  }
  float cosI = dot(-d, mn);
  if (cosI <= 0.0) return kSpecularAbsorbed;
  // The interface rule (shared/interface.h): reflection and transmission weights; one lobe is
  // chosen with probability proportional to its luminance and the weight divided by that
  // probability (what neither lobe takes, the diffuse base, is deposited by the caller).
  InterfaceLobes l = interfaceLobes(albedo, m.metallic, m.transmission, m.ior, m.specularFactor,
                                    m.specularColor, m.thickness, front, cosI);
  float lr = luminance709(l.reflect), lt = luminance709(l.transmit);
  if (lr + lt <= 0.0) return kSpecularAbsorbed;
  uint lobe = kSpecularReflected;
  vec3 t = l.thin != 0u ? d : refractDirection(d, mn, l.eta);
  if (t == vec3(0.0)) lt = 0.0;  // total internal reflection: F = 1 already; guard rounding
  float pReflect = lr / (lr + lt);
  if (rnd() < pReflect) {
    weight *= l.reflect / pReflect;
    d = reflectDirection(d, mn);
  } else {
    weight *= l.transmit / (1.0 - pReflect);
    eta = l.eta;
    lobe = kSpecularRefracted;
    if (l.thin == 0u) {
      d = normalize(t);
      medium = front ? mat : kNoMedium;
    }
  }
  if (dot(d, d) < 0.5) return kSpecularAbsorbed;
  // Russian roulette after the first bounce (an absorption event, method.md).
  if (events >= 1u) {
    float q = min(1.0, maxComponent(weight) / max(maxComponent(weight0), 1e-30));
    if (rnd() >= q) return kSpecularAbsorbed;
    weight /= q;
  }
  return lobe;
}

#endif  // CAUSTICS_COMMON_SPECULAR_EVENT_GLSL
