// Texel statistics for material classification: the range of every channel of the images that
// metallicRoughness and transmission textures use (docs/gltf-import.md, "Texture ranges").
// Internal to caustics_bake_import.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace caustics::bake::detail {

// Texture extensions that name an image source of their own, tried in this order when a texture
// has no core `source`.
inline constexpr const char* kAlternativeImageSources[] = {"KHR_texture_basisu", "EXT_texture_webp",
                                                           "MSFT_texture_dds"};

// Per-channel [lo, hi] of one image's texels, normalized to [0, 1], as RGBA: a grey image's
// value is replicated into R, G and B (what sampling it as RGB returns), a missing alpha is 1.
struct ChannelRange {
  std::array<float, 4> lo{};
  std::array<float, 4> hi{};
};

// Refuses to decode more texels than this (16384^2): a corrupt or hostile header must not become
// a multi-gigabyte allocation.
inline constexpr uint64_t kMaxDecodedTexels = uint64_t(1) << 28;

// Decodes `bytes` with stb_image (PNG, JPEG, ...; 8 and 16 bits per channel kept exact) and scans
// every texel once. On failure returns nullopt and sets `error` (stb_image's reason, or the
// size limit).
std::optional<ChannelRange> imageChannelRange(const unsigned char* bytes, size_t size,
                                              std::string& error);

// For each image of the (schema-validated) glTF JSON: whether some material's
// metallicRoughnessTexture or KHR_materials_transmission transmissionTexture samples it (through
// the texture's `source`, else kAlternativeImageSources). Only these are decoded.
std::vector<bool> imagesNeedingRanges(const nlohmann::json& root);

}  // namespace caustics::bake::detail
