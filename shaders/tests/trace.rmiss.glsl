#version 460
// Miss: t = -1, customIndex = kTraceMissed, recordTag from the miss record's inline data.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "tests/trace_test.h"
#include "tests/trace_common.glsl"

layout(location = 0) rayPayloadInEXT TraceHit payload;

void main() {
  payload.t = -1.0;
  payload.customIndex = kTraceMissed;
  payload.primitiveId = kTraceMissed;
  payload.instanceId = kTraceMissed;
  payload.hitKind = 0u;
  payload.recordTag = record.tag;
  payload.normal = vec3(0.0);
  payload.geometryIndex = kTraceMissed;
}
