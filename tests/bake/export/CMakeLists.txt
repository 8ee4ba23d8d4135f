caustics_add_test(caustics_bake_export_test SOURCES pbrt_export_test.cpp LIBS
                      caustics_bake_export caustics_bake_import glm::glm)
add_dependencies(caustics_bake_export_test caustics-export-pbrt)
target_compile_definitions(caustics_bake_export_test PRIVATE
  CAUSTICS_EXPORT_PBRT_EXE="$<TARGET_FILE:caustics-export-pbrt>")
