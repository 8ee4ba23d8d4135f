// Times computeVisibility and fitLayouts on a generated atrium: a diffuse box room with a grid of
// spheres (half mirror or glass, half diffuse) and 4 or 16 mixed lights.
//   caustics_bake_visibility_bench --benchmark_filter=.
#include <cmath>
#include <string>

#include <benchmark/benchmark.h>
#include <glm/gtc/matrix_transform.hpp>

#include "caustics/bake/layout.h"
#include "caustics/bake/visibility.h"
#include "test_scenes.h"

namespace caustics::bake {
namespace {

using test::MaterialClass;

// spheres x (2 * rings * segments) triangles plus the room.
Scene atrium(uint32_t spheres, uint32_t rings, uint32_t segments, uint32_t lights) {
  Scene s;
  const uint32_t paint = test::addMaterial(s, "paint", MaterialClass::Diffuse);
  const uint32_t mirror = test::addMaterial(s, "mirror", MaterialClass::Specular);
  const uint32_t glass = test::addMaterial(s, "glass", MaterialClass::Specular);
  const uint32_t lacquer = test::addMaterial(s, "lacquer", MaterialClass::Mixed);
  test::addRect(s, "floor", paint, {0, 0, 0}, {0, 1, 0}, 40, 40, 64);
  test::addRect(s, "ceiling", paint, {0, 20, 0}, {0, -1, 0}, 40, 40, 64);
  test::addRect(s, "wallE", paint, {20, 10, 0}, {-1, 0, 0}, 40, 20, 32);
  test::addRect(s, "wallW", paint, {-20, 10, 0}, {1, 0, 0}, 40, 20, 32);
  test::addRect(s, "wallN", paint, {0, 10, -20}, {0, 0, 1}, 40, 20, 32);
  const uint32_t materials[4] = {mirror, paint, glass, lacquer};
  uint32_t meshes[4];
  for (int m = 0; m < 4; ++m) {
    meshes[m] = test::addMesh(s, "ball" + std::to_string(m),
                              test::sphereGeometry(materials[m], 1.0f, rings, segments));
  }
  const uint32_t side = static_cast<uint32_t>(std::ceil(std::sqrt(spheres)));
  for (uint32_t i = 0; i < spheres; ++i) {
    const float x = -16.0f + 32.0f * static_cast<float>(i % side) / static_cast<float>(side);
    const float z = -16.0f + 32.0f * static_cast<float>(i / side) / static_cast<float>(side);
    const float y = 1.0f + 3.0f * static_cast<float>(i % 5);
    test::addInstance(s, "ball" + std::to_string(i), meshes[i % 4],
                      glm::translate(glm::mat4(1.0f), glm::vec3(x, y, z)));
  }
  for (uint32_t l = 0; l < lights; ++l) {
    const float a = 6.2831853f * static_cast<float>(l) / static_cast<float>(lights);
    const glm::vec3 p(12.0f * std::cos(a), 18.0f - static_cast<float>(l % 3), 12.0f * std::sin(a));
    const std::string name = "light" + std::to_string(l);
    switch (l % 4) {
      case 0:
      case 1:
        s.lights.push_back(test::pointLight(name, p));
        break;
      case 2:
        s.lights.push_back(test::spotLight(name, p, -p, 0.7f, 0.5f));
        break;
      default:
        s.lights.push_back(test::directionalLight(name, {0.3f * std::cos(a), -1, 0.3f}));
        break;
    }
  }
  return s;
}

size_t triangles(const Scene& s) {
  size_t n = 0;
  for (const Instance& i : s.instances) {
    for (const Geometry& g : s.meshes[i.mesh].geometries)
      n += g.indices.size() / 3;
  }
  return n;
}

void BM_ComputeVisibility(benchmark::State& state) {
  const Scene s =
      atrium(static_cast<uint32_t>(state.range(0)), 48, 104, static_cast<uint32_t>(state.range(1)));
  VisibilityOptions o;
  o.threads = 2;
  for (auto _ : state)
    benchmark::DoNotOptimize(computeVisibility(s, o));
  state.counters["triangles"] = static_cast<double>(triangles(s));
  state.counters["lights"] = static_cast<double>(s.lights.size());
}
// 10 spheres ~ 100k triangles with 4 lights (the atrium); 100 ~ 1M with 16 (the stress variant).
BENCHMARK(BM_ComputeVisibility)
    ->Args({10, 4})
    ->Args({100, 16})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // "CPU" is then both threads' time: less sensitive to load
    ->UseRealTime();

void BM_FitLayouts(benchmark::State& state) {
  const Scene s =
      atrium(static_cast<uint32_t>(state.range(0)), 48, 104, static_cast<uint32_t>(state.range(1)));
  VisibilityOptions vo;
  vo.threads = 2;
  const VisibilityResult vis = computeVisibility(s, vo);
  LayoutOptions lo;
  lo.threads = 2;
  size_t views = 0;
  for (auto _ : state) {
    const LayoutResult layout = fitLayouts(s, vis, lo);
    views = layout.views.size();
    benchmark::DoNotOptimize(layout);
  }
  state.counters["views"] = static_cast<double>(views);
}
BENCHMARK(BM_FitLayouts)
    ->Args({10, 4})
    ->Args({100, 16})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // "CPU" is then both threads' time: less sensitive to load
    ->UseRealTime();

}  // namespace
}  // namespace caustics::bake

BENCHMARK_MAIN();
