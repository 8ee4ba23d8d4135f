// fitLayouts: the light-space views that caustic visibility maps are rasterized into, fitted to
// the specular geometry each light sees; their resolutions, texture arrays and ray budgets.
// Method and conventions: docs/bake-visibility.md, "Light-space layouts".
#include "caustics/bake/layout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "caustics/bake/emitters.h"
#include "caustics/bake/error.h"
#include "layout_math.h"
#include "parallel.h"
#include "scene_access.h"

namespace caustics::bake {
namespace {

using detail::Frame;
using detail::LightModel;
using detail::SpecularMesh;

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kNearScale = 0.9;  // near = 0.9 * the closest covered point's depth
constexpr double kFarScale = 1.1;   // far = 1.1 * the farthest
// Geometry closer to a light than this fraction of the view's far distance is not covered (a
// surface through the light itself cannot be rasterized from it).
constexpr double kMinNearFraction = 1e-4;
// Frustum sides closer than this (in tangent units) are widened: a view of zero width is singular.
constexpr double kMinTangentWidth = 1e-6;

struct ViewDraft {
  formats::Projection projection = formats::Projection::Perspective;
  glm::dmat4 view{1.0}, proj{1.0};
  double extent = 0.0;  // solid angle (sr) for perspective, area (m^2) for orthographic
  std::vector<uint32_t> instances;
  double flux = 0.0;  // lm reaching specular surfaces through this view
};

bool isPowerOfTwo(uint32_t x) {
  return x != 0 && (x & (x - 1)) == 0;
}

void validateOptions(const Scene& scene, const LayoutOptions& o) {
  auto fail = [&](const std::string& what) {
    throw BakeError(scene.gltfPath, "layout options", what);
  };
  const double half = static_cast<double>(o.maxHalfAngle);
  if (!(half >= 5.0 * kDegree - 1e-9 && half <= 89.0 * kDegree + 1e-9)) {
    fail("maxHalfAngle is " + std::to_string(o.maxHalfAngle) + " rad (must be in [5, 89] degrees)");
  }
  if (o.texelBudget == 0) fail("texelBudget is 0");
  if (!isPowerOfTwo(o.minResolution) || !isPowerOfTwo(o.maxResolution) ||
      o.minResolution > o.maxResolution || o.maxResolution > 16384) {
    fail("minResolution " + std::to_string(o.minResolution) + " and maxResolution " +
         std::to_string(o.maxResolution) +
         " must be powers of two with minResolution <= maxResolution <= 16384");
  }
  if (o.threads > 1024) fail("threads is " + std::to_string(o.threads) + " (must be <= 1024)");
}

void validateVisibility(const Scene& scene, const VisibilityResult& vis) {
  auto fail = [&](const std::string& what) {
    throw BakeError(scene.gltfPath, "visibility result", what);
  };
  if (vis.lights.size() != scene.lights.size()) {
    fail("has " + std::to_string(vis.lights.size()) + " lights, the scene " +
         std::to_string(scene.lights.size()));
  }
  const size_t specularCount = vis.specularInstances.size();
  for (size_t k = 0; k < specularCount; ++k) {
    const SpecularInstance& si = vis.specularInstances[k];
    if (si.instance >= scene.instances.size()) {
      fail("specular instance " + std::to_string(k) + " names instance " +
           std::to_string(si.instance) +
           ", out of range (instances: " + std::to_string(scene.instances.size()) + ")");
    }
  }
  for (size_t l = 0; l < vis.lights.size(); ++l) {
    const LightVisibility& lv = vis.lights[l];
    const std::string name = detail::describeLight(scene, static_cast<uint32_t>(l));
    if (lv.light != l) fail(name + ": entry names light " + std::to_string(lv.light));
    for (size_t i = 0; i < lv.visibleInstances.size(); ++i) {
      if (lv.visibleInstances[i] >= specularCount ||
          (i > 0 && lv.visibleInstances[i] <= lv.visibleInstances[i - 1])) {
        fail(name + ": visibleInstances must be sorted, unique and < " +
             std::to_string(specularCount) + " (entry " + std::to_string(i) + " is " +
             std::to_string(lv.visibleInstances[i]) + ")");
      }
    }
    for (const VisibleSample& s : lv.samples) {
      if (!std::binary_search(lv.visibleInstances.begin(), lv.visibleInstances.end(),
                              s.specularInstance)) {
        fail(name + ": a sample lies on specular instance " + std::to_string(s.specularInstance) +
             ", which is not in visibleInstances");
      }
    }
    if (lv.cull == formats::CullReason::None && lv.visibleInstances.empty()) {
      fail(name + ": kept, but sees no specular instance");
    }
  }
}

void widen(double& lo, double& hi, double minWidth) {
  if (hi - lo >= minWidth) return;
  const double mid = 0.5 * (lo + hi);
  lo = mid - 0.5 * minWidth;
  hi = mid + 0.5 * minWidth;
}

// Per-worker buffers, reused from light to light: fitting touches every covered vertex a few
// times, and fresh multi-megabyte allocations per light cost more in page faults than the math.
struct Scratch {
  std::vector<glm::dvec3> points, directions;
  std::vector<int> vertexRegion;
  std::vector<std::vector<glm::dvec3>> regionPoints;
  std::vector<std::vector<uint32_t>> regionInstances;
  std::vector<glm::dvec2> plane, hull;
};

// A perspective view from the light along `axis`, fitted to the points (light-relative): the
// minimal-area rectangle of their tangent-plane projections (x/-z, y/-z), which fixes the roll,
// and near/far from their depths. nullopt when every point sits at the light. nearAtApex: the
// points bound a volume around the light (an area light inside its targets' grown bounds), so
// the near plane goes as close as it can.
std::optional<ViewDraft> fitPerspective(const glm::dvec3& lightPosition, const glm::dvec3& axis,
                                        const std::vector<glm::dvec3>& points, bool nearAtApex,
                                        Scratch& scratch) {
  const Frame unrolled = detail::frameLookingAlong(axis);
  double maxDepth = 0.0;
  for (const glm::dvec3& q : points)
    maxDepth = std::max(maxDepth, glm::dot(q, unrolled.forward));
  if (!(maxDepth > 0.0)) return std::nullopt;
  std::vector<glm::dvec2>& tangents = scratch.plane;
  tangents.clear();
  tangents.reserve(points.size());
  double minDepth = maxDepth;
  for (const glm::dvec3& q : points) {
    const double d = glm::dot(q, unrolled.forward);
    // Callers guarantee d > 0 for every point off the light; points within rounding of the apex
    // (a clipped polygon through the light) have no direction.
    if (!(d > 1e-12 * maxDepth)) continue;
    tangents.emplace_back(glm::dot(q, unrolled.right) / d, glm::dot(q, unrolled.up) / d);
    minDepth = std::min(minDepth, d);
  }
  detail::OrientedRect rect = detail::minAreaRectInPlace(tangents, scratch.hull);
  widen(rect.x0, rect.x1, kMinTangentWidth);
  widen(rect.y0, rect.y1, kMinTangentWidth);
  const Frame frame = detail::rollFrame(unrolled, rect.angle);
  const double far = kFarScale * maxDepth;
  const double near =
      nearAtApex ? kMinNearFraction * far : std::max(kNearScale * minDepth, kMinNearFraction * far);
  ViewDraft v;
  v.projection = formats::Projection::Perspective;
  v.view = detail::viewMatrix(lightPosition, frame);
  v.proj = detail::perspectiveZO(rect.x0, rect.x1, rect.y0, rect.y1, near, far);
  v.extent = detail::rectangleSolidAngle(rect.x0, rect.x1, rect.y0, rect.y1);
  return v;
}

// An orthographic box looking along the light's direction, fitted to world-space points: the
// minimal-area rectangle of their projections across the direction (which fixes the roll), the
// depth range along it with a margin, the eye behind the geometry. A source of angular radius
// `halfAngle` (the sun's disc) sends rays up to halfAngle off the axis: one that reaches a point
// at distance z behind the eye plane starts up to z tan(halfAngle) beside it there, so the
// rectangle grows by that much for the deepest point on every side.
ViewDraft fitOrthographic(const glm::dvec3& direction, double halfAngle,
                          const std::vector<glm::dvec3>& points, Scratch& scratch) {
  glm::dvec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
  for (const glm::dvec3& p : points)
    lo = glm::min(lo, p), hi = glm::max(hi, p);
  // Work relative to the points' centre: exact for scenes far from the origin.
  const glm::dvec3 centre = 0.5 * (lo + hi);
  const Frame unrolled = detail::frameLookingAlong(direction);
  std::vector<glm::dvec2>& across = scratch.plane;
  across.clear();
  across.reserve(points.size());
  double d0 = std::numeric_limits<double>::infinity(), d1 = -d0;
  for (const glm::dvec3& p : points) {
    const glm::dvec3 q = p - centre;
    across.emplace_back(glm::dot(q, unrolled.right), glm::dot(q, unrolled.up));
    const double d = glm::dot(q, unrolled.forward);
    d0 = std::min(d0, d), d1 = std::max(d1, d);
  }
  detail::OrientedRect rect = detail::minAreaRectInPlace(across, scratch.hull);
  double scale = std::max({rect.x1 - rect.x0, rect.y1 - rect.y0, d1 - d0});
  if (!(scale > 0.0)) scale = 1e-6 * (1.0 + glm::length(centre));
  widen(rect.x0, rect.x1, 1e-6 * scale);
  widen(rect.y0, rect.y1, 1e-6 * scale);
  // The margin keeps surfaces off the near/far planes (a flat mirror facing the sun has zero depth
  // extent).
  const double margin = 0.05 * (d1 - d0) + 1e-3 * scale;
  const Frame frame = detail::rollFrame(unrolled, rect.angle);
  const double cx = 0.5 * (rect.x0 + rect.x1), cy = 0.5 * (rect.y0 + rect.y1);
  const double cone = std::tan(halfAngle) * ((d1 - d0) + margin);
  const double hw = 0.5 * (rect.x1 - rect.x0) + cone, hh = 0.5 * (rect.y1 - rect.y0) + cone;
  const glm::dvec3 eye = centre + cx * frame.right + cy * frame.up + (d0 - margin) * frame.forward;
  ViewDraft v;
  v.projection = formats::Projection::Orthographic;
  v.view = detail::viewMatrix(eye, frame);
  v.proj = detail::orthographicZO(-hw, hw, -hh, hh, 0.0, (d1 - d0) + 2.0 * margin);
  v.extent = 4.0 * hw * hh;
  return v;
}

double sampleWeightSum(const LightVisibility& lv) {
  double sum = 0.0;
  for (const VisibleSample& s : lv.samples)
    sum += static_cast<double>(s.weight);
  return sum;
}

// Splits the light's geometry into direction regions, one view per region that holds geometry.
// axisIsSpot: every view looks along the spot axis (a single clamping pyramid), else each view's
// axis is refit to its region's points.
std::vector<ViewDraft> fitRegions(const LightModel& light, const LightVisibility& lv,
                                  const std::vector<SpecularMesh>& meshes,
                                  const detail::DirectionRegions& regions,
                                  const std::vector<bool>& active, bool axisIsSpot, bool nearAtApex,
                                  Scratch& scratch) {
  const size_t regionCount = regions.size();
  if (scratch.regionPoints.size() < regionCount) scratch.regionPoints.resize(regionCount);
  if (scratch.regionInstances.size() < regionCount) scratch.regionInstances.resize(regionCount);
  for (size_t r = 0; r < regionCount; ++r) {
    scratch.regionPoints[r].clear();
    scratch.regionInstances[r].clear();
  }
  auto cover = [&](int r, uint32_t k) {
    std::vector<uint32_t>& list = scratch.regionInstances[static_cast<size_t>(r)];
    if (list.empty() || list.back() != k) list.push_back(k);  // k ascends: list stays sorted
  };
  // Pass 1 classifies every vertex once and counts per region, so pass 2 appends into buffers
  // reserved to size (growing multi-megabyte vectors dominated the cost).
  std::vector<int>& vertexRegion = scratch.vertexRegion;
  std::vector<size_t> perRegion(regionCount, 0);
  vertexRegion.clear();
  for (uint32_t k : lv.visibleInstances) {
    for (const glm::dvec3& p : meshes[k].positions) {
      const int r = regions.classify(p - light.position);
      vertexRegion.push_back(r);
      if (r >= 0) ++perRegion[static_cast<size_t>(r)];
    }
  }
  for (size_t r = 0; r < regionCount; ++r) {
    if (active[r]) scratch.regionPoints[r].reserve(perRegion[r] + perRegion[r] / 8 + 16);
  }
  size_t first = 0;  // this instance's first entry in vertexRegion
  for (uint32_t k : lv.visibleInstances) {
    const SpecularMesh& mesh = meshes[k];
    const int* region = vertexRegion.data() + first;
    first += mesh.positions.size();
    for (size_t v = 0; v < mesh.positions.size(); ++v) {
      const int r = region[v];
      if (r >= 0 && active[static_cast<size_t>(r)]) {
        scratch.regionPoints[static_cast<size_t>(r)].push_back(mesh.positions[v] - light.position);
        cover(r, k);
      }
    }
    for (size_t i = 0; i < mesh.indices.size(); i += 3) {
      const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
      // A triangle whose vertices share a region is inside it (regions are convex cones).
      const int ra = region[a];
      if (ra >= 0 && ra == region[b] && ra == region[c]) continue;
      regions.clipTriangle(
          mesh.positions[a] - light.position, mesh.positions[b] - light.position,
          mesh.positions[c] - light.position, [&](int r, const std::vector<glm::dvec3>& polygon) {
            if (!active[static_cast<size_t>(r)]) return;
            std::vector<glm::dvec3>& pts = scratch.regionPoints[static_cast<size_t>(r)];
            pts.insert(pts.end(), polygon.begin(), polygon.end());
            cover(r, k);
          });
    }
  }

  std::vector<ViewDraft> views;
  std::vector<int> regionView(regionCount, -1);
  for (size_t r = 0; r < regionCount; ++r) {
    const std::vector<glm::dvec3>& points = scratch.regionPoints[r];
    if (!active[r] || points.empty()) continue;
    glm::dvec3 axis = light.direction;
    if (!axisIsSpot) {
      std::vector<glm::dvec3>& directions = scratch.directions;
      directions.clear();
      for (const glm::dvec3& q : points) {
        const double len = glm::length(q);
        if (len > 0.0) directions.push_back(q / len);
      }
      const glm::dvec3 centre = regions.region(r).centerDirection();
      const detail::Cone cone = detail::boundingCone(directions, {centre});
      // The region's centre bounds it within its angular radius (< 90 degrees), so the best
      // cone is never wider; guard anyway, every point must be in front of the view.
      axis = cone.halfAngle < 89.0 * kDegree ? cone.axis : centre;
    }
    std::optional<ViewDraft> view =
        fitPerspective(light.position, axis, points, nearAtApex, scratch);
    if (!view) continue;
    view->instances = scratch.regionInstances[r];
    regionView[r] = static_cast<int>(views.size());
    views.push_back(std::move(*view));
  }
  // Each visible sample's flux goes to the view of the region its direction falls in.
  for (const VisibleSample& s : lv.samples) {
    const int r = regions.classify(glm::dvec3(s.position) - light.position);
    const int v = r >= 0 ? regionView[static_cast<size_t>(r)] : -1;
    if (v >= 0) {
      views[static_cast<size_t>(v)].flux += static_cast<double>(s.weight);
    } else if (axisIsSpot && views.size() == 1) {
      // Lit samples are inside the cone, which the clamping pyramid contains: only rounding on
      // its boundary gets here.
      views[0].flux += static_cast<double>(s.weight);
    }
  }
  return views;
}

std::vector<ViewDraft> fitLight(const LightModel& light, const LightVisibility& lv,
                                const std::vector<SpecularMesh>& meshes,
                                const LayoutOptions& options, bool nearAtApex, Scratch& scratch) {
  std::vector<ViewDraft> views;
  size_t vertexCount = 0;
  for (uint32_t k : lv.visibleInstances)
    vertexCount += meshes[k].positions.size();
  std::vector<glm::dvec3>& points = scratch.points;
  points.clear();
  points.reserve(vertexCount);
  if (light.type == formats::LightType::Directional) {
    for (uint32_t k : lv.visibleInstances) {
      points.insert(points.end(), meshes[k].positions.begin(), meshes[k].positions.end());
    }
    views.push_back(fitOrthographic(light.direction, light.halfAngle, points, scratch));
    views.back().instances = lv.visibleInstances;
    views.back().flux = sampleWeightSum(lv);
  } else {
    std::vector<glm::dvec3>& directions = scratch.directions;
    directions.clear();
    directions.reserve(vertexCount);
    for (uint32_t k : lv.visibleInstances) {
      for (const glm::dvec3& p : meshes[k].positions) {
        const glm::dvec3 q = p - light.position;
        const double len = glm::length(q);
        if (len == 0.0) continue;
        points.push_back(q);
        directions.push_back(q / len);
      }
    }
    const bool spot = light.type == formats::LightType::Spot;
    const double maxHalf = static_cast<double>(options.maxHalfAngle);
    const detail::Cone cone = spot ? detail::boundingCone(directions, {light.direction})
                                   : detail::boundingCone(directions);
    const double outer = spot ? std::acos(light.cosOuter) : std::numbers::pi;
    const double axisToSpot =
        spot ? std::acos(std::clamp(glm::dot(cone.axis, light.direction), -1.0, 1.0)) : 0.0;
    const bool insideSpot = !spot || axisToSpot + cone.halfAngle <= outer;
    if (insideSpot && cone.halfAngle <= maxHalf) {
      // One view around the geometry's own cone: every point is within maxHalf (< 90 degrees)
      // of the axis, so in front of the light.
      std::optional<ViewDraft> view =
          fitPerspective(light.position, cone.axis, points, nearAtApex, scratch);
      if (view) {
        view->instances = lv.visibleInstances;
        view->flux = sampleWeightSum(lv);
        views.push_back(std::move(*view));
      }
    } else if (!insideSpot && outer <= maxHalf) {
      // The geometry reaches beyond the spot cone: look along the spot axis, covering the
      // square pyramid circumscribing the cone (the frustum's tangent extents stay within
      // +-tan(outer)), and only the geometry clipped to it.
      const Frame f = detail::frameLookingAlong(light.direction);
      detail::Pyramid p;
      p.u = f.right, p.v = f.up, p.w = f.forward;
      p.u0 = p.v0 = -std::tan(outer);
      p.u1 = p.v1 = std::tan(outer);
      views = fitRegions(light, lv, meshes, detail::DirectionRegions::single(p), {true}, true,
                         nearAtApex, scratch);
    } else {
      // Too wide for one view: cube-face tiles of directions, n x n per face so that each tile
      // spans at most maxHalf around its centre (the central tile's corner is atan(sqrt(2)/n)
      // away). Point lights use world axes; spots a frame whose +e2 face is centred on the spot
      // axis, dropping tiles entirely outside the cone.
      const uint32_t n = static_cast<uint32_t>(
          std::max(1.0, std::ceil(std::numbers::sqrt2 / std::tan(maxHalf) - 1e-9)));
      const Frame f = detail::frameLookingAlong(light.direction);
      const detail::DirectionRegions regions =
          spot ? detail::DirectionRegions::cubeTiles(f.right, f.up, f.forward, n)
               : detail::DirectionRegions::cubeTiles({1, 0, 0}, {0, 1, 0}, {0, 0, 1}, n);
      std::vector<bool> active(regions.size(), true);
      if (spot) {
        for (size_t r = 0; r < regions.size(); ++r) {
          const detail::Pyramid& p = regions.region(r);
          const double toCentre =
              std::acos(std::clamp(glm::dot(p.centerDirection(), light.direction), -1.0, 1.0));
          active[r] = toCentre - p.angularRadius() <= outer + 1e-9;
        }
      }
      views = fitRegions(light, lv, meshes, regions, active, false, nearAtApex, scratch);
    }
  }
  for (ViewDraft& v : views)
    v.flux *= light.power;
  return views;
}

// What an area light's views must cover, as stand-in specular meshes (indexed like
// visibility.specularInstances, only the visible ones filled). The runtime starts each ray of an
// area view at a point p of the emitter, within `radius` of the centroid c, in the texel's
// direction; a ray from p toward a target point t has the direction t - p = (t - (p - c)) - c,
// from c toward a point of t's ball of radius `radius`. So the views, fitted from c like a point
// light's, cover each visible instance's bounds enlarged by the radius (its Minkowski sum with the
// ball lies in the box grown by the radius), as the box's 12 triangles. A flat one-sided emitter
// sends nothing behind its plane: the boxes are clipped to the half-space dot(q - c, n) >= 0
// (directions at or behind the plane carry cos <= 0).
struct AreaTargets {
  std::vector<SpecularMesh> meshes;
  bool around = false;  // the centroid is inside a grown box: targets come arbitrarily close
};
AreaTargets areaLightTargets(const LightModel& light, bool frontOnly, const VisibilityResult& vis,
                             const LightVisibility& lv) {
  static constexpr int kBoxTriangles[12][3] = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6},
                                               {0, 1, 5}, {0, 5, 4}, {2, 6, 7}, {2, 7, 3},
                                               {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  AreaTargets targets;
  targets.meshes.resize(vis.specularInstances.size());
  std::vector<glm::dvec3> polygon, scratch;
  for (uint32_t k : lv.visibleInstances) {
    const SpecularInstance& si = vis.specularInstances[k];
    const glm::dvec3 lo = glm::dvec3(si.boundsMin) - light.radius;
    const glm::dvec3 hi = glm::dvec3(si.boundsMax) + light.radius;
    targets.around = targets.around || (glm::all(glm::greaterThan(light.position, lo)) &&
                                        glm::all(glm::lessThan(light.position, hi)));
    glm::dvec3 corners[8];
    for (int c = 0; c < 8; ++c)
      corners[c] = glm::dvec3(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
    SpecularMesh& mesh = targets.meshes[k];
    for (const auto& tri : kBoxTriangles) {
      polygon.assign({corners[tri[0]] - light.position, corners[tri[1]] - light.position,
                      corners[tri[2]] - light.position});
      if (frontOnly) detail::clipToHalfSpace(polygon, light.direction, scratch);
      // A fan: the clipped triangle is convex.
      const uint32_t first = static_cast<uint32_t>(mesh.positions.size());
      for (const glm::dvec3& q : polygon)
        mesh.positions.push_back(q + light.position);
      for (uint32_t v = 2; v < polygon.size(); ++v)
        mesh.indices.insert(mesh.indices.end(), {first, first + v - 1, first + v});
    }
  }
  return targets;
}

formats::Mat4 toMat4(const glm::dmat4& m) {
  formats::Mat4 out{};
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r)
      out[static_cast<size_t>(c * 4 + r)] = static_cast<float>(m[c][r]);
  }
  return out;
}

uint32_t resolutionFor(double texels, const LayoutOptions& o) {
  const double side = std::sqrt(std::max(0.0, texels));
  uint32_t res = 1;
  while (res <= o.maxResolution && 2.0 * res <= side)
    res *= 2;
  return std::clamp(res, o.minResolution, o.maxResolution);
}

}  // namespace

LayoutResult fitLayouts(const Scene& scene, const VisibilityResult& visibility,
                        const LayoutOptions& options) {
  validateOptions(scene, options);
  detail::validateScene(scene);
  validateVisibility(scene, visibility);
  const uint32_t threads = detail::resolveThreadCount(options.threads);

  std::vector<uint32_t> kept;
  std::vector<bool> needed(visibility.specularInstances.size(), false);
  for (const LightVisibility& lv : visibility.lights) {
    if (lv.cull != formats::CullReason::None) continue;
    kept.push_back(lv.light);
    if (scene.lights[lv.light].type == formats::LightType::Area) continue;  // fitted to bounds
    for (uint32_t k : lv.visibleInstances)
      needed[k] = true;
  }
  std::vector<SpecularMesh> meshes(visibility.specularInstances.size());
  detail::parallelForChunks(threads, meshes.size(), [&](size_t k) {
    if (needed[k])
      meshes[k] = detail::buildSpecularMesh(scene, visibility.specularInstances[k].instance);
  });

  std::vector<std::vector<ViewDraft>> perLight(kept.size());
  std::vector<Scratch> scratch(std::max<size_t>(1, std::min<size_t>(threads, kept.size())));
  detail::parallelForChunks(threads, kept.size(), [&](size_t i, uint32_t worker) {
    const uint32_t l = kept[i];
    const Light& light = scene.lights[l];
    const LightModel model = detail::makeLightModel(light);
    if (light.type == formats::LightType::Area) {
      const bool frontOnly =
          !light.twoSided && emitterShape(scene, light.emitterInstance, light.emitterGeometry).flat;
      const AreaTargets targets =
          areaLightTargets(model, frontOnly, visibility, visibility.lights[l]);
      perLight[i] = fitLight(model, visibility.lights[l], targets.meshes, options, targets.around,
                             scratch[worker]);
    } else {
      perLight[i] = fitLight(model, visibility.lights[l], meshes, options, false, scratch[worker]);
    }
  });

  LayoutResult result;
  for (size_t i = 0; i < kept.size(); ++i) {
    const std::vector<ViewDraft>& views = perLight[i];
    if (views.empty()) {
      throw BakeError(scene.gltfPath, detail::describeLight(scene, kept[i]),
                      "kept, but no view could be fitted (all its specular geometry is at the "
                      "light's position)");
    }
    double extentSum = 0.0;
    for (const ViewDraft& v : views)
      extentSum += v.extent;
    for (const ViewDraft& v : views) {
      formats::LightViewRecord rec;
      rec.light = kept[i];
      rec.projection = v.projection;
      rec.view = toMat4(v.view);
      rec.proj = toMat4(v.proj);
      const double share = extentSum > 0.0 ? v.extent / extentSum : 1.0 / views.size();
      rec.resolution = resolutionFor(share * options.texelBudget, options);
      rec.instances = v.instances;
      result.views.push_back(std::move(rec));
    }
  }

  // Texture arrays: one per resolution, ascending; layers in view order (light, then view).
  std::vector<uint32_t> resolutions;
  for (const formats::LightViewRecord& v : result.views)
    resolutions.push_back(v.resolution);
  std::sort(resolutions.begin(), resolutions.end());
  resolutions.erase(std::unique(resolutions.begin(), resolutions.end()), resolutions.end());
  for (uint32_t res : resolutions)
    result.textureArrays.push_back({res, 0});
  for (formats::LightViewRecord& v : result.views) {
    const size_t a =
        static_cast<size_t>(std::lower_bound(resolutions.begin(), resolutions.end(), v.resolution) -
                            resolutions.begin());
    v.textureArray = static_cast<uint32_t>(a);
    v.layer = result.textureArrays[a].layers++;
  }

  // Ray budgets in proportion to flux, largest-remainder rounding (ties: lower view index), so
  // the budgets sum exactly to the total and a view without flux gets none.
  uint64_t total = options.rayBudget;
  if (total == 0) {
    for (const formats::LightViewRecord& v : result.views) {
      total += static_cast<uint64_t>(v.resolution) * v.resolution;
    }
  }
  std::vector<double> flux;
  for (const std::vector<ViewDraft>& views : perLight) {
    for (const ViewDraft& v : views)
      flux.push_back(v.flux);
  }
  double fluxSum = 0.0;
  for (double f : flux)
    fluxSum += f;
  if (fluxSum > 0.0) {
    std::vector<std::pair<double, size_t>> remainders;
    uint64_t assigned = 0;
    std::vector<uint64_t> budget(flux.size(), 0);
    for (size_t v = 0; v < flux.size(); ++v) {
      const double quota = static_cast<double>(total) * (flux[v] / fluxSum);
      budget[v] = static_cast<uint64_t>(std::floor(quota));
      assigned += budget[v];
      if (flux[v] > 0.0) remainders.emplace_back(quota - std::floor(quota), v);
    }
    std::stable_sort(remainders.begin(), remainders.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (size_t r = 0; r < remainders.size() && assigned < total; ++r, ++assigned) {
      ++budget[remainders[r].second];
    }
    for (size_t v = 0; v < flux.size(); ++v) {
      if (budget[v] > UINT32_MAX) {
        throw BakeError(scene.gltfPath, "layout options",
                        "rayBudget " + std::to_string(total) + " gives view " + std::to_string(v) +
                            " " + std::to_string(budget[v]) + " rays, more than 2^32 - 1");
      }
      result.views[v].rayBudget = static_cast<uint32_t>(budget[v]);
    }
  }
  return result;
}

}  // namespace caustics::bake
