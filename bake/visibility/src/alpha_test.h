// glTF alpha coverage for the baker's shadow rays (docs/bake-visibility.md, "Alpha"): a Mask
// surface is cut out where its alpha is below alphaCutoff, a Blend surface transmits 1 - alpha.
// A shadow ray passes a surface point if any light passes it, so it passes Mask texels below the
// cutoff and Blend texels below 1. Pure functions, so tests can check them without Embree.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>

#include "caustics/bake/scene.h"

namespace caustics::bake::detail {

// KHR_texture_transform: uv' = offset + [cos r, sin r; -sin r, cos r] (scale * uv) (rows;
// formats::TextureTransform).
glm::dvec2 applyTextureTransform(const formats::TextureTransform& t, glm::dvec2 uv);

// The texel a nearest-neighbour lookup at uv reads (texel i covers [i, i + 1) / n), as a value in
// [0, 1], after the sampler's wrap modes. Non-finite coordinates read texel 0.
float sampleNearest(const TexelChannel& image, Wrap wrapS, Wrap wrapT, glm::dvec2 uv);

// What a material's alpha does to shadow rays over its whole surface.
enum class AlphaCoverage : uint8_t {
  Opaque,       // every point blocks: no test needed
  Transparent,  // no point blocks: the geometry can be left out of the occluder scene
  Tested,       // per hit: AlphaTest::passes
};
AlphaCoverage alphaCoverage(const Material& m);

// The per-hit test for one geometry of a Tested material.
struct AlphaTest {
  const Geometry* geometry = nullptr;  // its indices and uvs (uv (0, 0) without uvs)
  const Material* material = nullptr;
  // True when a shadow ray passes the surface at Embree's barycentrics (u, v) of `triangle`
  // (the hit point is (1 - u - v) p0 + u p1 + v p2).
  bool passes(uint32_t triangle, float u, float v) const;
};

}  // namespace caustics::bake::detail
