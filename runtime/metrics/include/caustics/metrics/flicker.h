// Temporal stability (issue 6 §4): frame-to-frame flicker of a layer along a camera path over a
// static scene. Each pixel of the current frame is reprojected into the previous frame through its
// world position and the previous camera's view-projection; where the previous frame saw the same
// surface, the absolute difference of the two values is flicker (noise that changes per frame),
// plus whatever the reprojection itself resamples (the same for every renderer along one path:
// compare a render's flicker with the reference's along the same path). No Vulkan.
#pragma once

#include <cstddef>
#include <span>

#include <glm/glm.hpp>

#include "caustics/image/image.h"

namespace caustics::metrics {

struct FlickerOptions {
  // A bilinear tap of the previous frame counts only where its world position lies within
  // depthTolerance x (the current pixel's linear depth) of the reprojected point: a disocclusion
  // (the previous frame saw another surface there) is not flicker.
  double depthTolerance = 0.05;
};

struct FlickerResult {
  double meanAbsLuminance = 0.0;  // mean |Y_cur - Y_prev| (Rec. 709 Y) over the valid pixels
  double meanAbsRgb = 0.0;        // mean |c_cur - c_prev| over the valid pixels' R, G, B
  double meanLuminance = 0.0;     // mean Y_cur over the valid pixels (to relate the flicker to)
  size_t valid = 0;               // pixels compared
  size_t background = 0;          // current pixels with no surface (linear depth <= 0)
  size_t offscreen = 0;           // reprojected outside the previous image
  size_t occluded = 0;            // no depth-consistent previous tap
  size_t pairs = 0;               // frame pairs averaged (1 for temporalFlicker)
};

// `prev`/`cur`: RGB (first 3 channels) layers of width x height; `curWorldPos`/`prevWorldPos`:
// the G-buffer positions (>= 4 channels: world xyz, linear view depth w, 0 = background);
// `prevViewProj`: the previous frame's view-projection (Vulkan clip space: y down, depth 0..1).
// Throws std::invalid_argument naming the image on a size or channel mismatch or a non-finite
// value, and when no pixel is valid.
FlickerResult temporalFlicker(const image::Layer& prev, const image::Layer& cur,
                              const image::Layer& curWorldPos, const image::Layer& prevWorldPos,
                              const glm::mat4& prevViewProj, uint32_t width, uint32_t height,
                              const FlickerOptions& options = {});

// One frame of a path: its colour layer, its G-buffer positions and its camera's view-projection.
struct FlickerFrame {
  image::Layer colour;
  image::Layer worldPos;
  glm::mat4 viewProj{1.0f};
};

// The mean of temporalFlicker over consecutive pairs (each pair weighs the same; counts are
// summed). Needs >= 2 frames (std::invalid_argument otherwise).
FlickerResult sequenceFlicker(std::span<const FlickerFrame> frames, uint32_t width, uint32_t height,
                              const FlickerOptions& options = {});

}  // namespace caustics::metrics
