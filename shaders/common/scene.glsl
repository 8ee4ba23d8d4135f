// The scene's descriptor set (set 0, shared/render_passes.h) and surface/material helpers.
// Include after shared/scene_types.h and shared/render_passes.h. Define CAUSTICS_SCENE_TLAS before
// including to declare the TLAS (ray-tracing stages only).
#ifndef CAUSTICS_COMMON_SCENE_GLSL
#define CAUSTICS_COMMON_SCENE_GLSL

#extension GL_EXT_nonuniform_qualifier : require

#ifdef CAUSTICS_SCENE_TLAS
layout(set = 0, binding = kSceneBindingTlas) uniform accelerationStructureEXT tlas;
#endif
layout(set = 0, binding = kSceneBindingVertices, scalar) readonly buffer SceneVertices {
  GpuVertex vertices[];
};
layout(set = 0, binding = kSceneBindingIndices, scalar) readonly buffer SceneIndices {
  uint indices[];
};
layout(set = 0, binding = kSceneBindingGeometries, scalar) readonly buffer SceneGeometries {
  GpuGeometry geometries[];
};
layout(set = 0, binding = kSceneBindingInstances, scalar) readonly buffer SceneInstances {
  GpuInstance instances[];
};
layout(set = 0, binding = kSceneBindingMaterials, scalar) readonly buffer SceneMaterials {
  GpuMaterial materials[];
};
layout(set = 0, binding = kSceneBindingLights, scalar) readonly buffer SceneLights {
  GpuLight lights[];
};
layout(set = 0, binding = kSceneBindingCamera, scalar) readonly buffer SceneCamera {
  GpuCamera camera;
};
layout(set = 0, binding = kSceneBindingEmitters, scalar) readonly buffer SceneEmitters {
  GpuEmitter emitters[];
};
layout(set = 0, binding = kSceneBindingEnvironment, scalar) readonly buffer SceneEnvironment {
  GpuEnvironment environment;
  float environmentTables[];  // marginal CDF (height + 1), then per-row CDFs (width + 1 each)
};
layout(set = 0, binding = kSceneBindingEnvironmentMap) uniform sampler2D environmentMap;
layout(set = 0, binding = kSceneBindingTextures) uniform sampler2D textures[];

#include "common/material.glsl"
#include "common/triangle.glsl"

// A surface point of a triangle hit, in world space.
struct SurfaceHit {
  vec3 position;
  vec3 normal;          // interpolated shading normal (unit, object orientation)
  vec3 geometryNormal;  // face normal from the winding (unit)
  vec2 uv;
  uint material;
};

SurfaceHit surfaceOf(SceneTriangle t, vec2 bary) {
  vec3 w = baryWeights(bary);
  vec3 p = w.x * t.v0.position + w.y * t.v1.position + w.z * t.v2.position;
  vec3 n = w.x * t.v0.normal + w.y * t.v1.normal + w.z * t.v2.normal;
  SurfaceHit h;
  h.position = (t.instance.objectToWorld * vec4(p, 1.0)).xyz;
  mat3 nm = mat3(t.instance.normalToWorld);
  h.normal = normalize(nm * n);
  h.geometryNormal =
      normalize(nm * cross(t.v1.position - t.v0.position, t.v2.position - t.v0.position));
  h.uv = triangleUv(t, bary);
  h.material = t.material;
  return h;
}

SurfaceHit fetchSurface(uint instance, uint geometry, uint primitive, vec2 bary) {
  return surfaceOf(loadTriangle(instance, geometry, primitive), bary);
}

#endif  // CAUSTICS_COMMON_SCENE_GLSL
