# bake/cli: the caustics-bake command.
find_package(CLI11 REQUIRED)
add_executable(caustics-bake main.cpp)
target_link_libraries(caustics-bake PRIVATE caustics_bake_core CLI11::CLI11 caustics_warnings)
