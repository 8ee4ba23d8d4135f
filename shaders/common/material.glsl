// The glTF material at a surface point, one definition for every pass (issue "One glTF material
// model in every pass", docs/materials.md): textures with their KHR_texture_transform, the
// metallic-roughness and transmission textures, emission, alpha. Include after the set's
// declarations of `materials[]` (GpuMaterial) and `textures[]` (sampler2D): common/scene.glsl
// (raster and pixel-trace passes) and passes/caustic_scene.glsl (caustic and photon paths) both
// declare them under these names.
#ifndef CAUSTICS_COMMON_MATERIAL_GLSL
#define CAUSTICS_COMMON_MATERIAL_GLSL

#extension GL_EXT_nonuniform_qualifier : require

#include "shared/material.h"
#include "shared/interface.h"
#include "shared/spectral.h"

// Material parameters at a surface point (textures applied; glTF 2.0 §3.9.2: metallic in B,
// roughness in G of the metallicRoughness texture; transmission in R; alpha: baseColor's A).
struct MaterialSample {
  vec3 baseColor;
  float metallic;
  float roughness;
  float transmission;
  float alpha;
  float clearcoat;           // KHR_materials_clearcoat factor x texture R
  float clearcoatRoughness;  // x texture G
  uint materialClass;
};

vec4 sampleTexture(int index, vec2 uv) {
  // Explicit LOD 0: ray-tracing stages have no derivatives (the textures have one mip).
  return textureLod(textures[nonuniformEXT(index)], uv, 0.0);
}

// Texture slot `slot` (kSlot*) of material m at uv: its KHR_texture_transform applied.
vec4 sampleSlot(GpuMaterial m, int index, uint slot, vec2 uv) {
  return sampleTexture(index, transformUv(m.uvRow0[slot], m.uvRow1[slot], uv));
}

MaterialSample evalMaterial(uint materialIndex, vec2 uv) {
  GpuMaterial m = materials[materialIndex];
  MaterialSample s;
  s.baseColor = m.baseColor.rgb;
  s.alpha = m.baseColor.a;
  s.metallic = m.metallic;
  s.roughness = m.roughness;
  s.transmission = m.transmission;
  s.clearcoat = m.clearcoat;
  s.clearcoatRoughness = m.clearcoatRoughness;
  s.materialClass = m.materialClass;
  if (m.baseColorTexture >= 0) {
    vec4 t = sampleSlot(m, m.baseColorTexture, kSlotBaseColor, uv);
    s.baseColor *= t.rgb;
    s.alpha *= t.a;
  }
  if (m.metallicRoughnessTexture >= 0) {
    vec4 mr = sampleSlot(m, m.metallicRoughnessTexture, kSlotMetallicRoughness, uv);
    s.roughness *= mr.g;
    s.metallic *= mr.b;
  }
  if (m.transmissionTexture >= 0)
    s.transmission *= sampleSlot(m, m.transmissionTexture, kSlotTransmission, uv).r;
  if (m.clearcoatTexture >= 0 && s.clearcoat > 0.0)
    s.clearcoat *= sampleSlot(m, m.clearcoatTexture, kSlotClearcoat, uv).r;
  if (m.clearcoatRoughnessTexture >= 0 && s.clearcoat > 0.0)
    s.clearcoatRoughness *=
        sampleSlot(m, m.clearcoatRoughnessTexture, kSlotClearcoatRoughness, uv).g;
  return s;
}

// baseColor alpha alone (factor x texel), for the alpha test.
float materialAlpha(uint materialIndex, vec2 uv) {
  GpuMaterial m = materials[materialIndex];
  float a = m.baseColor.a;
  if (m.baseColorTexture >= 0) a *= sampleSlot(m, m.baseColorTexture, kSlotBaseColor, uv).a;
  return a;
}

// The alpha test of a hit (any-hit shaders, the raster passes' discard): true keeps the hit.
// u in [0, 1) decides a blended surface's coverage (shared/material.h alphaCoverage).
bool alphaKeeps(uint materialIndex, vec2 uv, float u) {
  GpuMaterial m = materials[materialIndex];
  if (m.alphaMode == kAlphaOpaque) return true;
  return u < alphaCoverage(m.alphaMode, materialAlpha(materialIndex, uv), m.alphaCutoff);
}

// Emitted radiance at a surface point: emissiveFactor * emissiveStrength, times the emissive
// texture's texel where there is one (glTF 2.0 §3.9.5; sRGB, decoded by the sampler).
vec3 surfaceEmission(uint materialIndex, vec2 uv) {
  GpuMaterial m = materials[materialIndex];
  vec3 e = m.emissive;
  if (m.emissiveTexture >= 0 && any(greaterThan(e, vec3(0.0))))
    e *= sampleSlot(m, m.emissiveTexture, kSlotEmissive, uv).rgb;
  return e;
}

// KHR_materials_dispersion applies to volumes only (never thin walls, as the extension says).
bool isDispersive(GpuMaterial m) {
  return m.dispersion > 0.0 && m.thickness > 0.0;
}

// The refractive index of material m's volume for a path of wavelength lambda (nm; 0: the path
// has drawn none): n(lambda) from the dispersion formula (shared/spectral.h) in a dispersive
// volume, else n_d (the glTF ior). One rule for the refractions (specularLobes) and the radiance's
// n^2 scaling (observation, photon records: method.md (1)).
float volumeIor(GpuMaterial m, float lambda) {
  return isDispersive(m) && lambda > 0.0 ? dispersionIor(m.ior, m.dispersion, lambda) : m.ior;
}

// Albedo of the Lambertian part: baseColor * (1 - metallic) * (1 - transmission).
vec3 diffuseAlbedo(MaterialSample s) {
  return s.baseColor * (1.0 - s.metallic) * (1.0 - s.transmission);
}

// Whether the observation pass follows the camera path at this surface: its specular layers are
// traced (Specular, Mixed), or it is a Diffuse-class surface whose light is mostly not diffuse
// (rough metal, rough glass: baseAlbedo leaves them little or nothing, so the camera sees them
// through their GGX lobes). A rough dielectric without transmission stays diffuse only.
bool tracesCameraLobes(MaterialSample s) {
  return s.materialClass != kMaterialDiffuse || s.metallic > 0.0 || s.transmission > 0.0;
}

// The albedo of a surface's diffuse base as the viewer sees it at cosine cosV (the camera, or the
// camera path arriving): every pass that deposits or shades diffuse light uses it (shading,
// observation, caustic deposits, photon records). Under traced specular layers (classes Mixed
// and Specular) the base gets what the interface rule leaves, baseColor * interfaceDiffuse
// (1 - F at the IOR, metallic and transmission removed); a Diffuse-class surface keeps
// diffuseAlbedo (its rough specular layer is not rendered at all). A clear coat passes
// 1 - coatReflectance to both, at cosCoat, the viewer's cosine to the coat's own normal (the
// G-buffer's coat normal at the camera's first surface, common/gbuffer.glsl; cosV at ray hits).
// The light side's (1 - F) is not applied (docs/materials.md).
vec3 baseAlbedo(MaterialSample s, GpuMaterial m, float cosV, float cosCoat) {
  float coat = 1.0 - coatReflectance(s.clearcoat, cosCoat);
  if (s.materialClass == kMaterialDiffuse) return diffuseAlbedo(s) * coat;
  return s.baseColor *
         (interfaceDiffuse(s.metallic, s.transmission, m.ior, m.thickness, true, cosV) * coat);
}

#endif  // CAUSTICS_COMMON_MATERIAL_GLSL
