// shaders/shared/optics.h on the CPU: the same functions the caustic passes run on the GPU.
#include <gtest/gtest.h>

#include <cmath>
#include <glm/gtc/packing.hpp>
#include <vector>

#include "shared/interface.h"
#include "shared/material.h"
#include "shared/optics.h"
#include "shared/scene_types.h"  // its CAUSTICS_ASSERT_SIZE checks run at compile time
#include "shared/spectral.h"

namespace caustics::shader {
namespace {

TEST(Fresnel, NormalIncidenceAndTotalInternalReflection) {
  // ((n1 - n2) / (n1 + n2))^2 = 0.04 for glass in air, from either side.
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.0f / 1.5f), 0.04f, 1e-6f);
  EXPECT_NEAR(fresnelDielectric(1.0f, 1.5f), 0.04f, 1e-6f);
  // Inside glass beyond the critical angle asin(1/1.5) = 41.8 degrees: total reflection.
  EXPECT_EQ(fresnelDielectric(std::cos(0.8f), 1.5f), 1.0f);
  EXPECT_LT(fresnelDielectric(std::cos(0.7f), 1.5f), 1.0f);
  // Grazing incidence reflects everything; IOR 1 reflects nothing.
  EXPECT_NEAR(fresnelDielectric(0.0f, 1.0f / 1.5f), 1.0f, 1e-6f);
  EXPECT_NEAR(fresnelDielectric(0.5f, 1.0f), 0.0f, 1e-7f);
  // Brewster's angle: the p-polarized part vanishes, so R = rs^2 / 2.
  const float thetaB = std::atan(1.5f), cosI = std::cos(thetaB);
  const float cosT = std::sqrt(1.0f - std::pow(std::sin(thetaB) / 1.5f, 2.0f));
  const float rs = (cosI - 1.5f * cosT) / (cosI + 1.5f * cosT);
  EXPECT_NEAR(fresnelDielectric(cosI, 1.0f / 1.5f), 0.5f * rs * rs, 1e-6f);
}

TEST(Refraction, SnellsLawAndTir) {
  for (float theta = 0.0f; theta < 1.5f; theta += 0.1f) {
    vec3 d(std::sin(theta), -std::cos(theta), 0.0f);
    vec3 t = refractDirection(d, vec3(0, 1, 0), 1.0f / 1.33f);
    EXPECT_NEAR(length(t), 1.0f, 1e-5f);
    EXPECT_NEAR(std::sin(theta), 1.33f * t.x, 1e-5f) << theta;  // n1 sin1 = n2 sin2
    EXPECT_LT(t.y, 0.0f);
  }
  vec3 inside(std::sin(1.0f), -std::cos(1.0f), 0.0f);  // 57 degrees inside water: TIR
  EXPECT_EQ(refractDirection(inside, vec3(0, 1, 0), 1.33f), vec3(0.0f));
  vec3 r = reflectDirection(normalize(vec3(1, -1, 0)), vec3(0, 1, 0));
  EXPECT_NEAR(r.x, std::sqrt(0.5f), 1e-6f);
  EXPECT_NEAR(r.y, std::sqrt(0.5f), 1e-6f);
}

TEST(SolidAngle, PlaneCellsSumToTheAnalyticPyramid) {
  // A square of half-size a on the plane at distance 1 subtends 4 asin(a^2 / (1 + a^2)).
  const float a = 1.2f;
  const int n = 512;
  const float cell = 2.0f * a / n;
  double sum = 0.0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x)
      sum += static_cast<double>(
          planeSolidAngle(vec2(-a + (x + 0.5f) * cell, -a + (y + 0.5f) * cell), vec2(cell)));
  const double a2 = static_cast<double>(a * a);
  const double expected = 4.0 * std::asin(a2 / (1.0 + a2));
  EXPECT_NEAR(sum, expected, 1e-4 * expected);
}

// The caustic splat's units, end to end on the CPU: a point light above a Lambertian floor, seen
// by a camera looking straight down. Flux leaves the light in light-map texels (I * texel solid
// angle), lands on the floor, and is splatted into camera pixels. Each pixel's estimate must equal
// the direct radiance of the same light (the plane-mirror test's CPU twin).
TEST(CausticSplat, FluxSplatsReproduceDirectLight) {
  const float h = 2.0f;         // light height above the floor
  const vec3 intensity(10.0f);  // W/sr
  const vec3 rho(0.5f);
  const float camHeight = 3.0f;  // camera above the floor, looking down (-y)
  const float tanHalf = 0.3f;    // camera: +-0.3 on its image plane at distance 1
  const int pixels = 16;
  const float pixelPlane = 2.0f * tanHalf / pixels;
  std::vector<vec3> splat(pixels * pixels, vec3(0.0f));

  // Light map: a perspective view straight down, +-0.5 on its plane at distance 1, fine texels.
  const int texels = 4096;  // ~230 texel rays per pixel side: binning error < 0.5%
  const float texelPlane = 1.0f / texels;
  for (int ty = 0; ty < texels; ++ty)
    for (int tx = 0; tx < texels; ++tx) {
      vec2 p(-0.5f + (tx + 0.5f) * texelPlane, -0.5f + (ty + 0.5f) * texelPlane);
      vec3 phi = intensity * planeSolidAngle(p, vec2(texelPlane));
      vec3 hit(p.x * h, 0.0f, p.y * h);  // where the texel's ray meets the floor y = 0
      // Project into the camera at (0, camHeight, 0).
      vec2 img(hit.x / camHeight, hit.z / camHeight);
      int px = static_cast<int>(std::floor((img.x + tanHalf) / pixelPlane));
      int py = static_cast<int>(std::floor((img.y + tanHalf) / pixelPlane));
      if (px < 0 || py < 0 || px >= pixels || py >= pixels) continue;
      vec2 centre(-tanHalf + (px + 0.5f) * pixelPlane, -tanHalf + (py + 0.5f) * pixelPlane);
      float omega = planeSolidAngle(centre, vec2(pixelPlane));
      vec3 toCam = vec3(0, camHeight, 0) - hit;
      float dist = length(toCam);
      splat[py * pixels + px] += causticSplatRadiance(phi, rho, omega, dist, toCam.y / dist);
    }
  for (int py = 0; py < pixels; ++py)
    for (int px = 0; px < pixels; ++px) {
      // Direct light at the pixel centre's floor point.
      vec2 c(-tanHalf + (px + 0.5f) * pixelPlane, -tanHalf + (py + 0.5f) * pixelPlane);
      vec3 p(c.x * camHeight, 0.0f, c.y * camHeight);
      vec3 toLight = vec3(0, h, 0) - p;
      float d = length(toLight);
      vec3 direct = lambertPointLight(rho, intensity, toLight.y / d, d);
      EXPECT_NEAR(splat[py * pixels + px].x, direct.x, 0.01f * direct.x) << px << "," << py;
    }
}

TEST(Ggx, VisibleNormalsFollowTheAnalyticCdf) {
  // At normal incidence the VNDF is D(m) cos(theta_m), whose CDF in tan^2 is
  // tan^2 / (alpha^2 + tan^2): half the samples have tan^2(theta_m) < alpha^2.
  const float alpha = 0.3f;
  int below = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    float u1 = uintToUnitFloat(pcgHash(2u * i));
    float u2 = uintToUnitFloat(pcgHash(2u * i + 1u));
    vec3 m = sampleGgxVndf(vec3(0, 0, 1), alpha, u1, u2);
    ASSERT_NEAR(length(m), 1.0f, 1e-4f);
    ASSERT_GE(m.z, 0.0f);
    float tan2 = (1.0f - m.z * m.z) / (m.z * m.z);
    below += tan2 < alpha * alpha;
  }
  EXPECT_NEAR(static_cast<double>(below) / n, 0.5, 0.01);
  // A near-delta lobe returns the macro normal.
  vec3 m = sampleGgxVndf(normalize(vec3(0.3f, 0.2f, 0.9f)), 1e-4f, 0.7f, 0.3f);
  EXPECT_GT(m.z, 0.9999f);
}

TEST(Basis, OrthonormalForEveryDirection) {
  for (int i = 0; i < 1000; ++i) {
    float z = 2.0f * uintToUnitFloat(pcgHash(3u * i)) - 1.0f;
    float phi = 6.2831853f * uintToUnitFloat(pcgHash(3u * i + 1u));
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    vec3 n(r * std::cos(phi), r * std::sin(phi), z);
    Basis b = makeBasis(n);
    EXPECT_NEAR(dot(b.t, b.b), 0.0f, 1e-5f);
    EXPECT_NEAR(dot(b.t, n), 0.0f, 1e-5f);
    EXPECT_NEAR(length(b.t), 1.0f, 1e-5f);
    vec3 v(0.1f, -0.4f, 0.7f);
    vec3 back = toWorld(b, toLocal(b, v));
    EXPECT_NEAR(length(back - v), 0.0f, 1e-5f);
  }
  EXPECT_NEAR(makeBasis(vec3(0, 0, -1)).t.x, 1.0f, 1e-6f);
}

// The octahedral encoding round-trips every direction, exactly in float and within 0.1 degrees
// after the G-buffer's RGBA16F quantization; the axes and the folded lower hemisphere included.
TEST(Octahedral, RoundTripsEveryDirectionThroughHalfFloats) {
  float worstFloat = 0.0f, worstHalf = 0.0f;
  auto check = [&](vec3 n) {
    const vec2 e = octEncode(n);
    EXPECT_LE(std::max(std::abs(e.x), std::abs(e.y)), 1.0f);  // the square [-1, 1]^2
    worstFloat = std::max(worstFloat, length(octDecode(e) - n));
    const vec2 h(glm::unpackHalf1x16(glm::packHalf1x16(e.x)),
                 glm::unpackHalf1x16(glm::packHalf1x16(e.y)));
    worstHalf = std::max(worstHalf, std::acos(std::min(1.0f, dot(octDecode(h), n))));
  };
  for (int i = 0; i < 4000; ++i) {
    float z = 2.0f * uintToUnitFloat(pcgHash(5u * i)) - 1.0f;
    float phi = 6.2831853f * uintToUnitFloat(pcgHash(5u * i + 1u));
    float r = std::sqrt(std::max(0.0f, 1.0f - z * z));
    check(vec3(r * std::cos(phi), r * std::sin(phi), z));
  }
  for (vec3 axis : {vec3(1, 0, 0), vec3(-1, 0, 0), vec3(0, 1, 0), vec3(0, -1, 0), vec3(0, 0, 1),
                    vec3(0, 0, -1)})
    check(axis);
  EXPECT_LT(worstFloat, 1e-5f);
  EXPECT_LT(worstHalf, glm::radians(0.1f));
}

TEST(Light, SpotAndRangeWindows) {
  const float ci = std::cos(0.3f), co = std::cos(0.5f);
  EXPECT_EQ(spotFalloff(1.0f, ci, co), 1.0f);
  EXPECT_EQ(spotFalloff(std::cos(0.6f), ci, co), 0.0f);
  float mid = spotFalloff(std::cos(0.4f), ci, co);
  EXPECT_GT(mid, 0.0f);
  EXPECT_LT(mid, 1.0f);
  EXPECT_EQ(rangeWindow(5.0f, 0.0f), 1.0f);
  EXPECT_EQ(rangeWindow(5.0f, 4.0f), 0.0f);
  EXPECT_NEAR(rangeWindow(2.0f, 4.0f), 1.0f - 1.0f / 16.0f, 1e-6f);
}

TEST(Random, HashIsDeterministicAndUniform) {
  EXPECT_EQ(pcgHash(12345u), pcgHash(12345u));
  double sum = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    float u = uintToUnitFloat(pcgHash(static_cast<uint>(i)));
    ASSERT_GE(u, 0.0f);
    ASSERT_LT(u, 1.0f);
    sum += static_cast<double>(u);
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
}

// The interface rule (shared/interface.h), which the caustic trace, the photon-map camera paths
// and observation all call: their reflectance of one surface at 0, 45 and 80 degrees is this
// one value, the exact dielectric Fresnel at the IOR (not Schlick's 0.04 F0).
TEST(Interface, OneRuleExactFresnelThinWallsMetalAndIorOne) {
  const vec3 white(1.0f);
  for (float deg : {0.0f, 45.0f, 80.0f}) {
    const float c = std::cos(deg * 3.14159265f / 180.0f);
    const float f = fresnelDielectric(c, 1.0f / 1.5f);
    // Solid clear glass entering: reflect F, transmit 1 - F, eta 1/1.5, no diffuse.
    const InterfaceLobes g = interfaceLobes(white, 0.0f, 1.0f, 1.5f, 1.0f, white, 1.0f, true, c);
    EXPECT_FLOAT_EQ(g.reflect.x, f) << deg;
    EXPECT_FLOAT_EQ(g.transmit.x, 1.0f - f) << deg;
    EXPECT_FLOAT_EQ(g.eta, 1.0f / 1.5f);
    EXPECT_EQ(g.thin, 0u);
    EXPECT_FLOAT_EQ(interfaceDiffuse(0.0f, 1.0f, 1.5f, 1.0f, true, c), 0.0f);
    // Leaving the volume: eta = 1.5 (total internal reflection past 41.8 degrees).
    const InterfaceLobes out = interfaceLobes(white, 0.0f, 1.0f, 1.5f, 1.0f, white, 1.0f, false, c);
    EXPECT_FLOAT_EQ(out.eta, 1.5f);
    EXPECT_FLOAT_EQ(out.reflect.x, fresnelDielectric(c, 1.5f));
    // A thin wall: the same Fresnel event from either side, no bending (eta 1), no medium.
    const InterfaceLobes t = interfaceLobes(white, 0.0f, 1.0f, 1.5f, 1.0f, white, 0.0f, false, c);
    EXPECT_EQ(t.thin, 1u);
    EXPECT_FLOAT_EQ(t.eta, 1.0f);
    EXPECT_FLOAT_EQ(t.reflect.x, f);
    // A metal: glTF's Schlick with F0 = baseColor, nothing transmitted.
    const vec3 gold(1.0f, 0.78f, 0.34f);
    const InterfaceLobes m = interfaceLobes(gold, 1.0f, 0.0f, 1.5f, 1.0f, white, 0.0f, true, c);
    EXPECT_FLOAT_EQ(m.reflect.y, fresnelSchlick(gold, c).y);
    EXPECT_FLOAT_EQ(m.transmit.y, 0.0f);
    // IOR 1: no interface at all.
    const InterfaceLobes one = interfaceLobes(white, 0.0f, 1.0f, 1.0f, 1.0f, white, 1.0f, true, c);
    EXPECT_NEAR(one.reflect.x, 0.0f, 1e-7f);
    EXPECT_NEAR(one.transmit.x, 1.0f, 1e-7f);
    // A diffuse dielectric with a specular layer (a plastic): reflect F, the rest diffuse, and
    // the three shares sum to 1 for a white base.
    const InterfaceLobes p = interfaceLobes(white, 0.0f, 0.0f, 1.5f, 1.0f, white, 0.0f, true, c);
    EXPECT_NEAR(p.reflect.x + p.transmit.x + interfaceDiffuse(0.0f, 0.0f, 1.5f, 0.0f, true, c),
                1.0f, 1e-6f);
  }
  // At 60 degrees exact Fresnel and Schlick (F0 0.04) differ by about 20 %: the rule uses exact.
  const float c60 = 0.5f;
  EXPECT_GT(std::abs(fresnelDielectric(c60, 1.0f / 1.5f) - fresnelSchlick(vec3(0.04f), c60).x) /
                fresnelDielectric(c60, 1.0f / 1.5f),
            0.1f);
}

}  // namespace
}  // namespace caustics::shader

namespace caustics::shader {
namespace {

// shared/spectral.h: the RGB weights of a uniform wavelength average to exactly (1, 1, 1) (white
// sums back to white: the normalization constants are the clamped channels' integrals), are never
// negative, peak in the right order (blue < green < red), and the CMF fit integrates y-bar to the
// CIE's 106.86 nm within 0.1 %.
TEST(Spectral, WhiteSumsBackToWhiteAndTheCmfFitIsTheCies) {
  const int n = 40000;
  glm::dvec3 mean(0.0), peak(0.0), peakAt(0.0);
  double yBar = 0.0;
  for (int k = 0; k < n; ++k) {
    const float lambda = sampleWavelength((float(k) + 0.5f) / float(n));
    const vec3 w = rgbWeights(lambda);
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(w[c], 0.0f);
      if (double(w[c]) > peak[c]) peak[c] = double(w[c]), peakAt[c] = double(lambda);
    }
    mean += glm::dvec3(w) / double(n);
    yBar += double(cieXyz(lambda).y) * 400.0 / n;
  }
  EXPECT_NEAR(mean.x, 1.0, 1e-3);
  EXPECT_NEAR(mean.y, 1.0, 1e-3);
  EXPECT_NEAR(mean.z, 1.0, 1e-3);
  EXPECT_LT(peakAt.z, peakAt.y);
  EXPECT_LT(peakAt.y, peakAt.x);
  EXPECT_NEAR(yBar, 106.86, 0.11);
}

// KHR_materials_dispersion's formula: n(587.56 nm) = n_d; dispersion 0 is no dispersion; blue
// bends more; the IOR never falls below 1.
TEST(Spectral, DispersionIorFollowsTheExtensionsFormula) {
  EXPECT_NEAR(dispersionIor(1.5f, 1.0f, 587.56f), 1.5f, 1e-4f);
  EXPECT_FLOAT_EQ(dispersionIor(1.5f, 0.0f, 420.0f), 1.5f);
  EXPECT_GT(dispersionIor(1.5f, 1.0f, 420.0f), dispersionIor(1.5f, 1.0f, 680.0f));
  // V_d = 20 / dispersion = 20: n_F - n_C = (n_d - 1) / V_d for F (486.13) and C (656.27 nm).
  const float dn = dispersionIor(1.5f, 1.0f, 486.13f) - dispersionIor(1.5f, 1.0f, 656.27f);
  EXPECT_NEAR(dn, 0.5f / 20.0f, 2e-4f);
  EXPECT_GE(dispersionIor(1.01f, 100.0f, 780.0f), 1.0f);
}

// shared/material.h: KHR_texture_transform's T R S order and the alpha coverage of each mode.
TEST(Material, TextureTransformAndAlphaCoverage) {
  const float r = 0.6f, c = std::cos(r), s = std::sin(r);
  const vec3 row0(c * 2.0f, s * 1.5f, 0.25f), row1(-s * 2.0f, c * 1.5f, -0.1f);
  const vec2 uv = transformUv(row0, row1, vec2(0.3f, 0.7f));
  const vec2 sc(0.3f * 2.0f, 0.7f * 1.5f);
  EXPECT_NEAR(uv.x, 0.25f + c * sc.x + s * sc.y, 1e-6f);
  EXPECT_NEAR(uv.y, -0.1f - s * sc.x + c * sc.y, 1e-6f);
  EXPECT_EQ(alphaCoverage(0u, 0.0f, 0.5f), 1.0f);
  EXPECT_EQ(alphaCoverage(1u, 0.49f, 0.5f), 0.0f);
  EXPECT_EQ(alphaCoverage(1u, 0.5f, 0.5f), 1.0f);
  EXPECT_EQ(alphaCoverage(2u, 0.3f, 0.5f), 0.3f);
}

// The clear coat: exact dielectric Fresnel at 1.5 from air, scaled by the factor (4 % at normal
// incidence, 1 at grazing).
TEST(Material, CoatReflectanceIsTheFactorTimesExactFresnel) {
  EXPECT_NEAR(coatReflectance(1.0f, 1.0f), 0.04f, 1e-5f);
  EXPECT_NEAR(coatReflectance(0.5f, 1.0f), 0.02f, 1e-5f);
  EXPECT_FLOAT_EQ(coatReflectance(0.0f, 0.3f), 0.0f);
  EXPECT_NEAR(coatReflectance(1.0f, 0.0f), 1.0f, 1e-5f);
  EXPECT_FLOAT_EQ(coatReflectance(0.7f, 0.5f), 0.7f * fresnelDielectric(0.5f, 1.0f / 1.5f));
}

}  // namespace
}  // namespace caustics::shader
