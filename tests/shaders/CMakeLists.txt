# The shared shader headers (shaders/shared/*.h) compiled as C++ and checked against analytic answers.
caustics_add_test(shader_shared_test SOURCES optics_test.cpp LIBS glm::glm)
target_include_directories(shader_shared_test PRIVATE ${CMAKE_SOURCE_DIR}/shaders)
