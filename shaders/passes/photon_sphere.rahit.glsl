#version 460
// Photon-sphere any-hit, float-atomic accumulation. Body and host bindings:
// passes/photon_sphere_body.glsl.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#extension GL_EXT_shader_atomic_float : require
#define CAUSTICS_FIXED_POINT 0
#include "passes/photon_sphere_body.glsl"
