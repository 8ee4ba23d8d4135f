# caustics-bench: parameter sweeps of the caustic passes, GPU ms and error vs a reference, CSV +
# SVG plots (issue 5 §3; docs/bench/README.md).
find_package(CLI11 REQUIRED)
add_executable(caustics-bench main.cpp plot.cpp)
target_link_libraries(caustics-bench PRIVATE caustics_passes caustics_scene caustics_image
                      caustics_metrics caustics_formats caustics_app_options CLI11::CLI11
                      nlohmann_json::nlohmann_json
                      caustics_warnings)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12's false null-dereference warning in CLI11's inlined code (see scenes/CMakeLists.txt).
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
