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

// A surface point of a triangle hit, in world space.
struct SurfaceHit {
  vec3 position;
  vec3 normal;          // interpolated shading normal (unit, object orientation)
  vec3 geometryNormal;  // face normal from the winding (unit)
  vec2 uv;
  uint material;
};

// instance: TLAS custom index; geometry: index within the instance's mesh (gl_GeometryIndexEXT).
SurfaceHit fetchSurface(uint instance, uint geometry, uint primitive, vec2 bary) {
  GpuInstance inst = instances[instance];
  GpuGeometry g = geometries[inst.firstGeometry + geometry];
  uint base = g.firstIndex + 3u * primitive;
  GpuVertex v0 = vertices[g.firstVertex + indices[base]];
  GpuVertex v1 = vertices[g.firstVertex + indices[base + 1u]];
  GpuVertex v2 = vertices[g.firstVertex + indices[base + 2u]];
  vec3 w = vec3(1.0 - bary.x - bary.y, bary.x, bary.y);
  vec3 p = w.x * v0.position + w.y * v1.position + w.z * v2.position;
  vec3 n = w.x * v0.normal + w.y * v1.normal + w.z * v2.normal;
  SurfaceHit h;
  h.position = (inst.objectToWorld * vec4(p, 1.0)).xyz;
  mat3 nm = mat3(inst.normalToWorld);
  h.normal = normalize(nm * n);
  h.geometryNormal = normalize(nm * cross(v1.position - v0.position, v2.position - v0.position));
  h.uv = w.x * vec2(v0.u, v0.v) + w.y * vec2(v1.u, v1.v) + w.z * vec2(v2.u, v2.v);
  h.material = g.material;
  return h;
}

#endif  // CAUSTICS_COMMON_SCENE_GLSL
