// caustic_trace_only, the trace-only baseline (issue 3 §7, issue 15 §3): it must trace exactly
// caustic_trace's rays (its first segments: N x the texels the light map covers, with the
// fractional-N rule; then every later segment from the log: the same count as caustic_trace's
// rays_traced), run only when FrameSettings::traceOnlyBaseline asks for it, and leave the
// caustics untouched.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "caustic_harness.h"
#include "shared/optics.h"
#include "vk_test_env.h"

namespace caustics::test {
namespace {

constexpr uint32_t kW = 64;
constexpr uint32_t kH = 64;
constexpr uint32_t kMapRes = 32;

// A diffuse floor and a perfect mirror lit by one point light (caustics_test.cpp's mirror scene).
std::filesystem::path writeScene() {
  const auto dir = std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "caustics" / "trace_only";
  std::filesystem::create_directories(dir);
  const std::vector<TestMaterial> materials = {{{0.8f, 0.8f, 0.8f, 1.0f}, 0.0f, 1.0f},
                                               {{1.0f, 1.0f, 1.0f, 1.0f}, 1.0f, 0.0f}};
  const std::vector<TestMesh> meshes = {
      makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
      makeQuad({1, 0.05f, -0.8f}, {0, 1.15f, 0}, {0, 0, 1.6f}, {-1, 0, 0}, 1)};
  return writeGltf(dir, "mirror", meshes, materials, {{{0.0f, 1.0f, 0.0f}, 2.0f}});
}

passes::FrameSettings settings(float raysPerTexel, bool traceOnly) {
  passes::FrameSettings s;
  s.width = kW;
  s.height = kH;
  s.mapResolution = kMapRes;
  s.raysPerTexel = raysPerTexel;
  s.maxDepth = 1;
  s.seed = 7;
  s.frame = 3;
  s.traceOnlyBaseline = traceOnly;
  return s;
}

shader::GpuCamera camera() {
  return makeCamera({-0.4f, 2.6f, 0.0f}, {-0.4f, 0.0f, 0.0f}, {1, 0, 0}, 1.1f, kW, kH);
}

double traceOnlyRays(const CausticHarness& h) {
  for (const auto& p : h.graph().passes()) {
    if (p->name() == "caustic_trace_only") return p->stats().at("trace_only_rays");
  }
  throw std::runtime_error("no caustic_trace_only pass in the graph");
}

// caustic_trace's own count of the first-segment rays it generated
// (CausticStats::firstSegmentRays).
double firstSegmentRays(const CausticHarness& h) {
  for (const auto& p : h.graph().passes()) {
    if (p->name() == "caustic_trace") return p->stats().at("first_segment_rays");
  }
  throw std::runtime_error("no caustic_trace pass in the graph");
}

// caustic_trace's first-segment rays, counted on the CPU from the light map read back: the shader's
// texel rule (covered texels only; ray floor(N) for texels whose golden-ratio number is <
// fract(N)).
double expectedFirstSegments(CausticHarness& h, const passes::FrameSettings& s) {
  const formats::Package& pkg = h.scene().package();
  EXPECT_EQ(pkg.lightViews.size(), 1u);
  const uint32_t layer = pkg.lightViews.at(0).layer;
  const std::vector<glm::vec4> map = h.lightMapPositions(layer);
  const uint32_t whole = uint32_t(std::floor(s.raysPerTexel));
  const float frac = s.raysPerTexel - float(whole);
  const uint32_t stream = shader::pcgHash(shader::pcgHash(s.seed) ^ (s.frame * 0x9E3779B9u));
  double rays = 0.0;
  for (uint32_t y = 0; y < kMapRes; ++y) {
    for (uint32_t x = 0; x < kMapRes; ++x) {
      if (map[size_t(y) * kMapRes + x].w == 0.0f) continue;
      const uint32_t texelIndex = (layer * kMapRes + y) * kMapRes + x;
      rays += whole;
      if (frac > 0.0f && shader::uintToUnitFloat(texelIndex * 2654435769u + stream) < frac)
        rays += 1.0;
    }
  }
  return rays;
}

class TraceOnlyTest : public VulkanTest {};

TEST_F(TraceOnlyTest, TracesExactlyCausticTracesRaysAndLeavesCausticsUntouched) {
  const auto gltf = writeScene();
  for (const float n : {2.0f, 1.5f}) {
    SCOPED_TRACE("rays per texel " + std::to_string(n));
    const passes::FrameSettings on = settings(n, true), off = settings(n, false);
    CausticHarness withBaseline(device(), bake(gltf), gltf, camera(), on);
    withBaseline.frame(on);
    const std::vector<uint32_t> wordsWith = withBaseline.words();
    EXPECT_EQ(withBaseline.ran(),
              (std::vector<std::string>{"light_maps", "caustic_trace", "caustic_trace_only"}));
    const double expected = expectedFirstSegments(withBaseline, on);
    ASSERT_GT(expected, 100.0) << "the mirror covers too few texels for a meaningful count";
    const double first = firstSegmentRays(withBaseline);
    EXPECT_EQ(first, expected);
    // Depth 1: every first segment, plus at most one reflected segment each (mirror hits); the
    // baseline traces them all: the first segments from the function both passes use
    // (caustic_texel_rays.glsl), the reflected ones from caustic_trace's log.
    const double all = withBaseline.stats().at("rays_traced");
    EXPECT_GT(all, first);
    EXPECT_LE(all, 2.0 * first);
    const double traceOnly = traceOnlyRays(withBaseline);
    EXPECT_EQ(traceOnly, all);

    CausticHarness without(device(), bake(gltf), gltf, camera(), off);
    without.frame(off);
    EXPECT_EQ(without.ran(), (std::vector<std::string>{"light_maps", "caustic_trace"}));
    EXPECT_EQ(traceOnlyRays(without), 0.0);
    EXPECT_EQ(firstSegmentRays(without), first);
    EXPECT_EQ(without.stats().at("rays_traced"), all);
    // The baseline writes no caustics: the accumulation is bit-identical with and without it.
    EXPECT_EQ(without.words(), wordsWith);
    EXPECT_GT(std::count_if(wordsWith.begin(), wordsWith.end(), [](uint32_t w) { return w != 0; }),
              0);
  }
}

// Through a glass sphere (depth 3: entering, leaving with its exit probe, and on) the baseline
// traces every ray caustic_trace traced, segment for segment from the log, and the log leaves the
// caustic as it is.
TEST_F(TraceOnlyTest, ReplaysEverySegmentOfRefractedPaths) {
  const auto dir = std::filesystem::path(CAUSTICS_BINARY_DIR) / "tests" / "caustics" / "trace_only";
  std::filesystem::create_directories(dir);
  const std::vector<TestMesh> meshes = {makeQuad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, {0, 1, 0}, 0),
                                        makeSphere({0.0f, 0.6f, 0.0f}, 0.4f, 16, 32, 1)};
  const auto gltf =
      writeGltf(dir, "glass", meshes, {{{0.8f, 0.8f, 0.8f, 1.0f}, 0.0f, 1.0f}, solidGlass()},
                {{{0.0f, 2.0f, 0.0f}, 4.0f}});
  passes::FrameSettings on = settings(1.0f, true), off = settings(1.0f, false);
  on.maxDepth = off.maxDepth = 3;
  const shader::GpuCamera cam =
      makeCamera({0.0f, 2.2f, 1.2f}, {0.0f, 0.0f, 0.0f}, {0, 1, 0}, 1.0f, kW, kH);
  CausticHarness with(device(), bake(gltf), gltf, cam, on);
  with.frame(on);
  const double all = with.stats().at("rays_traced"), first = firstSegmentRays(with);
  // Paths through the sphere: two segments or more after the first, exit probes among them.
  EXPECT_GT(all, 2.0 * first);
  EXPECT_EQ(traceOnlyRays(with), all);
  CausticHarness without(device(), bake(gltf), gltf, cam, off);
  without.frame(off);
  EXPECT_EQ(without.stats().at("rays_traced"), all);
  EXPECT_EQ(without.words(), with.words());
}

// The segment log is sized at setScene: a frame that would log more than it holds is refused
// with an error naming the sizes, not written past its end. It throws while the frame is
// recorded, as the passes' other per-frame checks do; the test does not reuse the renderer,
// whose tracked image layouts no longer match (checked: the next frame fails validation).
TEST_F(TraceOnlyTest, ALogTooSmallForTheFrameIsRefused) {
  const auto gltf = writeScene();
  const passes::FrameSettings on = settings(1.0f, true);
  CausticHarness h(device(), bake(gltf), gltf, camera(), on);
  passes::FrameSettings deeper = on;
  deeper.maxDepth = 3;
  try {
    h.frame(deeper);
    FAIL() << "a frame deeper than the log was traced";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("segment log holds 1 rays a texel and 2 segments"),
              std::string::npos)
        << e.what();
  }
}

// FrameSettings::lightMaps = Off (GPUs with little raster hardware): no light_maps pass, every
// texel of the view gets its rays, and the rays of texels the map would have dropped end on their
// first hit. The caustic is the same: the trace checks each ray's hit itself, so the mean over
// frames agrees with the masked one, a little above it (the mask drops the texels whose centre
// misses the mirror's edge while part of them sees it).
TEST_F(TraceOnlyTest, WithoutLightMapsEveryTexelIsTracedAndTheCausticIsTheSame) {
  const auto gltf = writeScene();
  passes::FrameSettings masked = settings(1.0f, true), every = masked;
  every.lightMaps = passes::LightMapMode::Off;
  CausticHarness raster(device(), bake(gltf), gltf, camera(), masked);
  CausticHarness off(device(), bake(gltf), gltf, camera(), every);
  off.frame(every);
  EXPECT_EQ(off.ran(), (std::vector<std::string>{"caustic_trace", "caustic_trace_only"}));
  EXPECT_EQ(off.lightMapDraws(), 0u);
  EXPECT_EQ(firstSegmentRays(off), double(kMapRes * kMapRes));
  EXPECT_EQ(traceOnlyRays(off), off.stats().at("rays_traced"));  // the same rays
  raster.frame(masked);
  const double covered = firstSegmentRays(raster);
  ASSERT_GT(covered, 100.0);
  ASSERT_LT(covered, double(kMapRes * kMapRes)) << "the map should drop some texels";
  // Depth 1: at most one reflected segment per mirror hit, and the mirror hits are the same
  // texels' rays (plus edge texels): the extra rays are first segments.
  EXPECT_LE(off.stats().at("rays_traced") - firstSegmentRays(off),
            1.1 * (raster.stats().at("rays_traced") - covered) + 4.0 * kMapRes);

  constexpr uint32_t kFrames = 16;
  masked.traceOnlyBaseline = every.traceOnlyBaseline = false;
  const std::vector<glm::vec3> a = raster.accumulate(masked, kFrames);
  const std::vector<glm::vec3> b = off.accumulate(every, kFrames);
  double sumA = 0.0, sumB = 0.0, diff = 0.0, norm = 0.0;
  for (size_t i = 0; i < a.size(); ++i) {
    sumA += double(a[i].r + a[i].g + a[i].b);
    sumB += double(b[i].r + b[i].g + b[i].b);
    diff += double(glm::dot(a[i] - b[i], a[i] - b[i]));
    norm += double(glm::dot(a[i], a[i]));
  }
  ASSERT_GT(sumA, 0.0);
  std::printf("[ light maps off ] flux %.4f of the masked, relative L2 difference %.4f\n",
              sumB / sumA, std::sqrt(diff / norm));
  EXPECT_GE(sumB / sumA, 0.995);
  EXPECT_LE(sumB / sumA, 1.05);
  EXPECT_LT(std::sqrt(diff / norm), 0.15);
}

}  // namespace
}  // namespace caustics::test
