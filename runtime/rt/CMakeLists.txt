add_library(caustics_rt
  src/blas.cpp
  src/tlas.cpp
  src/sbt.cpp
  src/rt_pipeline.cpp
  src/morton.cpp)
target_include_directories(caustics_rt PUBLIC include)
# Only formats::AsInstanceRecord (a header-only POD) is needed here, so the rt layer depends on the
# formats headers, not on the caustics_formats library; the scene loader will link that.
target_include_directories(caustics_rt PUBLIC ${CMAKE_SOURCE_DIR}/formats/include)
target_link_libraries(caustics_rt PUBLIC caustics_vk glm::glm PRIVATE caustics_warnings)
