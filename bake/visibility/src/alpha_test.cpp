#include "alpha_test.h"

#include <algorithm>
#include <cmath>

#include "caustics/formats/texture_transform.h"

namespace caustics::bake::detail {
namespace {

// The texel index along one axis of n texels for coordinate x (glTF 2.0 "Samplers"; OpenGL's
// wrap rules for nearest filtering).
uint32_t texelIndex(double x, uint32_t n, Wrap wrap) {
  if (!std::isfinite(x)) return 0;
  // Clamped first so the int64 conversion cannot overflow; 2^40 texels is far beyond any period.
  const double scaled = std::clamp(std::floor(x * double(n)), -0x1p40, 0x1p40);
  const int64_t i = static_cast<int64_t>(scaled);
  const int64_t size = n;
  switch (wrap) {
    case Wrap::ClampToEdge:
      return static_cast<uint32_t>(std::clamp<int64_t>(i, 0, size - 1));
    case Wrap::MirroredRepeat: {
      const int64_t m = ((i % (2 * size)) + 2 * size) % (2 * size);
      return static_cast<uint32_t>(m < size ? m : 2 * size - 1 - m);
    }
    case Wrap::Repeat:
      break;
  }
  return static_cast<uint32_t>(((i % size) + size) % size);
}

// baseColorFactor alpha times the texel, as the runtime multiplies them.
float alphaAt(const Material& m, const glm::dvec2& uv) {
  const float factor = m.params.baseColor[3];
  if (!m.alphaTexture) return factor;
  const AlphaTexture& t = *m.alphaTexture;
  const glm::dvec2 st =
      applyTextureTransform(m.params.textureTransforms[formats::kSlotBaseColor], uv);
  return factor * sampleNearest(*t.alpha, t.wrapS, t.wrapT, st);
}

bool alphaPasses(const Material& m, float alpha) {
  return m.params.alphaMode == formats::AlphaMode::Mask ? alpha < m.params.alphaCutoff
                                                        : alpha < 1.0f;
}

}  // namespace

glm::dvec2 applyTextureTransform(const formats::TextureTransform& t, glm::dvec2 uv) {
  const formats::TextureTransformRows m = formats::textureTransformRows(t);
  return glm::dvec2(m.row0[0] * uv.x + m.row0[1] * uv.y + m.row0[2],
                    m.row1[0] * uv.x + m.row1[1] * uv.y + m.row1[2]);
}

float sampleNearest(const TexelChannel& image, Wrap wrapS, Wrap wrapT, glm::dvec2 uv) {
  if (image.width == 0 || image.height == 0 ||
      image.texels.size() != size_t(image.width) * image.height) {
    return 1.0f;
  }
  const uint32_t x = texelIndex(uv.x, image.width, wrapS);
  const uint32_t y = texelIndex(uv.y, image.height, wrapT);
  return float(image.texels[size_t(y) * image.width + x]) / 65535.0f;
}

AlphaCoverage alphaCoverage(const Material& m) {
  if (m.params.alphaMode == formats::AlphaMode::Opaque) return AlphaCoverage::Opaque;
  // The extremes the surface can take: the factor times the texture's lowest and highest texel.
  float lo = m.params.baseColor[3], hi = lo;
  if (m.alphaTexture && m.alphaTexture->alpha && !m.alphaTexture->alpha->texels.empty()) {
    const auto [mn, mx] = std::minmax_element(m.alphaTexture->alpha->texels.begin(),
                                              m.alphaTexture->alpha->texels.end());
    lo = m.params.baseColor[3] * (float(*mn) / 65535.0f);
    hi = m.params.baseColor[3] * (float(*mx) / 65535.0f);
  }
  // Passing is monotone in alpha (alpha < threshold), so the extremes decide the whole surface.
  if (alphaPasses(m, hi)) return AlphaCoverage::Transparent;
  if (!alphaPasses(m, lo)) return AlphaCoverage::Opaque;
  return AlphaCoverage::Tested;
}

bool AlphaTest::passes(uint32_t triangle, float u, float v) const {
  const Geometry& g = *geometry;
  glm::dvec2 uv(0.0);
  if (!g.uvs.empty()) {
    const size_t base = size_t(triangle) * 3;
    const double b1 = u, b2 = v, b0 = 1.0 - b1 - b2;
    uv = b0 * glm::dvec2(g.uvs[g.indices[base]]) + b1 * glm::dvec2(g.uvs[g.indices[base + 1]]) +
         b2 * glm::dvec2(g.uvs[g.indices[base + 2]]);
  }
  return alphaPasses(*material, alphaAt(*material, uv));
}

}  // namespace caustics::bake::detail
