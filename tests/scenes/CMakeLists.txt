# Tests for scenes/: the generator's shapes, its output (determinism, checked-in files, structure),
# the physics each scene is built for, the rigs, and the command line.
find_package(TinyGLTF REQUIRED CONFIG)

caustics_add_test(scenes_mesh_test
  SOURCES mesh_test.cpp
  LIBS caustics_scenegen)

caustics_add_test(scenes_output_test
  SOURCES scene_output_test.cpp
  LIBS caustics_scenegen)

caustics_add_test(scenes_physics_test
  SOURCES scene_physics_test.cpp
  LIBS TinyGLTF::TinyGLTF glm::glm)

caustics_add_test(scenes_rig_test
  SOURCES rig_test.cpp
  LIBS nlohmann_json::nlohmann_json)

caustics_add_test(scenes_cli_test
  SOURCES cli_test.cpp)
add_dependencies(scenes_cli_test caustics-scenegen)
