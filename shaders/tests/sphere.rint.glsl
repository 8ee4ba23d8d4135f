#version 460
// Analytic sphere intersection for procedural AABB primitives: primitive i is
// SphereRecord[i] at TraceParams.spheres, in object space. Reports the nearest root inside
// [tMin, tMax] with hit kind 0 (entering) or 1 (leaving, ray starts inside). The object-space ray
// parameter equals the world-space one (the instance transform is affine), so t needs no
// conversion.
#extension GL_EXT_ray_tracing : require
#extension GL_EXT_buffer_reference : require
#extension GL_GOOGLE_include_directive : require

#include "tests/trace_test.h"
#include "tests/trace_common.glsl"

layout(buffer_reference, scalar) readonly buffer Spheres {
  SphereRecord spheres[];
};

hitAttributeEXT vec3 hitNormal;

void main() {
  const SphereRecord s = Spheres(params.spheres).spheres[gl_PrimitiveID];
  const vec3 o = gl_ObjectRayOriginEXT - s.center;
  const vec3 d = gl_ObjectRayDirectionEXT;
  // |o + t d|^2 = r^2  ->  a t^2 + 2 b t + c = 0
  const float a = dot(d, d);
  const float b = dot(o, d);
  const float c = dot(o, o) - s.radius * s.radius;
  const float disc = b * b - a * c;
  if (disc < 0.0) return;
  // Numerically stable roots (Press et al., Numerical Recipes 5.6): q = -(b + sign(b) sqrt(disc)).
  const float q = -(b + (b >= 0.0 ? 1.0 : -1.0) * sqrt(disc));
  float t0 = q / a;
  float t1 = q != 0.0 ? c / q : t0;
  if (t0 > t1) {
    const float tmp = t0;
    t0 = t1;
    t1 = tmp;
  }
  if (t0 >= gl_RayTminEXT && t0 <= gl_RayTmaxEXT) {
    hitNormal = (o + t0 * d) / s.radius;
    reportIntersectionEXT(t0, 0u);
  } else if (t1 >= gl_RayTminEXT && t1 <= gl_RayTmaxEXT) {
    hitNormal = (o + t1 * d) / s.radius;
    reportIntersectionEXT(t1, 1u);
  }
}
