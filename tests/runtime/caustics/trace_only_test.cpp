// caustic_trace_only, the trace-only baseline (issue 3 §7): it must trace exactly caustic_trace's
// first-segment rays (count = N x the texels the light map covers, with the fractional-N rule),
// run only when FrameSettings::traceOnlyBaseline asks for it, and leave the caustics untouched.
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

TEST_F(TraceOnlyTest, TracesExactlyTheFirstSegmentsAndLeavesCausticsUntouched) {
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
    const double traceOnly = traceOnlyRays(withBaseline);
    EXPECT_EQ(traceOnly, expected);
    // Both passes generate the rays with one function (caustic_texel_rays.glsl): equal exactly.
    EXPECT_EQ(traceOnly, firstSegmentRays(withBaseline));
    // Depth 1: every first segment, plus at most one reflected segment each (mirror hits).
    const double all = withBaseline.stats().at("rays_traced");
    EXPECT_GT(all, traceOnly);
    EXPECT_LE(all, 2.0 * traceOnly);

    CausticHarness without(device(), bake(gltf), gltf, camera(), off);
    without.frame(off);
    EXPECT_EQ(without.ran(), (std::vector<std::string>{"light_maps", "caustic_trace"}));
    EXPECT_EQ(traceOnlyRays(without), 0.0);
    EXPECT_EQ(firstSegmentRays(without), traceOnly);
    EXPECT_EQ(without.stats().at("rays_traced"), all);
    // The baseline writes no caustics: the accumulation is bit-identical with and without it.
    EXPECT_EQ(without.words(), wordsWith);
    EXPECT_GT(std::count_if(wordsWith.begin(), wordsWith.end(), [](uint32_t w) { return w != 0; }),
              0);
  }
}

}  // namespace
}  // namespace caustics::test
