# scenes/: the scene generator (caustics-scenegen) and its checked-in glTF output.
# Depends only on tinygltf (Debian's libtinygltf, implementation compiled in: do not define
# TINYGLTF_IMPLEMENTATION, nor the TINYGLTF_NO_* macros, which change the TinyGLTF class layout)
# and GLM.

find_package(TinyGLTF REQUIRED CONFIG)
find_package(CLI11 REQUIRED CONFIG)

add_library(caustics_scenegen STATIC
  generator/src/arcade.cpp
  generator/src/gltf_builder.cpp
  generator/src/mesh.cpp
  generator/src/scene_atrium.cpp
  generator/src/scene_cornell_box.cpp
  generator/src/scene_glass_sphere.cpp
  generator/src/scene_metal_ring.cpp
  generator/src/scene_pool.cpp
  generator/src/scene_glass_sphere_mirror.cpp
  generator/src/scenes.cpp
  generator/src/water.cpp)
target_include_directories(caustics_scenegen PUBLIC generator/include)
target_link_libraries(caustics_scenegen PUBLIC TinyGLTF::TinyGLTF glm::glm
                      PRIVATE caustics_warnings)
# Byte-identical output across builds: no fused multiply-add contraction (which -march flags
# could otherwise enable) changes a rounded coordinate.
target_compile_options(caustics_scenegen PRIVATE -ffp-contract=off)

add_executable(caustics-scenegen generator/cli/main.cpp)
target_link_libraries(caustics-scenegen PRIVATE caustics_scenegen CLI11::CLI11 caustics_warnings)
# GCC 12 at -O2 reports a false "potential null pointer dereference" in libstdc++ code inlined into
# CLI11's CLI::detail::split (any use of CLI11 triggers it); only this file includes CLI11.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(generator/cli/main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
