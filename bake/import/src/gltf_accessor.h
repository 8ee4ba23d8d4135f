// Validated accessor reads (glTF 2.0 spec, "Binary Data Storage"): component and
// element types, normalization, byteStride, bufferView/buffer bounds and sparse substitution.
// Every failure throws BakeError naming the file, the accessor and its use. Internal to
// caustics_bake_import.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <tiny_gltf.h>

namespace caustics::bake::detail {

// Component formats an attribute may use (glTF 2.0 spec, "Meshes / Overview", attribute table).
enum AccessorFormat : uint32_t {
  kFormatFloat = 1u << 0,
  kFormatUByteNormalized = 1u << 1,
  kFormatUShortNormalized = 1u << 2,
  kFormatByteNormalized = 1u << 3,
  kFormatShortNormalized = 1u << 4,
};

struct AccessorContext {
  const tinygltf::Model& model;
  const std::filesystem::path& file;
};

// "accessor 3 (mesh 'Box', primitive 0, POSITION)"
std::string accessorName(int accessor, const std::string& use);

// Number of components of a tinygltf accessor type (SCALAR = 1 ... MAT4 = 16); 0 if unknown.
int componentCount(int type);

// Reads `accessor` as `components` floats per element; normalized integer formats are mapped to
// [0, 1] or [-1, 1] (spec, "Animations", normalized integers: c / (2^n - 1), signed clamped).
// The result has count * components values; non-finite values are passed through for the caller
// to judge (POSITION rejects them, NORMAL and TEXCOORD repair).
std::vector<float> readFloatAccessor(const AccessorContext& ctx, int accessor, int components,
                                     uint32_t allowedFormats, const std::string& use);

// Reads an index accessor (UNSIGNED_BYTE/SHORT/INT SCALAR, not normalized).
std::vector<uint32_t> readIndexAccessor(const AccessorContext& ctx, int accessor,
                                        const std::string& use);

}  // namespace caustics::bake::detail
