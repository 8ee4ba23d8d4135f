// Choosing an area light's emitter triangle (docs/runtime.md, "Area lights"): the first of
// emitters[first..last] whose cumulative share exceeds u, by binary search over GpuEmitter::cdf
// (the scene's emitted power: shading) or GpuEmitter::lightCdf (one light's textured area:
// caustic rays). Include where `emitters[]` (GpuEmitter) is declared: common/scene.glsl's
// SceneEmitters or passes/caustic_scene.glsl's Emitters.
#ifndef CAUSTICS_COMMON_EMITTERS_GLSL
#define CAUSTICS_COMMON_EMITTERS_GLSL

uint findEmitter(uint first, uint last, float u, bool byLight) {
  uint lo = first, hi = last;
  while (lo < hi) {
    uint mid = (lo + hi) / 2u;
    if ((byLight ? emitters[mid].lightCdf : emitters[mid].cdf) > u)
      hi = mid;
    else
      lo = mid + 1u;
  }
  return lo;
}

#endif  // CAUSTICS_COMMON_EMITTERS_GLSL
