caustics_add_test(bake_cli_test SOURCES cli_test.cpp LIBS caustics_formats nlohmann_json::nlohmann_json)
add_dependencies(bake_cli_test caustics-bake)
target_compile_definitions(bake_cli_test PRIVATE CAUSTICS_BAKE_EXE="$<TARGET_FILE:caustics-bake>")
