#include "layout_math.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace caustics::bake::detail {
namespace {

double cross2(const glm::dvec2& o, const glm::dvec2& a, const glm::dvec2& b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

// Drops the points strictly inside the polygon of the extreme points in 8 directions: they cannot
// be hull vertices (Akl & Toussaint 1978).
void aklToussaintFilter(std::vector<glm::dvec2>& points) {
  if (points.size() < 64) return;
  static constexpr double kDirs[8][2] = {{1, 0},  {1, 1},   {0, 1},  {-1, 1},
                                         {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  glm::dvec2 extreme[8];
  double best[8];
  for (int k = 0; k < 8; ++k)
    best[k] = -std::numeric_limits<double>::infinity();
  for (const glm::dvec2& p : points) {
    for (int k = 0; k < 8; ++k) {
      const double d = p.x * kDirs[k][0] + p.y * kDirs[k][1];
      if (d > best[k]) best[k] = d, extreme[k] = p;
    }
  }
  // Support points in increasing direction angle form a convex CCW polygon.
  std::vector<glm::dvec2> poly;
  for (const glm::dvec2& e : extreme) {
    if (poly.empty() || poly.back() != e) poly.push_back(e);
  }
  while (poly.size() > 1 && poly.back() == poly.front())
    poly.pop_back();
  if (poly.size() < 3) return;
  auto strictlyInside = [&](const glm::dvec2& p) {
    for (size_t i = 0; i < poly.size(); ++i) {
      if (cross2(poly[i], poly[(i + 1) % poly.size()], p) <= 0.0) return false;
    }
    return true;
  };
  std::erase_if(points, strictlyInside);
}

}  // namespace

std::vector<glm::dvec2> convexHull(std::vector<glm::dvec2> points) {
  std::vector<glm::dvec2> hull;
  convexHullInPlace(points, hull);
  return hull;
}

void convexHullInPlace(std::vector<glm::dvec2>& points, std::vector<glm::dvec2>& hull) {
  aklToussaintFilter(points);
  std::sort(points.begin(), points.end(), [](const glm::dvec2& a, const glm::dvec2& b) {
    return a.x < b.x || (a.x == b.x && a.y < b.y);
  });
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) {
    hull.assign(points.begin(), points.end());
    return;
  }
  hull.resize(2 * points.size());
  size_t k = 0;
  for (size_t i = 0; i < points.size(); ++i) {  // lower chain
    while (k >= 2 && cross2(hull[k - 2], hull[k - 1], points[i]) <= 0.0)
      --k;
    hull[k++] = points[i];
  }
  for (size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {  // upper chain
    while (k >= lower && cross2(hull[k - 2], hull[k - 1], points[i]) <= 0.0)
      --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
}

OrientedRect minAreaRect(const std::vector<glm::dvec2>& points) {
  std::vector<glm::dvec2> copy(points), hull;
  return minAreaRectInPlace(copy, hull);
}

OrientedRect minAreaRectInPlace(std::vector<glm::dvec2>& points, std::vector<glm::dvec2>& hull) {
  OrientedRect rect;
  convexHullInPlace(points, hull);
  auto extents = [&](double angle, const std::vector<glm::dvec2>& pts) {
    const glm::dvec2 ex(std::cos(angle), std::sin(angle)), ey(-ex.y, ex.x);
    OrientedRect r;
    r.angle = angle;
    r.x0 = r.y0 = std::numeric_limits<double>::infinity();
    r.x1 = r.y1 = -r.x0;
    for (const glm::dvec2& p : pts) {
      const double x = glm::dot(p, ex), y = glm::dot(p, ey);
      r.x0 = std::min(r.x0, x), r.x1 = std::max(r.x1, x);
      r.y0 = std::min(r.y0, y), r.y1 = std::max(r.y1, y);
    }
    return r;
  };
  if (hull.size() < 3) return hull.empty() ? rect : extents(0.0, hull);

  const size_t h = hull.size();
  auto next = [h](size_t i) { return i + 1 == h ? 0 : i + 1; };
  size_t right = 0, top = 0, left = 0;
  double bestArea = std::numeric_limits<double>::infinity();
  double bestAngle = 0.0;
  for (size_t i = 0; i < h; ++i) {
    const glm::dvec2 a = hull[i];
    const glm::dvec2 e = glm::normalize(hull[next(i)] - a);
    const glm::dvec2 n(-e.y, e.x);  // inward for a CCW hull
    auto along = [&](size_t j) { return glm::dot(hull[j], e); };
    auto height = [&](size_t j) { return glm::dot(hull[j] - a, n); };
    if (i == 0) {
      for (size_t j = 1; j < h; ++j) {
        if (along(j) > along(right)) right = j;
        if (height(j) > height(top)) top = j;
        if (along(j) < along(left)) left = j;
      }
    } else {
      // Support points only move forward as the edge direction turns (calipers); each pointer
      // takes at most h steps in total, capped here per edge against degenerate input.
      for (size_t s = 0; s < h && along(next(right)) >= along(right); ++s)
        right = next(right);
      for (size_t s = 0; s < h && height(next(top)) >= height(top); ++s)
        top = next(top);
      for (size_t s = 0; s < h && along(next(left)) <= along(left); ++s)
        left = next(left);
    }
    const double area = (along(right) - along(left)) * height(top);
    // Rectangles rotated by 90 degrees are the same rectangle: fold the angle into [-pi/4, pi/4).
    double angle = std::atan2(e.y, e.x);
    angle -= std::numbers::pi / 2.0 *
             std::floor((angle + std::numbers::pi / 4.0) / (std::numbers::pi / 2.0));
    const double tolerance = 1e-12 * area;
    if (area < bestArea - tolerance) {
      bestArea = area, bestAngle = angle;
    } else if (area <= bestArea + tolerance && std::abs(angle) < std::abs(bestAngle)) {
      bestAngle = angle;  // as small within rounding: prefer the least rolled frame
    }
  }
  return extents(bestAngle, hull);
}

Cone boundingCone(const std::vector<glm::dvec3>& directions,
                  const std::vector<glm::dvec3>& candidates) {
  Cone cone;
  if (directions.empty()) return cone;
  auto evaluate = [](const std::vector<glm::dvec3>& dirs, const glm::dvec3& axis,
                     size_t& farthest) {
    double minDot = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < dirs.size(); ++i) {
      const double d = glm::dot(axis, dirs[i]);
      if (d < minDot) minDot = d, farthest = i;
    }
    return minDot;
  };
  glm::dvec3 mean(0.0);
  for (const glm::dvec3& d : directions)
    mean += d;
  const glm::dvec3 axis0 = glm::length(mean) > 1e-9 * static_cast<double>(directions.size())
                               ? glm::normalize(mean)
                               : directions.front();
  size_t farthest = 0;
  double bestDot = evaluate(directions, axis0, farthest);
  glm::dvec3 best = axis0;

  // When every direction is within 80 degrees of the mean, only the vertices of their spherical
  // convex hull can be farthest from any axis whose cone is narrower than 90 degrees (such caps
  // are spherically convex). The gnomonic projection about the mean maps great circles to lines,
  // so those vertices are the planar hull's: refine on them, usually a few hundred directions.
  const std::vector<glm::dvec3>* set = &directions;
  std::vector<glm::dvec3> extreme;
  if (directions.size() > 256 && bestDot > std::cos(80.0 * std::numbers::pi / 180.0)) {
    const Frame f = frameLookingAlong(axis0);
    std::vector<glm::dvec2> plane;
    plane.reserve(directions.size());
    for (const glm::dvec3& d : directions) {
      const double w = glm::dot(d, f.forward);
      plane.emplace_back(glm::dot(d, f.right) / w, glm::dot(d, f.up) / w);
    }
    for (const glm::dvec2& g : convexHull(std::move(plane))) {
      extreme.push_back(glm::normalize(f.forward + g.x * f.right + g.y * f.up));
    }
    set = &extreme;
    bestDot = evaluate(*set, axis0, farthest);
  }
  for (const glm::dvec3& c : candidates) {
    size_t unused = 0;
    const glm::dvec3 axis = glm::normalize(c);
    const double d = evaluate(*set, axis, unused);
    if (d > bestDot) bestDot = d, best = axis;
  }
  // Badoiu & Clarkson (2003): c_{k+1} = c_k + (p_far - c_k) / (k + 1) converges to the centre of
  // the minimal enclosing ball of the unit directions, whose direction is a near-minimal cone axis.
  constexpr int kIterations = 24;
  glm::dvec3 centre = axis0;
  for (int k = 1; k <= kIterations; ++k) {
    centre += ((*set)[farthest] - centre) / (k + 1.0);
    const double len = glm::length(centre);
    if (len < 1e-12) break;
    const glm::dvec3 axis = centre / len;
    const double d = evaluate(*set, axis, farthest);
    if (d > bestDot) bestDot = d, best = axis;
  }
  cone.axis = best;
  cone.halfAngle = std::acos(std::clamp(bestDot, -1.0, 1.0));
  return cone;
}

Frame frameLookingAlong(const glm::dvec3& forward) {
  Frame f;
  f.forward = glm::normalize(forward);
  const glm::dvec3 reference =
      std::abs(f.forward.y) > 0.99 ? glm::dvec3(0.0, 0.0, -1.0) : glm::dvec3(0.0, 1.0, 0.0);
  f.right = glm::normalize(glm::cross(f.forward, reference));
  f.up = glm::cross(f.right, f.forward);
  return f;
}

Frame rollFrame(const Frame& f, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Frame r = f;
  r.right = c * f.right + s * f.up;
  r.up = -s * f.right + c * f.up;
  return r;
}

bool Pyramid::contains(const glm::dvec3& q) const {
  const double qw = glm::dot(q, w);
  if (!(qw > 0.0)) return false;
  const double qu = glm::dot(q, u), qv = glm::dot(q, v);
  return qu >= u0 * qw && qu <= u1 * qw && qv >= v0 * qw && qv <= v1 * qw;
}

glm::dvec3 Pyramid::centerDirection() const {
  return glm::normalize(w + 0.5 * (u0 + u1) * u + 0.5 * (v0 + v1) * v);
}

double Pyramid::angularRadius() const {
  const glm::dvec3 c = centerDirection();
  double minDot = 1.0;
  for (double cu : {u0, u1}) {
    for (double cv : {v0, v1}) {
      minDot = std::min(minDot, glm::dot(c, glm::normalize(w + cu * u + cv * v)));
    }
  }
  return std::acos(std::clamp(minDot, -1.0, 1.0));
}

void clipToHalfSpace(std::vector<glm::dvec3>& polygon, const glm::dvec3& plane,
                     std::vector<glm::dvec3>& scratch) {
  if (polygon.empty()) return;
  scratch.clear();
  for (size_t i = 0; i < polygon.size(); ++i) {
    const glm::dvec3& a = polygon[i];
    const glm::dvec3& b = polygon[(i + 1) % polygon.size()];
    const double da = glm::dot(a, plane), db = glm::dot(b, plane);
    if (da >= 0.0) scratch.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) scratch.push_back(a + (da / (da - db)) * (b - a));
  }
  polygon.swap(scratch);
}

void clipToPyramid(std::vector<glm::dvec3>& polygon, const Pyramid& p,
                   std::vector<glm::dvec3>& scratch) {
  // Inside is dot(q, plane) >= 0 for the 4 side planes through the apex.
  const glm::dvec3 planes[4] = {p.u - p.u0 * p.w, p.u1 * p.w - p.u, p.v - p.v0 * p.w,
                                p.v1 * p.w - p.v};
  for (const glm::dvec3& plane : planes)
    clipToHalfSpace(polygon, plane, scratch);
}

DirectionRegions DirectionRegions::cubeTiles(const glm::dvec3& e0, const glm::dvec3& e1,
                                             const glm::dvec3& e2, uint32_t n) {
  DirectionRegions r;
  r.m_axes[0] = e0, r.m_axes[1] = e1, r.m_axes[2] = e2;
  r.m_tiles = n;
  for (int face = 0; face < 6; ++face) {
    const int a = face / 2;
    Pyramid base;
    base.w = (face % 2 == 0 ? 1.0 : -1.0) * r.m_axes[a];
    base.u = r.m_axes[(a + 1) % 3];
    base.v = r.m_axes[(a + 2) % 3];
    r.m_faces[face] = base;
    for (uint32_t i = 0; i < n; ++i) {
      for (uint32_t j = 0; j < n; ++j) {
        Pyramid tile = base;
        tile.u0 = -1.0 + 2.0 * i / n, tile.u1 = -1.0 + 2.0 * (i + 1) / n;
        tile.v0 = -1.0 + 2.0 * j / n, tile.v1 = -1.0 + 2.0 * (j + 1) / n;
        r.m_regions.push_back(tile);
      }
    }
  }
  return r;
}

DirectionRegions DirectionRegions::single(const Pyramid& p) {
  DirectionRegions r;
  r.m_regions.push_back(p);
  return r;
}

int DirectionRegions::classify(const glm::dvec3& q) const {
  if (m_tiles == 0) return m_regions[0].contains(q) ? 0 : -1;
  const double c[3] = {glm::dot(q, m_axes[0]), glm::dot(q, m_axes[1]), glm::dot(q, m_axes[2])};
  int a = 0;
  if (std::abs(c[1]) > std::abs(c[a])) a = 1;
  if (std::abs(c[2]) > std::abs(c[a])) a = 2;
  if (c[a] == 0.0) return -1;
  const int face = 2 * a + (c[a] < 0.0 ? 1 : 0);
  const double w = std::abs(c[a]);
  const uint32_t n = m_tiles;
  auto tileOf = [n](double t) {
    const double x = std::floor((t + 1.0) * 0.5 * n);
    return static_cast<uint32_t>(std::clamp(x, 0.0, static_cast<double>(n - 1)));
  };
  const uint32_t i = tileOf(c[(a + 1) % 3] / w), j = tileOf(c[(a + 2) % 3] / w);
  return static_cast<int>(static_cast<uint32_t>(face) * n * n + i * n + j);
}

void DirectionRegions::clipToFace(int face, const glm::dvec3& a, const glm::dvec3& b,
                                  const glm::dvec3& c) const {
  m_face.assign({a, b, c});
  clipToPyramid(m_face, m_faces[face], m_scratch);
}

double rectangleSolidAngle(double x0, double x1, double y0, double y1) {
  auto f = [](double x, double y) { return std::atan(x * y / std::sqrt(1.0 + x * x + y * y)); };
  return f(x1, y1) - f(x0, y1) - f(x1, y0) + f(x0, y0);
}

glm::dmat4 viewMatrix(const glm::dvec3& eye, const Frame& f) {
  const glm::dvec3 back = -f.forward;
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c) {
    m[c][0] = f.right[c];
    m[c][1] = f.up[c];
    m[c][2] = back[c];
  }
  m[3][0] = -glm::dot(f.right, eye);
  m[3][1] = -glm::dot(f.up, eye);
  m[3][2] = -glm::dot(back, eye);
  return m;
}

glm::dmat4 perspectiveZO(double tx0, double tx1, double ty0, double ty1, double n, double f) {
  glm::dmat4 m(0.0);
  m[0][0] = 2.0 / (tx1 - tx0);
  m[2][0] = (tx1 + tx0) / (tx1 - tx0);
  m[1][1] = 2.0 / (ty1 - ty0);
  m[2][1] = (ty1 + ty0) / (ty1 - ty0);
  m[2][2] = f / (n - f);
  m[3][2] = f * n / (n - f);
  m[2][3] = -1.0;
  return m;
}

glm::dmat4 orthographicZO(double l, double r, double b, double t, double n, double f) {
  glm::dmat4 m(1.0);
  m[0][0] = 2.0 / (r - l);
  m[3][0] = -(r + l) / (r - l);
  m[1][1] = 2.0 / (t - b);
  m[3][1] = -(t + b) / (t - b);
  m[2][2] = -1.0 / (f - n);
  m[3][2] = -n / (f - n);
  return m;
}

}  // namespace caustics::bake::detail
