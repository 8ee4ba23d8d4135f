caustics_add_test(bake_core_test
  SOURCES baker_test.cpp area_light_bake_test.cpp material_bake_test.cpp
    ${CMAKE_SOURCE_DIR}/tests/bake/import/test_gltf.cpp
  LIBS caustics_bake_core)
# The glTF writer of the import tests (GltfBuilder, TempDir).
target_include_directories(bake_core_test PRIVATE ${CMAKE_SOURCE_DIR}/tests/bake/import)
