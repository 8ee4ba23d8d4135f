#include "caustics/bake/mesh_cleanup.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>

#include "caustics/bake/error.h"
#include "cell_lists.h"
#include "corner_normals.h"

namespace caustics::bake {
namespace {

using detail::cellKey;
using detail::CellLists;
using detail::kNoItem;

constexpr double kMinNormalLength = 1e-6;

std::string describe(const Mesh& mesh, size_t meshIndex, size_t geometryIndex) {
  return "mesh '" + mesh.name + "' (mesh " + std::to_string(meshIndex) + "), geometry " +
         std::to_string(geometryIndex);
}

std::string formatNumber(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", v);
  return buffer;
}

void checkOption(const std::filesystem::path& file, const char* name, float value, float lo,
                 float hi) {
  if (!(std::isfinite(value) && value >= lo && value <= hi)) {
    throw BakeError(file, "mesh cleanup options",
                    std::string(name) + " = " + formatNumber(value) + " is outside [" +
                        formatNumber(lo) + ", " + formatNumber(hi) + "]");
  }
}

void validateOptions(const CleanupOptions& o, const std::filesystem::path& file) {
  if (o.weldTolerance != 0.0f) checkOption(file, "weldTolerance", o.weldTolerance, 1e-12f, 1e-2f);
  checkOption(file, "areaTolerance", o.areaTolerance, 0.0f, 1e-2f);
  checkOption(file, "uvTolerance", o.uvTolerance, 0.0f, 0.1f);
  checkOption(file, "normalTolerance", o.normalTolerance, 0.0f, std::numbers::pi_v<float>);
  checkOption(file, "creaseAngle", o.creaseAngle, 0.0f, std::numbers::pi_v<float>);
}

// Grid coordinate of a value in cells of the given inverse size; clamped so absurd
// magnitudes cannot overflow (they only make the grid coarser, never wrong: candidates are
// always checked against the exact tolerance).
int64_t gridCoord(double value, double invCell) {
  constexpr double kLimit = 4.0e18;
  return static_cast<int64_t>(std::clamp(std::floor(value * invCell), -kLimit, kLimit));
}

// The bits of a float with -0 folded onto +0, for exact-equality hashing.
uint32_t exactBits(float v) {
  return std::bit_cast<uint32_t>(v == 0.0f ? 0.0f : v);
}

// Checks one geometry's arrays and marks the vertices its triangles use.
std::vector<uint8_t> validateGeometry(const Geometry& g, const Scene& scene,
                                      const std::string& object) {
  const std::filesystem::path& file = scene.gltfPath;
  if (g.material >= scene.materials.size()) {
    throw BakeError(file, object,
                    "material " + std::to_string(g.material) + " out of range (" +
                        std::to_string(scene.materials.size()) + " materials)");
  }
  // 2^31: edge records pack a vertex index and a direction bit into 32 bits.
  if (g.positions.size() >= (size_t{1} << 31) || g.indices.size() >= kNoItem) {
    throw BakeError(file, object,
                    std::to_string(g.positions.size()) + " vertices and " +
                        std::to_string(g.indices.size()) + " indices exceed the 32-bit limit");
  }
  if (g.indices.size() % 3 != 0) {
    throw BakeError(file, object,
                    "index count " + std::to_string(g.indices.size()) + " is not a multiple of 3");
  }
  if (!g.normals.empty() && g.normals.size() != g.positions.size()) {
    throw BakeError(file, object,
                    std::to_string(g.normals.size()) + " normals for " +
                        std::to_string(g.positions.size()) + " positions");
  }
  if (!g.uvs.empty() && g.uvs.size() != g.positions.size()) {
    throw BakeError(file, object,
                    std::to_string(g.uvs.size()) + " uvs for " +
                        std::to_string(g.positions.size()) + " positions");
  }
  std::vector<uint8_t> used(g.positions.size(), 0);
  for (size_t i = 0; i < g.indices.size(); ++i) {
    const uint32_t v = g.indices[i];
    if (v >= g.positions.size()) {
      throw BakeError(file, object,
                      "index " + std::to_string(i) + " is " + std::to_string(v) +
                          ", but there are " + std::to_string(g.positions.size()) + " vertices");
    }
    if (used[v]) continue;
    used[v] = 1;
    const glm::vec3& p = g.positions[v];
    if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
      throw BakeError(file, object,
                      "vertex " + std::to_string(v) + " has a non-finite position (" +
                          formatNumber(p.x) + ", " + formatNumber(p.y) + ", " + formatNumber(p.z) +
                          ")");
    }
    if (!g.uvs.empty() && !(std::isfinite(g.uvs[v].x) && std::isfinite(g.uvs[v].y))) {
      throw BakeError(file, object,
                      "vertex " + std::to_string(v) + " has a non-finite uv (" +
                          formatNumber(g.uvs[v].x) + ", " + formatNumber(g.uvs[v].y) + ")");
    }
  }
  return used;
}

// Neighbour cells to search along one axis for a point at fractional cell position f, when the
// search radius is `margin` cells (< 0.5): the own cell, plus the lower or upper neighbour only if
// the point lies within the radius of that side. With cells 16x the radius, 7 in 8 points per
// axis need only their own cell.
struct AxisCells {
  int64_t offsets[2] = {0, 0};
  int count = 1;
};
AxisCells axisCells(double f, double margin) {
  AxisCells a;
  if (f < margin) a.offsets[a.count++] = -1;
  if (f > 1.0 - margin) a.offsets[a.count++] = 1;
  return a;
}
constexpr double kCellsPerTolerance = 16.0;

// Step 1: position-only weld. Greedy clustering in input order: each vertex joins the nearest
// earlier representative within eps, else becomes one. Expected O(1) per vertex.
struct PositionWeld {
  std::vector<uint32_t> topologyOf;      // per input vertex; kNoItem if unused
  std::vector<uint32_t> representative;  // per topology vertex: the input vertex it keeps
};

PositionWeld weldPositions(const Geometry& g, const std::vector<uint8_t>& used, size_t usedCount,
                           const glm::dvec3& lo, double eps) {
  PositionWeld weld;
  weld.topologyOf.assign(g.positions.size(), kNoItem);
  weld.representative.reserve(usedCount);
  CellLists cells(usedCount);
  if (eps == 0.0) {
    for (size_t v = 0; v < g.positions.size(); ++v) {
      if (!used[v]) continue;
      const glm::vec3& p = g.positions[v];
      const uint64_t key = cellKey(exactBits(p.x), exactBits(p.y), exactBits(p.z));
      uint32_t match = kNoItem;
      for (uint32_t item = cells.head(key); item != kNoItem; item = cells.next(item)) {
        if (g.positions[weld.representative[item]] == p) match = item;
      }
      if (match == kNoItem) {
        match = cells.push(key);
        weld.representative.push_back(static_cast<uint32_t>(v));
      }
      weld.topologyOf[v] = match;
    }
    return weld;
  }
  const double invCell = 1.0 / (kCellsPerTolerance * eps);
  const double margin = 1.0 / kCellsPerTolerance;
  const double eps2 = eps * eps;
  for (size_t v = 0; v < g.positions.size(); ++v) {
    if (!used[v]) continue;
    const glm::dvec3 p = glm::dvec3(g.positions[v]) - lo;
    int64_t c[3];
    AxisCells axes[3];
    for (int a = 0; a < 3; ++a) {
      c[a] = gridCoord(p[a], invCell);
      axes[a] = axisCells(p[a] * invCell - static_cast<double>(c[a]), margin);
    }
    uint32_t best = kNoItem;
    double bestD2 = eps2;
    for (int i = 0; i < axes[0].count; ++i) {
      for (int j = 0; j < axes[1].count; ++j) {
        for (int k = 0; k < axes[2].count; ++k) {
          const uint64_t key = cellKey(c[0] + axes[0].offsets[i], c[1] + axes[1].offsets[j],
                                       c[2] + axes[2].offsets[k]);
          for (uint32_t item = cells.head(key); item != kNoItem; item = cells.next(item)) {
            const glm::dvec3 d = glm::dvec3(g.positions[weld.representative[item]]) - lo - p;
            const double d2 = glm::dot(d, d);
            if (d2 < bestD2 || (d2 == bestD2 && item < best)) {
              best = item;
              bestD2 = d2;
            }
          }
        }
      }
    }
    if (best == kNoItem) {
      best = cells.push(cellKey(c[0], c[1], c[2]));
      weld.representative.push_back(static_cast<uint32_t>(v));
    }
    weld.topologyOf[v] = best;
  }
  return weld;
}

// Step 2: vertices of one topology vertex whose uvs (per component, within uvTolerance) and
// normals (both invalid, or within normalTolerance) agree become one attribute class.
struct AttributeWeld {
  std::vector<uint32_t> classOf;         // per input vertex; kNoItem if unused
  std::vector<uint32_t> representative;  // per class: the input vertex whose attributes it keeps
};

AttributeWeld weldAttributes(const Geometry& g, const std::vector<uint8_t>& used, size_t usedCount,
                             const PositionWeld& positions, const std::vector<uint8_t>& normalValid,
                             const std::vector<glm::vec3>& unitNormals,
                             const CleanupOptions& options) {
  AttributeWeld weld;
  weld.classOf.assign(g.positions.size(), kNoItem);
  weld.representative.reserve(usedCount);
  const bool hasUvs = !g.uvs.empty();
  const double uvTol = options.uvTolerance;
  const double invCell = uvTol > 0.0 ? 1.0 / (kCellsPerTolerance * uvTol) : 0.0;
  const double margin = 1.0 / kCellsPerTolerance;
  const double cosNormal = std::cos(static_cast<double>(options.normalTolerance));

  const auto matches = [&](uint32_t a, uint32_t b) {
    if (hasUvs) {
      const glm::dvec2 d = glm::abs(glm::dvec2(g.uvs[a]) - glm::dvec2(g.uvs[b]));
      if (!(d.x <= uvTol && d.y <= uvTol)) return false;
    }
    if (normalValid[a] != normalValid[b]) return false;
    return !normalValid[a] ||
           glm::dot(glm::dvec3(unitNormals[a]), glm::dvec3(unitNormals[b])) >= cosNormal;
  };

  // Most topology vertices have a single input vertex (no seam): those need no search at all.
  std::vector<uint32_t> share(positions.representative.size(), 0);
  for (size_t v = 0; v < g.positions.size(); ++v) {
    if (used[v]) share[positions.topologyOf[v]] += share[positions.topologyOf[v]] < 2;
  }
  size_t shared = 0;
  for (size_t v = 0; v < g.positions.size(); ++v) {
    shared += used[v] && share[positions.topologyOf[v]] > 1;
  }
  CellLists cells(shared);
  std::vector<uint32_t> itemClass;  // cell item -> its class
  itemClass.reserve(shared);

  for (size_t v = 0; v < g.positions.size(); ++v) {
    if (!used[v]) continue;
    const uint32_t topo = positions.topologyOf[v];
    if (share[topo] == 1) {
      weld.classOf[v] = static_cast<uint32_t>(weld.representative.size());
      weld.representative.push_back(static_cast<uint32_t>(v));
      continue;
    }
    int64_t c[2] = {0, 0};
    AxisCells axes[2];
    if (hasUvs && uvTol > 0.0) {
      for (int a = 0; a < 2; ++a) {
        const double u = g.uvs[v][a];
        c[a] = gridCoord(u, invCell);
        axes[a] = axisCells(u * invCell - static_cast<double>(c[a]), margin);
      }
    } else if (hasUvs) {
      c[0] = exactBits(g.uvs[v].x);
      c[1] = exactBits(g.uvs[v].y);
    }
    uint32_t match = kNoItem;  // lowest matching class id: first seen wins
    for (int i = 0; i < axes[0].count; ++i) {
      for (int j = 0; j < axes[1].count; ++j) {
        const uint64_t key = cellKey(topo, c[0] + axes[0].offsets[i], c[1] + axes[1].offsets[j]);
        for (uint32_t item = cells.head(key); item != kNoItem; item = cells.next(item)) {
          const uint32_t cls = itemClass[item];
          const uint32_t rep = weld.representative[cls];
          if (cls < match && positions.topologyOf[rep] == topo &&
              matches(rep, static_cast<uint32_t>(v))) {
            match = cls;
          }
        }
      }
    }
    if (match == kNoItem) {
      match = static_cast<uint32_t>(weld.representative.size());
      weld.representative.push_back(static_cast<uint32_t>(v));
      cells.push(cellKey(topo, c[0], c[1]));
      itemClass.push_back(match);
    }
    weld.classOf[v] = match;
  }
  return weld;
}

// Step 4: edge use counts on the position-welded topology. Each undirected edge is filed under its
// smaller vertex (a CSR built by counting), so every vertex sorts only its own few edges.
struct EdgeCounts {
  uint32_t boundary = 0;
  uint32_t nonManifold = 0;
  uint32_t inconsistent = 0;
};

EdgeCounts countEdges(const std::vector<uint32_t>& triangles, size_t vertexCount) {
  std::vector<uint32_t> offsets(vertexCount + 1, 0);
  for (size_t t = 0; t < triangles.size(); t += 3) {
    for (size_t k = 0; k < 3; ++k) {
      ++offsets[std::min(triangles[t + k], triangles[t + (k + 1) % 3]) + 1];
    }
  }
  for (size_t v = 0; v < vertexCount; ++v) {
    offsets[v + 1] += offsets[v];
  }
  // Entry: (other vertex << 1) | (1 if the edge runs from the larger vertex to the smaller).
  std::vector<uint32_t> entries(triangles.size());
  std::vector<uint32_t> fill(offsets.begin(), offsets.end() - 1);
  for (size_t t = 0; t < triangles.size(); t += 3) {
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t a = triangles[t + k];
      const uint32_t b = triangles[t + (k + 1) % 3];
      entries[fill[std::min(a, b)]++] = (std::max(a, b) << 1) | (a > b ? 1u : 0u);
    }
  }
  EdgeCounts counts;
  for (size_t v = 0; v < vertexCount; ++v) {
    const auto begin = entries.begin() + offsets[v];
    const auto end = entries.begin() + offsets[v + 1];
    std::sort(begin, end);
    for (auto run = begin; run != end;) {
      auto runEnd = run;
      uint32_t reversed = 0;
      while (runEnd != end && (*runEnd >> 1) == (*run >> 1)) {
        reversed += (*runEnd++ & 1);
      }
      const auto uses = static_cast<uint32_t>(runEnd - run);
      if (uses == 1) {
        ++counts.boundary;
      } else if (uses == 2) {
        counts.inconsistent += reversed != 1;
      } else {
        ++counts.nonManifold;
      }
      run = runEnd;
    }
  }
  return counts;
}

GeometryReport cleanGeometry(Geometry& g, const Mesh& mesh, size_t meshIndex, size_t geometryIndex,
                             const Scene& scene, const CleanupOptions& options) {
  const std::vector<uint8_t> used =
      validateGeometry(g, scene, describe(mesh, meshIndex, geometryIndex));
  const size_t usedCount = static_cast<size_t>(std::count(used.begin(), used.end(), 1));

  GeometryReport report;
  report.mesh = mesh.name;
  report.geometry = static_cast<uint32_t>(geometryIndex);
  report.inputVertices = static_cast<uint32_t>(g.positions.size());
  report.inputTriangles = static_cast<uint32_t>(g.indices.size() / 3);

  glm::dvec3 lo(std::numeric_limits<double>::max());
  glm::dvec3 hi(std::numeric_limits<double>::lowest());
  for (size_t v = 0; v < g.positions.size(); ++v) {
    if (!used[v]) continue;
    lo = glm::min(lo, glm::dvec3(g.positions[v]));
    hi = glm::max(hi, glm::dvec3(g.positions[v]));
  }
  const double diagonal = usedCount > 0 ? glm::length(hi - lo) : 0.0;
  const glm::dvec3 center = usedCount > 0 ? 0.5 * (lo + hi) : glm::dvec3(0.0);
  const auto relative = [&](uint32_t v) { return glm::dvec3(g.positions[v]) - center; };

  std::vector<uint8_t> normalValid(g.positions.size(), 0);
  std::vector<glm::vec3> unitNormals(g.normals.size());
  for (size_t v = 0; v < g.normals.size(); ++v) {
    const glm::dvec3 n(g.normals[v]);
    const double length = glm::length(n);
    if (std::isfinite(length) && length >= kMinNormalLength) {
      normalValid[v] = 1;
      // Unit normals are kept bit for bit; others are rescaled (glTF requires unit normals).
      unitNormals[v] = std::abs(length - 1.0) <= 1e-6 ? g.normals[v] : glm::vec3(n / length);
    }
  }

  const double eps = static_cast<double>(options.weldTolerance) * diagonal;
  const PositionWeld positionWeld = weldPositions(g, used, usedCount, lo, eps);
  const AttributeWeld attributeWeld =
      weldAttributes(g, used, usedCount, positionWeld, normalValid, unitNormals, options);
  report.weldedVertices = static_cast<uint32_t>(usedCount - attributeWeld.representative.size());

  // Step 3: degenerate triangles, on the position-welded mesh.
  const double minArea2 = [&] {
    const double a = static_cast<double>(options.areaTolerance) * diagonal * diagonal;
    return 4.0 * a * a;  // |cross|^2 = (2 * area)^2
  }();
  std::vector<uint32_t> kept;  // surviving input triangle indices
  kept.reserve(g.indices.size() / 3);
  for (size_t t = 0; t < g.indices.size() / 3; ++t) {
    const uint32_t* tri = &g.indices[3 * t];
    const uint32_t a = positionWeld.topologyOf[tri[0]];
    const uint32_t b = positionWeld.topologyOf[tri[1]];
    const uint32_t c = positionWeld.topologyOf[tri[2]];
    bool degenerate = a == b || b == c || a == c;
    if (!degenerate) {
      const glm::dvec3 pa = relative(positionWeld.representative[a]);
      const glm::dvec3 cross = glm::cross(relative(positionWeld.representative[b]) - pa,
                                          relative(positionWeld.representative[c]) - pa);
      degenerate = !(glm::dot(cross, cross) > minArea2) || diagonal == 0.0;
    }
    if (degenerate) {
      ++report.degenerateTriangles;
    } else {
      kept.push_back(static_cast<uint32_t>(t));
    }
  }

  // Compact topology vertices to those the surviving triangles use.
  std::vector<uint32_t> compactOf(positionWeld.representative.size(), kNoItem);
  std::vector<glm::dvec3> topologyPositions;
  topologyPositions.reserve(positionWeld.representative.size());
  std::vector<uint32_t> topologyTriangles;
  topologyTriangles.reserve(3 * kept.size());
  for (const uint32_t t : kept) {
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t topo = positionWeld.topologyOf[g.indices[3 * t + k]];
      if (compactOf[topo] == kNoItem) {
        compactOf[topo] = static_cast<uint32_t>(topologyPositions.size());
        topologyPositions.push_back(relative(positionWeld.representative[topo]));
      }
      topologyTriangles.push_back(compactOf[topo]);
    }
  }
  report.topologyVertices = static_cast<uint32_t>(topologyPositions.size());

  // Step 4: closedness, orientation, volume (divergence theorem: V = sum p0 . (p1 x p2) / 6).
  const EdgeCounts edges = countEdges(topologyTriangles, topologyPositions.size());
  report.boundaryEdges = edges.boundary;
  report.nonManifoldEdges = edges.nonManifold;
  report.inconsistentEdges = edges.inconsistent;
  report.consistentlyOriented = edges.inconsistent == 0;
  report.closed =
      !kept.empty() && edges.boundary == 0 && edges.nonManifold == 0 && report.consistentlyOriented;
  for (size_t t = 0; t < topologyTriangles.size(); t += 3) {
    report.signedVolume += glm::dot(topologyPositions[topologyTriangles[t]],
                                    glm::cross(topologyPositions[topologyTriangles[t + 1]],
                                               topologyPositions[topologyTriangles[t + 2]])) /
                           6.0;
  }

  // Step 5: normals for the classes that have none.
  bool needNormals = false;
  for (const uint32_t t : kept) {
    for (size_t k = 0; k < 3; ++k) {
      needNormals |= !normalValid[g.indices[3 * t + k]];
    }
  }
  detail::CornerNormals corners;
  if (needNormals) {
    corners = detail::computeCornerNormals(topologyPositions, topologyTriangles,
                                           std::cos(static_cast<double>(options.creaseAngle)));
    report.normalsComputed = true;
    report.normalFallbackTriangles = corners.fallbackTriangles;
  }

  // Output vertices in first-use order: one per attribute class, or, for classes with computed
  // normals, one per (class, smoothing wedge). A class's output vertices form a short chain.
  const size_t classCount = attributeWeld.representative.size();
  std::vector<uint32_t> classHead(classCount, kNoItem);
  std::vector<uint32_t> chainNext;
  std::vector<uint32_t> vertexWedge;
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<glm::vec2> uvs;
  std::vector<uint32_t> indices;
  indices.reserve(3 * kept.size());
  const size_t expectedVertices = classCount + classCount / 8;  // a few crease splits
  chainNext.reserve(expectedVertices);
  vertexWedge.reserve(expectedVertices);
  positions.reserve(expectedVertices);
  normals.reserve(expectedVertices);
  if (!g.uvs.empty()) uvs.reserve(expectedVertices);
  uint32_t classesUsed = 0;
  for (size_t i = 0; i < kept.size(); ++i) {
    for (size_t k = 0; k < 3; ++k) {
      const uint32_t input = g.indices[3 * kept[i] + k];
      const uint32_t cls = attributeWeld.classOf[input];
      const uint32_t rep = attributeWeld.representative[cls];
      const uint32_t wedge = normalValid[rep] ? kNoItem : corners.wedges[3 * i + k];
      uint32_t out = classHead[cls];
      while (out != kNoItem && vertexWedge[out] != wedge) {
        out = chainNext[out];
      }
      if (out == kNoItem) {
        classesUsed += classHead[cls] == kNoItem;
        out = static_cast<uint32_t>(positions.size());
        chainNext.push_back(classHead[cls]);
        classHead[cls] = out;
        vertexWedge.push_back(wedge);
        // Every class of a topology vertex snaps to its representative position: no cracks.
        positions.push_back(
            g.positions[positionWeld.representative[positionWeld.topologyOf[input]]]);
        normals.push_back(normalValid[rep] ? unitNormals[rep] : corners.normals[3 * i + k]);
        if (!g.uvs.empty()) uvs.push_back(g.uvs[rep]);
      }
      indices.push_back(out);
    }
  }
  report.droppedVertices =
      static_cast<uint32_t>((g.positions.size() - usedCount) + (classCount - classesUsed));
  report.creaseSplitVertices = static_cast<uint32_t>(positions.size() - classesUsed);
  report.outputVertices = static_cast<uint32_t>(positions.size());
  report.outputTriangles = static_cast<uint32_t>(kept.size());

  g.positions = std::move(positions);
  g.normals = std::move(normals);
  g.uvs = std::move(uvs);
  g.indices = std::move(indices);
  g.closed = report.closed;

  // Warnings. Refraction needs a closed, consistently oriented, outward-facing surface: the
  // runtime decides entering vs leaving from the normal's side.
  const std::string who = "mesh '" + mesh.name + "': ";
  const std::string refractive = who + "refractive geometry " + std::to_string(geometryIndex);
  const std::string wrong = ": refraction through it will be wrong";
  if (report.inputTriangles > 0 && kept.empty()) {
    report.warnings.push_back(who + "geometry " + std::to_string(geometryIndex) +
                              " has no triangles left after removing " +
                              std::to_string(report.degenerateTriangles) + " degenerate ones");
  }
  if (scene.materials[g.material].params.transmission > 0.0f && !kept.empty()) {
    if (edges.boundary > 0) {
      report.warnings.push_back(refractive + " is open (" + std::to_string(edges.boundary) +
                                " boundary edges)" + wrong);
    }
    if (edges.nonManifold > 0) {
      report.warnings.push_back(refractive + " has " + std::to_string(edges.nonManifold) +
                                " non-manifold edges (used by 3 or more triangles)" + wrong);
    }
    if (edges.inconsistent > 0) {
      report.warnings.push_back(refractive + " is inconsistently oriented (" +
                                std::to_string(edges.inconsistent) +
                                " edges used twice in the same direction)" + wrong);
    }
    if (report.closed) {
      // A double-sided sheet is "closed" with zero volume; rounding is ~1e-16 * diagonal^3.
      if (std::abs(report.signedVolume) <= 1e-9 * diagonal * diagonal * diagonal) {
        report.warnings.push_back(refractive + " encloses no volume (signed volume " +
                                  formatNumber(report.signedVolume) + ")" + wrong);
      } else if (report.signedVolume < 0.0) {
        report.warnings.push_back(refractive + " is inside out (signed volume " +
                                  formatNumber(report.signedVolume) +
                                  " < 0): its faces point inward, so entering and leaving the "
                                  "medium are swapped");
      }
    }
  }
  return report;
}

}  // namespace

CleanupReport cleanMeshes(Scene& scene, const CleanupOptions& options) {
  validateOptions(options, scene.gltfPath);
  // Validate everything before changing anything: a BakeError leaves the scene as it was.
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    for (size_t gi = 0; gi < scene.meshes[m].geometries.size(); ++gi) {
      validateGeometry(scene.meshes[m].geometries[gi], scene, describe(scene.meshes[m], m, gi));
    }
  }
  CleanupReport report;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    Mesh& mesh = scene.meshes[m];
    for (size_t gi = 0; gi < mesh.geometries.size(); ++gi) {
      GeometryReport geometry = cleanGeometry(mesh.geometries[gi], mesh, m, gi, scene, options);
      report.removedTriangles += geometry.degenerateTriangles;
      scene.warnings.insert(scene.warnings.end(), geometry.warnings.begin(),
                            geometry.warnings.end());
      report.geometries.push_back(std::move(geometry));
    }
  }
  // Geometries left without triangles are dropped (a BLAS geometry with no primitive and a
  // light-map view of nothing serve no one), then meshes left without geometry together with
  // their instances. Done here, before classification, visibility and layout, so the specular
  // instances and views built later never see them (one consistent renumbering).
  std::vector<uint32_t> meshRemap(scene.meshes.size(), kNoItem);
  std::vector<Mesh> kept;
  for (size_t m = 0; m < scene.meshes.size(); ++m) {
    Mesh& mesh = scene.meshes[m];
    std::erase_if(mesh.geometries, [](const Geometry& g) { return g.indices.empty(); });
    if (mesh.geometries.empty()) {
      const auto users = std::count_if(scene.instances.begin(), scene.instances.end(),
                                       [&](const Instance& i) { return i.mesh == m; });
      scene.warnings.push_back("mesh '" + mesh.name + "': no geometry left after mesh cleanup: " +
                               std::to_string(users) + " instance(s) of it removed");
      continue;
    }
    meshRemap[m] = static_cast<uint32_t>(kept.size());
    kept.push_back(std::move(mesh));
  }
  scene.meshes = std::move(kept);
  std::erase_if(scene.instances, [&](const Instance& i) { return meshRemap[i.mesh] == kNoItem; });
  for (Instance& i : scene.instances)
    i.mesh = meshRemap[i.mesh];
  return report;
}

}  // namespace caustics::bake
