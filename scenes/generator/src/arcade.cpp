#include "caustics/scenes/arcade.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace caustics::scenes {

namespace {

// The band's face profile in the xy plane, triangles counter-clockwise seen from +z. Points are
// shared by exact coordinates, so neighbouring bays meet on common vertices.
struct Face2D {
  std::vector<glm::dvec2> points;
  std::map<std::pair<double, double>, uint32_t> lookup;
  std::vector<std::array<uint32_t, 3>> triangles;

  uint32_t point(const glm::dvec2& p) {
    const auto [it, inserted] =
        lookup.try_emplace({p.x, p.y}, static_cast<uint32_t>(points.size()));
    if (inserted) points.push_back(p);
    return it->second;
  }

  // A triangle meant to be counter-clockwise; a clockwise or flat one means the strip folded.
  void triangle(const glm::dvec2& a, const glm::dvec2& b, const glm::dvec2& c) {
    const glm::dvec2 e1 = b - a;
    const glm::dvec2 e2 = c - a;
    const double cross = e1.x * e2.y - e1.y * e2.x;
    if (!(cross > 0.0)) {
      throw std::logic_error("makeArcadeBand: folded or degenerate profile triangle at (" +
                             std::to_string(a.x) + ", " + std::to_string(a.y) + ")");
    }
    triangles.push_back({point(a), point(b), point(c)});
  }
};

void validate(const ArcadeBandParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("arcade band: " + what); };
  if (p.columnX.size() < 2) fail("needs at least 2 columns");
  if (p.arcSegments < 8 || p.arcSegments % 4 != 0) {
    fail("arcSegments " + std::to_string(p.arcSegments) + " is not a multiple of 4 >= 8");
  }
  if (!(p.xBegin < p.columnX.front() && p.columnX.back() < p.xEnd)) {
    fail("columns must lie strictly inside [xBegin, xEnd]");
  }
  if (!(p.depth > 0.0)) fail("depth <= 0");
  const double height = p.topY - p.springY;
  if (!(p.archRadius > 0.0 && p.archRadius < height)) fail("need 0 < archRadius < band height");
  for (size_t i = 0; i + 1 < p.columnX.size(); ++i) {
    const double halfBay = 0.5 * (p.columnX[i + 1] - p.columnX[i]);
    if (!(p.archRadius < halfBay)) {
      fail("arch radius " + std::to_string(p.archRadius) + " does not fit bay " +
           std::to_string(i) + " (half width " + std::to_string(halfBay) + ")");
    }
  }
}

}  // namespace

MeshData makeArcadeBand(const ArcadeBandParams& p) {
  validate(p);
  const int n = p.arcSegments;
  const int m = n / 4;
  const double r = p.archRadius;
  const double ys = p.springY;
  const double yt = p.topY;
  const double zFront = p.zCenter - 0.5 * p.depth;
  const double zBack = p.zCenter + 0.5 * p.depth;
  auto sideY = [&](int q) { return lerpIndex(ys, yt, q, m); };

  Face2D face;
  std::set<double> topX{p.xBegin, p.xEnd};
  std::vector<std::pair<double, double>> bottom;  // underside segments [x0, x1] at y = ys
  std::vector<std::vector<glm::dvec2>> arcs;      // per bay, k = 0..n from the right springer

  // Left end piece: a fan from its bottom-left corner to the first bay's left side points.
  {
    const double x0 = p.columnX.front();
    const glm::dvec2 lb(p.xBegin, ys);
    for (int q = 0; q < m; ++q)
      face.triangle(lb, {x0, sideY(q)}, {x0, sideY(q + 1)});
    face.triangle(lb, {x0, yt}, {p.xBegin, yt});
    bottom.emplace_back(p.xBegin, x0);
  }

  for (size_t bay = 0; bay + 1 < p.columnX.size(); ++bay) {
    const double xl = p.columnX[bay];
    const double xr = p.columnX[bay + 1];
    const double xc = 0.5 * (xl + xr);
    std::vector<glm::dvec2> arc(static_cast<size_t>(n) + 1);
    std::vector<glm::dvec2> outline(static_cast<size_t>(n) + 1);
    for (int k = 0; k <= n; ++k) {
      const double theta = std::numbers::pi * static_cast<double>(k) / n;
      if (k == 0) {
        arc[k] = {xc + r, ys};
      } else if (k == n) {
        arc[k] = {xc - r, ys};
      } else if (2 * k == n) {
        arc[k] = {xc, ys + r};
      } else {
        arc[k] = {xc + r * std::cos(theta), ys + r * std::sin(theta)};
      }
      if (k <= m) {
        outline[k] = {xr, sideY(k)};
      } else if (k < 3 * m) {
        outline[k] = {lerpIndex(xr, xl, k - m, 2 * m), yt};
      } else {
        outline[k] = {xl, sideY(n - k)};
      }
      if (k >= m && k <= 3 * m) topX.insert(outline[k].x);
    }
    for (int k = 0; k < n; ++k) {
      face.triangle(arc[k], outline[k], outline[k + 1]);
      face.triangle(arc[k], outline[k + 1], arc[k + 1]);
    }
    bottom.emplace_back(xl, arc[n].x);
    bottom.emplace_back(arc[0].x, xr);
    arcs.push_back(std::move(arc));
  }

  // Right end piece: a fan from its bottom-right corner.
  {
    const double x1 = p.columnX.back();
    const glm::dvec2 rb(p.xEnd, ys);
    for (int q = 0; q < m; ++q)
      face.triangle(rb, {x1, sideY(q + 1)}, {x1, sideY(q)});
    face.triangle(rb, {p.xEnd, yt}, {x1, yt});
    bottom.emplace_back(x1, p.xEnd);
  }

  MeshData mesh;
  constexpr double kUv = 0.5;  // texture coordinates in half-metres
  // Back face (+z) keeps the profile's winding; the front face (-z) mirrors it.
  for (const bool back : {true, false}) {
    const double z = back ? zBack : zFront;
    const glm::dvec3 normal(0.0, 0.0, back ? 1.0 : -1.0);
    const uint32_t base = static_cast<uint32_t>(mesh.vertexCount());
    for (const glm::dvec2& q : face.points) {
      mesh.addVertex({q.x, q.y, z}, normal, glm::dvec2(back ? -q.x : q.x, q.y) * kUv);
    }
    for (const auto& t : face.triangles) {
      if (back) {
        mesh.addTriangle(base + t[0], base + t[1], base + t[2]);
      } else {
        mesh.addTriangle(base + t[0], base + t[2], base + t[1]);
      }
    }
  }

  // Intrados: the arch's curved underside, facing the opening's centre.
  for (const std::vector<glm::dvec2>& arc : arcs) {
    const glm::dvec2 centre = 0.5 * (arc.front() + arc.back());
    std::vector<uint32_t> front;
    std::vector<uint32_t> backRow;
    double arcLength = 0.0;
    for (int k = 0; k <= n; ++k) {
      if (k > 0) arcLength += glm::length(arc[k] - arc[k - 1]);
      const glm::dvec2 d = glm::normalize(arc[k] - centre);
      const glm::dvec3 normal(-d.x, -d.y, 0.0);
      front.push_back(mesh.addVertex({arc[k].x, arc[k].y, zFront}, normal, {arcLength * kUv, 0.0}));
      backRow.push_back(
          mesh.addVertex({arc[k].x, arc[k].y, zBack}, normal, {arcLength * kUv, p.depth * kUv}));
    }
    for (int k = 0; k < n; ++k) {
      mesh.addTriangle(front[k], backRow[k], backRow[k + 1]);
      mesh.addTriangle(front[k], backRow[k + 1], front[k + 1]);
    }
  }

  // Flat strips: the underside between openings (-y), the top (+y), one quad per x interval.
  auto strip = [&](double x0, double x1, double y, const glm::dvec3& normal) {
    const uint32_t a = mesh.addVertex({x0, y, zFront}, normal, glm::dvec2(x0, zFront) * kUv);
    const uint32_t b = mesh.addVertex({x1, y, zFront}, normal, glm::dvec2(x1, zFront) * kUv);
    const uint32_t c = mesh.addVertex({x1, y, zBack}, normal, glm::dvec2(x1, zBack) * kUv);
    const uint32_t d = mesh.addVertex({x0, y, zBack}, normal, glm::dvec2(x0, zBack) * kUv);
    mesh.addTriangleFacing(a, b, c, normal);
    mesh.addTriangleFacing(a, c, d, normal);
  };
  std::sort(bottom.begin(), bottom.end());
  for (const auto& [x0, x1] : bottom)
    strip(x0, x1, ys, {0.0, -1.0, 0.0});
  double previous = *topX.begin();
  for (auto it = std::next(topX.begin()); it != topX.end(); ++it) {
    strip(previous, *it, yt, {0.0, 1.0, 0.0});
    previous = *it;
  }

  // End faces.
  for (const bool right : {false, true}) {
    const double x = right ? p.xEnd : p.xBegin;
    const glm::dvec3 normal(right ? 1.0 : -1.0, 0.0, 0.0);
    const uint32_t a = mesh.addVertex({x, ys, zFront}, normal, glm::dvec2(zFront, ys) * kUv);
    const uint32_t b = mesh.addVertex({x, ys, zBack}, normal, glm::dvec2(zBack, ys) * kUv);
    const uint32_t c = mesh.addVertex({x, yt, zBack}, normal, glm::dvec2(zBack, yt) * kUv);
    const uint32_t d = mesh.addVertex({x, yt, zFront}, normal, glm::dvec2(zFront, yt) * kUv);
    mesh.addTriangleFacing(a, b, c, normal);
    mesh.addTriangleFacing(a, c, d, normal);
  }
  return mesh;
}

}  // namespace caustics::scenes
