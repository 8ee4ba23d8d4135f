// Spatial (Morton / Z-order) ordering of primitives.
//
// Why: lavapipe's BVH builder splits primitives in input order without sorting them spatially, so
// a mesh in arbitrary order gives a BVH whose nodes overlap heavily and traversal crawls. GPU
// drivers sort internally; feeding Morton order costs them nothing. Reordering triangles changes
// gl_PrimitiveID, so per-primitive data must be permuted alike (the returned permutation).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace caustics::rt {

// 30-bit Morton code of a point in the unit cube (10 bits per axis; coordinates clamped to [0,1]).
uint32_t mortonCode(const glm::vec3& unitPoint);

// The order of `points` along the Z-order curve of their bounding box: result[k] is the index of
// the k-th point. Stable (equal codes keep their input order). NaN coordinates sort as 0.
std::vector<uint32_t> mortonOrder(std::span<const glm::vec3> points);

// Reorders the triangles of an indexed list (3 indices each) by the Morton order of their
// centroids, in place. Returns the permutation: new triangle k was old triangle result[k].
// Throws std::invalid_argument naming the problem for a count that is not a multiple of 3 or an
// index outside `positions`.
std::vector<uint32_t> mortonSortTriangles(std::span<const glm::vec3> positions,
                                          std::span<uint32_t> indices);

}  // namespace caustics::rt
