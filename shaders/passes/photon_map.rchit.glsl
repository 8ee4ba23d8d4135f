#version 460
// Closest hit of photon_map's camera paths: caustic.rchit's hit (position, shading and geometric
// normal, material, instance) plus the triangle's curvature for the ray cone: the mean over its
// edges of dot(n_j - n_i, p_j - p_i) / |p_j - p_i|^2 in world space (1/R on a sphere of radius R
// with outward normals, 0 on a plane), for the stored (interpolated) normal's orientation.
// Host binds: set 0 as passes/caustic_scene.glsl; no specialization constants.
#extension GL_EXT_ray_tracing : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "shared/photon.h"
#include "passes/caustic_scene.glsl"

layout(location = 0) rayPayloadInEXT PhotonHit hit;
hitAttributeEXT vec2 bary;

float edgeCurvature(vec3 pa, vec3 na, vec3 pb, vec3 nb) {
  vec3 dp = pb - pa;
  float dp2 = dot(dp, dp);
  return dp2 > 1e-20 ? dot(nb - na, dp) / dp2 : 0.0;
}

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
  // World-space vertices and unit normals (the transform's scale must not enter the normals).
  mat4x3 o2w = gl_ObjectToWorldEXT;
  vec3 p0 = o2w * vec4(v0.position, 1.0), p1 = o2w * vec4(v1.position, 1.0);
  vec3 p2 = o2w * vec4(v2.position, 1.0);
  vec3 n0 = normalize(n2w * v0.normal), n1 = normalize(n2w * v1.normal);
  vec3 n2 = normalize(n2w * v2.normal);
  float k = (edgeCurvature(p0, n0, p1, n1) + edgeCurvature(p1, n1, p2, n2) +
             edgeCurvature(p2, n2, p0, n0)) / 3.0;
  hit.curvature = (isnan(k) || isinf(k)) ? 0.0 : k;
}
