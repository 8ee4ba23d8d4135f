// Bake time per stage for the scenes given on the command line:
//   caustics-bake-bench [benchmark flags] SCENE.gltf [SCENE.gltf ...]
// Each scene is one benchmark; per-stage times (ms, mean over iterations) are reported as counters.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "caustics/bake/baker.h"

namespace {

void bakeOnce(benchmark::State& state, const std::filesystem::path& scene) {
  std::map<std::string, double> stageMs;
  uint64_t triangles = 0, lights = 0;
  for (auto _ : state) {
    caustics::bake::BakeOptions o;
    o.input = scene;
    caustics::bake::BakeResult r = caustics::bake::bakeScene(o);
    for (const auto& [name, ms] : r.report.at("timings_ms").items())
      stageMs[name] += ms.get<double>();
    triangles = r.report.at("scene").at("triangles").get<uint64_t>();
    lights = r.report.at("lights").size();
    benchmark::DoNotOptimize(r.package.vertices.data());
  }
  for (const auto& [name, ms] : stageMs)
    state.counters[name + "_ms"] = ms / static_cast<double>(state.iterations());
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["lights"] = static_cast<double>(lights);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::vector<std::filesystem::path> scenes;
  for (int i = 1; i < argc; ++i)
    scenes.emplace_back(argv[i]);
  if (scenes.empty()) {
    std::fprintf(stderr, "usage: caustics-bake-bench [benchmark flags] SCENE.gltf...\n");
    return 2;
  }
  for (const auto& s : scenes)
    benchmark::RegisterBenchmark(("bake/" + s.stem().string()).c_str(),
                                 [s](benchmark::State& st) { bakeOnce(st, s); })
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MinTime(1.0);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
