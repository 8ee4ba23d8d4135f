// The denoiser's tile activity (shared/denoise.h, kDenoiseTile): one uint per 8x8 workgroup of
// an image, nonzero when a pixel of it has a colour or a variance. The includer declares the
// buffers `outTiles` (written) and, to test a footprint, `inTiles` (read), and dispatches one
// workgroup per tile (gl_NumWorkGroups = the tile grid).
#ifndef CAUSTICS_DENOISE_TILES_GLSL
#define CAUSTICS_DENOISE_TILES_GLSL

shared uint sTileActive;

uint tileIndex(ivec2 tile) {
  return uint(tile.y) * gl_NumWorkGroups.x + uint(tile.x);
}

// Every invocation of the workgroup calls it (uniform control flow): the tile's flag is the OR
// of `pixelActive` over its pixels.
void publishTileActivity(bool pixelActive) {
  if (gl_LocalInvocationIndex == 0u) sTileActive = 0u;
  barrier();
  if (pixelActive) atomicOr(sTileActive, 1u);
  barrier();
  if (gl_LocalInvocationIndex == 0u) outTiles[tileIndex(ivec2(gl_WorkGroupID.xy))] = sTileActive;
}

#ifdef DENOISE_TILES_INPUT
shared uint sFootprintActive;

// Whether any input tile within `reach` px of this workgroup's tile is active: the same answer
// for every invocation of the workgroup, which all call it once (uniform control flow). The
// (2r + 1)^2 flags are read side by side, one an invocation (64 cover r <= 3: every kernel and
// step up to the 8 px one; wider steps loop). Read one after another, each behind the early exit
// of the last, a skipped tile waited for up to 25 L2 round trips before it could exit, where the
// skipped tiles' dispatches are most of a sparse layer's a-trous time on the H100 (glass_sphere:
// 1.16 ms with the skip, 1.76 without; docs/bench/denoiser-2026-12-25-d measures the change).
bool footprintActive(uint reach) {
  int r = int((reach + kDenoiseTile - 1u) / kDenoiseTile);
  int side = 2 * r + 1;
  ivec2 t = ivec2(gl_WorkGroupID.xy), n = ivec2(gl_NumWorkGroups.xy);
  if (gl_LocalInvocationIndex == 0u) sFootprintActive = 0u;
  barrier();
  bool any = false;
  for (int k = int(gl_LocalInvocationIndex); k < side * side;
       k += int(gl_WorkGroupSize.x * gl_WorkGroupSize.y)) {
    ivec2 u = t + ivec2(k % side - r, k / side - r);
    if (all(greaterThanEqual(u, ivec2(0))) && all(lessThan(u, n)) && inTiles[tileIndex(u)] != 0u)
      any = true;
  }
  if (any) atomicOr(sFootprintActive, 1u);
  barrier();
  return sFootprintActive != 0u;
}
#endif

#endif
