# runtime/metrics: image error metrics against a reference (RMSE, relMSE, PSNR, mean relative
# error), over a whole layer, a mask, or the caustic layers alone; the temporal flicker of a layer
# along a camera path (flicker.h). CPU only, no Vulkan.
add_library(caustics_metrics src/metrics.cpp src/flicker.cpp)
target_include_directories(caustics_metrics PUBLIC include)
target_link_libraries(caustics_metrics PUBLIC caustics_image glm::glm PRIVATE caustics_warnings)
