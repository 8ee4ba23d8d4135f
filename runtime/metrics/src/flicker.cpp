#include "caustics/metrics/flicker.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace caustics::metrics {

namespace {

double luminance(double r, double g, double b) {
  return 0.2126 * r + 0.7152 * g + 0.0722 * b;
}

// `what` names the image's role (e.g. "previous colour"), the layer its name.
void checkLayer(const image::Layer& l, const char* what, size_t minChannels, uint32_t w,
                uint32_t h) {
  const std::string name = std::string(what) + " layer '" + l.name + "'";
  if (l.channels() < minChannels) {
    throw std::invalid_argument("temporalFlicker: " + name + " has " +
                                std::to_string(l.channels()) +
                                " channels, needs >= " + std::to_string(minChannels));
  }
  const size_t want = size_t(w) * h * l.channels();
  if (l.pixels.size() != want) {
    throw std::invalid_argument("temporalFlicker: " + name + " has " +
                                std::to_string(l.pixels.size()) + " floats, " + std::to_string(w) +
                                "x" + std::to_string(h) + "x" + std::to_string(l.channels()) +
                                " = " + std::to_string(want) + " expected");
  }
  for (size_t i = 0; i < l.pixels.size(); ++i) {
    if (!std::isfinite(l.pixels[i])) {
      const size_t p = i / l.channels();
      throw std::invalid_argument("temporalFlicker: " + name + " is not finite at pixel (" +
                                  std::to_string(p % w) + ", " + std::to_string(p / w) +
                                  ") channel " + std::to_string(i % l.channels()));
    }
  }
}

}  // namespace

FlickerResult temporalFlicker(const image::Layer& prev, const image::Layer& cur,
                              const image::Layer& curWorldPos, const image::Layer& prevWorldPos,
                              const glm::mat4& prevViewProj, uint32_t width, uint32_t height,
                              const FlickerOptions& options) {
  if (width == 0 || height == 0) {
    throw std::invalid_argument("temporalFlicker: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is empty");
  }
  if (!(options.depthTolerance > 0.0)) {
    throw std::invalid_argument("temporalFlicker: depthTolerance " +
                                std::to_string(options.depthTolerance) + " must be > 0");
  }
  checkLayer(prev, "previous colour", 3, width, height);
  checkLayer(cur, "current colour", 3, width, height);
  checkLayer(curWorldPos, "current world-position", 4, width, height);
  checkLayer(prevWorldPos, "previous world-position", 4, width, height);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(prevViewProj[c][r])) {
        throw std::invalid_argument("temporalFlicker: prevViewProj is not finite");
      }

  const size_t cc = cur.channels(), pc = prev.channels();
  const size_t cw = curWorldPos.channels(), pw = prevWorldPos.channels();
  FlickerResult out;
  out.pairs = 1;
  double sumY = 0.0, sumRgb = 0.0, sumCurY = 0.0;
  for (uint32_t y = 0; y < height; ++y) {
    for (uint32_t x = 0; x < width; ++x) {
      const size_t p = size_t(y) * width + x;
      const float* wp = &curWorldPos.pixels[p * cw];
      const double depth = wp[3];
      if (!(depth > 0.0)) {
        ++out.background;
        continue;
      }
      const glm::vec3 world(wp[0], wp[1], wp[2]);
      const glm::vec4 clip = prevViewProj * glm::vec4(world, 1.0f);
      if (!(clip.w > 0.0f)) {
        ++out.offscreen;
        continue;
      }
      // Vulkan NDC -> continuous pixel coordinates whose integers are pixel centres (row 0 at
      // the top: makeCamera's projection flips y).
      const double u = (0.5 * double(clip.x / clip.w) + 0.5) * width - 0.5;
      const double v = (0.5 * double(clip.y / clip.w) + 0.5) * height - 0.5;
      if (!(u >= -0.5 && u <= width - 0.5 && v >= -0.5 && v <= height - 0.5)) {
        ++out.offscreen;
        continue;
      }
      // Bilinear over the depth-consistent taps (weights renormalised); taps outside the image
      // are left out like occluded ones.
      const double fu = std::floor(u), fv = std::floor(v);
      const double ax = u - fu, ay = v - fv;
      const long x0 = long(fu), y0 = long(fv);
      const double tol = options.depthTolerance * depth;
      std::array<double, 3> value{0.0, 0.0, 0.0};
      double weight = 0.0;
      for (int dy = 0; dy < 2; ++dy) {
        for (int dx = 0; dx < 2; ++dx) {
          const double wgt = (dx ? ax : 1.0 - ax) * (dy ? ay : 1.0 - ay);
          const long tx = x0 + dx, ty = y0 + dy;
          if (wgt <= 0.0 || tx < 0 || ty < 0 || tx >= long(width) || ty >= long(height)) continue;
          const size_t q = size_t(ty) * width + size_t(tx);
          const float* pp = &prevWorldPos.pixels[q * pw];
          if (!(pp[3] > 0.0f)) continue;
          if (double(glm::length(glm::vec3(pp[0], pp[1], pp[2]) - world)) > tol) continue;
          for (size_t k = 0; k < 3; ++k)
            value[k] += wgt * double(prev.pixels[q * pc + k]);
          weight += wgt;
        }
      }
      // A pixel whose consistent taps carry almost no weight would take its value from a
      // neighbour across a depth edge: occluded.
      if (weight < 1e-3) {
        ++out.occluded;
        continue;
      }
      const float* c = &cur.pixels[p * cc];
      double dRgb = 0.0;
      for (size_t k = 0; k < 3; ++k) {
        value[k] /= weight;
        dRgb += std::abs(double(c[k]) - value[k]);
      }
      const double yCur = luminance(c[0], c[1], c[2]);
      sumY += std::abs(yCur - luminance(value[0], value[1], value[2]));
      sumRgb += dRgb / 3.0;
      sumCurY += yCur;
      ++out.valid;
    }
  }
  if (out.valid == 0) {
    throw std::invalid_argument(
        "temporalFlicker: no pixel of '" + cur.name + "' reprojects onto the previous frame (" +
        std::to_string(out.background) + " background, " + std::to_string(out.offscreen) +
        " off-screen, " + std::to_string(out.occluded) + " occluded)");
  }
  out.meanAbsLuminance = sumY / double(out.valid);
  out.meanAbsRgb = sumRgb / double(out.valid);
  out.meanLuminance = sumCurY / double(out.valid);
  return out;
}

FlickerResult sequenceFlicker(std::span<const FlickerFrame> frames, uint32_t width, uint32_t height,
                              const FlickerOptions& options) {
  if (frames.size() < 2) {
    throw std::invalid_argument("sequenceFlicker: " + std::to_string(frames.size()) +
                                " frame(s), needs >= 2");
  }
  FlickerResult sum;
  for (size_t i = 1; i < frames.size(); ++i) {
    const FlickerFrame &a = frames[i - 1], &b = frames[i];
    FlickerResult r;
    try {
      r = temporalFlicker(a.colour, b.colour, b.worldPos, a.worldPos, a.viewProj, width, height,
                          options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("sequenceFlicker: frames " + std::to_string(i - 1) + " -> " +
                                  std::to_string(i) + ": " + e.what());
    }
    sum.meanAbsLuminance += r.meanAbsLuminance;
    sum.meanAbsRgb += r.meanAbsRgb;
    sum.meanLuminance += r.meanLuminance;
    sum.valid += r.valid;
    sum.background += r.background;
    sum.offscreen += r.offscreen;
    sum.occluded += r.occluded;
  }
  sum.pairs = frames.size() - 1;
  const double n = double(sum.pairs);
  sum.meanAbsLuminance /= n;
  sum.meanAbsRgb /= n;
  sum.meanLuminance /= n;
  return sum;
}

}  // namespace caustics::metrics
