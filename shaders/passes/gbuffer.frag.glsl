#version 460
// G-buffer fragment shader: world position + linear view depth, world normal (normal-mapped,
// facing the side the camera sees) + material index, base colour + front-side flag, (metallic,
// roughness, transmission, class), motion (current minus previous pixel position of this world
// point, camera.prevViewProj; exactly 0 when it equals viewProj).
// Host: set 0 = scene, push constants GbufferPush; 5 colour attachments in res:: order.
//
// Normal maps (glTF 2.0 §3.9.3, normalTexture): n_t = normalize((2 tex - 1) * (scale, scale, 1))
// in the tangent frame (T, B, N). The package has no vertex tangents, so the frame is built per
// pixel from screen-space derivatives (Schüler, "Normal Mapping without Precomputed Tangents",
// ShaderX5, 2006): on a triangle, position is an affine function of uv, so dp = J duv with J =
// (dp/du, dp/dv) solved exactly from dFdx/dFdy of p and uv. T = dp/du made orthogonal to the
// interpolated N; B = w cross(N, T), w = ±1 the uv handedness, so that B points toward decreasing v
// (image "up": glTF's +Y, uv origin at the top left), as MikkTSpace's bitangent sign would. What
// differs from MikkTSpace (which glTF expects): its tangents are averaged per vertex over the
// triangles that share it and interpolated (smooth over a curved mesh), ours are per triangle (they
// jump at edges where the uv mapping shears), and its bitangent is not re-orthogonalized; on
// planar, uniformly mapped surfaces the two frames are identical. Degenerate uv (no or constant
// texcoords) skip the map.
#extension GL_GOOGLE_include_directive : require

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#include "common/scene.glsl"

layout(push_constant, scalar) uniform Push {
  GbufferPush pc;
};

// constant_id 0: the pipeline draws alpha-tested (MASK / BLEND) geometries. The opaque pipeline
// has no discard, so the driver keeps its early depth test.
layout(constant_id = 0) const bool kAlphaTested = false;

layout(location = 0) in vec3 inWorldPos;
layout(location = 1) in vec3 inNormal;
layout(location = 2) in vec2 inUv;

layout(location = 0) out vec4 outPosition;
layout(location = 1) out vec4 outNormal;
layout(location = 2) out vec4 outAlbedo;
layout(location = 3) out vec4 outMaterial;
layout(location = 4) out vec2 outMotion;

// Pixel position (x right, y down, pixel centres at +0.5) of world point p under clip matrix m.
vec2 pixelOf(mat4 m, vec3 p) {
  vec4 clip = m * vec4(p, 1.0);
  return (clip.xy / clip.w * 0.5 + 0.5) * camera.resolution;
}

// The normal-mapped shading normal at this fragment (object-side orientation, before the facing
// flip), or n when the material has no normal map or the uv mapping is degenerate here.
vec3 applyNormalMap(GpuMaterial gm, vec3 n) {
  if (gm.normalTexture < 0) return n;
  // The frame follows the normal texture's own uv (KHR_texture_transform applied: a rotated
  // texture rotates its tangent frame with it).
  vec2 uv = transformUv(gm.uvRow0[kSlotNormal], gm.uvRow1[kSlotNormal], inUv);
  vec3 dpx = dFdxFine(inWorldPos), dpy = dFdyFine(inWorldPos);
  vec2 dux = dFdxFine(uv), duy = dFdyFine(uv);
  float det = dux.x * duy.y - dux.y * duy.x;
  if (abs(det) < 1e-20) return n;
  vec3 dpdu = (dpx * duy.y - dpy * dux.y) / det;
  vec3 dpdv = (dpy * dux.x - dpx * duy.x) / det;
  vec3 t = dpdu - n * dot(n, dpdu);
  if (dot(t, t) < 1e-30) return n;
  t = normalize(t);
  // B toward decreasing v: w = +1 when cross(N, T) and dp/dv point apart.
  float w = dot(cross(n, t), dpdv) < 0.0 ? 1.0 : -1.0;
  vec3 b = w * cross(n, t);
  vec3 tex = sampleTexture(gm.normalTexture, uv).xyz * 2.0 - 1.0;
  vec3 nt = normalize(tex * vec3(gm.normalScale, gm.normalScale, 1.0));
  return normalize(nt.x * t + nt.y * b + nt.z * n);
}

void main() {
  uint materialIndex = geometries[pc.geometry].material;
  // Alpha (glTF 2.0 §3.9.4): a masked texel is not there; a blended one covers the pixel with
  // probability alpha (stochastic transparency, the same rule as the ray passes' any-hit test).
  uint h = pcgHash(uint(gl_FragCoord.x) + 65536u * uint(gl_FragCoord.y) + pcgHash(camera.frame));
  if (kAlphaTested && !alphaKeeps(materialIndex, inUv, uintToUnitFloat(pcgHash(h ^ pc.geometry))))
    discard;
  MaterialSample m = evalMaterial(materialIndex, inUv);
  vec3 n = applyNormalMap(materials[materialIndex], normalize(inNormal));
  // The side of the surface the camera sees (glTF: a negative determinant swaps the winding). Back
  // side: the camera is inside a closed mesh (observation picks eta from it); the normal of the
  // back of a sheet is the negated normal (a bump in front is a dent behind).
  bool mirrored = determinant(mat3(instances[pc.instance].objectToWorld)) < 0.0;
  bool frontSide = gl_FrontFacing != mirrored;
  if (!frontSide) n = -n;
  float viewDepth = -(camera.view * vec4(inWorldPos, 1.0)).z;
  outPosition = vec4(inWorldPos, viewDepth);
  outNormal = vec4(n, float(materialIndex));
  outAlbedo = vec4(m.baseColor, frontSide ? 1.0 : 0.0);
  outMaterial = vec4(m.metallic, m.roughness, m.transmission, float(m.materialClass));
  // Both positions from the same interpolated point (not gl_FragCoord): a static camera gives 0.
  outMotion = pixelOf(camera.viewProj, inWorldPos) - pixelOf(camera.prevViewProj, inWorldPos);
}
