// Declarations shared by the trace_* test shaders. Include after "tests/trace_test.h".
#ifndef CAUSTICS_SHADERS_TESTS_TRACE_COMMON_GLSL
#define CAUSTICS_SHADERS_TESTS_TRACE_COMMON_GLSL

layout(push_constant, scalar) uniform PushConstants {
  TraceParams params;
};

layout(shaderRecordEXT, scalar) buffer ShaderRecord {
  RecordData record;
};

#endif
