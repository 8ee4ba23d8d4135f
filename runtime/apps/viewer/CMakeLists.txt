# caustics-viewer: the interactive viewer (docs/viewer.md). A composition root: it links the
# renderer (runtime/passes), the window side of the Vulkan layer (caustics_vk_window) and the baker
# (caustics_bake_core) for on-the-fly bakes. No raw vk* here.
find_package(CLI11 REQUIRED)
caustics_add_shaders(caustics_viewer_shaders
  SOURCES ${CMAKE_SOURCE_DIR}/shaders/passes/viewer_tonemap.comp.glsl)

# The logic without a window (camera controller, package source and rig overrides): also used by
# tests/runtime/viewer.
add_library(caustics_viewer_core camera_controller.cpp scene_source.cpp)
target_include_directories(caustics_viewer_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(caustics_viewer_core PUBLIC caustics_passes caustics_bake_core
                      caustics_formats nlohmann_json::nlohmann_json PRIVATE caustics_warnings)

add_executable(caustics-viewer main.cpp viewer.cpp tonemap.cpp)
add_dependencies(caustics-viewer caustics_viewer_shaders)
target_link_libraries(caustics-viewer PRIVATE caustics_viewer_core caustics_vk_window
                      caustics_passes caustics_scene caustics_image caustics_app_options CLI11::CLI11
                      caustics_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12's false null-dereference warning in CLI11's inlined code (see scenes/CMakeLists.txt).
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
