// The viewer's display tone map (runtime/apps/viewer, shaders/passes/viewer_tonemap.comp.glsl),
// shared by C++ and GLSL.
#ifndef CAUSTICS_SHADERS_SHARED_VIEWER_H
#define CAUSTICS_SHADERS_SHARED_VIEWER_H

#include "shared/host_device.h"

CAUSTICS_SHADER_BEGIN

CAUSTICS_CONST(uint, kTonemapBindingHdr, 0u);    // rgba32f storage image (the composite)
CAUSTICS_CONST(uint, kTonemapBindingLdr, 1u);    // rgba8 storage image (blitted to the swapchain)
CAUSTICS_CONST(uint, kTonemapBindingAccum, 2u);  // rgba32f: running sum of hdr while the view rests

struct TonemapPush {
  uvec2 size;
  float exposure;
  uint encodeSrgb;   // 1: write sRGB-encoded values (UNORM swapchain); 0: linear (SRGB swapchain)
  uint sampleCount;  // frames in the sum including this one; 1 restarts it
  uint _pad0;
};
CAUSTICS_ASSERT_SIZE(TonemapPush, 24);

CAUSTICS_SHADER_END

#endif  // CAUSTICS_SHADERS_SHARED_VIEWER_H
