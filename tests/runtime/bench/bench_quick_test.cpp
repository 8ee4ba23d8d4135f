// caustics-bench --quick (glass_sphere and a 20k-triangle atrium at 96x96, lavapipe): runs it once
// and checks what the sweep must show, not only that it ran.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

using Row = std::map<std::string, std::string>;

std::string readAll(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A CSV (fields quoted with "" escapes) as rows keyed by header; every row must have the header's
// field count.
std::vector<Row> readCsv(const fs::path& p) {
  std::vector<std::vector<std::string>> lines;
  std::vector<std::string> cur;
  std::string field;
  bool quoted = false;
  const std::string t = readAll(p);
  for (size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (quoted) {
      if (c == '"' && i + 1 < t.size() && t[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cur.push_back(field);
      field.clear();
    } else if (c == '\n') {
      cur.push_back(field);
      field.clear();
      lines.push_back(cur);
      cur.clear();
    } else {
      field += c;
    }
  }
  EXPECT_TRUE(cur.empty() && field.empty()) << p << ": no newline at the end";
  EXPECT_FALSE(quoted) << p << ": unterminated quote";
  std::vector<Row> rows;
  if (lines.empty()) {
    ADD_FAILURE() << p << " is empty";
    return rows;
  }
  for (size_t l = 1; l < lines.size(); ++l) {
    EXPECT_EQ(lines[l].size(), lines[0].size()) << p << " line " << l + 1;
    Row r;
    for (size_t k = 0; k < lines[0].size() && k < lines[l].size(); ++k)
      r[lines[0][k]] = lines[l][k];
    rows.push_back(r);
  }
  return rows;
}

double num(const Row& r, const std::string& key) {
  const auto it = r.find(key);
  if (it == r.end()) {
    ADD_FAILURE() << "no column " << key;
    return NAN;
  }
  size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(it->second, &used);
  } catch (...) {
  }
  EXPECT_EQ(used, it->second.size()) << key << " = '" << it->second << "' is not a number";
  return v;
}

std::vector<Row> select(const std::vector<Row>& rows, const std::string& key,
                        const std::string& value) {
  std::vector<Row> out;
  for (const Row& r : rows)
    if (r.at(key) == value) out.push_back(r);
  return out;
}

class BenchQuick : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ctest runs every test of this suite as its own process, two at a time: each process sweeps
    // into its own folder (a shared one let one run delete the other's scenes).
    s_out = fs::temp_directory_path() /
            ("caustics_bench_quick_test." + std::to_string(static_cast<long>(getpid())));
    fs::remove_all(s_out);
    // Against its own long accumulation (rpt 8, depth 16): the estimator's noise alone, so the
    // 1/sqrt(N) law is testable; the real reference mode's bias would hide it at small N.
    // llvmpipe's worker threads wait on each other; on a shared 2-core machine that stalls a
    // frame for seconds, while rendering on the calling thread (LP_NUM_THREADS=0) does not.
    const std::string cmd = std::string(std::getenv("LP_NUM_THREADS") ? "" : "LP_NUM_THREADS=0 ") +
                            "'" + CAUSTICS_BENCH_EXE + "' --quick --out '" + s_out.string() +
                            "' --tools '" + CAUSTICS_TOOLS_DIR +
                            "' --reference-mode accumulation --validation > '" + s_out.string() +
                            ".log' 2>&1";
    const auto t0 = std::chrono::steady_clock::now();
    s_rc = std::system(cmd.c_str());
    s_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    s_log = readAll(s_out.string() + ".log");
  }
  static void TearDownTestSuite() {
    std::error_code ec;
    fs::remove_all(s_out, ec);
    fs::remove(s_out.string() + ".log", ec);
  }
  void SetUp() override {
    if (s_rc != 0 && s_log.find("no Vulkan device") != std::string::npos &&
        !std::getenv("CAUSTICS_REQUIRE_VULKAN")) {
      GTEST_SKIP() << s_log;
    }
    ASSERT_EQ(s_rc, 0) << s_log;
  }
  static fs::path s_out;
  static int s_rc;
  static double s_seconds;
  static std::string s_log;
};
fs::path BenchQuick::s_out;
int BenchQuick::s_rc = -1;
double BenchQuick::s_seconds = 0.0;
std::string BenchQuick::s_log;

TEST_F(BenchQuick, FinishesInTime) {
  // Target: 2 minutes on an idle 2-core machine. Not a timing (the bench itself reports time):
  // a guard against a hang or an order-of-magnitude regression, loose enough for a machine that
  // is also compiling (355 s seen while a -j2 build shared the 2 cores).
  EXPECT_LT(s_seconds, 600.0) << s_log;
  std::printf("caustics-bench --quick: %.1f s\n", s_seconds);
}

TEST_F(BenchQuick, ErrorFallsAsRaysPerTexelGrow) {
  const std::vector<Row> rows = select(readCsv(s_out / "settings.csv"), "sweep", "rays_per_texel");
  ASSERT_GE(rows.size(), 4u);
  // log RMSE = a + b log rpt: b ~ -1/2 (Monte Carlo noise, 1/sqrt(rays)) on the illumination
  // layer; the summed caustic layers (mixed fireflies) must at least not grow beyond noise.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (size_t i = 0; i < rows.size(); ++i) {
    const double x = std::log(num(rows[i], "rays_per_texel"));
    const double y = std::log(num(rows[i], "illumination_rmse"));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    if (i > 0) {
      EXPECT_LT(num(rows[i], "illumination_rmse"), num(rows[i - 1], "illumination_rmse"))
          << "rpt " << rows[i].at("rays_per_texel");
      EXPECT_LT(num(rows[i], "caustic_rmse"), 1.1 * num(rows[i - 1], "caustic_rmse"))
          << "rpt " << rows[i].at("rays_per_texel");
      EXPECT_GT(num(rows[i], "caustic_psnr"), num(rows[i - 1], "caustic_psnr") - 0.5);
    }
  }
  const double n = double(rows.size());
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  EXPECT_GT(slope, -0.75);
  EXPECT_LT(slope, -0.3);
  std::printf("illumination RMSE vs rays per texel: log-log slope %.3f\n", slope);
}

TEST_F(BenchQuick, RaysScaleLinearlyWithRaysPerTexelAndMapTexels) {
  const std::vector<Row> settings = readCsv(s_out / "settings.csv");
  const std::vector<Row> rpt = select(settings, "sweep", "rays_per_texel");
  const Row* one = nullptr;
  for (const Row& r : rpt)
    if (num(r, "rays_per_texel") == 1.0) one = &r;
  ASSERT_NE(one, nullptr);
  for (const Row& r : rpt) {
    const double ratio = num(r, "rays_per_frame") / num(*one, "rays_per_frame");
    EXPECT_NEAR(ratio / num(r, "rays_per_texel"), 1.0, 0.1) << "rpt " << r.at("rays_per_texel");
  }
  // Map resolution m: m^2 texels per view, one ray each.
  const std::vector<Row> maps = select(settings, "sweep", "map_res");
  ASSERT_GE(maps.size(), 2u);
  for (size_t i = 1; i < maps.size(); ++i) {
    const double texels = std::pow(num(maps[i], "map_res") / num(maps[i - 1], "map_res"), 2.0);
    EXPECT_NEAR(num(maps[i], "rays_per_frame") / num(maps[i - 1], "rays_per_frame") / texels, 1.0,
                0.15)
        << "map " << maps[i].at("map_res");
  }
  // Depth 1 cannot pass a glass sphere (two refractions): its caustic is missing, far more error.
  const std::vector<Row> depth = select(settings, "sweep", "max_depth");
  ASSERT_GE(depth.size(), 3u);
  EXPECT_EQ(num(depth[0], "max_depth"), 1.0);
  EXPECT_GT(num(depth[0], "caustic_rmse"), 5.0 * num(depth[2], "caustic_rmse"));
  for (const Row& r : settings)
    EXPECT_EQ(r.at("reference_mode").rfind("accumulation", 0), 0u) << r.at("reference_mode");
}

TEST_F(BenchQuick, RaysScaleWithLightsTraced) {
  const std::vector<Row> rows = readCsv(s_out / "lights.csv");
  ASSERT_GE(rows.size(), 4u);
  const double perLight0 =
      num(rows[0], "first_segment_rays_per_frame") / num(rows[0], "lights_traced");
  for (const Row& r : rows) {
    // One of the 4 fixed lights is culled: K - 1 traced.
    EXPECT_EQ(num(r, "lights_traced"), num(r, "lights") - 1.0) << r.at("scene");
    // Rays per traced light stay within 35% (the aisle lights see less specular surface than the
    // fixed ones, so not exactly equal); the camera does not change them.
    EXPECT_NEAR(num(r, "first_segment_rays_per_frame") / num(r, "lights_traced") / perLight0, 1.0,
                0.35)
        << r.at("scene") << " " << r.at("view");
  }
  for (size_t i = 0; i + 1 < rows.size(); i += 2) {
    EXPECT_EQ(rows[i].at("view"), "visible");
    EXPECT_EQ(rows[i + 1].at("view"), "out_of_view");
    EXPECT_EQ(num(rows[i], "rays_per_frame"), num(rows[i + 1], "rays_per_frame"));
  }
  EXPECT_GT(num(rows[2], "rays_per_frame"), 1.3 * num(rows[0], "rays_per_frame"));
}

TEST_F(BenchQuick, CulledLightsAddNoRays) {
  const std::vector<Row> rows = readCsv(s_out / "culled.csv");
  ASSERT_EQ(rows.size(), 2u);
  const double extra = num(rows[1], "extra_culled_lights");
  EXPECT_GT(extra, 0.0);
  EXPECT_EQ(num(rows[1], "lights"), num(rows[0], "lights") + extra);
  EXPECT_EQ(num(rows[1], "lights_culled_by_bake"), num(rows[0], "lights_culled_by_bake") + extra);
  EXPECT_EQ(num(rows[1], "lights_traced"), num(rows[0], "lights_traced"));
  EXPECT_EQ(num(rows[1], "rays_per_frame"), num(rows[0], "rays_per_frame"));
  EXPECT_EQ(num(rows[1], "first_segment_rays_per_frame"),
            num(rows[0], "first_segment_rays_per_frame"));
}

TEST_F(BenchQuick, ParetoHasTheReferenceCurve) {
  const std::vector<Row> rows = readCsv(s_out / "pareto.csv");
  const std::vector<Row> ref = select(rows, "series", "reference");
  ASSERT_GE(ref.size(), 2u);
  for (size_t i = 1; i < ref.size(); ++i)
    EXPECT_GT(num(ref[i], "time_ms"), num(ref[i - 1], "time_ms"));
  size_t speedups = 0;
  for (const Row& r : rows) {
    EXPECT_GT(num(r, "time_ms"), 0.0);
    EXPECT_GE(num(r, "caustic_rmse"), 0.0);
    if (!r.at("speedup_at_equal_error").empty()) {
      ++speedups;
      EXPECT_GT(num(r, "speedup_at_equal_error"), 0.0);
    }
  }
  EXPECT_GT(speedups, 0u);
}

// The illumination layer alone: its error follows the Monte Carlo law, so the reference's own
// time-to-error curve falls at every step and every setting's running mean improves with frames
// (the sum with the heavy-tailed mixed layer need not: docs/results.md).
TEST_F(BenchQuick, IlluminationParetoFallsWithTime) {
  const std::vector<Row> rows = readCsv(s_out / "pareto_illumination.csv");
  const std::vector<Row> ref = select(rows, "series", "reference");
  ASSERT_GE(ref.size(), 2u);
  for (size_t i = 1; i < ref.size(); ++i) {
    EXPECT_GT(num(ref[i], "time_ms"), num(ref[i - 1], "time_ms"));
    EXPECT_LT(num(ref[i], "illumination_rmse"), num(ref[i - 1], "illumination_rmse"));
  }
  for (const char* series : {"rpt=0.25", "rpt=1", "rpt=4"}) {
    const std::vector<Row> s = select(rows, "series", series);
    ASSERT_GE(s.size(), 2u) << series;
    EXPECT_LT(num(s.back(), "illumination_rmse"), num(s.front(), "illumination_rmse")) << series;
    EXPECT_FALSE(s.back().at("speedup_at_equal_error").empty()) << series;
  }
  EXPECT_TRUE(fs::exists(s_out / "pareto_glass_sphere_illumination.svg"));
}

// One test for the denoise sweep and the flicker rows: ctest runs each test of this suite as its
// own process, each of which runs the whole quick sweep.
TEST_F(BenchQuick, DenoiserLowersTheErrorAndTheFlicker) {
  // The denoise sweep: every rays-per-texel setting once raw, once denoised (the last frame's
  // image of the same run), error against the reference.
  const std::vector<Row> rows = readCsv(s_out / "denoise.csv");
  ASSERT_EQ(rows.size(), 10u);
  const Row *raw = nullptr, *den = nullptr;
  for (const Row& r : rows) {
    EXPECT_GT(num(r, "gpu_ms"), 0.0);
    EXPECT_TRUE(std::isfinite(num(r, "caustic_rmse"))) << r.at("variant");
    if (r.at("variant") == "denoised") {
      EXPECT_GT(num(r, "denoise_ms"), 0.0);
      EXPECT_FALSE(r.at("raw_rmse_at_equal_gpu_ms").empty()) << "no equal-time raw error";
    }
    if (num(r, "rays_per_texel") == 0.5) (r.at("variant") == "raw" ? raw : den) = &r;
  }
  ASSERT_NE(raw, nullptr);
  ASSERT_NE(den, nullptr);
  EXPECT_LT(num(*den, "caustic_rmse"), num(*raw, "caustic_rmse"));
  // relMSE weighs every pixel by its reference brightness (the halo as much as the focus).
  EXPECT_LT(num(*den, "caustic_rel_mse"), 0.5 * num(*raw, "caustic_rel_mse"));
  std::printf("0.5 rays per texel, caustic RMSE: raw %s, denoised %s\n",
              raw->at("caustic_rmse").c_str(), den->at("caustic_rmse").c_str());
  const std::vector<Row> summary = readCsv(s_out / "denoise_summary.csv");
  ASSERT_GE(summary.size(), 1u);
  EXPECT_EQ(summary[0].at("comparison"), "at_0.5_rpt");
  EXPECT_EQ(num(summary[0], "denoised_rmse"), num(*den, "caustic_rmse"));

  // The frame a player sees (issue 14 §2): frames 1, 2, 4, 8 of the 0.5-rays-per-texel run, for
  // both caustic layers summed and for each layer; the last is the denoise row's frame; the filter
  // conserves every layer's flux, and lowers both errors of the sum.
  const std::vector<Row> all = readCsv(s_out / "frames.csv");
  ASSERT_EQ(all.size(), 12u);
  std::map<std::string, std::vector<Row>> byLayer;
  for (const Row& r : all)
    byLayer[r.at("layer")].push_back(r);
  ASSERT_EQ(byLayer.size(), 3u);
  for (const char* layer : {"caustics", "caustics_illumination", "caustics_mixed"}) {
    const std::vector<Row>& layerRows = byLayer[layer];
    ASSERT_EQ(layerRows.size(), 4u) << layer;
    for (size_t i = 0; i < layerRows.size(); ++i) {
      EXPECT_EQ(num(layerRows[i], "frame"), double(1u << i)) << layer;
      EXPECT_NEAR(num(layerRows[i], "flux_ratio"), 1.0, 0.02) << layer << " frame " << i;
    }
  }
  const std::vector<Row>& frames = byLayer["caustics"];
  for (const Row& r : frames) {
    EXPECT_LE(num(r, "denoised_rmse"), num(r, "raw_rmse")) << "frame " << r.at("frame");
    EXPECT_LE(num(r, "denoised_rel_mse"), num(r, "raw_rel_mse")) << "frame " << r.at("frame");
    EXPECT_GT(num(r, "peak_ratio"), 0.0) << "frame " << r.at("frame");
  }
  EXPECT_EQ(num(frames.back(), "denoised_rmse"), num(*den, "caustic_rmse"));
  EXPECT_TRUE(fs::exists(s_out / "frames_glass_sphere.svg"));

  // Flicker along the short orbit: raw and denoised frames of one run, the reference per pose.
  const std::vector<Row> flicker = readCsv(s_out / "flicker.csv");
  ASSERT_EQ(flicker.size(), 3u);
  std::map<std::string, Row> by;
  for (const Row& r : flicker)
    by[r.at("series")] = r;
  ASSERT_EQ(by.size(), 3u);
  for (const auto& [series, r] : by) {
    EXPECT_GT(num(r, "flicker_luminance"), 0.0) << series;
    // The same path for all three: the same pixels compared.
    EXPECT_EQ(r.at("valid_share"), by.at("raw").at("valid_share")) << series;
    EXPECT_GT(num(r, "valid_share"), 0.3) << series;
  }
  EXPECT_LT(num(by.at("denoised"), "flicker_luminance"), num(by.at("raw"), "flicker_luminance"));
  // Relative to the layer's brightness too (a darker image flickers less in absolute terms).
  EXPECT_LT(num(by.at("denoised"), "relative_flicker"), num(by.at("raw"), "relative_flicker"));
  // The converged reference flickers less than raw 0.5-rays-per-texel frames.
  EXPECT_LT(num(by.at("reference"), "flicker_luminance"), num(by.at("raw"), "flicker_luminance"));
  EXPECT_DOUBLE_EQ(num(by.at("reference"), "over_reference"), 1.0);
}

TEST_F(BenchQuick, SvgPlotsAreWellFormed) {
  size_t n = 0;
  for (const char* name :
       {"rays_per_texel_error.svg", "rays_per_texel_ms.svg", "max_depth_error.svg",
        "map_res_error.svg", "lights_ms.svg", "culled_ms.svg", "pareto_glass_sphere.svg",
        "denoise_error_glass_sphere.svg", "denoise_time_glass_sphere.svg"}) {
    const std::string t = readAll(s_out / name);
    ASSERT_FALSE(t.empty()) << name;
    EXPECT_EQ(t.rfind("<svg xmlns=\"http://www.w3.org/2000/svg\"", 0), 0u) << name;
    EXPECT_EQ(t.substr(t.size() - 7), "</svg>\n") << name;
    // Tags balance: every '<' closes before the next one opens.
    int depth = 0;
    for (char c : t) {
      depth += c == '<' ? 1 : c == '>' ? -1 : 0;
      ASSERT_TRUE(depth == 0 || depth == 1) << name;
    }
    EXPECT_EQ(depth, 0) << name;
    EXPECT_NE(t.find("<circle"), std::string::npos) << name << ": no data point";
    EXPECT_EQ(t.find("nan"), std::string::npos) << name;
    ++n;
  }
  EXPECT_EQ(n, 9u);
  // The Pareto plot has the denoised curve.
  EXPECT_NE(readAll(s_out / "pareto_glass_sphere.svg").find("denoised"), std::string::npos);
}

}  // namespace
