// temporalFlicker / sequenceFlicker on analytic frames: a camera looking down -z at the plane
// z = 0, moved by whole pixels between frames, the colour a function of the world position (what
// a static scene gives a moving camera).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/image/image.h"
#include "caustics/metrics/flicker.h"

namespace caustics::metrics {
namespace {

constexpr uint32_t kSize = 32;
constexpr float kDistance = 2.0f;  // camera to plane
const float kTanHalf = std::tan(0.4f);
// One pixel's footprint on the plane.
const float kPixel = 2.0f * kTanHalf * kDistance / float(kSize);

// makeCamera's projection (runtime/passes renderer.cpp): Vulkan clip, depth 0..1, y flipped so
// row 0 is the top. Camera at `eye` looking down -z.
glm::mat4 viewProj(glm::vec3 eye) {
  const float znear = 0.01f, zfar = 100.0f;
  glm::mat4 proj(0.0f);
  proj[0][0] = 1.0f / kTanHalf;
  proj[1][1] = -1.0f / kTanHalf;
  proj[2][2] = zfar / (znear - zfar);
  proj[2][3] = -1.0f;
  proj[3][2] = znear * zfar / (znear - zfar);
  glm::mat4 view(1.0f);
  view[3] = glm::vec4(-eye, 1.0f);
  return proj * view;
}

glm::vec3 colourAt(glm::vec3 p) {
  return {0.5f + 0.1f * p.x, 0.3f + 0.2f * p.y, 1.0f};
}

// The frame a G-buffer would hold: each pixel centre's ray through inverse(viewProj) meets the
// plane z = 0; world position + linear depth, colour = colourAt + offset.
FlickerFrame planeFrame(glm::vec3 eye, float offset = 0.0f) {
  FlickerFrame f;
  f.viewProj = viewProj(eye);
  f.colour = image::makeLayer("caustics", {"R", "G", "B"}, kSize, kSize);
  f.worldPos = image::makeLayer("position", {"X", "Y", "Z", "W"}, kSize, kSize);
  const glm::mat4 inv = glm::inverse(f.viewProj);
  for (uint32_t y = 0; y < kSize; ++y) {
    for (uint32_t x = 0; x < kSize; ++x) {
      const float nx = (float(x) + 0.5f) / kSize * 2.0f - 1.0f;
      const float ny = (float(y) + 0.5f) / kSize * 2.0f - 1.0f;
      glm::vec4 a = inv * glm::vec4(nx, ny, 0.0f, 1.0f), b = inv * glm::vec4(nx, ny, 1.0f, 1.0f);
      const glm::vec3 p0 = glm::vec3(a) / a.w, p1 = glm::vec3(b) / b.w;
      const glm::vec3 p = p0 + (p1 - p0) * (p0.z / (p0.z - p1.z));
      const size_t i = size_t(y) * kSize + x;
      f.worldPos.pixels[4 * i + 0] = p.x;
      f.worldPos.pixels[4 * i + 1] = p.y;
      f.worldPos.pixels[4 * i + 2] = 0.0f;
      f.worldPos.pixels[4 * i + 3] = eye.z - p.z;  // linear view depth
      const glm::vec3 c = colourAt(p) + offset;
      for (int k = 0; k < 3; ++k)
        f.colour.pixels[3 * i + k] = c[k];
    }
  }
  return f;
}

FlickerResult flicker(const FlickerFrame& prev, const FlickerFrame& cur) {
  return temporalFlicker(prev.colour, cur.colour, cur.worldPos, prev.worldPos, prev.viewProj, kSize,
                         kSize);
}

TEST(Flicker, FrameConventionRowZeroIsTheTop) {
  const FlickerFrame f = planeFrame({0, 0, kDistance});
  // +y (up) at row 0; a pixel's footprint is kPixel.
  EXPECT_GT(f.worldPos.pixels[1], f.worldPos.pixels[4 * (kSize * (kSize - 1)) + 1]);
  EXPECT_NEAR(f.worldPos.pixels[4 * 1] - f.worldPos.pixels[0], kPixel, 1e-5f);
  EXPECT_NEAR(f.worldPos.pixels[3], kDistance, 1e-5f);
}

TEST(Flicker, StaticContentSeenByAShiftedCameraHasNoFlicker) {
  // The camera moves 2 pixels to the right: current pixel x was previous pixel x + 2; the last two
  // columns were off-screen before.
  const FlickerFrame a = planeFrame({0, 0, kDistance}), b = planeFrame({2 * kPixel, 0, kDistance});
  const FlickerResult r = flicker(a, b);
  EXPECT_EQ(r.offscreen, 2u * kSize);
  EXPECT_EQ(r.valid, size_t(kSize - 2) * kSize);
  EXPECT_EQ(r.occluded, 0u);
  EXPECT_EQ(r.background, 0u);
  EXPECT_LT(r.meanAbsLuminance, 1e-5);
  EXPECT_LT(r.meanAbsRgb, 1e-5);
  EXPECT_GT(r.meanLuminance, 0.3);
  // Up by 3 pixels: the world moves down the image; the top 3 rows were off-screen (this fails
  // with the y axis the wrong way round).
  const FlickerFrame c = planeFrame({0, 3 * kPixel, kDistance});
  const FlickerResult u = flicker(a, c);
  EXPECT_EQ(u.offscreen, 3u * kSize);
  EXPECT_LT(u.meanAbsRgb, 1e-5);
  // Without reprojection (previous camera = current) the same pair does flicker: the colour
  // gradient moved by 3 pixels, 0.2 * 3 * kPixel in G.
  const FlickerResult wrong =
      temporalFlicker(a.colour, c.colour, c.worldPos, a.worldPos, c.viewProj, kSize, kSize, {1e3});
  EXPECT_NEAR(wrong.meanAbsRgb, 0.2 * 3 * double(kPixel) / 3.0, 1e-4);
}

TEST(Flicker, SubPixelShiftOfAnAffineImageIsExactInside) {
  // Bilinear reprojection of a colour affine in the pixel coordinates is exact; the last column
  // (its right tap off the image) takes the nearest previous value: 1/4 px of the R gradient.
  const FlickerFrame a = planeFrame({0, 0, kDistance}),
                     b = planeFrame({0.25f * kPixel, 0, kDistance});
  const FlickerResult r = flicker(a, b);
  EXPECT_EQ(r.valid, size_t(kSize) * kSize);
  const double border =
      0.1 * 0.25 * double(kPixel) / 3.0;  // |dR| / 3 channels, on 1 of kSize columns
  EXPECT_NEAR(r.meanAbsRgb, border / kSize, 1e-5);
}

TEST(Flicker, AKnownStepGivesItsMean) {
  // Everything 0.25 brighter: flicker 0.25 in RGB and in luminance (the Rec. 709 weights sum to 1).
  const FlickerFrame a = planeFrame({0, 0, kDistance}),
                     b = planeFrame({kPixel, 0, kDistance}, 0.25f);
  const FlickerResult r = flicker(a, b);
  EXPECT_NEAR(r.meanAbsRgb, 0.25, 1e-5);
  EXPECT_NEAR(r.meanAbsLuminance, 0.25, 1e-5);
  // A step in the world: +1 in R where x > 0 only -> mean = share of those pixels x (1 / 3) in RGB,
  // x 0.2126 in luminance.
  FlickerFrame c = planeFrame({kPixel, 0, kDistance});
  size_t stepped = 0, valid = 0;
  for (uint32_t i = 0; i < kSize * kSize; ++i) {
    const bool inPrev = i % kSize < kSize - 1;  // the last column was off-screen
    if (c.worldPos.pixels[4 * i] > 0.0f) {
      c.colour.pixels[3 * i] += 1.0f;
      stepped += inPrev;
    }
    valid += inPrev;
  }
  const FlickerResult s = flicker(a, c);
  ASSERT_EQ(s.valid, valid);
  const double share = double(stepped) / double(valid);
  EXPECT_GT(share, 0.4);
  EXPECT_NEAR(s.meanAbsRgb, share / 3.0, 1e-5);
  EXPECT_NEAR(s.meanAbsLuminance, share * 0.2126, 1e-5);
}

TEST(Flicker, OccludedAndBackgroundPixelsAreExcluded) {
  // In the previous frame a 10 x 10 block saw a bright surface 0.5 in front of the plane: the
  // current pixels that reproject there are occluded, the bright value must not leak.
  FlickerFrame a = planeFrame({0, 0, kDistance});
  for (uint32_t y = 10; y < 20; ++y) {
    for (uint32_t x = 10; x < 20; ++x) {
      const size_t i = size_t(y) * kSize + x;
      a.worldPos.pixels[4 * i + 2] = 0.5f;
      a.worldPos.pixels[4 * i + 3] = kDistance - 0.5f;
      for (int k = 0; k < 3; ++k)
        a.colour.pixels[3 * i + k] = 100.0f;
    }
  }
  FlickerFrame b = planeFrame({2 * kPixel, 0, kDistance});
  // The current frame's row 0 sees no surface.
  for (uint32_t x = 0; x < kSize; ++x)
    b.worldPos.pixels[4 * x + 3] = 0.0f;
  const FlickerResult r = flicker(a, b);
  EXPECT_EQ(r.occluded, 100u);
  EXPECT_EQ(r.background, size_t(kSize));
  EXPECT_EQ(r.offscreen, 2u * (kSize - 1));
  EXPECT_EQ(r.valid, size_t(kSize) * kSize - 100 - kSize - 2 * (kSize - 1));
  EXPECT_LT(r.meanAbsRgb, 1e-5);
}

TEST(Flicker, SequenceAveragesPairs) {
  const std::vector<FlickerFrame> frames = {planeFrame({0, 0, kDistance}),
                                            planeFrame({kPixel, 0, kDistance}, 0.25f),
                                            planeFrame({2 * kPixel, 0, kDistance}, 1.0f)};
  const FlickerResult r = sequenceFlicker(frames, kSize, kSize);
  EXPECT_EQ(r.pairs, 2u);
  EXPECT_NEAR(r.meanAbsRgb, 0.5 * (0.25 + 0.75), 1e-5);
  EXPECT_EQ(r.valid, 2u * (kSize - 1) * kSize);
  EXPECT_THROW(sequenceFlicker(std::span(frames).first(1), kSize, kSize), std::invalid_argument);
}

std::string errorOf(const FlickerFrame& prev, const FlickerFrame& cur) {
  try {
    flicker(prev, cur);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no error";
}

TEST(Flicker, BadInputsAreRejectedNamingTheImage) {
  const FlickerFrame a = planeFrame({0, 0, kDistance});
  FlickerFrame b = planeFrame({kPixel, 0, kDistance});
  b.colour.pixels[3 * 37 + 1] = std::numeric_limits<float>::quiet_NaN();
  std::string e = errorOf(a, b);
  EXPECT_NE(e.find("current colour layer 'caustics'"), std::string::npos) << e;
  EXPECT_NE(e.find("(5, 1)"), std::string::npos) << e;
  FlickerFrame p = planeFrame({0, 0, kDistance});
  p.worldPos.pixels[6] = std::numeric_limits<float>::infinity();
  e = errorOf(p, planeFrame({kPixel, 0, kDistance}));
  EXPECT_NE(e.find("previous world-position layer 'position'"), std::string::npos) << e;
  // Sizes and channels.
  FlickerFrame small = planeFrame({0, 0, kDistance});
  small.colour.pixels.resize(3 * 10);
  e = errorOf(small, a);
  EXPECT_NE(e.find("previous colour"), std::string::npos) << e;
  FlickerFrame rgbPos = planeFrame({0, 0, kDistance});
  rgbPos.worldPos = image::makeLayer("position", {"X", "Y", "Z"}, kSize, kSize);
  e = errorOf(a, rgbPos);
  EXPECT_NE(e.find("current world-position"), std::string::npos) << e;
  EXPECT_NE(e.find("3 channels"), std::string::npos) << e;
  // The previous camera faced away: nothing reprojects.
  // (A camera behind the plane at z = -kDistance looking down -z.)
  FlickerFrame away = planeFrame({0, 0, kDistance});
  away.viewProj = viewProj({0, 0, -kDistance});
  e = errorOf(away, a);
  EXPECT_NE(e.find("no pixel"), std::string::npos) << e;
}

}  // namespace
}  // namespace caustics::metrics
