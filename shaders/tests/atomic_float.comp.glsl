#version 460
// Every invocation adds `value` to accumulator[0] with a float atomic
// (GL_EXT_shader_atomic_float, shaderBufferFloat32AtomicAdd). Push constants: float value.
#extension GL_EXT_shader_atomic_float : require

layout(local_size_x = 64) in;
layout(push_constant) uniform PushConstants {
  float value;
};
layout(set = 0, binding = 0, std430) buffer Accumulator {
  float accumulator[];
};

void main() {
  atomicAdd(accumulator[0], value);
}
