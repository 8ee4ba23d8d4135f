// Triangle-hit reconstruction of the closest hits that share caustic_trace's set 0
// (caustic.rchit.glsl for light paths, photon_map.rchit.glsl for camera paths): the world
// position, interpolated shading normal, geometric normal, material and textured base colour, from
// the scene buffers via the instance custom index (GpuInstance), gl_GeometryIndexEXT and
// gl_PrimitiveID, and the uv at which the raygen evaluates the material (common/material.glsl).
// Both passes' paths thus see the same surface.
// Include in a closest-hit stage after shared/scene_types.h, shared/caustics.h and
// passes/caustic_scene.glsl.
#ifndef CAUSTICS_SHADERS_PASSES_CAUSTIC_HIT_GLSL
#define CAUSTICS_SHADERS_PASSES_CAUSTIC_HIT_GLSL

#extension GL_EXT_nonuniform_qualifier : require

struct TriangleHit {
  GpuVertex v0, v1, v2;  // the triangle's vertices (object space)
  mat3 normalToWorld;    // the instance's normal matrix
  vec3 position;         // world
  vec3 normal;           // world shading normal (interpolated), unit
  vec3 geoNormal;        // world geometric normal, unit, cross(v1 - v0, v2 - v0) order
  uint material;         // index into materials
  uint instance;         // custom index (GpuInstance)
  vec2 uv;               // texture coordinates (interpolated TEXCOORD_0)
};

// bary: the triangle's hit attributes (barycentrics of v1 and v2).
TriangleHit reconstructHit(vec2 bary) {
  TriangleHit h;
  SceneTriangle t =
      loadTriangle(gl_InstanceCustomIndexEXT, gl_GeometryIndexEXT, uint(gl_PrimitiveID));
  h.v0 = t.v0;
  h.v1 = t.v1;
  h.v2 = t.v2;
  vec3 w = baryWeights(bary);
  h.normalToWorld = mat3(t.instance.normalToWorld);
  vec3 ns = h.normalToWorld * (w.x * h.v0.normal + w.y * h.v1.normal + w.z * h.v2.normal);
  vec3 ng = h.normalToWorld * cross(h.v1.position - h.v0.position, h.v2.position - h.v0.position);
  h.position = gl_WorldRayOriginEXT + gl_WorldRayDirectionEXT * gl_HitTEXT;
  h.geoNormal = normalize(ng);
  h.normal = dot(ns, ns) > 0.0 ? normalize(ns) : h.geoNormal;
  h.material = t.material;
  h.instance = gl_InstanceCustomIndexEXT;
  h.uv = triangleUv(t, bary);
  return h;
}

// Stores TriangleHit h into a closest-hit payload with CausticHit's surface fields (CausticHit,
// PhotonHit); the payload's own extra fields are left alone. A macro: the payload types differ.
#define STORE_TRIANGLE_HIT(payload, h) \
  payload.position = h.position;       \
  payload.t = gl_HitTEXT;              \
  payload.normal = h.normal;           \
  payload.geoNormal = h.geoNormal;     \
  payload.material = h.material;       \
  payload.instance = h.instance;       \
  payload.uv = h.uv

#endif  // CAUSTICS_SHADERS_PASSES_CAUSTIC_HIT_GLSL
