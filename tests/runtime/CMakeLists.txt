# Runtime tests. runtime_logic_test needs no GPU; the others create a Vulkan device with
# validation on (lavapipe on CPU machines) and fail on any validation warning or error.

caustics_add_shaders(caustics_runtime_test_shaders SOURCES
  ${CMAKE_SOURCE_DIR}/shaders/tests/trace.rgen.glsl
  ${CMAKE_SOURCE_DIR}/shaders/tests/trace.rmiss.glsl
  ${CMAKE_SOURCE_DIR}/shaders/tests/trace.rchit.glsl
  ${CMAKE_SOURCE_DIR}/shaders/tests/sphere.rint.glsl
  ${CMAKE_SOURCE_DIR}/shaders/tests/sphere.rchit.glsl
  ${CMAKE_SOURCE_DIR}/shaders/tests/atomic_float.comp.glsl
  ${CMAKE_SOURCE_DIR}/shaders/tests/atomic_fixed.comp.glsl)

caustics_add_test(runtime_logic_test
  SOURCES range_allocator_test.cpp sbt_layout_test.cpp vk_logic_test.cpp rt_logic_test.cpp
  LIBS caustics_rt)

caustics_add_test(runtime_device_test
  SOURCES vk_test_env.cpp device_test.cpp memory_test.cpp compute_test.cpp
  LIBS caustics_rt)

caustics_add_test(runtime_ray_tracing_test
  SOURCES vk_test_env.cpp ray_tracing_test.cpp
  LIBS caustics_rt)

foreach(t runtime_device_test runtime_ray_tracing_test)
  add_dependencies(${t} caustics_runtime_test_shaders)
  target_compile_definitions(${t} PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
  # The shared test headers (shaders/tests/*.h) are included by C++ too.
  target_include_directories(${t} PRIVATE ${CMAKE_SOURCE_DIR}/shaders)
endforeach()

add_subdirectory(caustics)
add_subdirectory(denoise)
add_subdirectory(stress)
