// The glTF's images, decoded on the CPU (stb_image): the package does not carry textures, the
// glTF stays their source (docs/architecture.md, "Ownership of data").
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace caustics::scene {

struct DecodedImage {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> rgba;  // 8-bit RGBA, row 0 at the top (glTF's uv origin)
};

// The glTF's JSON (and a GLB's BIN chunk), read once; decode() decodes glTF image `index`: an
// external URI relative to the glTF's folder, a data URI, or a buffer view (of a .bin, a data-URI
// buffer or the GLB's BIN chunk). Throws std::runtime_error naming the file and the image.
class GltfImageSource {
 public:
  explicit GltfImageSource(const std::filesystem::path& gltfPath);
  ~GltfImageSource();
  DecodedImage decode(int index) const;
  // glTF material `index`'s normalTexture.scale (glTF default 1). The package keeps the glTF's
  // material order but not this factor; `name` (the package material's name) must match the glTF
  // material's name (or "material <index>" for an unnamed one), else the material is looked up by
  // name, else 1 (the package's own materials, e.g. rig_ground, have no normal map).
  float normalScale(size_t index, const std::string& name) const;

 private:
  DecodedImage decodeImpl(int index) const;
  struct Impl;
  std::filesystem::path m_path;
  std::unique_ptr<Impl> m_impl;
};

// Base64 (RFC 4648, standard alphabet, '=' padding) for data URIs; throws on a bad character.
std::vector<uint8_t> decodeBase64(std::string_view text);

}  // namespace caustics::scene
