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

// What specularEvent did.
const uint kSpecularAbsorbed = 0u;   // the path ends (no lobe, lost to the roulette)
const uint kSpecularReflected = 1u;  // d is the reflected direction
const uint kSpecularRefracted = 2u;  // d is the refracted direction, eta = n_i / n_t

// m / mat: the surface's material and its index; albedo: its textured base colour (every
// baseColor term of the glTF material); f0: Schlick F0 of its specular layer; nf: shading normal
// on the incoming side; front: entering by the geometric normal (closed glass, outward oriented);
// events: specular events before this one; weight0: the path's starting weight (roulette scale).
// Updates d (unit direction), weight (flux or importance) and medium (the glass the path is in).
uint specularEvent(GpuMaterial m, uint mat, vec3 albedo, vec3 f0, vec3 nf, bool front,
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
  uint lobe = kSpecularReflected;
  if (m.transmission > 0.5 && m.metallic < 0.5) {
    // Dielectric interface: reflect with probability F (exact Fresnel), refract otherwise; the
    // Fresnel weight cancels against its probability.
    eta = front ? 1.0 / m.ior : m.ior;
    float fr = fresnelDielectric(cosI, eta);
    vec3 t = refractDirection(d, mn, eta);
    if (rnd() < fr || t == vec3(0.0)) {
      d = reflectDirection(d, mn);
    } else {
      d = normalize(t);
      weight *= albedo;  // glTF: transmitted light is tinted by the base colour
      medium = front ? mat : kNoMedium;
      lobe = kSpecularRefracted;
    }
  } else if (m.metallic >= 0.5) {
    weight *= fresnelSchlick(albedo, cosI);  // conductor: always reflects
    d = reflectDirection(d, mn);
  } else {
    // Specular layer of a dielectric (the rest is diffuse/absorbed): reflect with probability
    // max(F), weight F / max(F).
    vec3 fr = fresnelSchlick(f0, cosI);
    float p = maxComponent(fr);
    if (rnd() >= p) return kSpecularAbsorbed;
    weight *= fr / p;
    d = reflectDirection(d, mn);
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
