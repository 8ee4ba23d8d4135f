# bake/core: the bake pipeline (orchestration, package building, report).
add_library(caustics_bake_core src/baker.cpp)
target_include_directories(caustics_bake_core PUBLIC include)
target_link_libraries(caustics_bake_core
  PUBLIC caustics_bake_scene caustics_bake_import caustics_bake_mesh caustics_bake_visibility
         caustics_formats nlohmann_json::nlohmann_json
  PRIVATE caustics_warnings)

