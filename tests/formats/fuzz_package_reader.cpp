// libFuzzer target for the package reader (scripts/fuzz.sh builds and runs it).
//
// Contract under test: decodePackage on any bytes either returns a Package or throws
// PackageError. Anything else (another exception, a sanitizer report, a large allocation under
// -malloc_limit_mb) is a crash. Each input is also tried with its checksums re-sealed, so the
// mutations reach the section validation behind the checksums. A package that decodes must
// re-encode to the same bytes (the encoding is canonical).
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <vector>

#include "caustics/formats/package_io.h"
#include "package_test_util.h"

namespace {

void check(std::span<const uint8_t> bytes) {
  using namespace caustics::formats;
  try {
    const Package pkg = decodePackage(bytes, "fuzz.cbk");
    if (encodePackage(pkg) != std::vector<uint8_t>(bytes.begin(), bytes.end())) {
      std::fprintf(stderr, "decoded package does not re-encode to its own bytes\n");
      std::abort();
    }
  } catch (const PackageError&) {
    // Refusing is the expected outcome for almost every input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "decodePackage threw a non-PackageError: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "decodePackage threw a non-exception\n");
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span<const uint8_t> input(data, size);
  check(input);
  std::vector<uint8_t> sealed(input.begin(), input.end());
  if (caustics::formats::testing::resealChecksums(sealed)) check(sealed);
  return 0;
}
