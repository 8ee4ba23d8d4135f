#version 460
// Closest hit of caustic_trace_only (the trace-only baseline): the hit distance only, so the
// baseline pays traversal and intersection but no attribute fetch. Host binds nothing it reads.
#extension GL_EXT_ray_tracing : require

layout(location = 0) rayPayloadInEXT float hitT;

void main() {
  hitT = gl_HitTEXT;
}
