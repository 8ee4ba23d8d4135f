#include "caustics/metrics/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace caustics::metrics {

namespace {

double luminance(const float* p) {
  return 0.2126 * double(p[0]) + 0.7152 * double(p[1]) + 0.0722 * double(p[2]);
}

std::string names(const image::Layer& l) {
  std::string s;
  for (const std::string& c : l.channelNames)
    s += (s.empty() ? "" : ",") + c;
  return "'" + l.name + "' (" + s + ")";
}

void checkSizes(const image::Image& test, const image::Image& reference) {
  if (test.width != reference.width || test.height != reference.height) {
    throw std::invalid_argument("metrics: test image " + std::to_string(test.width) + "x" +
                                std::to_string(test.height) + " vs reference " +
                                std::to_string(reference.width) + "x" +
                                std::to_string(reference.height));
  }
}

}  // namespace

Metrics compare(std::span<const float> test, std::span<const float> reference, size_t channels,
                const MetricOptions& options, std::span<const uint8_t> mask) {
  if (channels == 0) throw std::invalid_argument("metrics::compare: 0 channels per pixel");
  if (test.size() != reference.size()) {
    throw std::invalid_argument("metrics::compare: test has " + std::to_string(test.size()) +
                                " floats, reference " + std::to_string(reference.size()));
  }
  if (test.size() % channels != 0) {
    throw std::invalid_argument("metrics::compare: " + std::to_string(test.size()) +
                                " floats are not a multiple of " + std::to_string(channels) +
                                " channels");
  }
  const size_t pixels = test.size() / channels;
  if (!mask.empty() && mask.size() != pixels) {
    throw std::invalid_argument("metrics::compare: mask has " + std::to_string(mask.size()) +
                                " pixels, the images " + std::to_string(pixels));
  }
  if (options.reduce == Reduce::Luminance && channels < 3) {
    throw std::invalid_argument("metrics::compare: luminance needs 3 channels, got " +
                                std::to_string(channels));
  }
  if (!(options.epsilon > 0.0)) {
    throw std::invalid_argument("metrics::compare: epsilon " + std::to_string(options.epsilon) +
                                " must be > 0");
  }
  double se = 0.0, rel = 0.0, absRel = 0.0, peak = 0.0;
  size_t n = 0;
  const auto add = [&](double t, double r) {
    const double d = t - r;
    se += d * d;
    rel += d * d / (r * r + options.epsilon);
    absRel += std::abs(d) / (std::abs(r) + options.epsilon);
    peak = std::max(peak, r);
    ++n;
  };
  for (size_t p = 0; p < pixels; ++p) {
    if (!mask.empty() && !mask[p]) continue;
    const float* t = test.data() + p * channels;
    const float* r = reference.data() + p * channels;
    if (options.reduce == Reduce::Luminance) {
      add(luminance(t), luminance(r));
    } else {
      for (size_t c = 0; c < channels; ++c)
        add(double(t[c]), double(r[c]));
    }
  }
  if (n == 0) throw std::invalid_argument("metrics::compare: the mask selects no pixel");
  Metrics m;
  m.samples = n;
  m.mse = se / double(n);
  m.rmse = std::sqrt(m.mse);
  m.relMse = rel / double(n);
  m.meanRelError = absRel / double(n);
  m.peak = options.peak > 0.0 ? options.peak : (peak > 0.0 ? peak : 1.0);
  m.psnr = m.mse > 0.0 ? 10.0 * std::log10(m.peak * m.peak / m.mse)
                       : std::numeric_limits<double>::infinity();
  return m;
}

Metrics compare(const image::Layer& test, const image::Layer& reference,
                const MetricOptions& options, std::span<const uint8_t> mask) {
  if (test.channelNames != reference.channelNames ||
      test.pixels.size() != reference.pixels.size()) {
    throw std::invalid_argument("metrics::compare: layer " + names(test) + " of " +
                                std::to_string(test.pixels.size()) + " floats vs reference " +
                                names(reference) + " of " +
                                std::to_string(reference.pixels.size()) + " floats");
  }
  return compare(test.pixels, reference.pixels, test.channels(), options, mask);
}

image::Layer causticLayer(const image::Image& img) {
  const image::Layer* illum = img.find("caustics_illumination");
  const image::Layer* mixed = img.find("caustics_mixed");
  if (!illum && !mixed) {
    std::string have;
    for (const image::Layer& l : img.layers)
      have += (have.empty() ? "'" : ", '") + l.name + "'";
    throw std::runtime_error(
        "metrics: the image has no caustics_illumination or caustics_mixed "
        "layer (it has " +
        have + ")");
  }
  image::Layer out = image::makeLayer("caustics", {"R", "G", "B"}, img.width, img.height);
  for (const image::Layer* l : {illum, mixed}) {
    if (!l) continue;
    if (l->channels() != 3 || l->pixels.size() != out.pixels.size()) {
      throw std::runtime_error("metrics: layer " + names(*l) + " is not " +
                               std::to_string(img.width) + "x" + std::to_string(img.height) +
                               " RGB");
    }
    for (size_t i = 0; i < out.pixels.size(); ++i)
      out.pixels[i] += l->pixels[i];
  }
  return out;
}

Metrics compareLayer(const image::Image& test, const image::Image& reference,
                     const std::string& layer, const MetricOptions& options,
                     std::span<const uint8_t> mask) {
  checkSizes(test, reference);
  return compare(test.layer(layer), reference.layer(layer), options, mask);
}

Metrics compareCaustics(const image::Image& test, const image::Image& reference,
                        const MetricOptions& options, std::span<const uint8_t> mask) {
  checkSizes(test, reference);
  return compare(causticLayer(test), causticLayer(reference), options, mask);
}

std::vector<uint8_t> maskAbove(const image::Layer& layer, float threshold) {
  const size_t c = layer.channels();
  std::vector<uint8_t> mask(c ? layer.pixels.size() / c : 0, 0);
  for (size_t p = 0; p < mask.size(); ++p) {
    float m = layer.pixels[p * c];
    for (size_t k = 1; k < c; ++k)
      m = std::max(m, layer.pixels[p * c + k]);
    mask[p] = m > threshold ? 1 : 0;
  }
  return mask;
}

double meanValue(std::span<const float> samples) {
  double sum = 0.0;
  for (float v : samples)
    sum += double(v);
  return samples.empty() ? 0.0 : sum / double(samples.size());
}

double litLuminanceQuantile(std::span<const float> test, std::span<const float> reference, double q,
                            double threshold) {
  if (test.size() != reference.size() || test.size() % 3 != 0) {
    throw std::invalid_argument("litLuminanceQuantile: test has " + std::to_string(test.size()) +
                                " floats, reference " + std::to_string(reference.size()) +
                                " (need equal sizes of 3 floats per pixel)");
  }
  if (!(q >= 0.0 && q <= 1.0)) {
    throw std::invalid_argument("litLuminanceQuantile: q " + std::to_string(q) +
                                " is outside [0, 1]");
  }
  std::vector<double> lit;
  for (size_t p = 0; p < reference.size(); p += 3) {
    if (luminance(&reference[p]) > threshold) lit.push_back(luminance(&test[p]));
  }
  if (lit.empty()) return 0.0;
  const size_t k = std::min(lit.size() - 1, size_t(q * double(lit.size())));
  std::nth_element(lit.begin(), lit.begin() + std::ptrdiff_t(k), lit.end());
  return lit[k];
}

image::Image loadReference(const std::filesystem::path& exr) {
  return image::readExr(exr);
}

}  // namespace caustics::metrics
