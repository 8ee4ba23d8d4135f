# Render tests (runtime/scene, runtime/passes, caustics-render). render_logic_test needs no GPU;
# render_device_test runs the passes on a validated Vulkan device (lavapipe on CPU machines) and
# fails on any validation warning or error. Scenes are baked in the tests (caustics_bake_core).
caustics_add_test(render_logic_test
  SOURCES render_logic_test.cpp
  LIBS caustics_passes caustics_scene)
target_include_directories(render_logic_test PRIVATE ${CMAKE_SOURCE_DIR}/runtime/scene/src)

if(TARGET caustics_bake_core)
  caustics_add_test(render_device_test
    SOURCES ${CMAKE_SOURCE_DIR}/tests/runtime/vk_test_env.cpp render_device_test.cpp
            render_test_scenes.cpp
    LIBS caustics_passes caustics_scene caustics_image caustics_bake_core
         nlohmann_json::nlohmann_json)
  target_include_directories(render_device_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/runtime)
  target_compile_definitions(render_device_test PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}"
    CAUSTICS_RENDER_EXE="$<TARGET_FILE:caustics-render>")
  add_dependencies(render_device_test caustics-render caustics_pass_shaders)

  # Normal maps, a camera inside glass, caustics-render --deterministic.
  pkg_check_modules(CAUSTICS_RENDER_TEST_STB REQUIRED IMPORTED_TARGET stb)
  caustics_add_test(render_features_test
    SOURCES ${CMAKE_SOURCE_DIR}/tests/runtime/vk_test_env.cpp render_features_test.cpp
            render_test_scenes.cpp
    LIBS caustics_passes caustics_scene caustics_image caustics_bake_core
         PkgConfig::CAUSTICS_RENDER_TEST_STB nlohmann_json::nlohmann_json)
  target_include_directories(render_features_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/runtime)
  target_compile_definitions(render_features_test PRIVATE
    CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}" CAUSTICS_RENDER_EXE="$<TARGET_FILE:caustics-render>")
  add_dependencies(render_features_test caustics-render caustics_pass_shaders)
endif()

if(TARGET caustics_bake_core)
  # caustics-render --orbit / --camera-path / --denoise (render_path_test.cpp).
  caustics_add_test(render_path_test
    SOURCES ${CMAKE_SOURCE_DIR}/tests/runtime/vk_test_env.cpp render_path_test.cpp
            render_test_scenes.cpp
    LIBS caustics_passes caustics_scene caustics_image caustics_bake_core
         nlohmann_json::nlohmann_json)
  target_include_directories(render_path_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/runtime)
  target_compile_definitions(render_path_test PRIVATE
    CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}" CAUSTICS_RENDER_EXE="$<TARGET_FILE:caustics-render>")
  add_dependencies(render_path_test caustics-render caustics_pass_shaders)
  if(TARGET caustics_metrics)  # the flicker metric on the renderer's G-buffer
    target_link_libraries(render_path_test PRIVATE caustics_metrics)
    target_compile_definitions(render_path_test PRIVATE CAUSTICS_HAVE_METRICS)
  endif()
endif()

if(TARGET caustics_bake_core)
  # The whole image against Blender Cycles / pbrt-v4 (../shared/references; skipped without it).
  caustics_add_test(shared_reference_test
    SOURCES ${CMAKE_SOURCE_DIR}/tests/runtime/vk_test_env.cpp shared_reference_test.cpp
            render_test_scenes.cpp
    LIBS caustics_passes caustics_scene caustics_image caustics_bake_core)
  target_include_directories(shared_reference_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/runtime)
  target_compile_definitions(shared_reference_test PRIVATE
    CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}" CAUSTICS_RENDER_EXE="$<TARGET_FILE:caustics-render>")
  add_dependencies(shared_reference_test caustics-render caustics_pass_shaders)
endif()
