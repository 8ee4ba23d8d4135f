#version 460
// Miss of caustic_trace_only (the trace-only baseline): t < 0 marks "no surface".
#extension GL_EXT_ray_tracing : require

layout(location = 0) rayPayloadInEXT float hitT;

void main() {
  hitT = -1.0;
}
