# GLSL -> SPIR-V at build time.
#
#   caustics_add_shaders(<target> SOURCES <file.stage.glsl>... [DEFINES NAME=VALUE...])
#
# Each source is named name.stage.glsl, stage one of rgen rmiss rchit rahit rint rcall comp vert
# frag; it compiles to ${CAUSTICS_SPIRV_DIR}/<path relative to shaders/>/name.stage.spv (sources
# outside shaders/ keep only their file name). The include path is shaders/, so shaders include
# "shared/xyz.h" (host/device layouts, also included by C++) and "common/xyz.glsl". glslangValidator
# writes a depfile per shader, so editing an included header recompiles exactly its users.
# <target> is a custom target; add_dependencies(<consumer> <target>) to build shaders first.
#
# Target environment: Vulkan 1.3 (SPIR-V 1.6); ray-tracing stages need SPIR-V >= 1.4.

find_program(CAUSTICS_GLSLANG glslangValidator REQUIRED
             DOC "glslangValidator (Debian package glslang-tools)")

set(CAUSTICS_SHADER_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR} CACHE INTERNAL "")
set(CAUSTICS_SPIRV_DIR ${CMAKE_BINARY_DIR}/spirv CACHE INTERNAL
    "Where caustics_add_shaders writes SPIR-V")

function(caustics_add_shaders target)
  cmake_parse_arguments(S "" "" "SOURCES;DEFINES" ${ARGN})
  if(NOT S_SOURCES)
    message(FATAL_ERROR "caustics_add_shaders(${target}): no SOURCES")
  endif()
  set(defines "")
  foreach(d IN LISTS S_DEFINES)
    list(APPEND defines "-D${d}")
  endforeach()
  # Debug builds keep shader debug info (source-level stepping in RenderDoc / Nsight).
  set(debugFlags "")
  if(CMAKE_BUILD_TYPE STREQUAL "Debug")
    set(debugFlags -g)
  endif()
  set(outputs "")
  foreach(src IN LISTS S_SOURCES)
    get_filename_component(abs "${src}" ABSOLUTE)
    get_filename_component(name "${abs}" NAME)
    if(NOT name MATCHES "^(.+)\\.(rgen|rmiss|rchit|rahit|rint|rcall|comp|vert|frag)\\.glsl$")
      message(FATAL_ERROR
        "caustics_add_shaders(${target}): '${src}' is not named name.stage.glsl "
        "(stage: rgen rmiss rchit rahit rint rcall comp vert frag)")
    endif()
    set(stage "${CMAKE_MATCH_2}")
    file(RELATIVE_PATH rel "${CAUSTICS_SHADER_SOURCE_DIR}" "${abs}")
    if(rel MATCHES "^\\.\\.")
      set(rel "${name}")
    endif()
    string(REGEX REPLACE "\\.glsl$" ".spv" rel "${rel}")
    set(out "${CAUSTICS_SPIRV_DIR}/${rel}")
    get_filename_component(outDir "${out}" DIRECTORY)
    add_custom_command(
      OUTPUT "${out}"
      COMMAND ${CMAKE_COMMAND} -E make_directory "${outDir}"
      COMMAND ${CAUSTICS_GLSLANG} --quiet -V --target-env vulkan1.3 -S ${stage}
              -I${CAUSTICS_SHADER_SOURCE_DIR} ${defines}
              ${debugFlags}
              --depfile "${out}.d" -o "${out}" "${abs}"
      MAIN_DEPENDENCY "${abs}"
      DEPFILE "${out}.d"
      COMMENT "glslang ${rel}"
      VERBATIM)
    list(APPEND outputs "${out}")
  endforeach()
  add_custom_target(${target} ALL DEPENDS ${outputs})
  set_property(TARGET ${target} PROPERTY CAUSTICS_SPIRV_FILES ${outputs})
endfunction()
