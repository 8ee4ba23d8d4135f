// The denoiser tests' images (looked at by hand): a layer as a tone-mapped PNG, upscaled by
// nearest neighbour so that its pixels stay visible.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "caustics/image/image.h"

namespace caustics::test {

// RGB (3 floats per pixel, w x h) -> `file` (its folder created), `scale` x upscaled.
inline void writeUpscaledPng(const std::filesystem::path& file, const std::vector<float>& rgb,
                             uint32_t w, uint32_t h, float exposure, uint32_t scale = 4) {
  std::filesystem::create_directories(file.parent_path());
  image::Layer layer = image::makeLayer("", {"R", "G", "B"}, w * scale, h * scale);
  for (uint32_t y = 0; y < h * scale; ++y) {
    for (uint32_t x = 0; x < w * scale; ++x) {
      for (uint32_t c = 0; c < 3; ++c) {
        layer.pixels[3 * (size_t(y) * w * scale + x) + c] =
            rgb[3 * (size_t(y / scale) * w + x / scale) + c];
      }
    }
  }
  image::ToneMap tm;
  tm.exposure = exposure;
  image::writePng(file, w * scale, h * scale, layer, tm);
}

}  // namespace caustics::test
