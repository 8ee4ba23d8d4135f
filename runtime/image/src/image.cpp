#include "caustics/image/image.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <stdexcept>

#include <ImfChannelList.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <half.h>
#include <stb_image.h>
#include <stb_image_write.h>

namespace caustics::image {
namespace {

std::filesystem::path tempPathFor(const std::filesystem::path& path) {
  return path.parent_path() /
         (path.filename().string() + ".tmp." + std::to_string(static_cast<long>(getpid())));
}

// Runs `write(tmp)` then renames tmp over `path`; on any failure removes tmp and rethrows with
// the path named.
template <typename Fn>
void writeAtomically(const std::filesystem::path& path, Fn&& write) {
  const std::filesystem::path tmp = tempPathFor(path);
  try {
    write(tmp);
    std::filesystem::rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot write: " + e.what());
  }
}

bool isColourLayer(const Layer& l) {
  return l.channelNames == std::vector<std::string>{"R", "G", "B"} ||
         l.channelNames == std::vector<std::string>{"R", "G", "B", "A"};
}

std::string channelName(const Layer& l, const std::string& c) {
  return l.name.empty() ? c : l.name + "." + c;
}

}  // namespace

const Layer* Image::find(const std::string& name) const {
  for (const Layer& l : layers)
    if (l.name == name) return &l;
  return nullptr;
}

Layer* Image::find(const std::string& name) {
  for (Layer& l : layers)
    if (l.name == name) return &l;
  return nullptr;
}

const Layer& Image::layer(const std::string& name) const {
  const Layer* l = find(name);
  if (!l) throw std::runtime_error("image has no layer '" + name + "'");
  return *l;
}

Layer makeLayer(const std::string& name, std::vector<std::string> channelNames, uint32_t width,
                uint32_t height) {
  Layer l;
  l.name = name;
  l.channelNames = std::move(channelNames);
  l.pixels.assign(static_cast<size_t>(width) * height * l.channelNames.size(), 0.0f);
  return l;
}

void writeExr(const std::filesystem::path& path, const Image& image) {
  if (image.width == 0 || image.height == 0)
    throw std::runtime_error(path.string() + ": cannot write an empty image");
  for (const Layer& l : image.layers) {
    const size_t expected = static_cast<size_t>(image.width) * image.height * l.channels();
    if (l.pixels.size() != expected)
      throw std::runtime_error(path.string() + ": layer '" + l.name + "' has " +
                               std::to_string(l.pixels.size()) + " floats, expected " +
                               std::to_string(expected));
  }
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    Imf::Header header(static_cast<int>(image.width), static_cast<int>(image.height));
    header.compression() = Imf::ZIP_COMPRESSION;
    Imf::FrameBuffer fb;
    // The output file does not convert pixel types, so half channels get half buffers.
    std::vector<std::vector<Imath::half>> halves;
    halves.reserve(image.layers.size());
    for (const Layer& l : image.layers) {
      // Colour survives half precision; depth and normals need full floats.
      const bool half = isColourLayer(l);
      if (half) halves.emplace_back(l.pixels.begin(), l.pixels.end());
      const size_t elem = half ? sizeof(Imath::half) : sizeof(float);
      const size_t xStride = elem * l.channels();
      for (size_t c = 0; c < l.channels(); ++c) {
        const std::string name = channelName(l, l.channelNames[c]);
        header.channels().insert(name, Imf::Channel(half ? Imf::HALF : Imf::FLOAT));
        char* base = half ? reinterpret_cast<char*>(halves.back().data() + c)
                          : reinterpret_cast<char*>(const_cast<float*>(l.pixels.data() + c));
        fb.insert(name,
                  Imf::Slice(half ? Imf::HALF : Imf::FLOAT, base, xStride, xStride * image.width));
      }
    }
    Imf::OutputFile file(tmp.c_str(), header);
    file.setFrameBuffer(fb);
    file.writePixels(static_cast<int>(image.height));
  });
}

Image readExr(const std::filesystem::path& path) {
  try {
    Imf::InputFile file(path.c_str());
    const Imath::Box2i dw = file.header().dataWindow();
    Image image;
    image.width = static_cast<uint32_t>(dw.max.x - dw.min.x + 1);
    image.height = static_cast<uint32_t>(dw.max.y - dw.min.y + 1);
    // Group channels by layer prefix, keeping the file's (alphabetical) channel order except for
    // R,G,B,A and X,Y,Z, which are put in their conventional order.
    std::map<std::string, std::vector<std::string>> groups;
    for (auto it = file.header().channels().begin(); it != file.header().channels().end(); ++it) {
      const std::string full = it.name();
      const size_t dot = full.rfind('.');
      const std::string layer = dot == std::string::npos ? "" : full.substr(0, dot);
      groups[layer].push_back(dot == std::string::npos ? full : full.substr(dot + 1));
    }
    auto rank = [](const std::string& c) {
      static const std::string order = "RGBAXYZ";
      const size_t p = c.size() == 1 ? order.find(c[0]) : std::string::npos;
      return p == std::string::npos ? 100 : static_cast<int>(p);
    };
    for (auto& [name, channels] : groups) {
      std::stable_sort(
          channels.begin(), channels.end(),
          [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
      image.layers.push_back(makeLayer(name, channels, image.width, image.height));
    }
    Imf::FrameBuffer fb;
    for (Layer& l : image.layers) {
      const size_t xStride = sizeof(float) * l.channels();
      for (size_t c = 0; c < l.channels(); ++c) {
        char* base =
            reinterpret_cast<char*>(l.pixels.data() + c) -
            (static_cast<ptrdiff_t>(dw.min.x) + static_cast<ptrdiff_t>(dw.min.y) * image.width) *
                static_cast<ptrdiff_t>(xStride);
        fb.insert(channelName(l, l.channelNames[c]),
                  Imf::Slice(Imf::FLOAT, base, xStride, xStride * image.width));
      }
    }
    file.setFrameBuffer(fb);
    file.readPixels(dw.min.y, dw.max.y);
    return image;
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": cannot read EXR: " + e.what());
  }
}

uint8_t toneMapChannel(float linear, const ToneMap& tm) {
  float x = linear * tm.exposure;
  if (!(x > 0.0f)) return 0;  // also NaN
  if (std::isinf(x)) return 255;
  // ACES filmic fit (K. Narkowicz, "ACES Filmic Tone Mapping Curve", 2015).
  const float a = 2.51f, b = 0.03f, c = 2.43f, d = 0.59f, e = 0.14f;
  float y = std::clamp((x * (a * x + b)) / (x * (c * x + d) + e), 0.0f, 1.0f);
  // sRGB transfer function (IEC 61966-2-1).
  y = y <= 0.0031308f ? 12.92f * y : 1.055f * std::pow(y, 1.0f / 2.4f) - 0.055f;
  return static_cast<uint8_t>(std::lround(std::clamp(y, 0.0f, 1.0f) * 255.0f));
}

void writePng(const std::filesystem::path& path, uint32_t width, uint32_t height, const Layer& rgb,
              const ToneMap& tm) {
  if (rgb.channels() < 3 ||
      rgb.pixels.size() != static_cast<size_t>(width) * height * rgb.channels())
    throw std::runtime_error(path.string() + ": layer '" + rgb.name +
                             "' is not an RGB image of the given size");
  std::vector<uint8_t> bytes(static_cast<size_t>(width) * height * 3);
  for (size_t i = 0; i < static_cast<size_t>(width) * height; ++i)
    for (size_t c = 0; c < 3; ++c)
      bytes[i * 3 + c] = toneMapChannel(rgb.pixels[i * rgb.channels() + c], tm);
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    if (!stbi_write_png(tmp.c_str(), static_cast<int>(width), static_cast<int>(height), 3,
                        bytes.data(), static_cast<int>(width * 3)))
      throw std::runtime_error("stbi_write_png failed");
  });
}

void writePngRgb8(const std::filesystem::path& path, uint32_t width, uint32_t height,
                  const std::vector<uint8_t>& rgb) {
  if (width == 0 || height == 0 || rgb.size() != static_cast<size_t>(width) * height * 3) {
    throw std::runtime_error(path.string() + ": writePngRgb8: " + std::to_string(rgb.size()) +
                             " bytes for " + std::to_string(width) + "x" + std::to_string(height) +
                             " RGB texels");
  }
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    if (!stbi_write_png(tmp.c_str(), static_cast<int>(width), static_cast<int>(height), 3,
                        rgb.data(), static_cast<int>(width * 3)))
      throw std::runtime_error("stbi_write_png failed");
  });
}

std::vector<uint8_t> readPng(const std::filesystem::path& path, uint32_t& width, uint32_t& height,
                             int& channels) {
  int w = 0, h = 0, n = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &n, 0);
  if (!data)
    throw std::runtime_error(path.string() + ": cannot read PNG: " + stbi_failure_reason());
  std::vector<uint8_t> out(data, data + static_cast<size_t>(w) * h * n);
  stbi_image_free(data);
  width = static_cast<uint32_t>(w);
  height = static_cast<uint32_t>(h);
  channels = n;
  return out;
}

RgbImage readRadianceImage(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path))
    throw std::runtime_error(path.string() + ": environment image not found");
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  RgbImage out;
  if (ext == ".exr") {
    const Image img = readExr(path);
    const Layer* main = img.find("");
    if (!main || main->channels() < 3)
      throw std::runtime_error(path.string() + ": environment image has no R, G, B channels");
    out.width = img.width;
    out.height = img.height;
    out.rgb.resize(size_t(img.width) * img.height * 3);
    const size_t c = main->channels();
    for (size_t i = 0; i < size_t(img.width) * img.height; ++i)
      for (size_t k = 0; k < 3; ++k)
        out.rgb[i * 3 + k] = main->pixels[i * c + k];
  } else if (ext == ".hdr") {
    int w = 0, h = 0, n = 0;
    float* data = stbi_loadf(path.c_str(), &w, &h, &n, 3);
    if (!data) {
      throw std::runtime_error(path.string() +
                               ": cannot read Radiance HDR: " + stbi_failure_reason());
    }
    out.width = static_cast<uint32_t>(w);
    out.height = static_cast<uint32_t>(h);
    out.rgb.assign(data, data + size_t(w) * size_t(h) * 3);
    stbi_image_free(data);
  } else {
    throw std::runtime_error(path.string() + ": environment image must be .exr or .hdr, not '" +
                             ext + "'");
  }
  if (out.width == 0 || out.height == 0)
    throw std::runtime_error(path.string() + ": environment image is empty");
  for (size_t i = 0; i < out.rgb.size(); ++i) {
    if (!std::isfinite(out.rgb[i]) || out.rgb[i] < 0.0f) {
      throw std::runtime_error(path.string() + ": environment texel " + std::to_string(i / 3) +
                               " (x " + std::to_string((i / 3) % out.width) + ", y " +
                               std::to_string((i / 3) / out.width) + ") is negative or not finite");
    }
  }
  return out;
}

}  // namespace caustics::image
