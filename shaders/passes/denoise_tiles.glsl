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
// Whether any input tile within `reach` px of this workgroup's tile is active: the same answer
// for every invocation of the workgroup.
bool footprintActive(uint reach) {
  int r = int((reach + kDenoiseTile - 1u) / kDenoiseTile);
  ivec2 t = ivec2(gl_WorkGroupID.xy), n = ivec2(gl_NumWorkGroups.xy);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      ivec2 u = t + ivec2(dx, dy);
      if (all(greaterThanEqual(u, ivec2(0))) && all(lessThan(u, n)) && inTiles[tileIndex(u)] != 0u)
        return true;
    }
  }
  return false;
}
#endif

#endif
