# caustics-bench --quick end to end (lavapipe): the sweep's CSV/SVG and the properties they must
# show (error vs rays per texel, ray counts, culled lights).
caustics_add_test(bench_quick_test SOURCES bench_quick_test.cpp LIBS caustics_warnings)
target_compile_definitions(bench_quick_test PRIVATE
  CAUSTICS_BENCH_EXE="$<TARGET_FILE:caustics-bench>"
  CAUSTICS_TOOLS_DIR="$<TARGET_FILE_DIR:caustics-bench>")
add_dependencies(bench_quick_test caustics-bench caustics-scenegen caustics-bake
                 caustics_pass_shaders)
