#version 460
// G-buffer vertex shader: pulls vertices from the scene's storage buffers (no vertex input;
// common/vertex_pull.glsl).
// Host: set 0 = scene (shared/render_passes.h), push constants GbufferPush {instance, geometry};
// vkCmdDraw(geometry.indexCount).
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#include "common/scene.glsl"
#include "common/vertex_pull.glsl"

layout(push_constant, scalar) uniform Push {
  GbufferPush pc;
};

layout(location = 0) out vec3 outWorldPos;
layout(location = 1) out vec3 outNormal;
layout(location = 2) out vec2 outUv;

void main() {
  WorldVertex v = pullVertex(pc.instance, pc.geometry, uint(gl_VertexIndex));
  outWorldPos = v.position.xyz;
  outNormal = v.normal;
  outUv = v.uv;
  gl_Position = camera.viewProj * v.position;
}
