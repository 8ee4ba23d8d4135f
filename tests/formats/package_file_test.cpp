// Files: atomic writes (nothing half-written, no temporaries left), reading, hashing and the
// source-identity check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include "caustics/formats/package_io.h"
#include "package_test_util.h"

namespace caustics::formats {
namespace {

namespace fs = std::filesystem;
using testing::makeRichPackage;

// A fresh, empty directory per test under the build tree.
fs::path freshDir() {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir = fs::path(CAUSTICS_BINARY_DIR) / "test_tmp" / "formats" /
                       (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> listDir(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << p;
}

// The size comes from the opened stream, not the path: a concurrent rename may replace the path.
std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  std::string text(static_cast<size_t>(std::max<std::streamoff>(0, in.tellg())), '\0');
  in.seekg(0);
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  return text;
}

TEST(PackageFile, WriteThenReadRoundTripsAndLeavesOnlyTheFile) {
  const fs::path dir = freshDir();
  const Package pkg = makeRichPackage();
  writePackage(pkg, dir / "scene.cbk");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"scene.cbk"});
  EXPECT_EQ(fs::file_size(dir / "scene.cbk"), encodePackage(pkg).size());
  EXPECT_TRUE(readPackage(dir / "scene.cbk") == pkg);

  // Overwriting replaces the whole file.
  Package smaller = testing::makeEmptyPackage();
  writePackage(smaller, dir / "scene.cbk");
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"scene.cbk"});
  EXPECT_TRUE(readPackage(dir / "scene.cbk") == smaller);
}

TEST(PackageFile, UnwritablePathThrowsNamingItAndLeavesNothing) {
  const fs::path dir = freshDir();
  // Neither depends on permissions (tests may run as root): a missing directory, and a "directory"
  // that is a regular file.
  const fs::path missing = dir / "no_such_dir" / "scene.cbk";
  writeText(dir / "plain_file", "x");
  const fs::path underFile = dir / "plain_file" / "scene.cbk";
  for (const fs::path& target : {missing, underFile}) {
    SCOPED_TRACE(target.string());
    try {
      writePackage(makeRichPackage(), target);
      FAIL() << "wrote to an unwritable path";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"plain_file"});
}

TEST(PackageFile, FailedRenameRemovesTheTemporary) {
  // The temporary is created and written, then rename() fails (a directory is in the way).
  const fs::path dir = freshDir();
  fs::create_directory(dir / "scene.cbk");
  writeText(dir / "scene.cbk" / "keep", "k");
  EXPECT_THROW(writePackage(makeRichPackage(), dir / "scene.cbk"), std::runtime_error);
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"scene.cbk"});
  EXPECT_TRUE(fs::is_directory(dir / "scene.cbk"));
  EXPECT_EQ(listDir(dir / "scene.cbk"), std::vector<std::string>{"keep"});
}

TEST(PackageFile, InvalidPackageIsNotWrittenAndTheOldFileSurvives) {
  const fs::path dir = freshDir();
  const Package good = makeRichPackage();
  writePackage(good, dir / "scene.cbk");
  Package bad = good;
  bad.lights[0].intensity = std::numeric_limits<float>::quiet_NaN();
  try {
    writePackage(bad, dir / "scene.cbk");
    FAIL() << "an invalid package was written";
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("refusing to write an invalid package"), std::string::npos) << msg;
    EXPECT_NE(msg.find("intensity is NaN"), std::string::npos) << msg;
    EXPECT_NE(msg.find((dir / "scene.cbk").string()), std::string::npos) << msg;
  }
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"scene.cbk"});
  EXPECT_TRUE(readPackage(dir / "scene.cbk") == good);
}

TEST(PackageFile, ConcurrentWritersNeverShowAPartialFile) {
  const fs::path dir = freshDir();
  const std::string a(200000, 'a');
  const std::string b(100000, 'b');
  auto writer = [&](const std::string& text) {
    for (int i = 0; i < 30; ++i)
      writeFileAtomic(dir / "shared.txt", text);
  };
  std::thread ta(writer, std::cref(a));
  std::thread tb(writer, std::cref(b));
  // Meanwhile the file, once there, is always one writer's complete content.
  int checks = 0;
  while (checks < 200) {
    if (fs::exists(dir / "shared.txt")) {
      const std::string now = readText(dir / "shared.txt");
      EXPECT_TRUE(now == a || now == b) << "saw " << now.size() << " bytes";
    }
    ++checks;
  }
  ta.join();
  tb.join();
  const std::string last = readText(dir / "shared.txt");
  EXPECT_TRUE(last == a || last == b);
  EXPECT_EQ(listDir(dir), std::vector<std::string>{"shared.txt"});
}

TEST(PackageFile, WriteFileAtomicWritesExactBytes) {
  const fs::path dir = freshDir();
  writeFileAtomic(dir / "report.json", std::string("{\"a\": 1}\n"));
  EXPECT_EQ(readText(dir / "report.json"), "{\"a\": 1}\n");
  const std::vector<uint8_t> bytes = {0, 1, 2, 255, 0};
  writeFileAtomic(dir / "blob", bytes);
  EXPECT_EQ(fs::file_size(dir / "blob"), bytes.size());
  writeFileAtomic(dir / "empty", std::string());
  EXPECT_EQ(fs::file_size(dir / "empty"), 0u);
  EXPECT_THROW(writeFileAtomic(dir / "", std::string("x")), std::runtime_error);
}

TEST(PackageFile, ReadErrorsNameTheFile) {
  const fs::path dir = freshDir();
  try {
    readPackage(dir / "absent.cbk");
    FAIL();
  } catch (const PackageError& e) {
    FAIL() << "a missing file is not a format error: " << e.what();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.cbk"), std::string::npos) << e.what();
  }
  writeText(dir / "junk.cbk", "not a package at all");
  try {
    readPackage(dir / "junk.cbk");
    FAIL();
  } catch (const PackageError& e) {
    EXPECT_EQ(e.file(), (dir / "junk.cbk").string());
    EXPECT_EQ(e.section(), "header");
  }
  EXPECT_THROW(readPackage(dir), std::runtime_error) << "a directory";
}

TEST(PackageFile, HashFileStreamsAndMatchesHashBytes) {
  const fs::path dir = freshDir();
  // Larger than the 1 MiB read buffer and not a multiple of it.
  std::vector<uint8_t> data((3u << 20) + 17);
  for (size_t i = 0; i < data.size(); ++i)
    data[i] = static_cast<uint8_t>((i * 2654435761u) >> 13);
  writeFileAtomic(dir / "big.bin", data);
  uint64_t size = 0;
  EXPECT_EQ(hashFile(dir / "big.bin", &size), hashBytes(data));
  EXPECT_EQ(size, data.size());
  writeFileAtomic(dir / "empty.bin", std::string());
  EXPECT_EQ(hashFile(dir / "empty.bin", &size), hashBytes({}));
  EXPECT_EQ(size, 0u);
  try {
    hashFile(dir / "nope.bin");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nope.bin"), std::string::npos) << e.what();
  }
}

TEST(PackageFile, CheckSourceCurrentDetectsChangedAndMissingFiles) {
  const fs::path dir = freshDir();
  fs::create_directories(dir / "sub");
  writeText(dir / "scene.gltf", "{\"asset\": {\"version\": \"2.0\"}}");
  writeText(dir / "sub" / "scene.bin", std::string(1000, '\x01'));
  SourceIdentity id;
  id.gltfPath = (dir / "scene.gltf").string();
  id.files = {describeSourceFile(dir, "scene.gltf"), describeSourceFile(dir, "sub/scene.bin")};
  id.combinedHash = combinedSourceHash(id.files);
  EXPECT_EQ(id.files[1].size, 1000u);
  EXPECT_EQ(checkSourceCurrent(id, dir), "");

  // Same size, one byte different.
  writeText(dir / "sub" / "scene.bin", std::string(999, '\x01') + '\x02');
  const std::string changed = checkSourceCurrent(id, dir);
  EXPECT_NE(changed.find("sub/scene.bin changed since the package was baked (hash 0x"),
            std::string::npos)
      << changed;

  fs::remove(dir / "sub" / "scene.bin");
  const std::string missing = checkSourceCurrent(id, dir);
  EXPECT_EQ(missing.rfind("missing file", 0), 0u) << missing;
  EXPECT_NE(missing.find("scene.bin"), std::string::npos) << missing;

  // A package whose combined hash disagrees with its own list is stale too.
  writeText(dir / "sub" / "scene.bin", std::string(1000, '\x01'));
  EXPECT_EQ(checkSourceCurrent(id, dir), "");
  id.combinedHash ^= 1;
  EXPECT_NE(checkSourceCurrent(id, dir).find("combined source hash"), std::string::npos);
}

}  // namespace
}  // namespace caustics::formats
