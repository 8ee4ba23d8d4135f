# The caustic denoiser (runtime/passes denoise_pass.h) and the G-buffer motion vectors through the
# full Renderer on a validated device (lavapipe on CPU machines): error against a converged
# reference, boundedness, disocclusion resets, finiteness, analytic motion vectors.
if(TARGET caustics_bake_core AND CAUSTICS_CAUSTIC_PASSES)
  caustics_add_test(runtime_denoise_test
    SOURCES ../vk_test_env.cpp denoise_test.cpp
    LIBS caustics_passes caustics_scene caustics_bake_core caustics_image)
  add_dependencies(runtime_denoise_test caustics_pass_shaders)
  target_compile_definitions(runtime_denoise_test PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
  target_include_directories(runtime_denoise_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders
                             ${CMAKE_SOURCE_DIR}/tests/runtime)
  # The frame a player sees (issue 14 §2): the denoiser's rules on every shipped scene.
  caustics_add_test(runtime_denoise_frame_rules_test
    SOURCES ../vk_test_env.cpp frame_rules_test.cpp
    LIBS caustics_passes caustics_scene caustics_bake_core caustics_metrics caustics_image)
  add_dependencies(runtime_denoise_frame_rules_test caustics_pass_shaders)
  target_compile_definitions(runtime_denoise_frame_rules_test
                             PRIVATE CAUSTICS_SPIRV_DIR="${CAUSTICS_SPIRV_DIR}")
  target_include_directories(runtime_denoise_frame_rules_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders
                             ${CMAKE_SOURCE_DIR}/tests/runtime)
endif()
