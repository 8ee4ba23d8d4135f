#version 460
// Closest hit of the caustic rays (caustic_trace): the hit's world position, interpolated shading
// normal, geometric normal, material and base colour (factor times the base-colour texture at the
// interpolated uv), from the scene buffers via the instance custom index (GpuInstance),
// gl_GeometryIndexEXT and gl_PrimitiveID.
// Host binds: set 0 as passes/caustic_scene.glsl plus the scene's textures (binding 17,
// kCausticBindingTextures); no specialization constants.
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_nonuniform_qualifier : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "passes/caustic_scene.glsl"

layout(set = 0, binding = 17) uniform sampler2D textures[];

layout(location = 0) rayPayloadInEXT CausticHit hit;
hitAttributeEXT vec2 bary;

void main() {
  GpuInstance inst = instances[gl_InstanceCustomIndexEXT];
  GpuGeometry g = geometries[inst.firstGeometry + gl_GeometryIndexEXT];
  uint base = g.firstIndex + 3u * uint(gl_PrimitiveID);
  GpuVertex v0 = vertices[g.firstVertex + indices[base]];
  GpuVertex v1 = vertices[g.firstVertex + indices[base + 1u]];
  GpuVertex v2 = vertices[g.firstVertex + indices[base + 2u]];
  vec3 w = vec3(1.0 - bary.x - bary.y, bary.x, bary.y);
  mat3 n2w = mat3(inst.normalToWorld);
  vec3 ns = n2w * (w.x * v0.normal + w.y * v1.normal + w.z * v2.normal);
  vec3 ng = n2w * cross(v1.position - v0.position, v2.position - v0.position);
  hit.position = gl_WorldRayOriginEXT + gl_WorldRayDirectionEXT * gl_HitTEXT;
  hit.t = gl_HitTEXT;
  hit.geoNormal = normalize(ng);
  hit.normal = dot(ns, ns) > 0.0 ? normalize(ns) : hit.geoNormal;
  hit.material = g.material;
  hit.instance = gl_InstanceCustomIndexEXT;
  // glTF: baseColor = factor * texture (the texture is sRGB, decoded by the sampler). Explicit
  // LOD 0: ray-tracing stages have no derivatives (textures have one mip).
  GpuMaterial m = materials[g.material];
  vec3 baseColor = m.baseColor.rgb;
  if (m.baseColorTexture >= 0) {
    vec2 uv = w.x * vec2(v0.u, v0.v) + w.y * vec2(v1.u, v1.v) + w.z * vec2(v2.u, v2.v);
    baseColor *= textureLod(textures[nonuniformEXT(m.baseColorTexture)], uv, 0.0).rgb;
  }
  hit.baseColor = baseColor;
}
