# The Vulkan ray-tracing runtime. Layers, each one library:
#   vk/  caustics_vk  the only code that calls raw vk* functions (device, memory, resources, commands,
#                     descriptors, pipelines, acceleration-structure objects, timestamps)
#   rt/  caustics_rt  BLAS/TLAS builders, ray-tracing pipelines and shader binding tables
# Shaders are compiled by shaders/CMakeLists.txt (caustics_add_shaders), included here because
# only the runtime consumes them. See docs/runtime-vulkan.md.

add_subdirectory(${CMAKE_SOURCE_DIR}/shaders ${CMAKE_BINARY_DIR}/shaders)
add_subdirectory(vk)
add_subdirectory(rt)
