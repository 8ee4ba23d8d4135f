// The raster G-buffer's fragment shader body (gbuffer.frag, gbuffer_coat.frag): the texel is
// common/gbuffer_encode.glsl's (the same as the ray-traced G-buffer's, passes/gbuffer.rgen.glsl),
// its tangent frame from the screen-space derivatives of position and uv.
// Host: set 0 = scene, push constants GbufferPush; colour attachments in res:: order: 6 in
// gbuffer_coat.frag (CAUSTICS_GBUFFER_COAT: scenes with a clear coat), 5 in gbuffer.frag (no coat
// image is written: runtime/passes GbufferPass).
#ifndef CAUSTICS_PASSES_GBUFFER_FRAG_BODY_GLSL
#define CAUSTICS_PASSES_GBUFFER_FRAG_BODY_GLSL

#include "shared/scene_types.h"
#include "shared/render_passes.h"
#include "common/scene.glsl"
#include "common/gbuffer_encode.glsl"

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
#ifdef CAUSTICS_GBUFFER_COAT
layout(location = 5) out vec4 outCoat;
const bool kWithCoat = true;
#else
const bool kWithCoat = false;
#endif

void main() {
  uint materialIndex = geometries[pc.geometry].material;
  // The derivatives first, in uniform control flow (before the discard).
  SurfaceFrame f;
  f.e1 = dFdxFine(inWorldPos);
  f.e2 = dFdyFine(inWorldPos);
  f.du1 = dFdxFine(inUv);
  f.du2 = dFdyFine(inUv);
  // Alpha (glTF 2.0 §3.9.4): a masked texel is not there; a blended one covers the pixel with
  // probability alpha (stochastic transparency, the same rule as the ray passes' any-hit test).
  uint h = pcgHash(uint(gl_FragCoord.x) + 65536u * uint(gl_FragCoord.y) + pcgHash(camera.frame));
  if (kAlphaTested && !alphaKeeps(materialIndex, inUv, uintToUnitFloat(pcgHash(h ^ pc.geometry))))
    discard;
  // The side of the surface the camera sees (glTF: a negative determinant swaps the winding).
  bool mirrored = determinant(mat3(instances[pc.instance].objectToWorld)) < 0.0;
  bool frontSide = gl_FrontFacing != mirrored;
  GbufferOut o =
      encodeGbuffer(materialIndex, inWorldPos, normalize(inNormal), inUv, frontSide, f, kWithCoat);
  outPosition = o.position;
  outNormal = o.normal;
  outAlbedo = o.albedo;
  outMaterial = o.material;
  outMotion = o.motion;
#ifdef CAUSTICS_GBUFFER_COAT
  outCoat = o.coat;
#endif
}

#endif  // CAUSTICS_PASSES_GBUFFER_FRAG_BODY_GLSL
