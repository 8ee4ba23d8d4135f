// Error metrics of a rendered image against a reference (issue 5 §2): RMSE, relative MSE, PSNR and
// mean relative error, per channel or on luminance, over every pixel or a mask, for one layer or
// the caustic layers (caustics_illumination + caustics_mixed) alone. No Vulkan.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "caustics/image/image.h"

namespace caustics::metrics {

// What one sample is: every channel of every pixel, or one Rec. 709 luminance per pixel
// (Y = 0.2126 R + 0.7152 G + 0.0722 B; needs 3 channels).
enum class Reduce { Channels, Luminance };

// relMSE epsilon: relMSE = mean (t - r)^2 / (r^2 + eps) (Rousselle et al. 2011, "Adaptive
// sampling and reconstruction using greedy error minimization", eq. 3; their eps = 0.01). The same
// eps bounds the mean relative error's denominator: mean |t - r| / (|r| + eps). It keeps black
// reference pixels (most of a caustic layer) from dominating: there the metric is ~ t^2 / eps.
inline constexpr double kDefaultRelEpsilon = 1e-2;

struct MetricOptions {
  Reduce reduce = Reduce::Channels;
  double epsilon = kDefaultRelEpsilon;
  // PSNR = 10 log10(peak^2 / MSE). HDR images have no fixed white, so peak <= 0 (default) uses the
  // reference's largest sample over the compared pixels (channels or luminance, as reduced); a
  // reference with no positive sample then uses peak 1.
  double peak = 0.0;
};

struct Metrics {
  double mse = 0.0;
  double rmse = 0.0;
  double relMse = 0.0;
  double psnr = 0.0;  // +inf for identical images
  double meanRelError = 0.0;
  double peak = 0.0;   // the peak PSNR used
  size_t samples = 0;  // values compared (pixels x channels, or pixels for luminance)
};

// Compares interleaved images of `channels` floats per pixel. `mask` (one byte per pixel, nonzero:
// compared) may be empty (every pixel). Throws std::invalid_argument naming both sizes when the
// spans disagree, and when the mask selects no pixel.
Metrics compare(std::span<const float> test, std::span<const float> reference, size_t channels,
                const MetricOptions& options = {}, std::span<const uint8_t> mask = {});

// Layers of equal size and channel names; throws std::invalid_argument naming both layers.
Metrics compare(const image::Layer& test, const image::Layer& reference,
                const MetricOptions& options = {}, std::span<const uint8_t> mask = {});

// The caustic layers summed: caustics_illumination + caustics_mixed (an absent layer counts as
// zero; at least one must be present, else std::runtime_error naming the image's layers).
image::Layer causticLayer(const image::Image& image);

// Metrics of the layer `layer` ("" for the main RGB) of two images; the images must have equal
// sizes (std::invalid_argument naming both).
Metrics compareLayer(const image::Image& test, const image::Image& reference,
                     const std::string& layer, const MetricOptions& options = {},
                     std::span<const uint8_t> mask = {});
// Metrics of the caustic layers alone (causticLayer of both).
Metrics compareCaustics(const image::Image& test, const image::Image& reference,
                        const MetricOptions& options = {}, std::span<const uint8_t> mask = {});

// A mask of the pixels where `layer`'s largest channel exceeds `threshold` (e.g. where the
// reference has caustic light).
std::vector<uint8_t> maskAbove(const image::Layer& layer, float threshold);

// The mean of every sample (every channel of every pixel); 0 for no sample.
double meanValue(std::span<const float> samples);

// The q-quantile (0 <= q <= 1; e.g. 0.99) of the Rec. 709 luminance of `test` (RGB, 3 floats per
// pixel) over the pixels where `reference`'s luminance exceeds `threshold`: issue 14's "foci
// kept" (a denoised caustic layer's 99th percentile against the converged image's). 0 when no
// pixel qualifies. Throws std::invalid_argument naming both sizes when they differ or are not
// whole RGB pixels, and naming q when it lies outside [0, 1].
double litLuminanceQuantile(std::span<const float> test, std::span<const float> reference, double q,
                            double threshold = 1e-6);

// The reference: an EXR written by caustics-render (image::readExr; throws naming the file).
image::Image loadReference(const std::filesystem::path& exr);

}  // namespace caustics::metrics
