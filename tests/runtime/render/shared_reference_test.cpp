// The whole image against an independent renderer (../shared/references/glass_point: Blender
// Cycles with manifold next-event estimation, 2048 spp; pbrt-v4 BDPT agrees on the region means
// within 0.4 %): a solid glass sphere over a Lambertian floor under a point light, black
// surroundings. With no hidden light (no ambient, no environment) the image must match it: region
// means within a few per cent, and per pixel after a 5x5 box blur (the reference's own noise).
// Skipped when ../shared is not beside the checkout (a clean clone without it).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include <glm/gtc/type_ptr.hpp>

#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "render_test_scenes.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

namespace fs = std::filesystem;

const fs::path kReferences = fs::path(CAUSTICS_SOURCE_DIR).parent_path() / "shared/references";

struct Plane {
  uint32_t width = 0, height = 0;
  std::vector<double> v;  // one channel (luminance-free: the mean of R, G, B)
  double at(int x, int y) const { return v[size_t(y) * width + size_t(x)]; }
};

// Mean of the first three channels (R, G, B; a mask's one channel) of an EXR's main layer.
Plane meanRgb(const image::Image& img) {
  const image::Layer& l = img.layer("");
  Plane p;
  p.width = img.width;
  p.height = img.height;
  p.v.resize(size_t(img.width) * img.height);
  const size_t c = l.channels();
  for (size_t i = 0; i < p.v.size(); ++i) {
    double s = 0.0;
    const size_t n = std::min<size_t>(c, 3);
    for (size_t k = 0; k < n; ++k)
      s += double(l.pixels[i * c + k]);
    p.v[i] = s / double(n);
  }
  return p;
}

Plane blur5(const Plane& in) {
  Plane out = in;
  for (int y = 0; y < int(in.height); ++y) {
    for (int x = 0; x < int(in.width); ++x) {
      double s = 0.0;
      int n = 0;
      for (int dy = -2; dy <= 2; ++dy) {
        for (int dx = -2; dx <= 2; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= int(in.width) || yy >= int(in.height)) continue;
          s += in.at(xx, yy);
          ++n;
        }
      }
      out.v[size_t(y) * in.width + size_t(x)] = s / n;
    }
  }
  return out;
}

class SharedReferenceTest : public VulkanTest {};

TEST_F(SharedReferenceTest, GlassPointMatchesCyclesRegionMeansAndBlurredPixels) {
  const fs::path dir = kReferences / "glass_point";
  if (!fs::exists(dir / "glass_point.gltf")) GTEST_SKIP() << dir << " is not beside this checkout";
  const fs::path work = freshTempDir("shared_reference");
  const fs::path pkg = work / "glass_point.cbk";
  bakePackage(dir / "glass_point.gltf", pkg);
  scene::GpuScene s(device(), scene::loadPackage(dir / "glass_point.gltf", pkg),
                    dir / "glass_point.gltf");
  ASSERT_FALSE(s.package().cameras.empty());
  EXPECT_EQ(s.package().environment.ambient, 0.0f);
  EXPECT_EQ(s.package().environment.color, (formats::Vec3{0, 0, 0}));
  constexpr uint32_t kSize = 256, kFrames = 24;
  passes::FrameSettings settings;
  settings.width = settings.height = kSize;
  settings.maxDepth = 8;
  passes::Renderer r(device(), s, settings);
  const formats::CameraRecord& c = s.package().cameras[0];
  const shader::GpuCamera camera =
      passes::makeSceneCamera(glm::make_mat4(c.transform.data()), c.yfov, c.znear, s.boundsMin(),
                              s.boundsMax(), kSize, kSize);
  Plane ours;
  ours.width = ours.height = kSize;
  ours.v.assign(size_t(kSize) * kSize, 0.0);
  for (uint32_t f = 0; f < kFrames; ++f) {
    shader::GpuCamera cf = camera;
    cf.frame = f;
    r.renderFrame(cf, f);
    const std::vector<float> hdr = r.readImage(passes::res::kHdr);
    for (size_t i = 0; i < ours.v.size(); ++i)
      ours.v[i] +=
          (double(hdr[4 * i]) + double(hdr[4 * i + 1]) + double(hdr[4 * i + 2])) / (3.0 * kFrames);
  }
  const Plane ref = meanRgb(image::readExr(dir / "blender_glass_point_mnee_2048spp.exr"));
  const Plane caustic = meanRgb(image::readExr(dir / "mask_caustic_region.exr"));
  const Plane through = meanRgb(image::readExr(dir / "mask_through_sphere.exr"));
  ASSERT_EQ(ref.width, kSize);
  ASSERT_EQ(ref.height, kSize);
  auto regionMean = [&](const Plane& p, const Plane* mask) {
    double s2 = 0.0, n = 0.0;
    for (size_t i = 0; i < p.v.size(); ++i) {
      const double w = mask ? (mask->v[i] > 0.5 ? 1.0 : 0.0) : 1.0;
      s2 += w * p.v[i];
      n += w;
    }
    return s2 / std::max(n, 1.0);
  };
  const double whole = regionMean(ours, nullptr) / regionMean(ref, nullptr);
  const double causticRatio = regionMean(ours, &caustic) / regionMean(ref, &caustic);
  const double throughRatio = regionMean(ours, &through) / regionMean(ref, &through);
  // Per pixel after a 5x5 blur: the mean absolute relative error over the caustic region and
  // over the whole image's lit pixels (reference > 1 % of its mean).
  const Plane bo = blur5(ours), br = blur5(ref);
  double causticErr = 0.0, causticN = 0.0, litErr = 0.0, litN = 0.0;
  const double refMean = regionMean(ref, nullptr);
  for (size_t i = 0; i < bo.v.size(); ++i) {
    if (br.v[i] <= 0.01 * refMean) continue;
    const double e = std::abs(bo.v[i] - br.v[i]) / br.v[i];
    litErr += e;
    litN += 1.0;
    if (caustic.v[i] > 0.5) {
      causticErr += e;
      causticN += 1.0;
    }
  }
  std::cout << "[ glass_point vs Cycles ] mean ratio: whole image " << whole << ", caustic region "
            << causticRatio << ", through the sphere " << throughRatio
            << "; 5x5-blurred per-pixel mean |rel. error|: caustic region " << causticErr / causticN
            << ", lit pixels " << litErr / litN << " (" << kFrames << " frames)\n";
  image::Image out;
  out.width = out.height = kSize;
  image::Layer rgb = image::makeLayer("", {"R", "G", "B"}, kSize, kSize);
  for (size_t i = 0; i < ours.v.size(); ++i)
    for (int k = 0; k < 3; ++k)
      rgb.pixels[i * 3 + size_t(k)] = float(ours.v[i]);
  image::writePng(work / "glass_point_ours.png", kSize, kSize, rgb);
  EXPECT_NEAR(whole, 1.0, 0.03);
  EXPECT_NEAR(causticRatio, 1.0, 0.03);
  EXPECT_NEAR(throughRatio, 1.0, 0.05);
  EXPECT_LT(causticErr / causticN, 0.10);
  if (!std::getenv("CAUSTICS_KEEP_TEST_DIR")) fs::remove_all(work);
}

}  // namespace
}  // namespace caustics::test
