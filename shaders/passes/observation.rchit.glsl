#version 460
// Observation closest hit: records the hit; the raygen fetches the surface (common/scene.glsl).
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "common/payload.glsl"

layout(location = 0) rayPayloadInEXT HitPayload payload;
hitAttributeEXT vec2 attribs;

void main() {
  payload.t = gl_HitTEXT;
  payload.instance = gl_InstanceCustomIndexEXT;
  payload.geometry = gl_GeometryIndexEXT;
  payload.primitive = gl_PrimitiveID;
  payload.bary = attribs;
  payload.frontFace = gl_HitKindEXT == gl_HitKindFrontFacingTriangleEXT ? 1u : 0u;
}
