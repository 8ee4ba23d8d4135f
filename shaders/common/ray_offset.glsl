// The self-intersection offset of every ray that starts on a surface (docs/runtime.md,
// "Self-intersection offsets"): shading and observation (G-buffer points and their hits),
// caustic_trace and photon_map. No defines; include anywhere (it declares no resources).
#ifndef CAUSTICS_COMMON_RAY_OFFSET_GLSL
#define CAUSTICS_COMMON_RAY_OFFSET_GLSL

// p = o + t d carries a rounding error of a few ulps of max(|o|inf, t) <= |p|inf + t per
// component (a raster-interpolated G-buffer point: a few ulps of its triangle's vertices, below
// |p|inf + camera distance for the triangles a camera sees). 16 ulps of that covers it with a
// margin and is relative, so it holds at every scene scale and far from the origin.
const float kOffsetUlps = 16.0 / 8388608.0;  // 16 * 2^-23

// The offset distance at p, `reach` the length of the segment that ended at p.
float offsetDistance(vec3 p, float reach) {
  vec3 a = abs(p);
  return kOffsetUlps * (max(a.x, max(a.y, a.z)) + max(reach, 0.0));
}

// p moved along the normal n (either side) to the side `dir` leaves to; trace from it with tMin 0.
vec3 offsetOrigin(vec3 p, vec3 n, vec3 dir, float reach) {
  return p + (dot(dir, n) >= 0.0 ? n : -n) * offsetDistance(p, reach);
}

// A ray leaving a medium through its face at p (normal n, direction dir) starts past the face's
// plane: a receiver coplanar with the face (glass resting on a floor) is behind its origin. The
// exit probe covers the face's plane: from one offset on the incoming side over two offsets
// across it (trace it with tMin 0, tMax = the returned length, diffuse instances only); its hit,
// if any, is the receiver the light leaving the face lands on.
float exitProbe(vec3 p, vec3 n, vec3 dir, float reach, out vec3 origin) {
  vec3 side = dot(dir, n) >= 0.0 ? n : -n;
  float s = offsetDistance(p, reach);
  origin = p - side * s;
  return 2.0 * s / max(dot(dir, side), 1e-3);
}

#endif  // CAUSTICS_COMMON_RAY_OFFSET_GLSL
