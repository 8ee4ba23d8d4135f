#version 460
// caustic_trace, fixed-point accumulation (fallback without float buffer atomics; scale and
// saturation: shared/caustics.h). Body and host bindings: passes/caustic_trace_body.glsl.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#define CAUSTICS_FIXED_POINT 1
#include "passes/caustic_trace_body.glsl"
