// Vertex pulling for the raster passes (gbuffer.vert, light_maps.vert): one vertex of one geometry
// of one instance, read from the scene's storage buffers (no vertex input) and moved to world
// space. Include after the `vertices`, `indices`, `geometries` and `instances` buffers are
// declared (common/scene.glsl, or light_maps.vert's set 0 bindings 1-4).
#ifndef CAUSTICS_COMMON_VERTEX_PULL_GLSL
#define CAUSTICS_COMMON_VERTEX_PULL_GLSL

struct WorldVertex {
  vec4 position;  // world, w = 1
  vec3 normal;    // world, not normalized (the rasterizer interpolates it)
  vec2 uv;
};

// vertexIndex: gl_VertexIndex of vkCmdDraw(geometry.indexCount), an index into its index range.
WorldVertex pullVertex(uint instance, uint geometry, uint vertexIndex) {
  GpuGeometry g = geometries[geometry];
  GpuVertex v = vertices[g.firstVertex + indices[g.firstIndex + vertexIndex]];
  GpuInstance inst = instances[instance];
  WorldVertex w;
  w.position = inst.objectToWorld * vec4(v.position, 1.0);
  w.normal = mat3(inst.normalToWorld) * v.normal;
  w.uv = vec2(v.u, v.v);
  return w;
}

#endif  // CAUSTICS_COMMON_VERTEX_PULL_GLSL
