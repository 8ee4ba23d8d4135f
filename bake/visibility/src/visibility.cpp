// computeVisibility: area-weighted samples on specular surfaces, shadow rays to every light
// (Embree, robust mode), culling and the share of each light's flux that reaches specular surfaces.
// Method and conventions: docs/bake-visibility.md.
#include "caustics/bake/visibility.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "caustics/bake/emitters.h"
#include "caustics/bake/error.h"
#include "occluder_scene.h"
#include "parallel.h"
#include "pcg32.h"
#include "scene_access.h"

namespace caustics::bake {
namespace {

using detail::LightModel;
using detail::WorldGeometry;

// Shadow rays per work item. Fixed (never derived from the thread count) so results are the same
// for any number of threads; large enough to amortize the scheduling, small enough to balance.
constexpr uint32_t kChunkSamples = 2048;
// Origin offset floor, in units of FLT_EPSILON * max|coordinate| (>= one float spacing there):
// rounding the offset origin to float moves it at most sqrt(3)/2 spacings, and Embree's robust
// triangle test works on vertex - origin differences, exact for nearby floats (Sterbenz), so its
// own error scales with the triangle, not the coordinates. 4 leaves a 4x margin
// (docs/bake-visibility.md, "Robust offsets"; tests: 0 fails at an offset of 1e5, 1 passes).
constexpr double kOffsetUlps = 4.0;
constexpr uint32_t kMaxSamples = 1u << 24;

struct SurfaceSample {
  glm::dvec3 position;
  glm::dvec3 normal;  // unit geometric normal of the world-space float triangle
  double area;        // surface area this sample stands for
  uint32_t specularInstance;
};

// Per specular instance: the world geometries it samples from and a CDF over their triangles.
struct SamplingTable {
  std::vector<uint32_t> geometries;     // indices into the WorldGeometry list
  std::vector<uint64_t> firstTriangle;  // per geometry, prefix count; back() = triangle count
  std::vector<double> cdf;              // cumulative world-space area per triangle
};

double maxAbs(const glm::dvec3& p) {
  return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)});
}

void validateOptions(const Scene& scene, const VisibilityOptions& o) {
  auto fail = [&](const std::string& what) {
    throw BakeError(scene.gltfPath, "visibility options", what);
  };
  if (o.samples == 0 || o.samples > kMaxSamples) {
    fail("samples is " + std::to_string(o.samples) + " (must be in [1, " +
         std::to_string(kMaxSamples) + "])");
  }
  if (o.minSamplesPerInstance == 0 || o.minSamplesPerInstance > 65536) {
    fail("minSamplesPerInstance is " + std::to_string(o.minSamplesPerInstance) +
         " (must be in [1, 65536])");
  }
  if (!std::isfinite(o.relativeOffset) || o.relativeOffset < 0.0f || o.relativeOffset > 1e-2f) {
    fail("relativeOffset is " + std::to_string(o.relativeOffset) + " (must be in [0, 0.01])");
  }
  if (o.emitterSamples == 0 || o.emitterSamples > 65536) {
    fail("emitterSamples is " + std::to_string(o.emitterSamples) + " (must be in [1, 65536])");
  }
  if (o.raysPerAreaSample == 0 || o.raysPerAreaSample > 8) {
    fail("raysPerAreaSample is " + std::to_string(o.raysPerAreaSample) + " (must be in [1, 8])");
  }
  if (o.threads > 1024) fail("threads is " + std::to_string(o.threads) + " (must be <= 1024)");
}

// World-space copies of every triangle list, with the bounds of each one's indexed vertices.
struct WorldScene {
  std::vector<WorldGeometry> geometries;
  std::vector<glm::dvec3> lo, hi;  // per geometry
  glm::dvec3 boundsMin{0.0}, boundsMax{0.0};
};

WorldScene buildWorldScene(const Scene& scene, uint32_t threads) {
  WorldScene w;
  for (uint32_t i = 0; i < scene.instances.size(); ++i) {
    const Mesh& mesh = scene.meshes[scene.instances[i].mesh];
    for (uint32_t g = 0; g < mesh.geometries.size(); ++g) {
      if (mesh.geometries[g].indices.empty()) continue;
      WorldGeometry wg;
      wg.instance = i;
      wg.geometry = g;
      w.geometries.push_back(std::move(wg));
    }
  }
  const size_t count = w.geometries.size();
  w.lo.assign(count, glm::dvec3(std::numeric_limits<double>::infinity()));
  w.hi.assign(count, -glm::dvec3(std::numeric_limits<double>::infinity()));
  detail::parallelForChunks(threads, count, [&](size_t k) {
    WorldGeometry& wg = w.geometries[k];
    const Instance& inst = scene.instances[wg.instance];
    const Geometry& geom = scene.meshes[inst.mesh].geometries[wg.geometry];
    const glm::dmat4 m(inst.transform);
    wg.xyz.resize(geom.positions.size() * 3 + 1, 0.0f);
    for (size_t v = 0; v < geom.positions.size(); ++v) {
      const glm::dvec3 p = detail::toWorld(m, geom.positions[v]);
      wg.xyz[3 * v + 0] = static_cast<float>(p.x);
      wg.xyz[3 * v + 1] = static_cast<float>(p.y);
      wg.xyz[3 * v + 2] = static_cast<float>(p.z);
    }
    glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-lo);
    for (uint32_t idx : geom.indices) {
      const glm::vec3 p = wg.vertex(idx);
      lo = glm::min(lo, p), hi = glm::max(hi, p);
    }
    w.lo[k] = glm::dvec3(lo), w.hi[k] = glm::dvec3(hi);
  });
  if (count > 0) {
    w.boundsMin = w.lo[0], w.boundsMax = w.hi[0];
    for (size_t k = 1; k < count; ++k) {
      w.boundsMin = glm::min(w.boundsMin, w.lo[k]), w.boundsMax = glm::max(w.boundsMax, w.hi[k]);
    }
  }
  return w;
}

// Splits `total` samples over instances in proportion to area, with a floor per instance
// (largest-remainder rounding, ties to the lower index: deterministic).
std::vector<uint32_t> allocateSamples(const std::vector<double>& areas, uint32_t total,
                                      uint32_t floorPerInstance) {
  std::vector<uint32_t> counts(areas.size(), 0);
  double areaSum = 0.0;
  for (double a : areas)
    areaSum += a;
  if (areaSum <= 0.0) return counts;
  std::vector<std::pair<double, uint32_t>> remainders;
  uint64_t assigned = 0;
  for (uint32_t k = 0; k < areas.size(); ++k) {
    if (areas[k] <= 0.0) continue;
    const double quota = static_cast<double>(total) * areas[k] / areaSum;
    const double whole = std::floor(quota);
    counts[k] = std::max(floorPerInstance, static_cast<uint32_t>(whole));
    assigned += counts[k];
    if (counts[k] == static_cast<uint32_t>(whole)) remainders.emplace_back(quota - whole, k);
  }
  if (assigned < total) {
    std::stable_sort(remainders.begin(), remainders.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    for (size_t r = 0; r < remainders.size() && assigned < total; ++r, ++assigned) {
      ++counts[remainders[r].second];
    }
  }
  return counts;
}

// Stratified (by cumulative area) uniform-area samples, instance by instance: consecutive samples
// are neighbours on the surface, which keeps ray packets coherent.
std::vector<SurfaceSample> sampleSurfaces(const std::vector<WorldGeometry>& world,
                                          const std::vector<SamplingTable>& tables,
                                          const std::vector<uint32_t>& counts, const Scene& scene,
                                          uint64_t seed) {
  uint64_t total = 0;
  for (uint32_t c : counts)
    total += c;
  std::vector<SurfaceSample> samples;
  samples.reserve(total);
  detail::Pcg32 rng(seed);
  for (uint32_t k = 0; k < tables.size(); ++k) {
    const SamplingTable& t = tables[k];
    if (counts[k] == 0) continue;
    const double area = t.cdf.back();
    const double areaPerSample = area / counts[k];
    const double below = std::nextafter(area, 0.0);
    for (uint32_t j = 0; j < counts[k]; ++j) {
      const double u = std::min(below, (j + rng.uniform()) / counts[k] * area);
      const uint64_t tri =
          static_cast<uint64_t>(std::upper_bound(t.cdf.begin(), t.cdf.end(), u) - t.cdf.begin());
      const size_t g = static_cast<size_t>(
          std::upper_bound(t.firstTriangle.begin(), t.firstTriangle.end(), tri) -
          t.firstTriangle.begin() - 1);
      const WorldGeometry& wg = world[t.geometries[g]];
      const Geometry& geom =
          scene.meshes[scene.instances[wg.instance].mesh].geometries[wg.geometry];
      const size_t local = static_cast<size_t>(tri - t.firstTriangle[g]);
      const glm::dvec3 v0(wg.vertex(geom.indices[3 * local + 0]));
      const glm::dvec3 v1(wg.vertex(geom.indices[3 * local + 1]));
      const glm::dvec3 v2(wg.vertex(geom.indices[3 * local + 2]));
      // Uniform on the triangle (Turk 1990 / pbrt's SampleUniformTriangle, square-root form).
      const double s = std::sqrt(rng.uniform());
      const double r2 = rng.uniform();
      const double b1 = r2 * s;
      const double b2 = s - b1;
      const double b0 = 1.0 - s;
      SurfaceSample sample;
      sample.position = b0 * v0 + b1 * v1 + b2 * v2;
      sample.normal = glm::normalize(glm::cross(v1 - v0, v2 - v0));
      sample.area = areaPerSample;
      sample.specularInstance = k;
      samples.push_back(sample);
    }
  }
  return samples;
}

// The area of an axis-aligned box's shadow on a plane perpendicular to unit d: the box is convex,
// so it is half the box's surface area seen along d: |dx| ey ez + |dy| ex ez + |dz| ex ey.
double boxShadowArea(const glm::dvec3& extent, const glm::dvec3& d) {
  return std::abs(d.x) * extent.y * extent.z + std::abs(d.y) * extent.x * extent.z +
         std::abs(d.z) * extent.x * extent.y;
}

// The ray offset at a point: relative to the scene size plus a floor in ulps of its coordinates
// ("Robust offsets").
double offsetAt(const glm::dvec3& p, double sceneOffset) {
  return sceneOffset + kOffsetUlps * static_cast<double>(FLT_EPSILON) * maxAbs(p);
}

// The shadow ray from sample `s` to the point `target` (a punctual light, a point of an area
// light): the origin offset along the geometric normal toward the target's side (specular
// surfaces are lit from either side), the far end shortened by the same offset at the target, so
// the ray cannot hit a surface the target sits on (an emitter's own triangles: a relative tmin
// from the light's side). False when the target is within the offset of the surface.
bool segmentTo(const glm::dvec3& target, const SurfaceSample& s, double cosTheta,
               double sceneOffset, glm::vec3& org, glm::vec3& dir, float& tfar) {
  const double eps = offsetAt(s.position, sceneOffset);
  const glm::dvec3 origin = s.position + (cosTheta > 0.0 ? eps : -eps) * s.normal;
  const glm::dvec3 span = target - origin;
  const double length = glm::length(span);
  const double t = length - std::max(eps, offsetAt(target, sceneOffset));
  if (!(t > 0.0)) return false;
  org = glm::vec3(origin);
  dir = glm::vec3(span / length);
  tfar = static_cast<float>(t);
  return true;
}

// Prepares one shadow ray from `s` toward a punctual light; returns the sample's weight (0: the
// light cannot reach it whatever the occluders, no ray).
double setupShadowRay(const LightModel& light, const SurfaceSample& s, double sceneOffset,
                      glm::vec3& org, glm::vec3& dir, float& tfar) {
  if (light.type == formats::LightType::Directional) {
    const glm::dvec3 toLight = -light.direction;
    const double cosTheta = glm::dot(s.normal, toLight);
    if (cosTheta == 0.0) return 0.0;
    const double eps = offsetAt(s.position, sceneOffset);
    const glm::dvec3 origin = s.position + (cosTheta > 0.0 ? eps : -eps) * s.normal;
    org = glm::vec3(origin);
    dir = glm::vec3(toLight);
    tfar = std::numeric_limits<float>::infinity();
    return s.area * std::abs(cosTheta);
  }
  const glm::dvec3 toLight = light.position - s.position;
  const double dist2 = glm::dot(toLight, toLight);
  const double dist = std::sqrt(dist2);
  if (dist == 0.0) return 0.0;
  if (light.range > 0.0 && dist > light.range) return 0.0;
  const glm::dvec3 unit = toLight / dist;
  const double cosTheta = glm::dot(s.normal, unit);
  if (cosTheta == 0.0) return 0.0;
  double falloff = 1.0;
  if (light.type == formats::LightType::Spot) {
    falloff = detail::spotFalloff(light, glm::dot(-unit, light.direction));
    if (falloff <= 0.0) return 0.0;
  }
  if (!segmentTo(light.position, s, cosTheta, sceneOffset, org, dir, tfar)) return 0.0;
  return s.area * std::abs(cosTheta) * falloff / dist2;
}

// One of a specular sample's rays to an area light, to emitter point `e`: the pair's share of the
// emitter-to-surface form factor times both areas, (A_e / rays) cos_e |cos_s| A_s / d^2 (m^2 sr;
// Lambertian emission of radiance L gives the flux L * weight). 0 when `e` emits away from the
// sample (one-sided: cos_e <= 0, the front face only) or the sample is edge-on.
double setupAreaShadowRay(const LightModel& light, const EmitterSample& e, const SurfaceSample& s,
                          double sceneOffset, uint32_t rays, glm::vec3& org, glm::vec3& dir,
                          float& tfar) {
  const glm::dvec3 toLight = e.position - s.position;
  const double dist2 = glm::dot(toLight, toLight);
  if (dist2 == 0.0) return 0.0;
  const glm::dvec3 unit = toLight / std::sqrt(dist2);
  const double cosEmitter = -glm::dot(e.normal, unit);
  if (light.twoSided ? cosEmitter == 0.0 : !(cosEmitter > 0.0)) return 0.0;
  const double cosTheta = glm::dot(s.normal, unit);
  if (cosTheta == 0.0) return 0.0;
  if (!segmentTo(e.position, s, cosTheta, sceneOffset, org, dir, tfar)) return 0.0;
  return light.area / rays * std::abs(cosEmitter) * std::abs(cosTheta) * s.area / dist2;
}

// The emitter point of a specular sample's k-th ray: a multiplicative hash (Knuth) spreads the
// consecutive samples of one instance over the whole emitter.
size_t emitterPointFor(size_t sample, uint32_t k, uint32_t rays, size_t points) {
  const uint64_t i = (static_cast<uint64_t>(sample) * rays + k) * 2654435761ull;
  return static_cast<size_t>(i % points);
}

}  // namespace

VisibilityResult computeVisibility(const Scene& scene, const VisibilityOptions& options) {
  validateOptions(scene, options);
  detail::validateScene(scene);
  const uint32_t threads = detail::resolveThreadCount(options.threads);

  const WorldScene worldScene = buildWorldScene(scene, threads);
  const std::vector<WorldGeometry>& world = worldScene.geometries;
  const glm::dvec3 sceneExtent = worldScene.boundsMax - worldScene.boundsMin;
  const double sceneDiagonal = glm::length(sceneExtent);

  // Specular instances, their bounds, areas and sampling tables. Triangle areas in parallel, the
  // per-instance prefix sums in order.
  std::vector<std::vector<double>> triangleAreas(world.size());
  detail::parallelForChunks(threads, world.size(), [&](size_t w) {
    const WorldGeometry& wg = world[w];
    const Geometry& geom = scene.meshes[scene.instances[wg.instance].mesh].geometries[wg.geometry];
    if (!detail::isSpecularClass(scene.materials[geom.material].cls)) return;
    std::vector<double>& out = triangleAreas[w];
    out.resize(geom.indices.size() / 3);
    for (size_t t = 0; t < out.size(); ++t) {
      const glm::dvec3 a(wg.vertex(geom.indices[3 * t]));
      const glm::dvec3 b(wg.vertex(geom.indices[3 * t + 1]));
      const glm::dvec3 c(wg.vertex(geom.indices[3 * t + 2]));
      out[t] = 0.5 * glm::length(glm::cross(b - a, c - a));
    }
  });
  VisibilityResult result;
  std::vector<SamplingTable> tables;
  {
    uint32_t current = UINT32_MAX;
    for (uint32_t w = 0; w < world.size(); ++w) {
      const WorldGeometry& wg = world[w];
      const Geometry& geom =
          scene.meshes[scene.instances[wg.instance].mesh].geometries[wg.geometry];
      const formats::MaterialClass cls = scene.materials[geom.material].cls;
      if (!detail::isSpecularClass(cls)) continue;
      if (current != wg.instance) {
        current = wg.instance;
        SpecularInstance si;
        si.instance = wg.instance;
        si.cls = formats::MaterialClass::Mixed;
        si.boundsMin = glm::vec3(worldScene.lo[w]);
        si.boundsMax = glm::vec3(worldScene.hi[w]);
        result.specularInstances.push_back(si);
        tables.emplace_back();
        tables.back().firstTriangle.push_back(0);
      }
      SpecularInstance& si = result.specularInstances.back();
      if (cls == formats::MaterialClass::Specular) si.cls = cls;
      si.boundsMin = glm::min(si.boundsMin, glm::vec3(worldScene.lo[w]));
      si.boundsMax = glm::max(si.boundsMax, glm::vec3(worldScene.hi[w]));
      SamplingTable& t = tables.back();
      t.geometries.push_back(w);
      double area = t.cdf.empty() ? 0.0 : t.cdf.back();
      for (double a : triangleAreas[w]) {
        area += a;
        t.cdf.push_back(area);
      }
      t.firstTriangle.push_back(t.cdf.size());
    }
  }
  std::vector<double> areas;
  for (size_t k = 0; k < tables.size(); ++k) {
    areas.push_back(tables[k].cdf.back());
    result.specularInstances[k].area = static_cast<float>(areas.back());
  }

  // Culling that needs no rays. Area lights get their emitter points here: an emitter without
  // area (its light's `area` notwithstanding) emits nothing.
  result.lights.resize(scene.lights.size());
  std::vector<LightModel> models;
  std::vector<std::vector<EmitterSample>> emitterPoints(scene.lights.size());
  std::vector<uint32_t> traced;  // lights that need shadow rays
  for (uint32_t l = 0; l < scene.lights.size(); ++l) {
    LightVisibility& lv = result.lights[l];
    lv.light = l;
    const Light& light = scene.lights[l];
    models.push_back(detail::makeLightModel(light));
    if (light.type == formats::LightType::Area && models.back().emits) {
      emitterPoints[l] = sampleEmitter(scene, light.emitterInstance, light.emitterGeometry,
                                       options.emitterSamples);
    }
    if (!models.back().emits ||
        (light.type == formats::LightType::Area && emitterPoints[l].empty())) {
      lv.cull = formats::CullReason::ZeroIntensity;
    } else if (result.specularInstances.empty()) {
      lv.cull = formats::CullReason::NoSpecularInScene;
    } else {
      traced.push_back(l);
    }
  }
  if (traced.empty()) return result;

  const std::vector<uint32_t> counts =
      allocateSamples(areas, options.samples, options.minSamplesPerInstance);
  const std::vector<SurfaceSample> samples =
      sampleSurfaces(world, tables, counts, scene, options.seed);

  // How many rays each sample sends: one per punctual light, raysPerAreaSample per area light.
  std::vector<uint32_t> raysPerSample(traced.size(), 1);
  for (size_t t = 0; t < traced.size(); ++t) {
    if (!emitterPoints[traced[t]].empty()) raysPerSample[t] = options.raysPerAreaSample;
  }

  // lit[t * samples.size() + s]: bit k is set when traced light t reaches sample s by its k-th
  // ray (punctual lights: one ray, bit 0; the weights are recomputed in the reduction rather
  // than stored).
  std::vector<uint8_t> lit(traced.size() * samples.size(), 0);
  const double sceneOffset = static_cast<double>(options.relativeOffset) * sceneDiagonal;
  if (!samples.empty()) {
    const detail::OccluderScene occluders(scene, world, threads);
    const size_t chunksPerLight = (samples.size() + kChunkSamples - 1) / kChunkSamples;
    detail::parallelForChunks(threads, traced.size() * chunksPerLight, [&](size_t chunk) {
      const size_t t = chunk / chunksPerLight;
      const LightModel& light = models[traced[t]];
      const std::vector<EmitterSample>& emitter = emitterPoints[traced[t]];
      const uint32_t raysEach = raysPerSample[t];
      const size_t begin = (chunk % chunksPerLight) * kChunkSamples;
      const size_t end = std::min(samples.size(), begin + kChunkSamples);
      uint8_t* out = lit.data() + t * samples.size();
      RTCIntersectContext context;
      rtcInitIntersectContext(&context);
      for (size_t first = begin; first < end; first += 16) {
        for (uint32_t k = 0; k < raysEach; ++k) {
          RTCRay16 rays;
          alignas(64) int valid[16];
          bool any = false;
          for (int i = 0; i < 16; ++i) {
            const size_t s = first + static_cast<size_t>(i);
            glm::vec3 org(0.0f), dir(0.0f, 0.0f, 1.0f);
            float tfar = -1.0f;
            const bool candidate =
                s < end &&
                (emitter.empty()
                     ? setupShadowRay(light, samples[s], sceneOffset, org, dir, tfar)
                     : setupAreaShadowRay(light,
                                          emitter[emitterPointFor(s, k, raysEach, emitter.size())],
                                          samples[s], sceneOffset, raysEach, org, dir, tfar)) > 0.0;
            valid[i] = candidate ? -1 : 0;
            any = any || candidate;
            rays.org_x[i] = org.x;
            rays.org_y[i] = org.y;
            rays.org_z[i] = org.z;
            rays.dir_x[i] = dir.x;
            rays.dir_y[i] = dir.y;
            rays.dir_z[i] = dir.z;
            rays.tnear[i] = 0.0f;
            rays.tfar[i] = candidate ? tfar : -1.0f;
            rays.time[i] = 0.0f;
            rays.mask[i] = 0xFFFFFFFFu;
            rays.id[i] = static_cast<unsigned>(i);
            rays.flags[i] = 0;
          }
          if (!any) continue;
          rtcOccluded16(valid, occluders.handle(), &context, &rays);
          for (int i = 0; i < 16; ++i) {
            // Embree marks an occluded ray by setting tfar to -inf.
            if (valid[i] && rays.tfar[i] != -std::numeric_limits<float>::infinity()) {
              out[first + static_cast<size_t>(i)] |= static_cast<uint8_t>(1u << k);
            }
          }
        }
      }
    });
    occluders.check("rtcOccluded16");
  }

  // Reductions in sample order, one light per chunk: identical sums for any thread count.
  detail::parallelForChunks(threads, traced.size(), [&](size_t t) {
    LightVisibility& lv = result.lights[traced[t]];
    const LightModel& light = models[traced[t]];
    const std::vector<EmitterSample>& emitter = emitterPoints[traced[t]];
    const uint32_t raysEach = raysPerSample[t];
    const uint8_t* isLit = lit.data() + t * samples.size();
    double sum = 0.0;
    lv.samples.reserve(static_cast<size_t>(
        std::count_if(isLit, isLit + samples.size(), [](uint8_t m) { return m != 0; })));
    std::vector<uint8_t> seen(result.specularInstances.size(), 0);
    for (size_t s = 0; s < samples.size(); ++s) {
      if (!isLit[s]) continue;
      glm::vec3 org, dir;
      float tfar;
      double w = 0.0;
      if (emitter.empty()) {
        w = setupShadowRay(light, samples[s], sceneOffset, org, dir, tfar);
      } else {
        for (uint32_t k = 0; k < raysEach; ++k) {
          if (!(isLit[s] >> k & 1u)) continue;
          w += setupAreaShadowRay(light, emitter[emitterPointFor(s, k, raysEach, emitter.size())],
                                  samples[s], sceneOffset, raysEach, org, dir, tfar);
        }
      }
      sum += w;
      seen[samples[s].specularInstance] = 1;
      lv.samples.push_back(
          {glm::vec3(samples[s].position), samples[s].specularInstance, static_cast<float>(w)});
    }
    for (uint32_t k = 0; k < seen.size(); ++k) {
      if (seen[k]) lv.visibleInstances.push_back(k);
    }
    if (lv.samples.empty()) {
      lv.cull = formats::CullReason::NoSpecularVisible;
      return;
    }
    // The share's denominator is what the light emits in total, in the weight's own measure:
    // point: the full sphere (4 pi sr); spot: the falloff-weighted cone; directional: the scene's
    // bounding-box shadow (everything the sun can light); area: pi A (times 2 two-sided), the
    // Lambertian emitter's power per unit radiance.
    double denominator = 0.0;
    switch (light.type) {
      case formats::LightType::Point:
        denominator = 4.0 * std::numbers::pi;
        break;
      case formats::LightType::Spot:
        denominator = detail::spotFalloffSolidAngle(light);
        break;
      case formats::LightType::Directional:
        denominator = boxShadowArea(sceneExtent, light.direction);
        break;
      case formats::LightType::Area:
        denominator = areaLightPowerPerRadiance(scene.lights[traced[t]]);
        break;
    }
    lv.specularFluxShare =
        denominator > 0.0 ? static_cast<float>(std::min(1.0, sum / denominator)) : 1.0f;
  });
  return result;
}

}  // namespace caustics::bake
