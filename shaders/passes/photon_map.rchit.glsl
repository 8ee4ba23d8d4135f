#version 460
// Closest hit of photon_map's camera paths: caustic.rchit's hit (position, shading and geometric
// normal, material, instance, textured base colour; passes/caustic_hit.glsl) plus the triangle's
// curvature for the ray cone: the mean over its
// edges of dot(n_j - n_i, p_j - p_i) / |p_j - p_i|^2 in world space (1/R on a sphere of radius R
// with outward normals, 0 on a plane), for the stored (interpolated) normal's orientation.
// Host binds: set 0 as passes/caustic_scene.glsl plus the scene's textures (binding 17,
// kCausticBindingTextures); no specialization constants.
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_nonuniform_qualifier : require
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/caustics.h"
#include "shared/photon.h"
#include "passes/caustic_scene.glsl"
#include "passes/caustic_hit.glsl"

layout(location = 0) rayPayloadInEXT PhotonHit hit;
hitAttributeEXT vec2 bary;

float edgeCurvature(vec3 pa, vec3 na, vec3 pb, vec3 nb) {
  vec3 dp = pb - pa;
  float dp2 = dot(dp, dp);
  return dp2 > 1e-20 ? dot(nb - na, dp) / dp2 : 0.0;
}

void main() {
  TriangleHit h = reconstructHit(bary);
  STORE_TRIANGLE_HIT(hit, h);
  GpuVertex v0 = h.v0, v1 = h.v1, v2 = h.v2;
  mat3 n2w = h.normalToWorld;
  // World-space vertices and unit normals (the transform's scale must not enter the normals).
  mat4x3 o2w = gl_ObjectToWorldEXT;
  vec3 p0 = o2w * vec4(v0.position, 1.0), p1 = o2w * vec4(v1.position, 1.0);
  vec3 p2 = o2w * vec4(v2.position, 1.0);
  vec3 n0 = normalize(n2w * v0.normal), n1 = normalize(n2w * v1.normal);
  vec3 n2 = normalize(n2w * v2.normal);
  float k = (edgeCurvature(p0, n0, p1, n1) + edgeCurvature(p1, n1, p2, n2) +
             edgeCurvature(p2, n2, p0, n0)) /
            3.0;
  hit.curvature = (isnan(k) || isinf(k)) ? 0.0 : k;
}
