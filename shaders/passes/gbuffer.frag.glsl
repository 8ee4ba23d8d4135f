#version 460
// G-buffer fragment shader: world position + linear view depth, world normal (facing the side the
// camera sees) + material index, base colour, (metallic, roughness, transmission, class).
// Host: set 0 = scene, push constants GbufferPush; 4 colour attachments in res:: order.
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#include "common/scene.glsl"

layout(push_constant, scalar) uniform Push { GbufferPush pc; };

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;

layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outAlbedo;
layout(location = 3) out vec4 outMaterial;

void main() {
  uint materialIndex = geometries[pc.geometry].material;
  MaterialSample m = evalMaterial(materialIndex, inUv);
  vec3 n = normalize(inNormal);
  if (!gl_FrontFacing) n = -n;
  float viewDepth = -(camera.view * vec4(inWorldPos, 1.0)).z;
  outPosition = vec4(inWorldPos, viewDepth);
  outNormal = vec4(n, float(materialIndex));
  outAlbedo = vec4(m.baseColor, 1.0);
  outMaterial = vec4(m.metallic, m.roughness, m.transmission, float(m.materialClass));
}
