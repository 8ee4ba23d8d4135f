// Texel statistics for material classification: the range of every channel of the images that
// metallicRoughness, transmission and clearcoat textures use (docs/gltf-import.md, "Texture
// ranges"); and the alpha channel of Mask/Blend base-colour images, which the baker's shadow rays
// test (docs/bake-visibility.md, "Alpha"). Internal to caustics_bake_import.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "caustics/bake/scene.h"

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
// every texel once. With `alpha`, also copies the image's alpha channel there when it has one
// (grey + alpha or RGBA; left empty otherwise: alpha is 1). On failure returns nullopt and sets
// `error` (stb_image's reason, or the size limit).
std::optional<ChannelRange> imageChannelRange(const unsigned char* bytes, size_t size,
                                              std::string& error, TexelChannel* alpha = nullptr);

// What the importer needs from one image.
struct ImageUse {
  // Some material's metallicRoughnessTexture, KHR_materials_transmission transmissionTexture,
  // or KHR_materials_clearcoat clearcoatTexture / clearcoatRoughnessTexture samples it: its
  // channel ranges bound the classification.
  bool range = false;
  // Some MASK or BLEND material's baseColorTexture samples it: its alpha channel is kept.
  bool alpha = false;
};
// For each image of the (schema-validated) glTF JSON (reached through a texture's `source`, else
// kAlternativeImageSources). Only images with a use are decoded.
std::vector<ImageUse> imageUses(const nlohmann::json& root);

}  // namespace caustics::bake::detail
