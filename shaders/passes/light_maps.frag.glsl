#version 460
// light_maps fragment shader: the nearest specular/mixed surface of the view's instances at each
// texel centre (reversed depth, GREATER). Outputs, one layer of each per-array map:
// lm_position (xyz world, w = 1), lm_normal (xyz world shading normal, unit, as stored on the
// mesh: not flipped toward the light), lm_material (material index + 1).
// Host binds: push constants LightMapPush; 3 colour attachments (RGBA32F, RGBA16F, R32UI) and a
// D32 depth attachment cleared to 0.
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"

layout(push_constant, scalar) uniform Push {
  LightMapPush pc;
};

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;

layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out uint outMaterial;

void main() {
  outPosition = vec4(inWorldPos, 1.0);
  outNormal = vec4(dot(inNormal, inNormal) > 0.0 ? normalize(inNormal) : vec3(0.0), 0.0);
  outMaterial = pc.material + 1u;
}
