// Every checked-in fuzz seed and every saved fuzzer crash (tests/formats/corpus/, regressions/)
// either decodes or is refused with a PackageError: never a crash or another exception. Seeds
// named valid_* must decode (they go stale on a format bump: regenerate them with
// formats_make_corpus), broken_* must be refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "caustics/formats/package_io.h"

namespace caustics::formats {
namespace {

namespace fs = std::filesystem;

std::vector<uint8_t> readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::vector<uint8_t> bytes(fs::file_size(p));
  in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  EXPECT_TRUE(in.good()) << p;
  return bytes;
}

size_t checkDirectory(const fs::path& dir) {
  size_t files = 0;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename().string().starts_with(".")) continue;
    const std::string name = e.path().filename().string();
    if (name == "README.md") continue;
    SCOPED_TRACE(e.path().string());
    ++files;
    const std::vector<uint8_t> bytes = readBytes(e.path());
    bool decoded = false;
    try {
      const Package pkg = decodePackage(bytes, name);
      decoded = true;
      // The encoding is canonical: what decodes re-encodes to the same bytes.
      EXPECT_EQ(encodePackage(pkg), bytes);
    } catch (const PackageError& err) {
      EXPECT_EQ(err.file(), name);
      EXPECT_FALSE(err.section().empty());
      if (name.starts_with("valid_")) {
        ADD_FAILURE() << "a valid seed is refused: " << err.what();
      }
    } catch (const std::exception& err) {
      ADD_FAILURE() << "not a PackageError: " << err.what();
    }
    if (name.starts_with("broken_")) {
      EXPECT_FALSE(decoded) << "a broken seed decodes";
    }
  }
  return files;
}

TEST(PackageCorpus, SeedsDecodeOrAreRefused) {
  const fs::path dir = fs::path(CAUSTICS_SOURCE_DIR) / "tests/formats/corpus";
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  EXPECT_GE(checkDirectory(dir), 6u);
}

TEST(PackageCorpus, RegressionsDecodeOrAreRefused) {
  const fs::path dir = fs::path(CAUSTICS_SOURCE_DIR) / "tests/formats/regressions";
  ASSERT_TRUE(fs::is_directory(dir)) << dir;
  EXPECT_GE(checkDirectory(dir), 1u);
}

}  // namespace
}  // namespace caustics::formats
