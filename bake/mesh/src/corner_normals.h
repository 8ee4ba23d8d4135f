// Angle-weighted per-corner normals on a position-welded triangle mesh, smoothed up to creases.
// Internal to caustics_bake_mesh; the only code here that touches OpenMesh.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace caustics::bake::detail {

struct CornerNormals {
  std::vector<glm::vec3> normals;  // 3 per triangle, unit length
  // 3 per triangle: corners with equal ids lie on one vertex and one smoothing wedge (the faces
  // around the vertex between two crease or boundary edges), so they share their normal.
  std::vector<uint32_t> wedges;
  // Triangles the halfedge mesh refused (complex edges); their corners carry the face normal.
  uint32_t fallbackTriangles = 0;
};

// triangles: 3 vertex ids per triangle, no two equal and no zero-area triangle (degenerates were
// removed). positions: per vertex, preferably relative to the mesh's centre (precision).
// Corners of one vertex are averaged, weighted by their corner angle, across every edge whose
// faces' normals are closer than the crease angle (cosCrease = cos(creaseAngle)).
CornerNormals computeCornerNormals(std::span<const glm::dvec3> positions,
                                   std::span<const uint32_t> triangles, double cosCrease);

}  // namespace caustics::bake::detail
