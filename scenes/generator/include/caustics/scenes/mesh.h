// Triangle meshes for the generated scenes: an indexed triangle list with normals and TEXCOORD_0,
// and the primitive shapes the scenes are built from. All shapes are computed in double precision
// and rounded to float once, so every run (and every build of the generator) writes the same bytes.
//
// Orientation: glTF front faces are counter-clockwise seen from outside; every builder emits
// triangles whose geometric normal agrees with the vertex normals. Shapes documented as "closed"
// have every edge shared by exactly two triangles once vertices are welded by position (seam and
// crease vertices are duplicated with bit-identical positions).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace caustics::scenes {

struct MeshData {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;  // unit length, one per position
  std::vector<glm::vec2> uvs;      // one per position
  std::vector<uint32_t> indices;   // triangle list

  size_t vertexCount() const { return positions.size(); }
  size_t triangleCount() const { return indices.size() / 3; }

  // `normal` is normalized here; a zero normal is a generator bug and throws std::logic_error.
  uint32_t addVertex(const glm::dvec3& position, const glm::dvec3& normal, const glm::dvec2& uv);
  void addTriangle(uint32_t a, uint32_t b, uint32_t c);
  // Appends `other` transformed by `transform` (normals by its inverse transpose; winding flipped
  // when the transform mirrors, so front faces stay front faces).
  void append(const MeshData& other, const glm::dmat4& transform = glm::dmat4(1.0));
  // Adds triangle (a, b, c), or (a, c, b) if its geometric normal points away from `outward`.
  // Lets builders state the intended facing instead of deriving each winding by hand.
  void addTriangleFacing(uint32_t a, uint32_t b, uint32_t c, const glm::dvec3& outward);
};

// a + (b - a) * i / n, returning a and b exactly at i == 0 and i == n, so grid boundaries built
// by different pieces of code land on bit-identical coordinates.
double lerpIndex(double a, double b, int i, int n);

// One vertex of a lathe profile in the (r, y) half-plane, r >= 0. A point with r == 0 is on the
// axis (a pole). `crease` splits the normal there (a hard edge); `normal`, when given, overrides
// the computed one (an analytic normal, e.g. for a sphere).
struct ProfilePoint {
  double r = 0.0;
  double y = 0.0;
  bool crease = false;
  std::optional<glm::dvec2> normal;  // (n_r, n_y)
};

// Solid of revolution about +Y. The profile is walked with the solid on its left in the (r, y)
// plane (r to the right, y up), so its outward normal is the walk direction turned clockwise.
// closedLoop: the last point connects back to the first (a torus-like solid, e.g. a tube);
// otherwise both end points must lie on the axis (r == 0) and become proper poles (triangle fans).
// Either way the result is closed. u = angle / 2pi, v = arc length / total length.
MeshData makeLathe(std::span<const ProfilePoint> profile, int segments, bool closedLoop);

// Sphere centred at the origin: `segments` around Y (>= 3), `rings` from pole to pole (>= 2).
// Closed, with single-position poles and analytic normals.
MeshData makeUvSphere(double radius, int segments, int rings);

// Axis-aligned box centred at the origin, 4 vertices per face (flat normals). Closed.
MeshData makeBox(const glm::dvec3& halfExtents);

// The same box seen from inside (normals and winding inward): the walls of a closed room.
MeshData makeInvertedBox(const glm::dvec3& halfExtents);

// Thick tube (a ring standing on y = 0): radii innerRadius < outerRadius, y in [0, height].
// Closed: outer wall, inner wall (facing the axis), top and bottom annuli, hard edges between.
MeshData makeTube(double innerRadius, double outerRadius, double height, int segments);

// Flat parallelogram grid: origin + s * edgeU + t * edgeV for s, t in [0, 1], facing
// normalize(cross(edgeU, edgeV)); uv = (s, t) * uvScale. Open (a single-sided surface).
MeshData makeGrid(const glm::dvec3& origin, const glm::dvec3& edgeU, const glm::dvec3& edgeV,
                  int divisionsU, int divisionsV, const glm::dvec2& uvScale = glm::dvec2(1.0));

// Flat disc of `radius` around the origin in the plane z = 0, facing -z (a glTF node's forward:
// lookRotation turns it onto a direction), a fan of `segments` triangles. Open.
MeshData makeDisc(double radius, int segments);

}  // namespace caustics::scenes
