#version 460
// Photon-sphere any-hit, fixed-point accumulation (no float buffer atomics). Body and host
// bindings: passes/photon_sphere_body.glsl.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require
#define CAUSTICS_FIXED_POINT 1
#include "passes/photon_sphere_body.glsl"
