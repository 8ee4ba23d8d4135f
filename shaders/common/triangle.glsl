// A hit triangle fetched from the scene buffers, for both scene layouts (common/scene.glsl and
// passes/caustic_scene.glsl declare `vertices`, `indices`, `geometries` and `instances` under these
// names): the surface reconstruction (common/scene.glsl fetchSurface, passes/caustic_hit.glsl),
// the any-hit alpha test (common/alpha_test.glsl) and the ray-traced G-buffer read it here, once.
#ifndef CAUSTICS_COMMON_TRIANGLE_GLSL
#define CAUSTICS_COMMON_TRIANGLE_GLSL

// One triangle of an instance's geometry: its vertices (object space), the instance and the
// geometry's material; every pass that fetches a hit's triangle goes through it.
struct SceneTriangle {
  GpuVertex v0, v1, v2;
  GpuInstance instance;
  uint material;
};

// instance: TLAS custom index; geometry: index within the instance's mesh (gl_GeometryIndexEXT).
SceneTriangle loadTriangle(uint instance, uint geometry, uint primitive) {
  SceneTriangle t;
  t.instance = instances[instance];
  GpuGeometry g = geometries[t.instance.firstGeometry + geometry];
  uint base = g.firstIndex + 3u * primitive;
  t.v0 = vertices[g.firstVertex + indices[base]];
  t.v1 = vertices[g.firstVertex + indices[base + 1u]];
  t.v2 = vertices[g.firstVertex + indices[base + 2u]];
  t.material = g.material;
  return t;
}

// The barycentric weights of hit attributes bary (w0, w1, w2).
vec3 baryWeights(vec2 bary) {
  return vec3(1.0 - bary.x - bary.y, bary.x, bary.y);
}

// The triangle's TEXCOORD_0 at hit attributes bary.
vec2 triangleUv(SceneTriangle t, vec2 bary) {
  vec3 w = baryWeights(bary);
  return w.x * vec2(t.v0.u, t.v0.v) + w.y * vec2(t.v1.u, t.v1.v) + w.z * vec2(t.v2.u, t.v2.v);
}

#endif  // CAUSTICS_COMMON_TRIANGLE_GLSL
