// Mesh cleanup and Morton sort timings on generated UV spheres (seams, poles, no normals: the
// slowest path, with the OpenMesh normal computation), 64k to 1M triangles.
#include <benchmark/benchmark.h>

#include "caustics/bake/mesh_cleanup.h"
#include "caustics/bake/morton.h"
#include "test_meshes.h"

namespace caustics::bake {
namespace {

// segments = 2 * rings gives 2 * segments * (rings - 1) triangles.
Scene sphereScene(uint32_t rings, bool withNormals) {
  Geometry g = test::uvSphere(2 * rings, rings);
  if (withNormals) {
    for (const glm::vec3& p : g.positions) {
      g.normals.push_back(glm::normalize(p));
    }
  }
  return test::sceneWith({std::move(g)}, 1.0f);
}

void cleanup(benchmark::State& state, bool withNormals) {
  const Scene input = sphereScene(static_cast<uint32_t>(state.range(0)), withNormals);
  const size_t triangles = input.meshes[0].geometries[0].indices.size() / 3;
  for (auto _ : state) {
    state.PauseTiming();
    Scene scene = input;
    state.ResumeTiming();
    const CleanupReport report = cleanMeshes(scene);
    benchmark::DoNotOptimize(report.geometries[0].closed);
    if (!report.geometries[0].closed) state.SkipWithError("the sphere must come out closed");
  }
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["triangles/s"] = benchmark::Counter(static_cast<double>(triangles),
                                                     benchmark::Counter::kIsIterationInvariantRate);
}

void BM_CleanupComputeNormals(benchmark::State& state) {
  cleanup(state, false);
}
void BM_CleanupKeepNormals(benchmark::State& state) {
  cleanup(state, true);
}

void BM_MortonSort(benchmark::State& state) {
  const Scene input = sphereScene(static_cast<uint32_t>(state.range(0)), true);
  for (auto _ : state) {
    state.PauseTiming();
    Scene scene = input;
    state.ResumeTiming();
    mortonSortTriangles(scene);
    benchmark::DoNotOptimize(scene.meshes[0].geometries[0].indices.data());
  }
  state.counters["triangles"] =
      static_cast<double>(input.meshes[0].geometries[0].indices.size() / 3);
}

// rings 128 -> 65k triangles, 512 -> 1.05M.
BENCHMARK(BM_CleanupComputeNormals)->Arg(128)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CleanupKeepNormals)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MortonSort)->Arg(512)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace caustics::bake

BENCHMARK_MAIN();
