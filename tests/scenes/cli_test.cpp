// caustics-scenegen's command line: bad input is a clear error that writes nothing.
#include <unistd.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace {

namespace fs = std::filesystem;

const fs::path kTool = fs::path(CAUSTICS_BINARY_DIR) / "bin" / "caustics-scenegen";

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    m_out = fs::temp_directory_path() / ("caustics_scenegen_cli_" + std::to_string(::getpid()));
    fs::remove_all(m_out);
  }
  void TearDown() override { fs::remove_all(m_out); }

  int run(const std::string& args) const {
    const std::string cmd =
        kTool.string() + " " + args + " > " + (m_out.string() + ".log") + " 2>&1";
    const int status = std::system(cmd.c_str());
    fs::remove(m_out.string() + ".log");
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }

  fs::path m_out;
};

TEST_F(Cli, WritesTheRequestedScene) {
  ASSERT_EQ(run("--out " + m_out.string() + " --scene metal_ring"), 0);
  EXPECT_TRUE(fs::is_regular_file(m_out / "metal_ring" / "metal_ring.gltf"));
  EXPECT_TRUE(fs::is_regular_file(m_out / "metal_ring" / "metal_ring.bin"));
  EXPECT_FALSE(fs::exists(m_out / "glass_sphere"));
}

TEST_F(Cli, BadArgumentsFailAndWriteNothing) {
  EXPECT_NE(run("--out " + m_out.string() + " --scene nope"), 0);
  EXPECT_NE(run("--out " + m_out.string() + " --atrium-lights 3"), 0);
  EXPECT_NE(run("--out " + m_out.string() + " --atrium-lights 100000"), 0);
  EXPECT_NE(run("--out " + m_out.string() + " --atrium-triangles 0"), 0);
  EXPECT_NE(run("--out " + m_out.string() + " --atrium-triangles -5"), 0);
  EXPECT_NE(run("--out " + m_out.string() + " --atrium-lights x"), 0);
  EXPECT_NE(run("--scene all"), 0) << "--out is required";
  EXPECT_FALSE(fs::exists(m_out));
}

}  // namespace
