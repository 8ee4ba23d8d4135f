// One G-buffer texel computed from the surface point the camera sees, shared by the raster
// G-buffer (passes/gbuffer_frag_body.glsl, a fragment) and the ray-traced one (passes/
// gbuffer.rgen.glsl, a primary ray's closest hit), so both write the same values (docs/runtime.md,
// "Resources and formats"; common/gbuffer.glsl decodes them): world position + linear view depth,
// world normal (normal-mapped, facing the side the camera sees) + material index, base colour +
// front-side flag, (metallic, roughness, transmission, class), motion (current minus previous
// pixel position of this world point, camera.prevViewProj; exactly 0 when it equals viewProj), and
// the clear coat (textured factor and roughness, the coat's normal octahedral-encoded:
// KHR_materials_clearcoat's clearcoatNormalTexture in the same tangent frame, or the vertex normal
// without one: the base's normal map does not bend the coat, as the extension says).
//
// Normal maps (glTF 2.0 §3.9.3, normalTexture): n_t = normalize((2 tex - 1) * (scale, scale, 1))
// in the tangent frame (T, B, N). The package has no vertex tangents, so the frame is built from
// two displacements across the triangle and their uv displacements (Schüler, "Normal Mapping
// without Precomputed Tangents", ShaderX5, 2006): on a triangle, position is an affine function of
// uv, so dp = J duv with J = (dp/du, dp/dv) solved exactly from any two independent displacements:
// the raster pass's screen derivatives (dFdx/dFdy of p and uv) or the ray-traced pass's two
// triangle edges give the same J. T = dp/du made orthogonal to the interpolated N; B = w cross(N,
// T), w = ±1 the uv handedness, so that B points toward decreasing v (image "up": glTF's +Y, uv
// origin at the top left), as MikkTSpace's bitangent sign would. What differs from MikkTSpace
// (which glTF expects): its tangents are averaged per vertex over the triangles that share it and
// interpolated (smooth over a curved mesh), ours are per triangle (they jump at edges where the uv
// mapping shears), and its bitangent is not re-orthogonalized; on planar, uniformly mapped
// surfaces the two frames are identical. Degenerate uv (no or constant texcoords) skip the map.
// Include after common/scene.glsl.
#ifndef CAUSTICS_COMMON_GBUFFER_ENCODE_GLSL
#define CAUSTICS_COMMON_GBUFFER_ENCODE_GLSL

// Two world-space displacements e1, e2 across the surface at the point and the raw (untransformed)
// uv displacements du1, du2 that go with them.
struct SurfaceFrame {
  vec3 e1;
  vec3 e2;
  vec2 du1;
  vec2 du2;
};

// A uv displacement through texture slot `slot`'s KHR_texture_transform (its linear part).
vec2 transformUvDelta(GpuMaterial gm, uint slot, vec2 du) {
  return transformUv(gm.uvRow0[slot], gm.uvRow1[slot], du) -
         transformUv(gm.uvRow0[slot], gm.uvRow1[slot], vec2(0.0));
}

// n bent by normal map `map` (texture slot `slot`, normal scale `scale`) at raw uv `uv`
// (object-side orientation, before the facing flip), or n when there is no map (map < 0) or
// the uv mapping is degenerate here. The base's normalTexture and the clear coat's
// clearcoatNormalTexture both go through it.
vec3 applyNormalMap(GpuMaterial gm, int map, uint slot, float scale, vec3 n, vec2 uv,
                    SurfaceFrame f) {
  if (map < 0) return n;
  // The frame follows the normal texture's own uv (KHR_texture_transform applied: a rotated
  // texture rotates its tangent frame with it).
  vec2 dux = transformUvDelta(gm, slot, f.du1), duy = transformUvDelta(gm, slot, f.du2);
  float det = dux.x * duy.y - dux.y * duy.x;
  if (abs(det) < 1e-20) return n;
  vec3 dpdu = (f.e1 * duy.y - f.e2 * dux.y) / det;
  vec3 dpdv = (f.e2 * dux.x - f.e1 * duy.x) / det;
  vec3 t = dpdu - n * dot(n, dpdu);
  if (dot(t, t) < 1e-30) return n;
  t = normalize(t);
  // B toward decreasing v: w = +1 when cross(N, T) and dp/dv point apart.
  float w = dot(cross(n, t), dpdv) < 0.0 ? 1.0 : -1.0;
  vec3 b = w * cross(n, t);
  vec3 tex = sampleSlot(gm, map, slot, uv).xyz * 2.0 - 1.0;
  vec3 nt = normalize(tex * vec3(scale, scale, 1.0));
  return normalize(nt.x * t + nt.y * b + nt.z * n);
}

// Pixel position (x right, y down, pixel centres at +0.5) of world point p under clip matrix m.
vec2 pixelOf(mat4 m, vec3 p) {
  vec4 clip = m * vec4(p, 1.0);
  return (clip.xy / clip.w * 0.5 + 0.5) * camera.resolution;
}

// The texel's images (gbuffer.coat's only meaningful where the material has a coat).
struct GbufferOut {
  vec4 position;
  vec4 normal;
  vec4 albedo;
  vec4 material;
  vec2 motion;
  vec4 coat;
};

// The G-buffer texel of surface point p (world) of material materialIndex with interpolated
// vertex normal vertexNormal (world, object-side orientation), raw uv, seen from its geometric
// front (frontSide) or back, and the tangent-frame displacements f. withCoat: compute the coat's
// normal (its normal map's texture read; the raster pass's variant without gbuffer.coat skips it).
GbufferOut encodeGbuffer(uint materialIndex, vec3 p, vec3 vertexNormal, vec2 uv, bool frontSide,
                         SurfaceFrame f, bool withCoat) {
  MaterialSample m = evalMaterial(materialIndex, uv);
  GpuMaterial gm = materials[materialIndex];
  vec3 n = applyNormalMap(gm, gm.normalTexture, kSlotNormal, gm.normalScale, vertexNormal, uv, f);
  vec3 nc = withCoat ? applyNormalMap(gm, gm.clearcoatNormalTexture, kSlotClearcoatNormal,
                                      gm.clearcoatNormalScale, vertexNormal, uv, f)
                     : vertexNormal;
  // Back side: the camera is inside a closed mesh (observation picks eta from it); the normal of
  // the back of a sheet is the negated normal (a bump in front is a dent behind).
  if (!frontSide) {
    n = -n;
    nc = -nc;
  }
  GbufferOut o;
  o.position = vec4(p, -(camera.view * vec4(p, 1.0)).z);
  o.normal = vec4(n, float(materialIndex));
  o.albedo = vec4(m.baseColor, frontSide ? 1.0 : 0.0);
  o.material = vec4(m.metallic, m.roughness, m.transmission, float(m.materialClass));
  // Both positions from the same point: a static camera gives exactly 0.
  o.motion = pixelOf(camera.viewProj, p) - pixelOf(camera.prevViewProj, p);
  o.coat = vec4(m.clearcoat, m.clearcoatRoughness, octEncode(nc));
  return o;
}

#endif  // CAUSTICS_COMMON_GBUFFER_ENCODE_GLSL
