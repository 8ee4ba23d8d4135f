#!/usr/bin/env bash
# Fuzzes the package reader (tests/formats/fuzz_package_reader.cpp) with libFuzzer + ASan + UBSan.
#
#   scripts/fuzz.sh                 # 1,000,000 executions on a copy of tests/formats/corpus/
#   RUNS=100000 scripts/fuzz.sh     # fewer
#   MAX_TIME=600 scripts/fuzz.sh    # stop after 10 minutes, whatever RUNS says
#
# Builds in build-fuzz/ (clang, formats only). Crashes, leaks, timeouts and over-limit allocations
# are saved to tests/formats/regressions/ (formats_corpus_test replays every file there): fix the
# reader, keep the file. The checked-in corpus is never modified: the fuzzer grows its own copy in
# build-fuzz/fuzz-corpus/, kept between runs so a second run starts where the first stopped.
set -euo pipefail

root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build-fuzz}
runs=${RUNS:-1000000}
regressions=$root/tests/formats/regressions

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCAUSTICS_WERROR=ON \
  -DCAUSTICS_BUILD_FUZZERS=ON \
  -DCAUSTICS_MODULES=formats \
  -DCAUSTICS_BUILD_TESTS=ON >/dev/null
# Two jobs at most: the build machine is shared.
cmake --build "$build" --target fuzz_package_reader -- -j2

work=$build/fuzz-corpus
mkdir -p "$work"
cp "$root"/tests/formats/corpus/* "$work/"
mkdir -p "$regressions"

# -malloc_limit_mb: any single allocation above it is a crash, so a forged count that the reader
# honours shows up even when the machine could satisfy it. Inputs up to 16 KiB (seeds are ~3 KiB).
args=(
  -runs="$runs"
  -max_len=16384
  -timeout=10
  -rss_limit_mb=2048
  -malloc_limit_mb=64
  -artifact_prefix="$regressions/"
  -print_final_stats=1
)
[ -n "${MAX_TIME:-}" ] && args+=(-max_total_time="$MAX_TIME")
[ -n "${SEED:-}" ] && args+=(-seed="$SEED")

echo "fuzz.sh: ${runs} runs on $(ls "$work" | wc -l) inputs in $work; artifacts go to $regressions/"
"$build/bin/fuzz_package_reader" "${args[@]}" "$work"
