#version 460
// G-buffer vertex shader: pulls vertices from the scene's storage buffers (no vertex input).
// Host: set 0 = scene (shared/render_passes.h), push constants GbufferPush {instance, geometry};
// vkCmdDraw(geometry.indexCount).
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#include "common/scene.glsl"

layout(push_constant, scalar) uniform Push { GbufferPush pc; };

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec2 outUv;

void main() {
  GpuGeometry g = geometries[pc.geometry];
  GpuVertex v = vertices[g.firstVertex + indices[g.firstIndex + uint(gl_VertexIndex)]];
  GpuInstance inst = instances[pc.instance];
  vec4 world = inst.objectToWorld * vec4(v.position, 1.0);
  outWorldPos = world.xyz;
  outNormal = mat3(inst.normalToWorld) * v.normal;
  outUv = vec2(v.u, v.v);
  gl_Position = camera.viewProj * world;
}
