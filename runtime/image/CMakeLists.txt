# runtime/image: HDR layers, EXR/PNG I/O, tone mapping (CPU only, no Vulkan).
find_package(OpenEXR REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
add_library(caustics_image src/image.cpp)
target_include_directories(caustics_image PUBLIC include)
target_link_libraries(caustics_image PUBLIC OpenEXR::OpenEXR PRIVATE PkgConfig::STB caustics_warnings)
