# caustics_app_options (header only): the command-line options the apps share (CLI11), so each
# option is spelled and documented once.
find_package(CLI11 REQUIRED)
add_library(caustics_app_options INTERFACE)
target_include_directories(caustics_app_options INTERFACE include)
target_link_libraries(caustics_app_options INTERFACE caustics_scene CLI11::CLI11)
