caustics_add_test(bake_core_test
  SOURCES baker_test.cpp
  LIBS caustics_bake_core)
