// GPU scene records: what runtime/scene uploads and every pass reads (scalar block layout; see
// host_device.h for the rules). Filled from the baked package (formats/package.h) by
// runtime/scene; the C++ side checks the sizes the GLSL side assumes.
#ifndef CAUSTICS_SHADERS_SHARED_SCENE_TYPES_H
#define CAUSTICS_SHADERS_SHARED_SCENE_TYPES_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

// Material classes, as formats::MaterialClass.
CAUSTICS_CONST(uint, kMaterialDiffuse, 0u);
CAUSTICS_CONST(uint, kMaterialSpecular, 1u);
CAUSTICS_CONST(uint, kMaterialMixed, 2u);

// Light types, as formats::LightType.
CAUSTICS_CONST(uint, kLightPoint, 0u);
CAUSTICS_CONST(uint, kLightSpot, 1u);
CAUSTICS_CONST(uint, kLightDirectional, 2u);
CAUSTICS_CONST(uint, kLightArea, 3u);  // emissive triangles (GpuEmitter), Lambertian

// glTF alphaMode, as formats::AlphaMode.
CAUSTICS_CONST(uint, kAlphaOpaque, 0u);
CAUSTICS_CONST(uint, kAlphaMask, 1u);
CAUSTICS_CONST(uint, kAlphaBlend, 2u);

// Texture slots, as formats::TextureSlot (GpuMaterial::uvRow0/uvRow1).
CAUSTICS_CONST(uint, kSlotBaseColor, 0u);
CAUSTICS_CONST(uint, kSlotMetallicRoughness, 1u);
CAUSTICS_CONST(uint, kSlotNormal, 2u);
CAUSTICS_CONST(uint, kSlotTransmission, 3u);
CAUSTICS_CONST(uint, kSlotEmissive, 4u);
CAUSTICS_CONST(uint, kSlotClearcoat, 5u);
CAUSTICS_CONST(uint, kSlotClearcoatRoughness, 6u);
CAUSTICS_CONST(uint, kSlotClearcoatNormal, 7u);
CAUSTICS_CONST(uint, kTextureSlotCount, 8u);

// Instance mask bits, as formats::InstanceMask (diffuse = 1, specular = 2).
CAUSTICS_CONST(uint, kMaskDiffuse, 1u);
CAUSTICS_CONST(uint, kMaskSpecular, 2u);

// One vertex of the package's vertex pool (object space).
struct GpuVertex {
  vec3 position;
  float u;
  vec3 normal;
  float v;
};
CAUSTICS_ASSERT_SIZE(GpuVertex, 32);

// One geometry (a BLAS geometry: a triangle list with one material). Indices are relative to
// firstVertex. Geometry g of instance i is geometries[instances[i].firstGeometry + g].
struct GpuGeometry {
  uint firstVertex;
  uint firstIndex;
  uint indexCount;
  uint material;
};
CAUSTICS_ASSERT_SIZE(GpuGeometry, 16);

// One instance; its index is the TLAS instance's custom index.
struct GpuInstance {
  mat4 objectToWorld;
  mat4 normalToWorld;  // inverse transpose of objectToWorld (upper 3x3 used)
  uint mesh;
  uint firstGeometry;
  uint geometryCount;
  uint mask;  // kMaskDiffuse | kMaskSpecular
};
CAUSTICS_ASSERT_SIZE(GpuInstance, 144);

// glTF metallic-roughness material with the KHR extensions the baker reads.
struct GpuMaterial {
  vec4 baseColor;
  float metallic;
  float roughness;
  float transmission;
  float ior;
  vec3 specularColor;
  float specularFactor;
  vec3 attenuationColor;
  float attenuationDistance;  // 0: no absorption (glTF's +infinity)
  vec3 emissive;              // emissiveFactor * emissiveStrength
  float thickness;
  int baseColorTexture;  // index into the scene's texture array, -1: none
  int metallicRoughnessTexture;
  int normalTexture;
  int transmissionTexture;
  uint materialClass;  // kMaterialDiffuse / kMaterialSpecular / kMaterialMixed
  uint doubleSided;
  float normalScale;    // glTF normalTexture.scale (not in the package: read from the glTF)
  int emissiveTexture;  // sRGB; the emission is emissive * its texel (-1: none)
  uint alphaMode;       // kAlphaOpaque / kAlphaMask / kAlphaBlend
  float alphaCutoff;    // kAlphaMask: cut out where alpha < alphaCutoff
  // KHR_materials_clearcoat (common/material.glsl): factor and roughness, their textures (R and
  // G), the coat's normal map.
  float clearcoat;
  float clearcoatRoughness;
  int clearcoatTexture;
  int clearcoatRoughnessTexture;
  int clearcoatNormalTexture;
  float clearcoatNormalScale;
  float dispersion;  // KHR_materials_dispersion: 20 / V_d, 0: none
  // KHR_texture_transform of slot s (kSlot*): uv' = (dot(uvRow0[s].xy, uv) + uvRow0[s].z,
  // dot(uvRow1[s].xy, uv) + uvRow1[s].z), the extension's T * R * S.
  vec3 uvRow0[kTextureSlotCount];
  vec3 uvRow1[kTextureSlotCount];
};
CAUSTICS_ASSERT_SIZE(GpuMaterial, 340);

// A light (kept or culled: culled lights still light the scene directly, they only produce no
// caustics).
struct GpuLight {
  vec3 position;   // area: the emitter's centroid
  uint type;       // kLightPoint / kLightSpot / kLightDirectional / kLightArea
  vec3 direction;  // unit, the direction light travels; area: the mean normal
  float range;     // 0: infinite
  // color * intensity: W/sr (point, spot), W/m^2 (directional), W/(sr m^2) (area: radiance).
  vec3 intensity;
  float cosInnerCone;
  float cosOuterCone;
  uint culled;
  // Directional: cos of the source's angular radius (1: a delta direction; the sun: cos 0.27 deg).
  float cosSourceRadius;
  uint twoSided;  // area: both faces emit
  // Area: emitters[firstEmitter, firstEmitter + emitterCount) are its triangles, `area` their
  // world area weighted by the emissive texture, sum of area * scaleLuminance (the plain area
  // without a texture), `radius` the largest vertex distance from `position`.
  uint firstEmitter;
  uint emitterCount;
  float area;
  float radius;
};
CAUSTICS_ASSERT_SIZE(GpuLight, 80);

// One emitting triangle of an area light, in world space (runtime/scene builds them from the
// package's emissive geometries). `cdf` is the inclusive prefix sum of every emitter's share of
// the scene's emitted power (the shading pass picks one emitter with it: importance by power);
// `lightCdf` the prefix sum of the triangle's share of its own light's area (caustic rays start at
// a point of the light chosen with it).
struct GpuEmitter {
  vec3 p0;
  float cdf;
  vec3 e1;  // p1 - p0
  uint light;
  vec3 e2;  // p2 - p0
  float area;
  vec3 normal;  // unit geometric normal, cross(e1, e2) / |.|: the emitting side
  float lightCdf;
  // The emissive texture's mean over the triangle (linear RGB; 1 without a texture): the
  // triangle emits the light's radiance times this (docs/runtime.md, "Area lights").
  vec3 scale;
  float scaleLuminance;  // luminance709(scale)
};
CAUSTICS_ASSERT_SIZE(GpuEmitter, 80);

// The environment: radiance seen by rays that leave the scene (docs/runtime.md, "Environment"),
// followed in its buffer by the sampling tables of an equirectangular map (width x height texels,
// u = 0.5 + atan2(d.x, -d.z) / 2pi, v = acos(d.y) / pi): the marginal CDF over rows (height + 1
// floats) then one CDF per row (width + 1 floats each), of luminance * sin(theta) (pbrt-v4's
// piecewise-constant 2D distribution).
struct GpuEnvironment {
  vec3 radiance;  // color * intensity: the constant radiance, or the map's scale
  uint hasMap;    // 1: the map (kSceneBindingEnvironmentMap) multiplies `radiance`
  uint width;
  uint height;
  float integral;      // of luminance * sin(theta) over [0,1]^2 in (u, v), for the map's pdf
  float ambient;       // NON-PHYSICAL fill: ambient * albedo on diffuse surfaces (default 0)
  uint enabled;        // 0: black (no environment): shading traces no environment rays
  uint emitterCount;   // emitters[] entries (area lights' triangles)
  float emitterPower;  // their summed luminance power (W), the emitter cdf's total
  uint _pad0;
};
CAUSTICS_ASSERT_SIZE(GpuEnvironment, 48);

// The camera of a frame (right-handed view looking down -z, Vulkan clip space).
struct GpuCamera {
  mat4 view;
  mat4 proj;
  mat4 viewInverse;
  mat4 projInverse;
  mat4 viewProj;
  vec3 position;
  float tanHalfFovY;
  vec2 resolution;
  float aspect;
  uint frame;
  // viewProj of the previously rendered frame (= viewProj on a first frame or after a history
  // reset): the G-buffer's motion vectors reproject with it (docs/runtime.md, "Denoising").
  mat4 prevViewProj;
};
CAUSTICS_ASSERT_SIZE(GpuCamera, 416);

// One light view (a layer of a light-map texture array).
struct GpuLightView {
  mat4 view;
  mat4 proj;
  mat4 viewInverse;
  uint light;
  uint projection;  // 0 perspective, 1 orthographic
  uint resolution;
  uint textureArray;
  uint layer;
  uint rayBudget;
  uint _pad0;
  uint _pad1;
};
CAUSTICS_ASSERT_SIZE(GpuLightView, 224);

CAUSTICS_SHADER_END

#endif  // CAUSTICS_SHADERS_SHARED_SCENE_TYPES_H
