// caustics-bake as a user runs it: exit codes, outputs, messages, and nothing left behind on error.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "caustics/formats/package_io.h"

namespace fs = std::filesystem;

namespace {

struct BakeRun {
  int exitCode;
  std::string output;  // stdout + stderr
};

BakeRun runBake(const std::string& args) {
  std::string cmd = std::string(CAUSTICS_BAKE_EXE) + " " + args + " 2>&1";
  BakeRun r{-1, {}};
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0)
    r.output.append(buf.data(), n);
  int status = pclose(pipe);
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return r;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  in.seekg(0, std::ios::end);
  std::string text(static_cast<size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

std::string q(const fs::path& p) {
  return "'" + p.string() + "'";
}

class BakeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    m_dir = fs::temp_directory_path() /
            ("caustics_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
             "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(m_dir);
    fs::create_directories(m_dir);
  }
  void TearDown() override { fs::remove_all(m_dir); }
  bool dirEmpty() const { return fs::is_empty(m_dir); }
  fs::path m_dir;
};

const fs::path kSource = CAUSTICS_SOURCE_DIR;
const fs::path kAssimp = "/usr/share/assimp/models/glTF2";

TEST_F(BakeCli, BakesAShippedSceneWithReportAndDepfile) {
  fs::path gltf = kSource / "scenes/glass_sphere/glass_sphere.gltf";
  BakeRun r = runBake(q(gltf) + " -o " + q(m_dir / "a.cbk") + " --report " + q(m_dir / "a.json") +
                      " --depfile " + q(m_dir / "a.d") + " --samples 4096");
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("lights"), std::string::npos) << r.output;
  caustics::formats::Package p = caustics::formats::readPackage(m_dir / "a.cbk");
  EXPECT_EQ(p.lights.size(), 1u);
  nlohmann::json report = nlohmann::json::parse(readText(m_dir / "a.json"));
  EXPECT_EQ(report.at("lights").size(), 1u);
  const std::string text = readText(m_dir / "a.d");
  EXPECT_NE(text.find("glass_sphere.gltf"), std::string::npos) << text;
  EXPECT_NE(text.find("glass_sphere.bin"), std::string::npos) << text;
  // Nothing else (no temp files) in the output folder.
  EXPECT_EQ(std::distance(fs::directory_iterator(m_dir), fs::directory_iterator()), 3);
}

TEST_F(BakeCli, SceneWithoutLightsBakesWithAWarning) {
  fs::path gltf = kAssimp / "BoxTextured-glTF/BoxTextured.gltf";
  if (!fs::exists(gltf)) GTEST_SKIP() << "assimp-testmodels not installed";
  BakeRun r = runBake(q(gltf) + " -o " + q(m_dir / "box.cbk"));
  ASSERT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("no lights"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(m_dir / "box.cbk"));
}

struct NegativeCase {
  const char* file;
  const char* mustMention;  // a fragment the error names (file or object)
};

TEST_F(BakeCli, NegativeCorpusFailsCleanly) {
  const NegativeCase cases[] = {
      {"IndexOutOfRange/IndexOutOfRange.gltf", "IndexOutOfRange.gltf"},
      {"IndexOutOfRange/AllIndicesOutOfRange.gltf", "AllIndicesOutOfRange.gltf"},
      {"MissingBin/BoxTextured.gltf", "BoxTextured.gltf"},
      {"wrongTypes/badArray.gltf", "badArray.gltf"},
      {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "BoxWithInfinites.glb"},
      {"IncorrectVertexArrays/Cube.gltf", "Cube.gltf"},
  };
  int tried = 0;
  for (const NegativeCase& c : cases) {
    fs::path gltf = kAssimp / c.file;
    if (!fs::exists(gltf)) continue;
    ++tried;
    fs::path out = m_dir / "bad.cbk";
    BakeRun r = runBake(q(gltf) + " -o " + q(out) + " --report " + q(m_dir / "bad.json"));
    EXPECT_EQ(r.exitCode, 1) << c.file << ": " << r.output;
    EXPECT_NE(r.output.find(c.mustMention), std::string::npos) << c.file << ": " << r.output;
    EXPECT_NE(r.output.find("error"), std::string::npos) << r.output;
    EXPECT_TRUE(dirEmpty()) << c.file << " left output behind";
  }
  if (tried == 0) GTEST_SKIP() << "assimp-testmodels not installed";
}

TEST_F(BakeCli, SchemaFailuresAreRejected) {
  if (!fs::exists(kAssimp / "SchemaFailures")) GTEST_SKIP() << "assimp-testmodels not installed";
  int tried = 0;
  for (const auto& e : fs::directory_iterator(kAssimp / "SchemaFailures")) {
    if (e.path().extension() != ".gltf") continue;
    ++tried;
    BakeRun r = runBake(q(e.path()) + " -o " + q(m_dir / "s.cbk"));
    EXPECT_EQ(r.exitCode, 1) << e.path() << ": " << r.output;
    EXPECT_NE(r.output.find(e.path().filename().string()), std::string::npos) << r.output;
    EXPECT_TRUE(dirEmpty()) << e.path();
  }
  EXPECT_GT(tried, 0);
}

TEST_F(BakeCli, UnwritableOutputFailsWithoutLeftovers) {
  fs::path gltf = kSource / "scenes/glass_sphere/glass_sphere.gltf";
  BakeRun r = runBake(q(gltf) + " -o " + q(m_dir / "missing_dir/a.cbk") + " --samples 1024");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("missing_dir"), std::string::npos) << r.output;
  EXPECT_TRUE(dirEmpty());
  // A report that cannot be written removes the package written just before it.
  r = runBake(q(gltf) + " -o " + q(m_dir / "a.cbk") + " --report " + q(m_dir / "nope/r.json") +
              " --samples 1024");
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_TRUE(dirEmpty());
}

TEST_F(BakeCli, AbsurdParametersAreUsageErrors) {
  fs::path gltf = kSource / "scenes/glass_sphere/glass_sphere.gltf";
  for (const char* args : {"--samples 0", "--min-res 100", "--max-res 65536", "--max-half-angle 5",
                           "--specular-roughness 2", "--texel-budget 1"}) {
    BakeRun r = runBake(q(gltf) + " -o " + q(m_dir / "a.cbk") + " " + args);
    EXPECT_EQ(r.exitCode, 2) << args << ": " << r.output;
    EXPECT_TRUE(dirEmpty()) << args;
  }
  BakeRun r = runBake(q(kSource / "scenes/nonexistent.gltf") + " -o " + q(m_dir / "a.cbk"));
  EXPECT_EQ(r.exitCode, 1) << r.output;
  EXPECT_NE(r.output.find("nonexistent.gltf"), std::string::npos) << r.output;
}

TEST_F(BakeCli, SharedAssetsBake) {
  const fs::path assets = kSource.parent_path() / "shared/assets";
  if (!fs::exists(assets)) GTEST_SKIP() << "../shared/assets is not beside this checkout";
  int baked = 0;
  for (const auto& dir : fs::directory_iterator(assets)) {
    if (!dir.is_directory()) continue;
    for (const char* sub : {"glTF", "glTF-Binary"}) {
      fs::path folder = dir.path() / sub;
      if (!fs::exists(folder)) continue;
      for (const auto& f : fs::directory_iterator(folder)) {
        const std::string ext = f.path().extension().string();
        if (ext != ".gltf" && ext != ".glb") continue;
        fs::path rig = kSource / "scenes/rigs" / (dir.path().filename().string() + ".rig.json");
        std::string args = q(f.path()) + " -o " + q(m_dir / "x.cbk") + " --samples 4096 --quiet";
        if (fs::exists(rig)) args += " --rig " + q(rig);
        BakeRun r = runBake(args);
        EXPECT_EQ(r.exitCode, 0) << f.path() << ": " << r.output;
        if (r.exitCode == 0) {
          caustics::formats::Package p = caustics::formats::readPackage(m_dir / "x.cbk");
          EXPECT_FALSE(p.lights.empty()) << f.path() << " has no lights (missing rig?)";
        }
        ++baked;
        fs::remove(m_dir / "x.cbk");
      }
    }
  }
  EXPECT_GE(baked, 7);
}

}  // namespace
