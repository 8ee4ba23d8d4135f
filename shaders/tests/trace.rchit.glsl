#version 460
// Triangle closest hit: records the hit distance and the traversal's built-in IDs.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "tests/trace_test.h"
#include "tests/trace_common.glsl"

layout(location = 0) rayPayloadInEXT TraceHit payload;

void main() {
  payload.t = gl_HitTEXT;
  payload.customIndex = gl_InstanceCustomIndexEXT;
  payload.primitiveId = gl_PrimitiveID;
  payload.instanceId = gl_InstanceID;
  payload.hitKind = gl_HitKindEXT;
  payload.recordTag = record.tag;
  payload.normal = vec3(0.0);
  payload.geometryIndex = gl_GeometryIndexEXT;
}
