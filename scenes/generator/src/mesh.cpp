#include "caustics/scenes/mesh.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace caustics::scenes {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// (cos, sin) of 2*pi*j/segments; index 0 and `segments` give exactly (1, 0) so that seam vertices
// are bit-identical to the first column.
glm::dvec2 unitCircle(int j, int segments) {
  const int wrapped = j % segments;
  if (wrapped == 0) return {1.0, 0.0};
  const double phi = kTwoPi * static_cast<double>(wrapped) / static_cast<double>(segments);
  return {std::cos(phi), std::sin(phi)};
}

// Outward normal of the profile edge a -> b (the solid lies on the walk's left).
glm::dvec2 edgeNormal(const ProfilePoint& a, const ProfilePoint& b) {
  const glm::dvec2 d(b.r - a.r, b.y - a.y);
  const double len = glm::length(d);
  if (!(len > 0.0)) {
    throw std::logic_error("makeLathe: zero-length profile edge at (" + std::to_string(a.r) + ", " +
                           std::to_string(a.y) + ")");
  }
  return glm::dvec2(d.y, -d.x) / len;
}

}  // namespace

uint32_t MeshData::addVertex(const glm::dvec3& position, const glm::dvec3& normal,
                             const glm::dvec2& uv) {
  const double len = glm::length(normal);
  if (!(len > 0.0) || !std::isfinite(len)) {
    throw std::logic_error("MeshData::addVertex: zero or non-finite normal");
  }
  positions.emplace_back(position);
  normals.emplace_back(normal / len);
  uvs.emplace_back(uv);
  return static_cast<uint32_t>(positions.size() - 1);
}

void MeshData::addTriangle(uint32_t a, uint32_t b, uint32_t c) {
  indices.push_back(a);
  indices.push_back(b);
  indices.push_back(c);
}

void MeshData::addTriangleFacing(uint32_t a, uint32_t b, uint32_t c, const glm::dvec3& outward) {
  const glm::dvec3 pa(positions[a]);
  const glm::dvec3 n = glm::cross(glm::dvec3(positions[b]) - pa, glm::dvec3(positions[c]) - pa);
  if (glm::dot(n, outward) < 0.0) {
    addTriangle(a, c, b);
  } else {
    addTriangle(a, b, c);
  }
}

double lerpIndex(double a, double b, int i, int n) {
  if (i <= 0) return a;
  if (i >= n) return b;
  return a + (b - a) * (static_cast<double>(i) / static_cast<double>(n));
}

void MeshData::append(const MeshData& other, const glm::dmat4& transform) {
  const glm::dmat3 linear(transform);
  const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(linear));
  const bool mirrored = glm::determinant(linear) < 0.0;
  const uint32_t base = static_cast<uint32_t>(positions.size());
  for (size_t i = 0; i < other.positions.size(); ++i) {
    const glm::dvec3 p = glm::dvec3(transform * glm::dvec4(glm::dvec3(other.positions[i]), 1.0));
    addVertex(p, normalMatrix * glm::dvec3(other.normals[i]), glm::dvec2(other.uvs[i]));
  }
  for (size_t t = 0; t + 2 < other.indices.size(); t += 3) {
    const uint32_t a = base + other.indices[t];
    const uint32_t b = base + other.indices[t + 1];
    const uint32_t c = base + other.indices[t + 2];
    if (mirrored) {
      addTriangle(a, c, b);
    } else {
      addTriangle(a, b, c);
    }
  }
}

MeshData makeLathe(std::span<const ProfilePoint> profile, int segments, bool closedLoop) {
  const size_t n = profile.size();
  if (segments < 3) throw std::logic_error("makeLathe: segments < 3");
  if (n < (closedLoop ? 3u : 2u)) throw std::logic_error("makeLathe: profile too short");
  for (const ProfilePoint& p : profile) {
    if (p.r < 0.0) throw std::logic_error("makeLathe: profile point with r < 0");
  }
  if (!closedLoop && (profile.front().r != 0.0 || profile.back().r != 0.0)) {
    throw std::logic_error("makeLathe: an open profile must start and end on the axis");
  }
  const size_t edgeCount = closedLoop ? n : n - 1;
  auto next = [&](size_t k) { return (k + 1) % n; };

  std::vector<glm::dvec2> edgeNormals(edgeCount);
  std::vector<double> arcLength(edgeCount + 1, 0.0);  // at the start of edge k; [edgeCount] = total
  for (size_t k = 0; k < edgeCount; ++k) {
    edgeNormals[k] = edgeNormal(profile[k], profile[next(k)]);
    const glm::dvec2 d(profile[next(k)].r - profile[k].r, profile[next(k)].y - profile[k].y);
    arcLength[k + 1] = arcLength[k] + glm::length(d);
  }
  const double total = arcLength[edgeCount];

  // The normal of profile vertex k on the side of edge `edge` (one of the edges meeting there).
  auto vertexNormal = [&](size_t k, size_t edge) -> glm::dvec2 {
    const ProfilePoint& p = profile[k];
    if (p.normal) return glm::normalize(*p.normal);
    const bool hasIn = closedLoop || k > 0;
    const bool hasOut = closedLoop || k + 1 < n;
    if (p.crease || !hasIn || !hasOut) return edgeNormals[edge];
    const size_t in = (k + edgeCount - 1) % edgeCount;
    const size_t out = k % edgeCount;
    const glm::dvec2 sum = edgeNormals[in] + edgeNormals[out];
    // A 180-degree fold has no average; the edge's own normal is the only sensible choice.
    return glm::length(sum) > 1e-12 ? glm::normalize(sum) : edgeNormals[edge];
  };

  MeshData mesh;
  // A ring of vertices for profile vertex k: segments+1 around (the last duplicates the first by
  // position, u = 1), or `segments` pole vertices (one per fan triangle, u at the sector centre).
  auto makeRing = [&](size_t k, const glm::dvec2& normal2, double v) {
    const ProfilePoint& p = profile[k];
    std::vector<uint32_t> ring;
    if (p.r == 0.0) {
      for (int j = 0; j < segments; ++j) {
        const double u = (static_cast<double>(j) + 0.5) / segments;
        const glm::dvec2 cs = unitCircle(j, segments);
        const glm::dvec3 normal(normal2.x * cs.x, normal2.y, normal2.x * cs.y);
        ring.push_back(mesh.addVertex({0.0, p.y, 0.0}, normal, {u, v}));
      }
    } else {
      for (int j = 0; j <= segments; ++j) {
        const glm::dvec2 cs = unitCircle(j, segments);
        const glm::dvec3 position(p.r * cs.x, p.y, p.r * cs.y);
        const glm::dvec3 normal(normal2.x * cs.x, normal2.y, normal2.x * cs.y);
        ring.push_back(mesh.addVertex(position, normal, {static_cast<double>(j) / segments, v}));
      }
    }
    return ring;
  };

  std::vector<uint32_t> startRing;  // the ring of edge k's start vertex on edge k's side
  std::vector<uint32_t> carried;    // the end ring of edge k-1, reused when vertex k is smooth
  for (size_t k = 0; k < edgeCount; ++k) {
    const size_t kEnd = next(k);
    const bool shareStart = k > 0 && !carried.empty();
    startRing = shareStart ? carried : makeRing(k, vertexNormal(k, k), arcLength[k] / total);
    std::vector<uint32_t> endRing = makeRing(kEnd, vertexNormal(kEnd, k), arcLength[k + 1] / total);

    const bool poleStart = profile[k].r == 0.0;
    const bool poleEnd = profile[kEnd].r == 0.0;
    if (poleStart && poleEnd) throw std::logic_error("makeLathe: profile edge along the axis");
    for (int j = 0; j < segments; ++j) {
      if (poleStart) {
        mesh.addTriangle(startRing[j], endRing[j], endRing[j + 1]);
      } else if (poleEnd) {
        mesh.addTriangle(startRing[j], endRing[j], startRing[j + 1]);
      } else {
        mesh.addTriangle(startRing[j], endRing[j], endRing[j + 1]);
        mesh.addTriangle(startRing[j], endRing[j + 1], startRing[j + 1]);
      }
    }
    // The next edge can reuse this end ring only if vertex kEnd has one normal for both sides
    // (smooth or explicit); the closed loop's wrap-around vertex always gets a fresh ring (v = 0).
    const ProfilePoint& pe = profile[kEnd];
    const bool smooth = pe.normal.has_value() || !pe.crease;
    carried = (smooth && k + 1 < edgeCount) ? endRing : std::vector<uint32_t>{};
  }
  return mesh;
}

MeshData makeUvSphere(double radius, int segments, int rings) {
  if (rings < 2) throw std::logic_error("makeUvSphere: rings < 2");
  std::vector<ProfilePoint> profile;
  profile.reserve(static_cast<size_t>(rings) + 1);
  for (int i = 0; i <= rings; ++i) {
    const double theta = std::numbers::pi * static_cast<double>(i) / rings;
    ProfilePoint p;
    if (i == 0) {
      p.r = 0.0;
      p.y = -radius;
      p.normal = glm::dvec2(0.0, -1.0);
    } else if (i == rings) {
      p.r = 0.0;
      p.y = radius;
      p.normal = glm::dvec2(0.0, 1.0);
    } else {
      p.r = radius * std::sin(theta);
      p.y = -radius * std::cos(theta);
      p.normal = glm::dvec2(std::sin(theta), -std::cos(theta));
    }
    profile.push_back(p);
  }
  return makeLathe(profile, segments, false);
}

namespace {

// One flat face: centre c, in-plane half axes u, v with cross(u, v) along the face normal.
void addFace(MeshData& mesh, const glm::dvec3& c, const glm::dvec3& u, const glm::dvec3& v,
             bool inward) {
  const glm::dvec3 n = glm::normalize(glm::cross(u, v)) * (inward ? -1.0 : 1.0);
  const uint32_t i0 = mesh.addVertex(c - u - v, n, {0.0, 0.0});
  const uint32_t i1 = mesh.addVertex(c + u - v, n, {1.0, 0.0});
  const uint32_t i2 = mesh.addVertex(c + u + v, n, {1.0, 1.0});
  const uint32_t i3 = mesh.addVertex(c - u + v, n, {0.0, 1.0});
  if (inward) {
    mesh.addTriangle(i0, i2, i1);
    mesh.addTriangle(i0, i3, i2);
  } else {
    mesh.addTriangle(i0, i1, i2);
    mesh.addTriangle(i0, i2, i3);
  }
}

MeshData boxFaces(const glm::dvec3& h, bool inward) {
  if (!(h.x > 0.0 && h.y > 0.0 && h.z > 0.0)) throw std::logic_error("makeBox: extent <= 0");
  MeshData mesh;
  const glm::dvec3 x(h.x, 0.0, 0.0);
  const glm::dvec3 y(0.0, h.y, 0.0);
  const glm::dvec3 z(0.0, 0.0, h.z);
  addFace(mesh, x, -z, y, inward);   // +X: cross(-z, y) = +x
  addFace(mesh, -x, z, y, inward);   // -X
  addFace(mesh, y, z, x, inward);    // +Y: cross(z, x) = +y
  addFace(mesh, -y, x, z, inward);   // -Y
  addFace(mesh, z, x, y, inward);    // +Z
  addFace(mesh, -z, -x, y, inward);  // -Z
  return mesh;
}

}  // namespace

MeshData makeBox(const glm::dvec3& halfExtents) {
  return boxFaces(halfExtents, false);
}

MeshData makeInvertedBox(const glm::dvec3& halfExtents) {
  return boxFaces(halfExtents, true);
}

MeshData makeTube(double innerRadius, double outerRadius, double height, int segments) {
  if (!(innerRadius > 0.0 && outerRadius > innerRadius && height > 0.0)) {
    throw std::logic_error("makeTube: need 0 < innerRadius < outerRadius and height > 0");
  }
  // Counter-clockwise in (r, y): bottom, outer wall, top, inner wall; every corner a hard edge.
  const ProfilePoint profile[] = {
      {innerRadius, 0.0, true, {}},
      {outerRadius, 0.0, true, {}},
      {outerRadius, height, true, {}},
      {innerRadius, height, true, {}},
  };
  return makeLathe(profile, segments, true);
}

MeshData makeGrid(const glm::dvec3& origin, const glm::dvec3& edgeU, const glm::dvec3& edgeV,
                  int divisionsU, int divisionsV, const glm::dvec2& uvScale) {
  if (divisionsU < 1 || divisionsV < 1) throw std::logic_error("makeGrid: divisions < 1");
  const glm::dvec3 normal = glm::cross(edgeU, edgeV);
  MeshData mesh;
  const int rowLength = divisionsU + 1;
  for (int j = 0; j <= divisionsV; ++j) {
    const double t = static_cast<double>(j) / divisionsV;
    for (int i = 0; i <= divisionsU; ++i) {
      const double s = static_cast<double>(i) / divisionsU;
      mesh.addVertex(origin + s * edgeU + t * edgeV, normal, glm::dvec2(s, t) * uvScale);
    }
  }
  for (int j = 0; j < divisionsV; ++j) {
    for (int i = 0; i < divisionsU; ++i) {
      const uint32_t a = static_cast<uint32_t>(j * rowLength + i);
      const uint32_t b = a + 1;
      const uint32_t c = a + 1 + static_cast<uint32_t>(rowLength);
      const uint32_t d = a + static_cast<uint32_t>(rowLength);
      mesh.addTriangle(a, b, c);
      mesh.addTriangle(a, c, d);
    }
  }
  return mesh;
}

MeshData makeDisc(double radius, int segments) {
  if (segments < 3 || !(radius > 0.0))
    throw std::logic_error("makeDisc: segments < 3 or radius <= 0");
  MeshData mesh;
  const glm::dvec3 normal(0.0, 0.0, -1.0);
  mesh.addVertex(glm::dvec3(0.0), normal, glm::dvec2(0.5));
  for (int i = 0; i < segments; ++i) {
    const double phi = 2.0 * std::numbers::pi * i / segments;
    // Clockwise seen from +z, so counter-clockwise seen from the -z side it faces.
    const glm::dvec3 p(radius * std::cos(phi), -radius * std::sin(phi), 0.0);
    mesh.addVertex(p, normal, glm::dvec2(0.5 + 0.5 * p.x / radius, 0.5 + 0.5 * p.y / radius));
  }
  for (int i = 0; i < segments; ++i)
    mesh.addTriangle(0, uint32_t(1 + i), uint32_t(1 + (i + 1) % segments));
  return mesh;
}

}  // namespace caustics::scenes
