#version 460
// light_maps vertex shader: one geometry of one specular/mixed instance into one light view's
// layer (method.md, "Illumination caustics"; docs/runtime.md, "Caustic tracing"). Vertices are
// pulled from the scene's storage buffers (no vertex input), as in gbuffer.vert.glsl.
// Host binds: set 0 bindings 1-4 (vertices, indices, geometries, instances; shared/caustics.h),
// push constants LightMapPush; vkCmdDraw(geometry.indexCount). No specialization constants.
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"

layout(set = 0, binding = 1, scalar) readonly buffer Vertices { GpuVertex vertices[]; };
layout(set = 0, binding = 2, scalar) readonly buffer Indices { uint indices[]; };
layout(set = 0, binding = 3, scalar) readonly buffer Geometries { GpuGeometry geometries[]; };
layout(set = 0, binding = 4, scalar) readonly buffer Instances { GpuInstance instances[]; };

layout(push_constant, scalar) uniform Push { LightMapPush pc; };

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;

void main() {
  GpuGeometry g = geometries[pc.geometry];
  GpuVertex v = vertices[g.firstVertex + indices[g.firstIndex + uint(gl_VertexIndex)]];
  GpuInstance inst = instances[pc.instance];
  vec4 world = inst.objectToWorld * vec4(v.position, 1.0);
  outWorldPos = world.xyz;
  outNormal = mat3(inst.normalToWorld) * v.normal;
  gl_Position = pc.viewProj * world;
}
