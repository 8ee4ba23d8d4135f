// The any-hit alpha test (glTF 2.0 §3.9.4, docs/materials.md "Alpha"), shared by the any-hit
// entries of both scene layouts (passes/alpha_test.rahit.glsl: common/scene.glsl;
// passes/caustic_alpha_test.rahit.glsl: passes/caustic_scene.glsl). Only geometries of MASK and
// BLEND materials are built non-opaque (runtime/scene), so opaque geometry never runs it.
// MASK cuts the surface out where alpha < alphaCutoff; BLEND keeps the hit with probability
// alpha, from a hash of the ray, the primitive and the frame (pbrt-v4 decides its stochastic
// alpha from a hash of the ray too): every ray type (camera, shadow, light path) then sees a thin
// layer that passes 1 - alpha of the light on average, unbent, and new frames draw new decisions.
// Include after the layout's declarations (instances, geometries, indices, vertices, materials,
// textures) and common/material.glsl.
#ifndef CAUSTICS_COMMON_ALPHA_TEST_GLSL
#define CAUSTICS_COMMON_ALPHA_TEST_GLSL

// bary: the triangle's hit attributes; frame: the frame index (decorrelates BLEND's decisions).
bool alphaTestKeepsHit(vec2 bary, uint frame) {
  GpuInstance inst = instances[gl_InstanceCustomIndexEXT];
  uint material = geometries[inst.firstGeometry + gl_GeometryIndexEXT].material;
  if (materials[material].alphaMode == kAlphaOpaque) return true;
  vec2 uv = triangleUv(
      loadTriangle(gl_InstanceCustomIndexEXT, gl_GeometryIndexEXT, uint(gl_PrimitiveID)), bary);
  vec3 o = gl_WorldRayOriginEXT, d = gl_WorldRayDirectionEXT;
  uint h = pcgHash(floatBitsToUint(o.x) ^
                   pcgHash(floatBitsToUint(o.y) ^ pcgHash(floatBitsToUint(o.z) ^ pcgHash(frame))));
  h = pcgHash(h ^ floatBitsToUint(d.x) ^
              pcgHash(floatBitsToUint(d.y) ^ pcgHash(floatBitsToUint(d.z))));
  h = pcgHash(h ^ uint(gl_PrimitiveID) ^ pcgHash(gl_InstanceCustomIndexEXT));
  return alphaKeeps(material, uv, uintToUnitFloat(h));
}

#endif  // CAUSTICS_COMMON_ALPHA_TEST_GLSL
