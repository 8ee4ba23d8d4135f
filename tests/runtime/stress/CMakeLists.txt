# Numerical-stability stress suite (issue 5): bake + full Renderer on tiny scenes at the
# numerical edges (IOR 1/1.0001/3, TIR, grazing, degenerate/sliver triangles, flipped normals,
# open glass, coplanar surfaces, scales 1e-3..1e4, offset 1e5, intensities 0 and 1e9).
caustics_add_test(runtime_stress_test
  SOURCES ../vk_test_env.cpp ../caustics/caustic_harness.cpp stress_test.cpp
  LIBS caustics_passes caustics_scene caustics_bake_core caustics_image nlohmann_json::nlohmann_json)
add_dependencies(runtime_stress_test caustics_pass_shaders)
target_compile_definitions(runtime_stress_test PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
target_include_directories(runtime_stress_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders
                           ${CMAKE_SOURCE_DIR}/tests/runtime ${CMAKE_SOURCE_DIR}/tests/runtime/caustics)
