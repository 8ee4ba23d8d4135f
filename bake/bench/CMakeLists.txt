# bake/bench: Google Benchmark of the bake pipeline (scripts/bench_bake.sh runs it).
find_package(benchmark REQUIRED)
add_executable(caustics-bake-bench bake_benchmark.cpp)
target_link_libraries(caustics-bake-bench PRIVATE caustics_bake_core benchmark::benchmark caustics_warnings)
