# caustics_bake_export: the importer's scene IR -> a pbrt-v4 scene file, and the
# caustics-export-pbrt command (docs/pbrt-export.md).
find_package(CLI11 REQUIRED)

add_library(caustics_bake_export src/pbrt_export.cpp src/pbrt_files.cpp)
target_include_directories(caustics_bake_export PUBLIC include PRIVATE src)
target_link_libraries(caustics_bake_export
  PUBLIC caustics_bake_scene
  PRIVATE caustics_bake_mesh nlohmann_json::nlohmann_json caustics_warnings)

add_executable(caustics-export-pbrt cli/main.cpp)
target_link_libraries(caustics-export-pbrt
  PRIVATE caustics_bake_export caustics_bake_import CLI11::CLI11 caustics_warnings)
