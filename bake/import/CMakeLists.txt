# caustics_bake_import: glTF 2.0 (tinygltf) -> the baker's scene IR, and the rig file.
find_package(TinyGLTF REQUIRED)
# stb_image: every image is checked for decodability; the images that metallicRoughness and
# transmission textures use are decoded once, to their texel ranges (src/gltf_texture_range.cpp).
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)

add_library(caustics_bake_import
  src/gltf_accessor.cpp
  src/gltf_document.cpp
  src/gltf_import.cpp
  src/gltf_schema.cpp
  src/gltf_texture_range.cpp
  src/rig.cpp
  src/strict_json.cpp)
target_include_directories(caustics_bake_import PUBLIC include PRIVATE src)
# Debian's libtinygltf.so carries the implementation (TINYGLTF_IMPLEMENTATION, stb_image and
# nlohmann_json compiled in); the header needs no configuration macros to match it.
target_link_libraries(caustics_bake_import
  PUBLIC caustics_bake_scene
  PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json PkgConfig::STB caustics_warnings)
