// The denoiser's tile activity (shared/denoise.h, kDenoiseTile): one uint per 8x8 tile of an
// image, nonzero when a pixel of it has a colour or a variance, 0 only where every pixel is 0
// (denoise_tile_lists relies on it: a tile it does not list keeps its zeros). The includer
// declares the buffer `outTiles` (written) and, for footprintActive, `inTiles` (read).
#ifndef CAUSTICS_DENOISE_TILES_GLSL
#define CAUSTICS_DENOISE_TILES_GLSL

shared uint sTileActive;

// The tile grid of an image of `size` px.
uvec2 tileGrid(uvec2 size) {
  return (size + kDenoiseTile - 1u) / kDenoiseTile;
}

uint tileIndex(ivec2 tile, uvec2 grid) {
  return uint(tile.y) * grid.x + uint(tile.x);
}

// Every invocation of the workgroup (one tile, `index`) calls it (uniform control flow): the
// tile's flag is the OR of `pixelActive` over its pixels.
void publishTileActivity(bool pixelActive, uint index) {
  if (gl_LocalInvocationIndex == 0u) sTileActive = 0u;
  barrier();
  if (pixelActive) atomicOr(sTileActive, 1u);
  barrier();
  if (gl_LocalInvocationIndex == 0u) outTiles[index] = sTileActive;
}

#ifdef DENOISE_TILES_INPUT
// Whether an input tile within `reach` px of `tile` is active, and (second) one within `near` px
// (near <= reach): one invocation's answer for one tile (denoise_tile_lists).
bvec2 footprintActive(ivec2 tile, uvec2 grid, uint reach, uint near) {
  int r = int((reach + kDenoiseTile - 1u) / kDenoiseTile);
  int rn = int((near + kDenoiseTile - 1u) / kDenoiseTile);
  bvec2 found = bvec2(false);
  for (int dy = -r; dy <= r; ++dy) {
    for (int dx = -r; dx <= r; ++dx) {
      ivec2 u = tile + ivec2(dx, dy);
      if (any(lessThan(u, ivec2(0))) || any(greaterThanEqual(u, ivec2(grid))) ||
          inTiles[tileIndex(u, grid)] == 0u)
        continue;
      found.x = true;
      if (max(abs(dx), abs(dy)) <= rn) found.y = true;
    }
  }
  return found;
}
#endif

#endif
