#include "gltf_texture_range.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>

#include <stb_image.h>

namespace caustics::bake::detail {
namespace {

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

// stb_image's channel layouts by channel count: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA. The
// RGBA channel each maps from (-1: absent; alpha then reads 1).
constexpr int kSource[5][4] = {
    {0, 0, 0, -1}, {0, 0, 0, -1}, {0, 0, 0, 1}, {0, 1, 2, -1}, {0, 1, 2, 3}};

// Min/max of each of the Comp interleaved channels in one pass, mapped to RGBA and divided by the
// format's largest value (a division, so 255 / 255 is exactly 1). Samples are taken in blocks of
// 16 texels: lane j of every block holds channel j % Comp, so the per-lane min/max is an
// elementwise operation on contiguous arrays, which the compiler vectorizes (a per-texel channel
// loop does not).
template <int Comp, typename T>
ChannelRange scanFixed(const T* samples, size_t texels, float maxValue) {
  constexpr size_t kBlock = 16 * size_t(Comp);
  std::array<T, kBlock> lo, hi;
  lo.fill(std::numeric_limits<T>::max());
  hi.fill(std::numeric_limits<T>::lowest());
  const size_t n = texels * size_t(Comp);
  size_t i = 0;
  for (; i + kBlock <= n; i += kBlock) {
    // A local copy: stores to lo/hi could alias `samples` (char types alias anything), which
    // keeps the compiler from vectorizing; with the copy it does (13 ms -> 1.2 ms for 2048^2 RGB).
    std::array<T, kBlock> block;
    std::memcpy(block.data(), samples + i, sizeof block);
    for (size_t j = 0; j < kBlock; ++j) {
      lo[j] = std::min(lo[j], block[j]);
      hi[j] = std::max(hi[j], block[j]);
    }
  }
  for (size_t j = 0; i + j < n; ++j) {  // the last, partial block; i is a multiple of Comp
    lo[j] = std::min(lo[j], samples[i + j]);
    hi[j] = std::max(hi[j], samples[i + j]);
  }
  std::array<T, Comp> channelLo, channelHi;
  for (size_t c = 0; c < size_t(Comp); ++c) {
    channelLo[c] = lo[c];
    channelHi[c] = hi[c];
    for (size_t j = c + size_t(Comp); j < kBlock; j += size_t(Comp)) {
      channelLo[c] = std::min(channelLo[c], lo[j]);
      channelHi[c] = std::max(channelHi[c], hi[j]);
    }
  }
  ChannelRange r;
  for (size_t c = 0; c < 4; ++c) {
    const int s = kSource[Comp][c];
    r.lo[c] = s < 0 ? 1.0f : std::clamp(float(channelLo[size_t(s)]) / maxValue, 0.0f, 1.0f);
    r.hi[c] = s < 0 ? 1.0f : std::clamp(float(channelHi[size_t(s)]) / maxValue, 0.0f, 1.0f);
  }
  return r;
}

template <typename T>
ChannelRange scan(const T* texels, size_t count, int comp, float maxValue) {
  switch (comp) {
    case 1:
      return scanFixed<1>(texels, count, maxValue);
    case 2:
      return scanFixed<2>(texels, count, maxValue);
    case 3:
      return scanFixed<3>(texels, count, maxValue);
    default:
      return scanFixed<4>(texels, count, maxValue);
  }
}

// Channel `channel` of `comp` interleaved channels, as 16-bit values (v * 65535 / maxValue:
// 8-bit v becomes 257 v exactly; floats are clamped to [0, 1] and rounded).
template <typename T>
void copyChannel(const T* samples, size_t texels, int comp, int channel, float maxValue,
                 std::vector<uint16_t>& out) {
  out.resize(texels);
  for (size_t t = 0; t < texels; ++t) {
    const float v =
        std::clamp(float(samples[t * size_t(comp) + size_t(channel)]) / maxValue, 0.0f, 1.0f);
    out[t] = static_cast<uint16_t>(std::lround(v * 65535.0f));
  }
}

// Fills `alpha` from the decoded texels when the image has an alpha channel (2 or 4 channels).
template <typename T>
void keepAlpha(const T* samples, int w, int h, int comp, float maxValue, TexelChannel* alpha) {
  if (!alpha || (comp != 2 && comp != 4)) return;
  alpha->width = uint32_t(w);
  alpha->height = uint32_t(h);
  copyChannel(samples, size_t(w) * size_t(h), comp, comp - 1, maxValue, alpha->texels);
}

const char* stbReason() {
  const char* r = stbi_failure_reason();
  return r ? r : "unknown format";
}

// obj[key], or nullptr when obj is not an object or has no such member.
const nlohmann::json* member(const nlohmann::json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

int imageOfTexture(const nlohmann::json& root, const nlohmann::json& textureInfo) {
  const nlohmann::json* index = member(textureInfo, "index");
  const nlohmann::json* textures = member(root, "textures");
  if (!index || !textures) return -1;
  const nlohmann::json& texture = textures->at(index->get<size_t>());
  if (const nlohmann::json* source = member(texture, "source")) return source->get<int>();
  if (const nlohmann::json* ext = member(texture, "extensions")) {
    for (const char* name : kAlternativeImageSources) {
      const nlohmann::json* e = member(*ext, name);
      if (const nlohmann::json* source = e ? member(*e, "source") : nullptr) {
        return source->get<int>();
      }
    }
  }
  return -1;
}

}  // namespace

std::optional<ChannelRange> imageChannelRange(const unsigned char* bytes, size_t size,
                                              std::string& error, TexelChannel* alpha) {
  if (size == 0 || size > size_t(std::numeric_limits<int>::max())) {
    error = size == 0 ? "empty" : "larger than 2 GiB";
    return std::nullopt;
  }
  const int length = int(size);
  int w = 0, h = 0, comp = 0;
  if (!stbi_info_from_memory(bytes, length, &w, &h, &comp)) {
    error = stbReason();
    return std::nullopt;
  }
  if (uint64_t(w) * uint64_t(h) > kMaxDecodedTexels) {
    error = std::to_string(w) + "x" + std::to_string(h) + " texels exceed the decoding limit of " +
            std::to_string(kMaxDecodedTexels);
    return std::nullopt;
  }
  // Request the file's own channel count (0): no conversion, every value as stored. 16-bit PNGs
  // are read as 16 bits (stbi_load would round them to 8); HDR files hold linear floats.
  if (stbi_is_hdr_from_memory(bytes, length)) {
    std::unique_ptr<float, StbFree> px(stbi_loadf_from_memory(bytes, length, &w, &h, &comp, 0));
    if (!px) {
      error = stbReason();
      return std::nullopt;
    }
    keepAlpha(px.get(), w, h, comp, 1.0f, alpha);
    return scan(px.get(), size_t(w) * size_t(h), comp, 1.0f);
  }
  if (stbi_is_16_bit_from_memory(bytes, length)) {
    std::unique_ptr<stbi_us, StbFree> px(stbi_load_16_from_memory(bytes, length, &w, &h, &comp, 0));
    if (!px) {
      error = stbReason();
      return std::nullopt;
    }
    keepAlpha(px.get(), w, h, comp, 65535.0f, alpha);
    return scan(px.get(), size_t(w) * size_t(h), comp, 65535.0f);
  }
  std::unique_ptr<stbi_uc, StbFree> px(stbi_load_from_memory(bytes, length, &w, &h, &comp, 0));
  if (!px) {
    error = stbReason();
    return std::nullopt;
  }
  keepAlpha(px.get(), w, h, comp, 255.0f, alpha);
  return scan(px.get(), size_t(w) * size_t(h), comp, 255.0f);
}

std::vector<ImageUse> imageUses(const nlohmann::json& root) {
  const nlohmann::json* images = member(root, "images");
  std::vector<ImageUse> uses(images ? images->size() : 0);
  const nlohmann::json* materials = member(root, "materials");
  if (!materials) return uses;
  // parent[key][slot] is a textureInfo.
  auto mark = [&](const nlohmann::json* parent, const char* key, const char* slot,
                  bool ImageUse::*use) {
    const nlohmann::json* owner = parent ? member(*parent, key) : nullptr;
    const nlohmann::json* info = owner ? member(*owner, slot) : nullptr;
    const int image = info ? imageOfTexture(root, *info) : -1;
    if (image >= 0 && size_t(image) < uses.size()) uses[size_t(image)].*use = true;
  };
  for (const nlohmann::json& m : *materials) {
    const nlohmann::json* ext = member(m, "extensions");
    mark(&m, "pbrMetallicRoughness", "metallicRoughnessTexture", &ImageUse::range);
    mark(ext, "KHR_materials_transmission", "transmissionTexture", &ImageUse::range);
    mark(ext, "KHR_materials_clearcoat", "clearcoatTexture", &ImageUse::range);
    mark(ext, "KHR_materials_clearcoat", "clearcoatRoughnessTexture", &ImageUse::range);
    const nlohmann::json* mode = member(m, "alphaMode");
    if (mode && mode->is_string() && *mode != "OPAQUE") {
      mark(&m, "pbrMetallicRoughness", "baseColorTexture", &ImageUse::alpha);
    }
  }
  return uses;
}

}  // namespace caustics::bake::detail
