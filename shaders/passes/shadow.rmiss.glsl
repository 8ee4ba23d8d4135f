#version 460
// Shadow miss: nothing between the point and the light (payload location 1, see
// common/lighting.glsl). Miss index 0 of the shading and observation pipelines.
#extension GL_EXT_ray_tracing : require

layout(location = 1) rayPayloadInEXT uint shadowVisible;

void main() {
  shadowVisible = 1u;
}
