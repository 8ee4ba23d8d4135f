// HDR images on the CPU: the render's layers, EXR and PNG output, tone mapping.
// No Vulkan here: the runtime reads back GPU images into these.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace caustics::image {

// A planar float image layer: `channels` floats per pixel, row 0 at the top.
struct Layer {
  std::string name;  // "" for the main RGB image; else e.g. "direct", "depth"
  // Channel names in EXR order, e.g. {"R","G","B"}, {"Z"}, {"X","Y","Z"}.
  std::vector<std::string> channelNames;
  std::vector<float> pixels;  // width * height * channelNames.size(), interleaved

  size_t channels() const { return channelNames.size(); }
};

struct Image {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<Layer> layers;

  // The layer named `name`; throws std::runtime_error naming it when absent.
  const Layer& layer(const std::string& name) const;
  Layer* find(const std::string& name);
  const Layer* find(const std::string& name) const;
};

// A layer with `channelNames`, zero-filled.
Layer makeLayer(const std::string& name, std::vector<std::string> channelNames, uint32_t width,
                uint32_t height);

// Writes every layer into one scanline EXR (half floats for colour, full floats for depth and
// normals): the main layer's channels are R,G,B; layer L's channel C is "L.C". Atomic (temp +
// rename); std::runtime_error naming the path on failure.
void writeExr(const std::filesystem::path& path, const Image& image);

// Reads an EXR written by writeExr (or any scanline/tiled EXR): channels grouped into layers by
// their "layer." prefix. Throws std::runtime_error naming the file.
Image readExr(const std::filesystem::path& path);

struct ToneMap {
  float exposure = 1.0f;  // linear scale before the curve
};

// ACES-fitted filmic curve (Narkowicz 2015) on exposure * x, then the sRGB transfer function;
// NaN and negative inputs map to 0. Returns 8-bit sRGB.
uint8_t toneMapChannel(float linear, const ToneMap& tm);

// Tone-maps an RGB layer to an 8-bit sRGB PNG. Atomic; throws naming the path.
void writePng(const std::filesystem::path& path, uint32_t width, uint32_t height, const Layer& rgb,
              const ToneMap& tm = {});

// Writes already-encoded 8-bit sRGB RGB texels (width * height * 3 bytes, row 0 at the top; e.g. a
// swapchain read back by the viewer). Atomic; throws naming the path.
void writePngRgb8(const std::filesystem::path& path, uint32_t width, uint32_t height,
                  const std::vector<uint8_t>& rgb);

// Reads an 8-bit PNG (tests and tools). Throws naming the path.
std::vector<uint8_t> readPng(const std::filesystem::path& path, uint32_t& width, uint32_t& height,
                             int& channels);

// An equirectangular environment map (docs/runtime.md, "Environment"): linear RGB, row 0 at the
// top (+y), 3 floats per texel.
struct RgbImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<float> rgb;
};
// Reads an .exr (its main R, G, B channels) or a Radiance .hdr (stb_image) into linear RGB.
// Throws std::runtime_error naming the file: missing, unreadable, another extension, no RGB,
// an empty image, or a negative or non-finite texel (the first one is named).
RgbImage readRadianceImage(const std::filesystem::path& path);

}  // namespace caustics::image
