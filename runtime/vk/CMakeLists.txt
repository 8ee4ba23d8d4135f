find_package(Vulkan REQUIRED)

add_library(caustics_vk
  src/check.cpp
  src/instance.cpp
  src/device.cpp
  src/range_allocator.cpp
  src/memory.cpp
  src/resources.cpp
  src/commands.cpp
  src/transfer.cpp
  src/timer.cpp
  src/descriptors.cpp
  src/pipeline.cpp
  src/acceleration_structure.cpp
  src/raster.cpp)
target_include_directories(caustics_vk PUBLIC include)
target_link_libraries(caustics_vk PUBLIC Vulkan::Vulkan PRIVATE caustics_warnings)
