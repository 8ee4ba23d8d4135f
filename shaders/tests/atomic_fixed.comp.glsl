#version 460
// The fallback without float atomics: `value` in 16.16 fixed point, added with a uint atomic.
// Push constants: float value.
layout(local_size_x = 64) in;
layout(push_constant) uniform PushConstants {
  float value;
};
layout(set = 0, binding = 0, std430) buffer Accumulator {
  uint accumulator[];
};

void main() {
  atomicAdd(accumulator[0], uint(round(value * 65536.0)));
}
