caustics_add_test(caustics_bake_import_test SOURCES
                      gltf_import_test.cpp gltf_corpus_test.cpp rig_test.cpp texture_range_test.cpp
                      test_gltf.cpp LIBS
                          caustics_bake_import nlohmann_json::nlohmann_json glm::glm)
