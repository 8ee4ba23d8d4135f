# runtime/passes: the frame graph and the render passes (docs/runtime.md).
# The caustic passes (light_maps*, caustic_*: another engineer's files) are picked up by glob so
# they can be added without editing this list; CAUSTICS_CAUSTIC_PASSES=OFF leaves them out.
option(CAUSTICS_CAUSTIC_PASSES "Build the caustic passes (light maps, caustic tracing)" ON)

set(CAUSTICS_PASS_SHADERS
  ${CMAKE_SOURCE_DIR}/shaders/passes/gbuffer.vert.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/gbuffer.frag.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/gbuffer_coat.frag.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/gbuffer.rgen.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/shading.rgen.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/shadow.rmiss.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/observation.rgen.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/observation.rchit.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/observation.rmiss.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/alpha_test.rahit.glsl
  ${CMAKE_SOURCE_DIR}/shaders/passes/composite.comp.glsl)
set(CAUSTICS_PASS_SOURCES
  src/frame_graph.cpp
  src/scene_set.cpp
  src/gbuffer.cpp
  src/pixel_trace.cpp
  src/composite.cpp
  src/renderer.cpp)
if(CAUSTICS_CAUSTIC_PASSES)
  file(GLOB causticSources CONFIGURE_DEPENDS src/light_maps*.cpp src/caustic_*.cpp src/photon_*.cpp)
  file(GLOB causticShaders CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/shaders/passes/light_maps*.glsl
       ${CMAKE_SOURCE_DIR}/shaders/passes/caustic*.glsl ${CMAKE_SOURCE_DIR}/shaders/passes/photon*.glsl)
  list(FILTER causticShaders INCLUDE REGEX "\\.(rgen|rmiss|rchit|rahit|rint|rcall|comp|vert|frag)\\.glsl$")
  list(APPEND CAUSTICS_PASS_SOURCES ${causticSources} src/denoise.cpp)
  # The caustic denoiser (denoise_pass.h) filters the caustic layers: built with them.
  list(APPEND CAUSTICS_PASS_SHADERS ${causticShaders}
       ${CMAKE_SOURCE_DIR}/shaders/passes/denoise_temporal.comp.glsl
       ${CMAKE_SOURCE_DIR}/shaders/passes/denoise_tile_lists.comp.glsl
       ${CMAKE_SOURCE_DIR}/shaders/passes/denoise_pairs.comp.glsl
       ${CMAKE_SOURCE_DIR}/shaders/passes/denoise_weights.comp.glsl
       ${CMAKE_SOURCE_DIR}/shaders/passes/denoise_atrous.comp.glsl)
endif()

caustics_add_shaders(caustics_pass_shaders SOURCES ${CAUSTICS_PASS_SHADERS})
add_library(caustics_passes ${CAUSTICS_PASS_SOURCES})
add_dependencies(caustics_passes caustics_pass_shaders)
target_include_directories(caustics_passes PUBLIC include ${CMAKE_SOURCE_DIR}/shaders)
target_compile_definitions(caustics_passes PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}"
  CAUSTICS_WITH_CAUSTIC_PASSES=$<BOOL:${CAUSTICS_CAUSTIC_PASSES}>)
target_link_libraries(caustics_passes PUBLIC caustics_scene caustics_rt PRIVATE caustics_warnings)
