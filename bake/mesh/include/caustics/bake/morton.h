// Spatially coherent triangle order for BVH builders (lavapipe's CPU builder and the GPU's both
// build faster, better trees from coherent input): triangles sorted along a Morton (Z-order)
// curve, vertices renumbered in first-use order.
#pragma once

#include <cstdint>

#include "caustics/bake/scene.h"

namespace caustics::bake {

// Interleaves the low 21 bits of x, y, z into a 63-bit Morton code: bit 3i is x's bit i, 3i + 1
// y's, 3i + 2 z's.
uint64_t mortonEncode63(uint32_t x, uint32_t y, uint32_t z);

// For each geometry: sorts the triangles by the 63-bit Morton code of their centroid, quantized
// in the cube spanned by the largest extent of the centroids' bounds (a cube, so elongated meshes
// keep square cells). Ties keep their input order, so the result is deterministic. Each
// triangle's corner order (its winding) is kept. Vertices are then renumbered in first-use order;
// vertices no triangle uses move to the end in their input order (none are dropped).
// Throws BakeError naming the mesh and geometry for an index out of range, an index count that is
// not a multiple of 3, attribute arrays of the wrong length, or a non-finite position.
void mortonSortTriangles(Scene& scene);

}  // namespace caustics::bake
