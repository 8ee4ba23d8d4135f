# runtime/scene: the baked package + the glTF's images on the GPU (buffers, textures, BLAS/TLAS).
pkg_check_modules(CAUSTICS_SCENE_STB REQUIRED IMPORTED_TARGET stb)
add_library(caustics_scene src/gpu_scene.cpp src/gltf_images.cpp src/lighting.cpp)
target_include_directories(caustics_scene PUBLIC include ${CMAKE_SOURCE_DIR}/shaders PRIVATE src)
target_link_libraries(caustics_scene
  PUBLIC caustics_rt caustics_formats glm::glm
  PRIVATE caustics_image
  PRIVATE PkgConfig::CAUSTICS_SCENE_STB nlohmann_json::nlohmann_json caustics_warnings)
