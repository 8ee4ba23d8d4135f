#version 460
// light_maps vertex shader: one geometry of one specular/mixed instance into one light view's
// layer (method.md, "Illumination caustics"; docs/runtime.md, "Caustic tracing"). Vertices are
// pulled from the scene's storage buffers (no vertex input) by common/vertex_pull.glsl, as in
// gbuffer.vert.glsl.
// Host binds: set 0 bindings 1-4 (vertices, indices, geometries, instances; shared/caustics.h),
// push constants LightMapPush; vkCmdDraw(geometry.indexCount). No specialization constants.
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"

layout(set = 0, binding = 1, scalar) readonly buffer Vertices {
  GpuVertex vertices[];
};
layout(set = 0, binding = 2, scalar) readonly buffer Indices {
  uint indices[];
};
layout(set = 0, binding = 3, scalar) readonly buffer Geometries {
  GpuGeometry geometries[];
};
layout(set = 0, binding = 4, scalar) readonly buffer Instances {
  GpuInstance instances[];
};

#include "common/vertex_pull.glsl"

layout(push_constant, scalar) uniform Push {
  LightMapPush pc;
};

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;

void main() {
  WorldVertex v = pullVertex(pc.instance, pc.geometry, uint(gl_VertexIndex));
  outWorldPos = v.position.xyz;
  outNormal = v.normal;
  gl_Position = pc.viewProj * v.position;
}
