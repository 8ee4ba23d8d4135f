caustics_add_test(caustics_bake_mesh_test
  SOURCES mesh_cleanup_test.cpp morton_test.cpp classify_test.cpp emitters_test.cpp
  LIBS caustics_bake_mesh)

# Not a test: times cleanup and Morton sorting on generated meshes up to 1M triangles.
#   build-x/bin/caustics_bake_mesh_bench --benchmark_filter=.
find_package(benchmark REQUIRED)
add_executable(caustics_bake_mesh_bench mesh_cleanup_bench.cpp)
target_link_libraries(caustics_bake_mesh_bench PRIVATE caustics_bake_mesh benchmark::benchmark
                      caustics_warnings)
