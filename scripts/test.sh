#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh), builds with warnings as errors, and runs the whole
# test suite with ctest. Exits non-zero on any failure.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${CAUSTICS_BUILD_DIR:-$root/build}
jobs=$(nproc)

bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCAUSTICS_WERROR=ON \
  -DCAUSTICS_BUILD_TESTS=ON
cmake --build "$build" -j "$jobs"
# Tests that use the GPU run on lavapipe here; they enable the validation layers themselves and
# fail on any validation message. No ray-tracing device is a failure, not a skip: lavapipe from
# Mesa >= 24.1 (setup.sh) provides one on every machine.
export CAUSTICS_REQUIRE_VULKAN=1
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 1200
