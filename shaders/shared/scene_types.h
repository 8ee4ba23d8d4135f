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
  float normalScale;  // glTF normalTexture.scale (not in the package: read from the glTF)
  uint _pad1;
};
CAUSTICS_ASSERT_SIZE(GpuMaterial, 112);

// A punctual light (kept or culled: culled lights still light the scene directly, they only
// produce no caustics).
struct GpuLight {
  vec3 position;
  uint type;       // kLightPoint / kLightSpot / kLightDirectional
  vec3 direction;  // unit, the direction light travels
  float range;     // 0: infinite
  vec3 intensity;  // color * intensity: W/sr (point, spot) or W/m^2 (directional)
  float cosInnerCone;
  float cosOuterCone;
  uint culled;
  uint _pad0;
  uint _pad1;
};
CAUSTICS_ASSERT_SIZE(GpuLight, 64);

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
