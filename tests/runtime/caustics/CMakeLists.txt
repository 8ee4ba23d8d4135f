# Caustic passes (light_maps, caustic_trace) on a validated device: analytic mirror, glass-sphere
# focus, metal-ring cusp, determinism, convergence, skipping. See docs/runtime.md.
caustics_add_shaders(caustics_caustic_test_shaders SOURCES
  ${CMAKE_SOURCE_DIR}/shaders/tests/caustics_gbuffer.rgen.glsl)

# stb_image_write: the textured-receiver test writes its texture (implementation in libstb).
pkg_check_modules(CAUSTICS_CAUSTIC_TEST_STB REQUIRED IMPORTED_TARGET stb)
caustics_add_test(runtime_caustics_test
  SOURCES ../vk_test_env.cpp caustic_harness.cpp caustics_test.cpp trace_only_test.cpp
  LIBS caustics_passes caustics_scene caustics_bake_core caustics_image nlohmann_json::nlohmann_json
       PkgConfig::CAUSTICS_CAUSTIC_TEST_STB)
add_dependencies(runtime_caustics_test caustics_caustic_test_shaders caustics_runtime_test_shaders)
target_compile_definitions(runtime_caustics_test PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
target_include_directories(runtime_caustics_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders
                           ${CMAKE_SOURCE_DIR}/tests/runtime)

# Mixed caustics (photon_map, photon spheres) through the full Renderer: mirrored-caustic
# consistency, records only from specular pixels, empty maps build nothing, radius bias/variance.
caustics_add_test(runtime_photon_test
  SOURCES ../vk_test_env.cpp caustic_harness.cpp photon_test.cpp
  LIBS caustics_passes caustics_scene caustics_bake_core caustics_image nlohmann_json::nlohmann_json
       PkgConfig::CAUSTICS_CAUSTIC_TEST_STB)
add_dependencies(runtime_photon_test caustics_pass_shaders)
target_compile_definitions(runtime_photon_test PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
target_include_directories(runtime_photon_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders
                           ${CMAKE_SOURCE_DIR}/tests/runtime)

# Reference mode (light tracing with exact camera visibility, progressive photon mapping) through
# the full Renderer: analytic mirror, exact visibility vs the depth test, the radius schedule.
caustics_add_test(runtime_reference_test
  SOURCES ../vk_test_env.cpp caustic_harness.cpp reference_test.cpp
  LIBS caustics_passes caustics_scene caustics_bake_core caustics_image nlohmann_json::nlohmann_json)
add_dependencies(runtime_reference_test caustics_pass_shaders)
target_compile_definitions(runtime_reference_test PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
target_include_directories(runtime_reference_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders
                           ${CMAKE_SOURCE_DIR}/tests/runtime)

# Physically based light (docs/runtime.md, "Light"): the environment (constant, map, black),
# area lights in shading and as caustic sources, directional sources with an angular size.
caustics_add_test(runtime_light_test
  SOURCES ../vk_test_env.cpp caustic_harness.cpp light_test.cpp
  LIBS caustics_passes caustics_scene caustics_bake_core caustics_image nlohmann_json::nlohmann_json)
add_dependencies(runtime_light_test caustics_pass_shaders)
target_compile_definitions(runtime_light_test PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
target_include_directories(runtime_light_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders
                           ${CMAKE_SOURCE_DIR}/tests/runtime)
