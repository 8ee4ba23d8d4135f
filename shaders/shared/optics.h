// Optics and radiometry shared by the GLSL passes and the C++ tests (and the CPU reference):
// one definition of Fresnel, light emission, GGX sampling, texel/pixel solid angles and the
// caustic splat, so the GPU code that is hard to test is the same code the unit tests check.
//
// Written in the common subset of GLSL 4.60 and C++20 + GLM: no out/inout parameters (functions
// return values or small structs), no GLSL-only built-ins beyond those GLM mirrors.
//
// Units (docs/runtime.md, "Units"): glTF light intensities are taken as radiometric quantities in
// linear RGB: point/spot `color * intensity` is radiant intensity I [W/sr], directional
// `color * intensity` is irradiance E [W/m^2] on a surface facing the light. Radiance is W/(sr
// m^2).
#ifndef CAUSTICS_SHADERS_SHARED_OPTICS_H
#define CAUSTICS_SHADERS_SHARED_OPTICS_H

#ifdef __cplusplus
#include <cstdint>
#include <glm/glm.hpp>
#define CAUSTICS_FN inline
namespace caustics::shader {
using namespace glm;
using uint = uint32_t;
#else
#define CAUSTICS_FN
#endif

#define CAUSTICS_PI 3.14159265358979f
#define CAUSTICS_INV_PI 0.318309886183791f

// Unpolarized Fresnel reflectance of a dielectric interface (exact, not Schlick): cosI is the
// cosine between the incident direction (pointing away from the surface) and the normal on the
// incident side, eta = n_incident / n_transmitted. Total internal reflection gives 1.
CAUSTICS_FN float fresnelDielectric(float cosI, float eta) {
  cosI = clamp(cosI, 0.0f, 1.0f);
  float sin2T = eta * eta * max(0.0f, 1.0f - cosI * cosI);
  if (sin2T >= 1.0f) return 1.0f;
  float cosT = sqrt(max(0.0f, 1.0f - sin2T));
  float rs = (eta * cosI - cosT) / (eta * cosI + cosT);
  float rp = (cosI - eta * cosT) / (cosI + eta * cosT);
  return 0.5f * (rs * rs + rp * rp);
}

// Schlick's approximation for conductors: glTF's metal F0 is the base colour.
CAUSTICS_FN vec3 fresnelSchlick(vec3 f0, float cosI) {
  float m = clamp(1.0f - cosI, 0.0f, 1.0f);
  float m5 = (m * m) * (m * m) * m;
  return f0 + (vec3(1.0f) - f0) * m5;
}

// Refraction of direction d (travelling toward the surface) through normal n (facing against d),
// eta = n_incident / n_transmitted. Returns vec3(0) on total internal reflection, as GLSL's
// refract() does.
CAUSTICS_FN vec3 refractDirection(vec3 d, vec3 n, float eta) {
  float cosI = -dot(d, n);
  float k = 1.0f - eta * eta * (1.0f - cosI * cosI);
  if (k < 0.0f) return vec3(0.0f);
  return eta * d + (eta * cosI - sqrt(k)) * n;
}

CAUSTICS_FN vec3 reflectDirection(vec3 d, vec3 n) {
  return d - 2.0f * dot(d, n) * n;
}

// KHR_lights_punctual spot falloff: smooth between the inner and outer cone (the extension's
// recommended implementation), 1 inside the inner cone, 0 outside the outer one.
CAUSTICS_FN float spotFalloff(float cosAngle, float cosInner, float cosOuter) {
  float t = clamp((cosAngle - cosOuter) / max(cosInner - cosOuter, 1e-4f), 0.0f, 1.0f);
  return t * t;
}

// KHR_lights_punctual range window: glTF's recommended smooth cut-off (range 0 = infinite).
CAUSTICS_FN float rangeWindow(float dist, float range) {
  if (range <= 0.0f) return 1.0f;
  float r = dist / range;
  float r4 = (r * r) * (r * r);
  return clamp(1.0f - r4, 0.0f, 1.0f);
}

// Solid angle of a small rectangle of size (w, h) on the plane z = -1 of a pinhole, centred at
// plane point (x, y): dOmega = dA cos(theta) / r^2 = dA / |p|^3 with p = (x, y, -1).
// Used for light-map texels (their flux) and camera pixels (their footprint).
CAUSTICS_FN float planeSolidAngle(vec2 planePoint, vec2 size) {
  float r2 = 1.0f + dot(planePoint, planePoint);
  return size.x * size.y / (r2 * sqrt(r2));
}

// Radiance of a Lambertian point with albedo rho receiving flux phi inside one camera pixel:
// L = (rho / pi) * E with E = phi / A, where A = pixelSolidAngle * d^2 / |cos(theta_v)| is the
// pixel's footprint on the surface at distance d, viewed at angle theta_v to the normal
// (method.md, formula (2): the splat turns a flux estimate into the pixel's radiance).
CAUSTICS_FN vec3 causticSplatRadiance(vec3 phi, vec3 rho, float pixelSolidAngle, float dist,
                                      float cosView) {
  float area = pixelSolidAngle * dist * dist / max(abs(cosView), 1e-4f);
  return rho * CAUSTICS_INV_PI * phi / area;
}

// Direct radiance of a Lambertian point lit by a point light of intensity I at distance d:
// L = (rho / pi) * I * cos(theta_l) / d^2 (times spot falloff and range window by the caller).
CAUSTICS_FN vec3 lambertPointLight(vec3 rho, vec3 intensity, float cosLight, float dist) {
  return rho * CAUSTICS_INV_PI * intensity * max(cosLight, 0.0f) / (dist * dist);
}

// GGX (Trowbridge-Reitz) visible-normal sampling, Heitz 2018, "Sampling the GGX Distribution of
// Visible Normals" (JCGT 7(4)). ve: view direction in the local frame (z = normal), alpha =
// roughness^2. Returns a microfacet normal in the local frame.
CAUSTICS_FN vec3 sampleGgxVndf(vec3 ve, float alpha, float u1, float u2) {
  vec3 vh = normalize(vec3(alpha * ve.x, alpha * ve.y, ve.z));
  float lensq = vh.x * vh.x + vh.y * vh.y;
  vec3 t1 = lensq > 0.0f ? vec3(-vh.y, vh.x, 0.0f) / sqrt(lensq) : vec3(1.0f, 0.0f, 0.0f);
  vec3 t2 = cross(vh, t1);
  float r = sqrt(u1);
  float phi = 2.0f * CAUSTICS_PI * u2;
  float p1 = r * cos(phi);
  float p2 = r * sin(phi);
  float s = 0.5f * (1.0f + vh.z);
  p2 = (1.0f - s) * sqrt(max(0.0f, 1.0f - p1 * p1)) + s * p2;
  vec3 nh = p1 * t1 + p2 * t2 + sqrt(max(0.0f, 1.0f - p1 * p1 - p2 * p2)) * vh;
  return normalize(vec3(alpha * nh.x, alpha * nh.y, max(0.0f, nh.z)));
}

// An orthonormal basis around n (Duff et al. 2017, "Building an Orthonormal Basis, Revisited").
struct Basis {
  vec3 t;
  vec3 b;
  vec3 n;
};
CAUSTICS_FN Basis makeBasis(vec3 n) {
  float s = n.z >= 0.0f ? 1.0f : -1.0f;
  float a = -1.0f / (s + n.z);
  float b = n.x * n.y * a;
  Basis o;
  o.t = vec3(1.0f + s * n.x * n.x * a, s * b, -s * n.x);
  o.b = vec3(b, s + n.y * n.y * a, -n.y);
  o.n = n;
  return o;
}
CAUSTICS_FN vec3 toLocal(Basis f, vec3 v) {
  return vec3(dot(v, f.t), dot(v, f.b), dot(v, f.n));
}
CAUSTICS_FN vec3 toWorld(Basis f, vec3 v) {
  return v.x * f.t + v.y * f.b + v.z * f.n;
}

// Octahedral encoding of a unit vector into [-1, 1]^2 (Cigolle et al. 2014, "A Survey of
// Efficient Representations for Independent Unit Vectors", JCGT 3(2), §3.3): the G-buffer keeps
// the clear coat's normal in two RGBA16F channels (docs/runtime.md, "Resources and formats").
CAUSTICS_FN vec2 octEncode(vec3 n) {
  vec2 p = vec2(n.x, n.y) / (abs(n.x) + abs(n.y) + abs(n.z));
  if (n.z < 0.0f) {
    // The lower hemisphere folds over the diagonals.
    p = vec2((1.0f - abs(p.y)) * (p.x >= 0.0f ? 1.0f : -1.0f),
             (1.0f - abs(p.x)) * (p.y >= 0.0f ? 1.0f : -1.0f));
  }
  return p;
}
CAUSTICS_FN vec3 octDecode(vec2 e) {
  vec3 n = vec3(e.x, e.y, 1.0f - abs(e.x) - abs(e.y));
  if (n.z < 0.0f) {
    n = vec3((1.0f - abs(e.y)) * (e.x >= 0.0f ? 1.0f : -1.0f),
             (1.0f - abs(e.x)) * (e.y >= 0.0f ? 1.0f : -1.0f), n.z);
  }
  return normalize(n);
}

// ---- Sampling (pbrt-v4 4th ed. §A.5, "Sampling Multidimensional Functions") --------------------

// The equirectangular environment's parameterization (docs/runtime.md, "Environment"): +y up,
// u = 0.5 + atan2(d.x, -d.z) / (2 pi) (u = 0.5 looks down -z), v = acos(d.y) / pi (v = 0 is +y,
// the image's top row). The Jacobian is dOmega = 2 pi^2 sin(theta) du dv.
CAUSTICS_FN vec3 equirectDirection(vec2 uv) {
  float phi = 2.0f * CAUSTICS_PI * (uv.x - 0.5f);
  float theta = CAUSTICS_PI * uv.y;
  float st = sin(theta);
  return vec3(st * sin(phi), cos(theta), -st * cos(phi));
}
CAUSTICS_FN vec2 equirectUv(vec3 d) {
  float u = 0.5f + atan(d.x, -d.z) * (0.5f * CAUSTICS_INV_PI);
  float v = acos(clamp(d.y, -1.0f, 1.0f)) * CAUSTICS_INV_PI;
  return vec2(u - floor(u), v);
}

// Cosine-weighted direction around +z (Malley's method): pdf = cos(theta) / pi.
CAUSTICS_FN vec3 sampleCosineHemisphere(float u1, float u2) {
  float r = sqrt(u1);
  float phi = 2.0f * CAUSTICS_PI * u2;
  return vec3(r * cos(phi), r * sin(phi), sqrt(max(0.0f, 1.0f - u1)));
}

// Uniform direction inside the cone of half-angle acos(cosMax) around +z:
// pdf = 1 / (2 pi (1 - cosMax)).
CAUSTICS_FN vec3 sampleUniformCone(float cosMax, float u1, float u2) {
  float c = 1.0f - u1 * (1.0f - cosMax);
  float s = sqrt(max(0.0f, 1.0f - c * c));
  float phi = 2.0f * CAUSTICS_PI * u2;
  return vec3(s * cos(phi), s * sin(phi), c);
}

// Uniform point on a triangle as barycentric weights of (p1, p2): p = p0 + b.x e1 + b.y e2.
CAUSTICS_FN vec2 sampleTriangleBarycentric(float u1, float u2) {
  float r = sqrt(u1);
  return vec2(r * (1.0f - u2), r * u2);
}

// The balance heuristic's weight of a sample from strategy a (one sample per strategy).
CAUSTICS_FN float misBalance(float pdfA, float pdfB) {
  return pdfA + pdfB > 0.0f ? pdfA / (pdfA + pdfB) : 0.0f;
}

// Rec. 709 luminance of linear RGB: the weight of every luminance-importance decision.
CAUSTICS_FN float luminance709(vec3 c) {
  return dot(c, vec3(0.2126f, 0.7152f, 0.0722f));
}

// PCG hash (Jarzynski & Olano 2020, "Hash Functions for GPU Rendering"): the per-ray random
// stream, seeded from (texel, frame seed) so the same seed gives bit-identical images.
CAUSTICS_FN uint pcgHash(uint v) {
  uint state = v * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}
CAUSTICS_FN float uintToUnitFloat(uint v) {
  return float(v >> 8u) * (1.0f / 16777216.0f);
}

#ifdef __cplusplus
}  // namespace caustics::shader
#endif

#endif  // CAUSTICS_SHADERS_SHARED_OPTICS_H
