#version 460
// Closest hit of the procedural sphere group: like trace.rchit plus the intersection's normal.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "tests/trace_test.h"
#include "tests/trace_common.glsl"

layout(location = 0) rayPayloadInEXT TraceHit payload;
hitAttributeEXT vec3 hitNormal;

void main() {
  payload.t = gl_HitTEXT;
  payload.customIndex = gl_InstanceCustomIndexEXT;
  payload.primitiveId = gl_PrimitiveID;
  payload.instanceId = gl_InstanceID;
  payload.hitKind = gl_HitKindEXT;
  payload.recordTag = record.tag;
  payload.normal = hitNormal;
  payload.geometryIndex = gl_GeometryIndexEXT;
}
