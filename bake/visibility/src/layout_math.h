// Geometry for fitting light views: 2D hulls and minimal rectangles, bounding cones of directions,
// pyramids of directions and their clipping, Vulkan-convention projection matrices. All double.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace caustics::bake::detail {

// Convex hull, counter-clockwise, without collinear or duplicate points (Andrew's monotone chain
// after the Akl-Toussaint octagon filter, which drops most interior points in O(n)).
std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> points);
// The same into `hull`, reusing its capacity; `points` is reordered and filtered in place.
void convexHullInPlace(std::vector<glm::dvec2>& points, std::vector<glm::dvec2>& hull);

// The minimal-area rectangle enclosing points (rotating calipers over the hull: one of its sides
// is collinear with a hull edge, Freeman & Shapira 1975). Its axes are (cos a, sin a) and
// (-sin a, cos a) with a in [-pi/4, pi/4) (ties: the smaller |a|); x0..y1 are the exact min/max of
// the points along them. Fewer than 3 non-collinear points: a = 0, the axis-aligned box.
struct OrientedRect {
  double angle = 0.0;
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
};
OrientedRect minAreaRect(const std::vector<glm::dvec2>& points);
// The same without allocating once the buffers have grown: `points` is consumed (reordered and
// filtered), `hull` is scratch.
OrientedRect minAreaRectInPlace(std::vector<glm::dvec2>& points, std::vector<glm::dvec2>& hull);

// A cone of directions: every direction d covered has dot(d, axis) >= cos(halfAngle).
struct Cone {
  glm::dvec3 axis{0.0, 0.0, -1.0};
  double halfAngle = 0.0;
};
// A small bounding cone of unit directions: the best of the mean direction, `candidates`, and
// Badoiu-Clarkson iterations toward the minimal enclosing ball of the directions.
Cone boundingCone(const std::vector<glm::dvec3>& directions,
                  const std::vector<glm::dvec3>& candidates = {});

// A right-handed view frame looking along `forward`: right x up = -forward (view space looks down
// -z). The reference up is +y, or -z when forward is within ~8 degrees of +-y.
struct Frame {
  glm::dvec3 right{1.0, 0.0, 0.0}, up{0.0, 1.0, 0.0}, forward{0.0, 0.0, -1.0};
};
Frame frameLookingAlong(const glm::dvec3& forward);
// Rotates right/up about forward by `angle` so that tangent-plane coordinates follow the axes of
// an OrientedRect fitted in the unrolled frame.
Frame rollFrame(const Frame& f, double angle);

// A pyramid of directions with its apex at the origin: q with q.w > 0 and
// u0 <= q.u / q.w <= u1, v0 <= q.v / q.w <= v1 (bounded by 4 planes through the apex).
struct Pyramid {
  glm::dvec3 u{1.0, 0.0, 0.0}, v{0.0, 1.0, 0.0}, w{0.0, 0.0, 1.0};
  double u0 = -1.0, u1 = 1.0, v0 = -1.0, v1 = 1.0;
  bool contains(const glm::dvec3& q) const;
  glm::dvec3 centerDirection() const;
  double angularRadius() const;  // max angle between centerDirection() and a corner ray
};
// Sutherland-Hodgman against one plane through the origin: keeps dot(q, plane) >= 0; polygon in
// place (empty: no overlap).
void clipToHalfSpace(std::vector<glm::dvec3>& polygon, const glm::dvec3& plane,
                     std::vector<glm::dvec3>& scratch);
// Sutherland-Hodgman against the pyramid's 4 planes; polygon in place (empty: no overlap).
void clipToPyramid(std::vector<glm::dvec3>& polygon, const Pyramid& p,
                   std::vector<glm::dvec3>& scratch);

// A partition of all directions into pyramids: the 6 faces of a cube in the axes (e0, e1, e2), each
// split into n x n tiles of its face's gnomonic square; or a single pyramid (directions outside
// it belong to no region). Not thread-safe: clipTriangle uses member scratch buffers (one object
// per light and thread).
class DirectionRegions {
 public:
  static DirectionRegions cubeTiles(const glm::dvec3& e0, const glm::dvec3& e1,
                                    const glm::dvec3& e2, uint32_t n);
  static DirectionRegions single(const Pyramid& p);

  size_t size() const { return m_regions.size(); }
  const Pyramid& region(size_t r) const { return m_regions[r]; }
  // The region a direction falls in (ties on a boundary: the dominant axis with the lower index,
  // then the lower tile), -1 for the zero vector or outside a single pyramid.
  int classify(const glm::dvec3& q) const;
  // Calls emit(region, polygon) for every region the triangle (apex-relative) overlaps, with the
  // triangle clipped to that region.
  template <typename Emit>
  void clipTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                    Emit&& emit) const;

 private:
  std::vector<Pyramid> m_regions;
  Pyramid m_faces[6]{};
  glm::dvec3 m_axes[3]{};
  uint32_t m_tiles = 0;  // n, 0 for a single pyramid
  mutable std::vector<glm::dvec3> m_face, m_tile, m_scratch;
  void clipToFace(int face, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) const;
};

// Solid angle of the off-centre rectangle [x0,x1] x [y0,y1] on the plane at distance 1:
// inclusion-exclusion of F(x, y) = atan(x y / sqrt(1 + x^2 + y^2)), the solid angle of the
// rectangle from the foot point to (x, y).
double rectangleSolidAngle(double x0, double x1, double y0, double y1);

// World -> view for a frame placed at eye (view space: x right, y up, looking down -z).
glm::dmat4 viewMatrix(const glm::dvec3& eye, const Frame& f);
// Vulkan clip conventions (depth 0 at near, 1 at far; y up in NDC, not flipped), right-handed view
// space. The same matrices as glm::frustumRH_ZO(n*tx0, n*tx1, n*ty0, n*ty1, n, f) and
// glm::orthoRH_ZO(l, r, b, t, n, f); tx/ty are the tangents x/-z, y/-z of the frustum's sides.
glm::dmat4 perspectiveZO(double tx0, double tx1, double ty0, double ty1, double n, double f);
glm::dmat4 orthographicZO(double l, double r, double b, double t, double n, double f);

// ----------------------------------------------------------------------------------------------

template <typename Emit>
void DirectionRegions::clipTriangle(const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c,
                                    Emit&& emit) const {
  if (m_tiles == 0) {
    m_face.assign({a, b, c});
    clipToPyramid(m_face, m_regions[0], m_scratch);
    if (!m_face.empty()) emit(0, m_face);
    return;
  }
  const uint32_t n = m_tiles;
  for (int face = 0; face < 6; ++face) {
    clipToFace(face, a, b, c);
    if (m_face.empty()) continue;
    const size_t base = static_cast<size_t>(face) * n * n;
    if (n == 1) {
      emit(static_cast<int>(base), m_face);
      continue;
    }
    // Tiles are convex in the gnomonic plane, so the clipped polygon's (u, v) bounds bound the
    // tiles it can overlap.
    const Pyramid& f0 = m_regions[base];
    double uMin = 1.0, uMax = -1.0, vMin = 1.0, vMax = -1.0;
    for (const glm::dvec3& q : m_face) {
      const double w = glm::dot(q, f0.w);
      if (w <= 0.0) continue;
      const double u = glm::dot(q, f0.u) / w, v = glm::dot(q, f0.v) / w;
      uMin = std::min(uMin, u), uMax = std::max(uMax, u);
      vMin = std::min(vMin, v), vMax = std::max(vMax, v);
    }
    if (uMin > uMax) continue;
    auto tileOf = [n](double t) {
      const double x = std::floor((t + 1.0) * 0.5 * n);
      return static_cast<uint32_t>(std::clamp(x, 0.0, static_cast<double>(n - 1)));
    };
    for (uint32_t i = tileOf(uMin); i <= tileOf(uMax); ++i) {
      for (uint32_t j = tileOf(vMin); j <= tileOf(vMax); ++j) {
        const size_t r = base + static_cast<size_t>(i) * n + j;
        m_tile = m_face;
        clipToPyramid(m_tile, m_regions[r], m_scratch);
        if (!m_tile.empty()) emit(static_cast<int>(r), m_tile);
      }
    }
  }
}

}  // namespace caustics::bake::detail
