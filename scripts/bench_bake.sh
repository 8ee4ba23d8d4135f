#!/usr/bin/env bash
# Bake-time benchmark on this machine: the shipped atrium and a generated 1M-triangle, 16-light
# variant. Writes docs/bench/bake-<date>.json (Google Benchmark JSON) and prints the table.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${CAUSTICS_BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)" --target caustics-bake-bench caustics-scenegen
work="$build/bench/bake"
mkdir -p "$work"
"$build/bin/caustics-scenegen" --out "$work" --scene atrium --atrium-triangles 1000000 --atrium-lights 16 >/dev/null
big=$(ls "$work"/atrium/*.gltf)
mv "$big" "$work/atrium/atrium_1m_16l.gltf" 2>/dev/null || true
out="$root/docs/bench/bake-$(date +%Y-%m-%d).json"
"$build/bin/caustics-bake-bench" --benchmark_out="$out" --benchmark_out_format=json \
  "$root/scenes/atrium/atrium.gltf" "$work/atrium/atrium_1m_16l.gltf"
echo "wrote $out"
