caustics_add_test(caustics_bake_visibility_test
  SOURCES visibility_test.cpp layout_test.cpp layout_math_test.cpp
  LIBS caustics_bake_visibility caustics_bake_mesh)
# layout_math_test exercises the module's internal geometry directly.
target_include_directories(caustics_bake_visibility_test PRIVATE
  ${CMAKE_SOURCE_DIR}/bake/visibility/src)

# Not a test: times computeVisibility/fitLayouts on generated scenes up to 1M triangles, 16 lights.
#   build-x/bin/caustics_bake_visibility_bench --benchmark_filter=.
find_package(benchmark REQUIRED)
add_executable(caustics_bake_visibility_bench visibility_bench.cpp)
target_link_libraries(caustics_bake_visibility_bench PRIVATE caustics_bake_visibility caustics_bake_mesh
                      benchmark::benchmark caustics_warnings)
