#version 460
// caustic_trace, float-atomic accumulation (device has shaderBufferFloat32AtomicAdd).
// Body and host bindings: passes/caustic_trace_body.glsl.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : require
#define CAUSTICS_FIXED_POINT 0
#include "passes/caustic_trace_body.glsl"
