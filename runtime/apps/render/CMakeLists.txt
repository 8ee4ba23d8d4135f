# caustics-render: renders one image (PNG or multi-layer EXR) of a glTF + its baked package.
find_package(CLI11 REQUIRED)
add_executable(caustics-render main.cpp)
target_link_libraries(caustics-render PRIVATE caustics_passes caustics_scene caustics_image
                      caustics_formats caustics_app_options CLI11::CLI11 nlohmann_json::nlohmann_json caustics_warnings)
