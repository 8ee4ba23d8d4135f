# caustics_bake_mesh: mesh cleanup (OpenMesh), Morton triangle order, material classification.
# Debian's libopenmesh-dev ships a CMake config whose imported targets are OpenMeshCore and
# OpenMeshTools; only the core (halfedge meshes) is needed.
find_package(OpenMesh REQUIRED CONFIG)

add_library(caustics_bake_mesh
  src/classify.cpp
  src/corner_normals.cpp
  src/emitters.cpp
  src/mesh_cleanup.cpp
  src/morton.cpp)
target_include_directories(caustics_bake_mesh PUBLIC include PRIVATE src)
target_link_libraries(caustics_bake_mesh PRIVATE OpenMeshCore caustics_warnings)
if(TARGET caustics_formats)
  target_link_libraries(caustics_bake_mesh PUBLIC caustics_bake_scene)
else()
  # Configured without formats/ (-DCAUSTICS_MODULES=bake/mesh): this module uses only the
  # package header's enums and structs, so the include paths suffice.
  target_include_directories(caustics_bake_mesh PUBLIC
    ${CMAKE_SOURCE_DIR}/bake/include ${CMAKE_SOURCE_DIR}/formats/include)
  target_link_libraries(caustics_bake_mesh PUBLIC glm::glm)
endif()
