#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "caustics/image/image.h"
#include "caustics/metrics/metrics.h"

namespace caustics::metrics {
namespace {

namespace fs = std::filesystem;

TEST(Metrics, IdenticalImagesHaveZeroErrorAndInfinitePsnr) {
  const std::vector<float> a = {0.1f, 0.5f, 2.0f, 0.0f, 3.0f, 1.0f};
  const Metrics m = compare(a, a, 3);
  EXPECT_EQ(m.mse, 0.0);
  EXPECT_EQ(m.rmse, 0.0);
  EXPECT_EQ(m.relMse, 0.0);
  EXPECT_EQ(m.meanRelError, 0.0);
  EXPECT_EQ(m.psnr, std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.samples, 6u);
}

TEST(Metrics, ConstantOffsetHasAnalyticValues) {
  // Reference 1 everywhere, test 1.5: every difference 0.5.
  const std::vector<float> ref(4 * 3, 1.0f), test(4 * 3, 1.5f);
  MetricOptions o;
  o.epsilon = 0.25;
  const Metrics m = compare(test, ref, 3, o);
  EXPECT_DOUBLE_EQ(m.mse, 0.25);
  EXPECT_DOUBLE_EQ(m.rmse, 0.5);
  EXPECT_DOUBLE_EQ(m.relMse, 0.25 / (1.0 + 0.25));
  EXPECT_DOUBLE_EQ(m.meanRelError, 0.5 / (1.0 + 0.25));
  // Peak = the reference's maximum (1): PSNR = 10 log10(1 / 0.25).
  EXPECT_DOUBLE_EQ(m.peak, 1.0);
  EXPECT_NEAR(m.psnr, 10.0 * std::log10(4.0), 1e-12);
  o.peak = 2.0;
  EXPECT_NEAR(compare(test, ref, 3, o).psnr, 10.0 * std::log10(16.0), 1e-12);
}

TEST(Metrics, MixedPixelsAverage) {
  // Two 1-channel pixels: errors 0 and 2 -> MSE 2, RMSE sqrt 2; ref 0 and 4 with eps 0.01.
  const std::vector<float> ref = {0.0f, 4.0f}, test = {0.0f, 6.0f};
  const Metrics m = compare(test, ref, 1);
  EXPECT_DOUBLE_EQ(m.mse, 2.0);
  EXPECT_DOUBLE_EQ(m.rmse, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(m.relMse, 0.5 * 4.0 / (16.0 + kDefaultRelEpsilon));
  EXPECT_DOUBLE_EQ(m.meanRelError, 0.5 * 2.0 / (4.0 + kDefaultRelEpsilon));
  EXPECT_NEAR(m.psnr, 10.0 * std::log10(16.0 / 2.0), 1e-12);
}

TEST(Metrics, ScaleBehaviour) {
  // Scaling both images by s: MSE by s^2, PSNR unchanged (the peak scales too), relMSE unchanged
  // when eps is negligible. Scaling the error alone by s: MSE by s^2.
  std::vector<float> ref, test;
  for (int i = 0; i < 30; ++i) {
    ref.push_back(1.0f + 0.1f * float(i));
    test.push_back(ref.back() * (1.0f + 0.01f * float((i * 7) % 5 - 2)));
  }
  MetricOptions o;
  o.epsilon = 1e-12;
  const Metrics m1 = compare(test, ref, 3, o);
  std::vector<float> ref4 = ref, test4 = test, testErr2 = test;
  for (size_t i = 0; i < ref.size(); ++i) {
    ref4[i] *= 4.0f;
    test4[i] *= 4.0f;
    testErr2[i] = ref[i] + 2.0f * (test[i] - ref[i]);
  }
  const Metrics m4 = compare(test4, ref4, 3, o);
  EXPECT_NEAR(m4.mse / m1.mse, 16.0, 1e-4);
  EXPECT_NEAR(m4.rmse / m1.rmse, 4.0, 1e-5);
  EXPECT_NEAR(m4.psnr, m1.psnr, 1e-4);
  EXPECT_NEAR(m4.relMse, m1.relMse, 1e-6 * m1.relMse + 1e-12);
  EXPECT_NEAR(m4.meanRelError, m1.meanRelError, 1e-5 * m1.meanRelError);
  const Metrics e2 = compare(testErr2, ref, 3, o);
  EXPECT_NEAR(e2.mse / m1.mse, 4.0, 1e-3);
  EXPECT_NEAR(m1.psnr - e2.psnr, 10.0 * std::log10(4.0), 1e-3);
}

TEST(Metrics, LuminanceUsesRec709Weights) {
  // Reference black, test pure green 1: Y = 0.7152.
  const std::vector<float> ref(3, 0.0f), test = {0.0f, 1.0f, 0.0f};
  MetricOptions o;
  o.reduce = Reduce::Luminance;
  const Metrics m = compare(test, ref, 3, o);
  EXPECT_EQ(m.samples, 1u);
  EXPECT_NEAR(m.mse, 0.7152 * 0.7152, 1e-12);
  EXPECT_NEAR(m.relMse, 0.7152 * 0.7152 / kDefaultRelEpsilon, 1e-9);
  EXPECT_THROW(compare(std::vector<float>{1.0f}, std::vector<float>{1.0f}, 1, o),
               std::invalid_argument);
}

TEST(Metrics, MaskSelectsPixels) {
  // Pixel 0 exact, pixel 1 off by 3 (1 channel): masked to pixel 1, MSE 9; to pixel 0, 0.
  const std::vector<float> ref = {1.0f, 1.0f}, test = {1.0f, 4.0f};
  const std::vector<uint8_t> only1 = {0, 1}, only0 = {1, 0};
  EXPECT_DOUBLE_EQ(compare(test, ref, 1, {}, only1).mse, 9.0);
  EXPECT_DOUBLE_EQ(compare(test, ref, 1, {}, only0).mse, 0.0);
  EXPECT_DOUBLE_EQ(compare(test, ref, 1).mse, 4.5);
  const std::vector<uint8_t> none = {0, 0}, wrong = {1};
  EXPECT_THROW(compare(test, ref, 1, {}, none), std::invalid_argument);
  EXPECT_THROW(compare(test, ref, 1, {}, wrong), std::invalid_argument);
}

TEST(Metrics, SizeMismatchNamesBothSizes) {
  const std::vector<float> a(6, 0.0f), b(9, 0.0f);
  try {
    compare(a, b, 3);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("6"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("9"), std::string::npos) << e.what();
  }
}

image::Image twoLayerImage(float illum, float mixed, float main) {
  image::Image img{2, 1, {}};
  img.layers.push_back(image::makeLayer("", {"R", "G", "B"}, 2, 1));
  img.layers.push_back(image::makeLayer("caustics_illumination", {"R", "G", "B"}, 2, 1));
  img.layers.push_back(image::makeLayer("caustics_mixed", {"R", "G", "B"}, 2, 1));
  for (float& v : img.layers[0].pixels)
    v = main;
  for (float& v : img.layers[1].pixels)
    v = illum;
  for (float& v : img.layers[2].pixels)
    v = mixed;
  return img;
}

TEST(Metrics, CausticLayersAreSummed) {
  // Caustics = illumination + mixed: 0.25 + 0.5 vs 0.5 + 0.5 -> every difference 0.25; the main
  // layer differs by 1 and must not enter the caustic metric.
  const image::Image test = twoLayerImage(0.25f, 0.5f, 2.0f), ref = twoLayerImage(0.5f, 0.5f, 1.0f);
  const image::Layer c = causticLayer(ref);
  EXPECT_FLOAT_EQ(c.pixels[0], 1.0f);
  EXPECT_DOUBLE_EQ(compareCaustics(test, ref).mse, 0.0625);
  EXPECT_DOUBLE_EQ(compareLayer(test, ref, "").mse, 1.0);
  image::Image noCaustics{2, 1, {}};
  noCaustics.layers.push_back(image::makeLayer("", {"R", "G", "B"}, 2, 1));
  EXPECT_THROW(causticLayer(noCaustics), std::runtime_error);
  const std::vector<uint8_t> mask = maskAbove(c, 0.9f);
  EXPECT_EQ(mask, (std::vector<uint8_t>{1, 1}));
  EXPECT_EQ(maskAbove(c, 1.0f), (std::vector<uint8_t>{0, 0}));
}

TEST(Metrics, ReadsExrReference) {
  // The reference goes through EXR (half floats): values exactly representable in half survive,
  // so the metric against the in-memory image is exactly 0.
  const fs::path dir = fs::temp_directory_path() / "caustics_metrics_exr";
  fs::create_directories(dir);
  const image::Image ref = twoLayerImage(0.5f, 0.25f, 1.0f);
  image::writeExr(dir / "ref.exr", ref);
  const image::Image back = loadReference(dir / "ref.exr");
  EXPECT_EQ(compareCaustics(ref, back).mse, 0.0);
  EXPECT_EQ(compareLayer(ref, back, "").psnr, std::numeric_limits<double>::infinity());
  EXPECT_THROW(loadReference(dir / "missing.exr"), std::runtime_error);
  image::Image small{1, 1, {}};
  small.layers.push_back(image::makeLayer("", {"R", "G", "B"}, 1, 1));
  EXPECT_THROW(compareLayer(small, back, ""), std::invalid_argument);
  fs::remove_all(dir);
}

// The quantile of a test layer's luminance over the reference's lit pixels (issue 14's "foci
// kept"): only lit pixels count, grey values give their luminance, bad inputs throw.
TEST(Metrics, LitLuminanceQuantileCountsOnlyLitPixels) {
  // Reference: 100 pixels, the first 10 dark. Test: pixel i has grey value i.
  std::vector<float> ref(300, 1.0f), test(300);
  for (size_t p = 0; p < 100; ++p) {
    for (size_t c = 0; c < 3; ++c) {
      test[3 * p + c] = float(p);
      if (p < 10) ref[3 * p + c] = 0.0f;
    }
  }
  // 90 lit pixels with luminance 10..99: the k-th smallest, k = floor(q * 90).
  EXPECT_NEAR(litLuminanceQuantile(test, ref, 0.0), 10.0, 1e-9);
  EXPECT_NEAR(litLuminanceQuantile(test, ref, 0.5), 55.0, 1e-9);
  EXPECT_NEAR(litLuminanceQuantile(test, ref, 0.99), 99.0, 1e-9);
  EXPECT_NEAR(litLuminanceQuantile(test, ref, 1.0), 99.0, 1e-9);
  EXPECT_EQ(litLuminanceQuantile(test, std::vector<float>(300, 0.0f), 0.99), 0.0);
  EXPECT_THROW(litLuminanceQuantile(test, std::vector<float>(297, 1.0f), 0.99),
               std::invalid_argument);
  EXPECT_THROW(litLuminanceQuantile(test, ref, 1.5), std::invalid_argument);
  EXPECT_NEAR(meanValue(test), 49.5, 1e-9);
  EXPECT_EQ(meanValue(std::vector<float>{}), 0.0);
}

}  // namespace
}  // namespace caustics::metrics
