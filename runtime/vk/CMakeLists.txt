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

# caustics_vk_window: the viewer's window side of the Vulkan layer (surface, swapchain, the Dear
# ImGui Vulkan backend glue). A separate target so nothing else links GLFW or imgui. Built when
# GLFW (libglfw3-dev) and imgui (libimgui-dev, with its GLFW + Vulkan backends) are installed.
find_package(glfw3 QUIET)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(CAUSTICS_IMGUI QUIET IMPORTED_TARGET imgui)
endif()
if(glfw3_FOUND AND CAUSTICS_IMGUI_FOUND)
  add_library(caustics_vk_window src/swapchain.cpp src/imgui_overlay.cpp)
  target_include_directories(caustics_vk_window PUBLIC include)
  target_include_directories(caustics_vk_window SYSTEM PUBLIC ${CAUSTICS_IMGUI_INCLUDEDIR}/backends)
  target_link_libraries(caustics_vk_window PUBLIC caustics_vk glfw PkgConfig::CAUSTICS_IMGUI
                        PRIVATE caustics_warnings)
else()
  message(STATUS "caustics_vk_window (the viewer) not built: needs libglfw3-dev and libimgui-dev")
endif()
