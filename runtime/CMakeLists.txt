# The Vulkan ray-tracing runtime. Layers, each one library:
#   vk/  caustics_vk  the only code that calls raw vk* functions (device, memory, resources, commands,
#                     descriptors, pipelines, acceleration-structure objects, timestamps)
#   rt/  caustics_rt  BLAS/TLAS builders, ray-tracing pipelines and shader binding tables
# Shaders are compiled by shaders/CMakeLists.txt (caustics_add_shaders), included here because
# only the runtime consumes them. See docs/runtime-vulkan.md.

add_subdirectory(${CMAKE_SOURCE_DIR}/shaders ${CMAKE_BINARY_DIR}/shaders)
add_subdirectory(vk)
add_subdirectory(rt)
#   scene/   caustics_scene   the package + glTF images on the GPU (buffers, textures, BLAS/TLAS)
#   passes/  caustics_passes  the frame graph and the render passes (docs/runtime.md)
#   apps/    caustics-render  the offline renderer
add_subdirectory(scene)
add_subdirectory(passes)
add_subdirectory(apps/options)
add_subdirectory(apps/render)
# caustics-bench (needs runtime/metrics in CAUSTICS_MODULES)
if(TARGET caustics_metrics)
  add_subdirectory(apps/bench)
  # Its test runs the quick sweep, which generates and bakes its scenes.
  if(CAUSTICS_BUILD_TESTS AND TARGET caustics-bake AND TARGET caustics-scenegen)
    add_subdirectory(${CMAKE_SOURCE_DIR}/tests/runtime/bench ${CMAKE_BINARY_DIR}/tests/runtime/bench)
  endif()
endif()
# caustics-viewer (needs GLFW + imgui: caustics_vk_window, and the baker for on-the-fly bakes).
if(TARGET caustics_vk_window AND TARGET caustics_bake_core)
  add_subdirectory(apps/viewer)
  if(CAUSTICS_BUILD_TESTS)
    add_subdirectory(${CMAKE_SOURCE_DIR}/tests/runtime/viewer ${CMAKE_BINARY_DIR}/tests/runtime/viewer)
  endif()
endif()
# The render tests live in tests/runtime/render (tests/runtime/CMakeLists.txt is the Vulkan layer's).
if(CAUSTICS_BUILD_TESTS)
  add_subdirectory(${CMAKE_SOURCE_DIR}/tests/runtime/render ${CMAKE_BINARY_DIR}/tests/runtime/render)
endif()
