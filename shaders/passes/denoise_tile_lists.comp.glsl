#version 460
// Denoiser stage 2 (docs/runtime.md, "Denoising", "Tiles"): the tile lists of one a-trous
// iteration, from its input's tile activity (shared/denoise.h kDenoiseAtrousBindingTileLists).
// One invocation per tile t of the grid:
//   - an active input tile within 2 R S px (R the kernel's radius in taps, S the step): t goes
//     to list 0, denoise_pairs and denoise_weights run it (denoise_atrous reads W_p at every
//     tap of a tile it runs);
//   - one within R S px: list 1, denoise_atrous filters it;
//   - none within R S px but the output's tile flag set (what the image holds from an earlier
//     iteration or frame is stale): list 1 marked kDenoiseTileClear, denoise_atrous writes
//     zeros;
//   - otherwise nothing: the output tile already holds zeros (its flag is 0 only then,
//     denoise_tiles.glsl), and no workgroup is launched for it.
// Before, every stage launched a workgroup for all tiles and each tested the footprint itself:
// a mostly black layer paid for 32 400 workgroups a dispatch at 1080p. The lists' order is that
// of the atomics, which changes nothing: each listed tile writes only its own pixels.
// Host: set 0 = kDenoiseAtrousBinding* (input tiles, output tiles, tile lists); push
// DenoiseAtrousPush (stepSize, iteration: its arguments' words, zeroed by the host each frame);
// dispatch ceil(tile grid / 8), before the iteration's stages.
#extension GL_GOOGLE_include_directive : require

#include "shared/denoise.h"
#include "shared/optics.h"
#include "passes/denoise_common.glsl"
#include "passes/denoise_guide.glsl"
#include "passes/denoise_tap.glsl"

void main() {
  uvec2 grid = tileGrid(pc.size);
  ivec2 t = ivec2(gl_GlobalInvocationID.xy);
  uint args = kDenoiseTileArgsStride * pc.iteration;
  if (t == ivec2(0)) {  // the dispatches' y and z
    tileLists[args + 1u] = 1u;
    tileLists[args + 2u] = 1u;
    tileLists[args + kDenoiseTileArgsAtrous + 1u] = 1u;
    tileLists[args + kDenoiseTileArgsAtrous + 2u] = 1u;
  }
  if (any(greaterThanEqual(uvec2(t), grid))) return;
  uint reach = uint(kAtrousRadius) * pc.stepSize;
  bvec2 near = footprintActive(t, grid, 2u * reach, reach);
  uint index = tileIndex(t, grid);
  uint tiles = grid.x * grid.y;
  if (near.x) tileLists[kDenoiseTileListsHeader + atomicAdd(tileLists[args], 1u)] = index;
  if (near.y || outTiles[index] != 0u) {
    uint slot = atomicAdd(tileLists[args + kDenoiseTileArgsAtrous], 1u);
    tileLists[kDenoiseTileListsHeader + tiles + slot] = near.y ? index : index | kDenoiseTileClear;
  }
}
