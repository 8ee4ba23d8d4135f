#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>

#include "caustics/image/image.h"

namespace caustics::image {
namespace {

namespace fs = std::filesystem;

fs::path tempDir() {
  fs::path d = fs::temp_directory_path() /
               ("caustics_image_" +
                std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(Exr, LayersRoundTrip) {
  const uint32_t w = 7, h = 5;
  Image img{w, h, {}};
  img.layers.push_back(makeLayer("", {"R", "G", "B"}, w, h));
  img.layers.push_back(makeLayer("direct", {"R", "G", "B"}, w, h));
  img.layers.push_back(makeLayer("depth", {"Z"}, w, h));
  img.layers.push_back(makeLayer("normal", {"X", "Y", "Z"}, w, h));
  for (Layer& l : img.layers)
    for (size_t i = 0; i < l.pixels.size(); ++i)
      l.pixels[i] = 0.25f * static_cast<float>(i % 37) + 0.001f * static_cast<float>(i);
  fs::path dir = tempDir();
  writeExr(dir / "a.exr", img);
  Image back = readExr(dir / "a.exr");
  ASSERT_EQ(back.width, w);
  ASSERT_EQ(back.height, h);
  for (const Layer& l : img.layers) {
    const Layer& b = back.layer(l.name);
    ASSERT_EQ(b.channelNames, l.channelNames) << l.name;
    for (size_t i = 0; i < l.pixels.size(); ++i) {
      // Colour is stored as half (11-bit mantissa), depth/normal as float.
      const float tol = l.channelNames[0] == "R" ? 2e-3f * std::abs(l.pixels[i]) + 1e-4f : 0.0f;
      ASSERT_NEAR(b.pixels[i], l.pixels[i], tol) << l.name << " " << i;
    }
  }
  // Only the final file, no temporaries.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(Exr, WrongLayerSizeIsRejectedAndNothingWritten) {
  Image img{4, 4, {}};
  img.layers.push_back(makeLayer("", {"R", "G", "B"}, 4, 3));
  fs::path dir = tempDir();
  EXPECT_THROW(writeExr(dir / "bad.exr", img), std::runtime_error);
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(Exr, UnreadableFileNamesThePath) {
  try {
    readExr("/nonexistent/x.exr");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.exr"), std::string::npos);
  }
}

TEST(ToneMap, MonotonicBoundedAndSafe) {
  ToneMap tm;
  EXPECT_EQ(toneMapChannel(0.0f, tm), 0);
  EXPECT_EQ(toneMapChannel(-1.0f, tm), 0);
  EXPECT_EQ(toneMapChannel(std::numeric_limits<float>::quiet_NaN(), tm), 0);
  EXPECT_EQ(toneMapChannel(std::numeric_limits<float>::infinity(), tm), 255);
  EXPECT_EQ(toneMapChannel(1e6f, tm), 255);
  int prev = 0;
  for (float x = 0.0f; x < 16.0f; x += 0.01f) {
    int v = toneMapChannel(x, tm);
    EXPECT_GE(v, prev) << x;
    prev = v;
  }
  // Exposure scales the input.
  EXPECT_EQ(toneMapChannel(0.5f, ToneMap{2.0f}), toneMapChannel(1.0f, tm));
}

TEST(Png, WritesTheToneMappedImage) {
  const uint32_t w = 3, h = 2;
  Layer rgb = makeLayer("", {"R", "G", "B"}, w, h);
  rgb.pixels[0] = 1.0f;                    // pixel 0 red
  rgb.pixels[(1 * w + 2) * 3 + 2] = 4.0f;  // pixel (2,1) blue
  fs::path dir = tempDir();
  writePng(dir / "a.png", w, h, rgb);
  uint32_t rw = 0, rh = 0;
  int n = 0;
  std::vector<uint8_t> px = readPng(dir / "a.png", rw, rh, n);
  ASSERT_EQ(rw, w);
  ASSERT_EQ(rh, h);
  ASSERT_EQ(n, 3);
  EXPECT_EQ(px[0], toneMapChannel(1.0f, {}));
  EXPECT_EQ(px[1], 0);
  EXPECT_EQ(px[(1 * w + 2) * 3 + 2], toneMapChannel(4.0f, {}));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace caustics::image
