// Layouts shared by tests/runtime/ray_tracing_test.cpp and the trace_* test shaders.
#ifndef CAUSTICS_SHADERS_TESTS_TRACE_TEST_H
#define CAUSTICS_SHADERS_TESTS_TRACE_TEST_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

CAUSTICS_CONST(uint, kTraceBindingTlas, 0);
CAUSTICS_CONST(uint, kTraceBindingHits, 1);
CAUSTICS_CONST(uint, kTraceMissed, 0xffffffffu);

// Push constants: an orthographic grid of rays. Ray (x, y) starts at
// origin + ((x + 0.5) * cellSize, (y + 0.5) * cellSize, 0) and travels along `direction`.
struct TraceParams {
  vec3 origin;
  float cellSize;
  vec3 direction;
  float tMax;
  uvec2 size;
  uint cullMask;
  uint _pad0;
  uint64_t spheres;  // device address of SphereRecord[] (procedural hit group), 0 when unused
};
CAUSTICS_ASSERT_SIZE(TraceParams, 56);

// One result per ray (also the ray payload).
struct TraceHit {
  float t;             // -1 on a miss
  uint customIndex;    // gl_InstanceCustomIndexEXT, kTraceMissed on a miss
  uint primitiveId;    // gl_PrimitiveID
  uint instanceId;     // gl_InstanceID
  uint hitKind;        // gl_HitKindEXT: 0xFE/0xFF front/back triangle, 0/1 sphere outside/inside
  uint recordTag;      // inline data of the SBT record that ran (hit group or miss)
  vec3 normal;         // sphere hits: object-space unit normal; zero otherwise
  uint geometryIndex;  // gl_GeometryIndexEXT
};
CAUSTICS_ASSERT_SIZE(TraceHit, 40);

// A sphere of the procedural BLAS, in object space; primitive i is sphere i.
struct SphereRecord {
  vec3 center;
  float radius;
};
CAUSTICS_ASSERT_SIZE(SphereRecord, 16);

// Inline data behind each hit-group and miss record handle.
struct RecordData {
  uint tag;
};
CAUSTICS_ASSERT_SIZE(RecordData, 4);

CAUSTICS_SHADER_END

#endif  // CAUSTICS_SHADERS_TESTS_TRACE_TEST_H
