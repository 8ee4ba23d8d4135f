# bake/visibility: which specular surfaces each light sees (Embree 3) and the light-space views
# their visibility maps are rasterized into (docs/bake-visibility.md).
find_package(embree 3 REQUIRED CONFIG)

add_library(caustics_bake_visibility
  src/alpha_test.cpp
  src/layout.cpp
  src/layout_math.cpp
  src/occluder_scene.cpp
  src/parallel.cpp
  src/scene_access.cpp
  src/visibility.cpp)
target_include_directories(caustics_bake_visibility
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(caustics_bake_visibility
  PUBLIC caustics_bake_scene
  PRIVATE caustics_bake_mesh embree Threads::Threads caustics_warnings)
