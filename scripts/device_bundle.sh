#!/usr/bin/env bash
# Stages what the GPU benchmark needs on the device machine (which has no Debian packages and no
# network) into .devicebin/ (git-ignored via .git/info/exclude): caustics-render (stripped), its
# SPIR-V, the non-libc shared libraries it links, and baked packages of the benchmark scenes
# (atrium, pool, glass_sphere, the atrium light sweep atrium_k{4,8,12,16}, atrium_c12: 12 extra
# culled lights, and glass_sphere_area: its point light as an emissive disc) packed as
# .devicebin/scenes.tar.xz (43 MB of near-identical atrium variants pack to ~3 MB; the device
# scripts unpack it with python3's tarfile); caustics-bench (scripts/bench_sweep.sh) too. Then checks that the working
# tree plus the carried .gl/ and .devicebin/ fit the device tool's 64 MiB.
# On the device: scripts/bench_gpu.sh (see docs/bench/README.md).
#
#   scripts/device_bundle.sh
#   CAUSTICS_BUILD_DIR=build-me CAUSTICS_JOBS=2 scripts/device_bundle.sh   # another build dir
# A build dir that does not exist yet is configured Release with the modules the bundle needs; an
# existing one is used as configured (its build type is printed).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${CAUSTICS_BUILD_DIR:-$root/build-device}
jobs=${CAUSTICS_JOBS:-2}  # the shared 2-core machine: never more than -j2 there
out="$root/.devicebin"
lightSweep=(4 8 12 16)
modules="formats;bake/import;bake/mesh;bake/visibility;bake/core;bake/cli;scenes;runtime/image;runtime/metrics;runtime"
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCAUSTICS_MODULES="$modules" \
    >/dev/null
fi
echo "device_bundle: build dir $build ($(grep -m1 '^CMAKE_BUILD_TYPE' "$build/CMakeCache.txt"))"
cmake --build "$build" -j "$jobs" --target caustics-render caustics-bench caustics-bake caustics-scenegen

stage="$out.tmp"
rm -rf "$stage"
mkdir -p "$stage/bin" "$stage/lib" "$stage/scenes" "$stage/spirv/passes"
cp "$build/bin/caustics-render" "$build/bin/caustics-bench" "$stage/bin/"
strip --strip-unneeded "$stage/bin/caustics-render" "$stage/bin/caustics-bench"
cp "$build"/spirv/passes/*.spv "$stage/spirv/passes/"
# Shared libraries except the C runtime and the Vulkan loader (carried separately as .gl/).
ldd "$stage/bin/caustics-render" "$stage/bin/caustics-bench" | awk '/=> \// {print $3}' | sort -u |
  while read -r lib; do
  case "$(basename "$lib")" in
    libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|ld-linux*|libvulkan.so*) ;;
    *) cp -L "$lib" "$stage/lib/" && strip --strip-unneeded "$stage/lib/$(basename "$lib")" ;;
  esac
done
if ldd "$stage/bin/caustics-render" | grep -q 'not found'; then
  echo "device_bundle: caustics-render has unresolved libraries:" >&2
  ldd "$stage/bin/caustics-render" | grep 'not found' >&2
  exit 1
fi

# Scenes and their packages, baked here (the device has no Embree).
bake() {  # dir/name.gltf -> dir/name.cbk
  "$build/bin/caustics-bake" "$1" -o "${1%.gltf}.cbk" --quiet
}
for s in atrium pool glass_sphere; do
  mkdir -p "$stage/scenes/$s"
  cp "$root/scenes/$s/$s.gltf" "$root/scenes/$s/$s.bin" "$stage/scenes/$s/"
  bake "$stage/scenes/$s/$s.gltf"
done
gen="$stage/gen.tmp"
for k in "${lightSweep[@]}"; do
  "$build/bin/caustics-scenegen" --out "$gen" --scene atrium --atrium-lights "$k" >/dev/null
  # K = 4 is the shipped atrium: bench_gpu.sh then uses scenes/atrium (saves 8 MB of carry).
  if cmp -s "$gen/atrium/atrium.gltf" "$stage/scenes/atrium/atrium.gltf" &&
    cmp -s "$gen/atrium/atrium.bin" "$stage/scenes/atrium/atrium.bin"; then
    rm -rf "$gen/atrium"
    continue
  fi
  mv "$gen/atrium" "$stage/scenes/atrium_k$k"
  bake "$stage/scenes/atrium_k$k/atrium.gltf"
done
# The cost of an area light (issue 12): glass_sphere with its point light as a 5 cm emissive disc.
"$build/bin/caustics-scenegen" --out "$gen" --scene glass_sphere --glass-sphere-area-light 0.05 \
  >/dev/null
mv "$gen/glass_sphere" "$stage/scenes/glass_sphere_area"
bake "$stage/scenes/glass_sphere_area/glass_sphere.gltf"
# caustics-bench's culled-light savings: the atrium plus 12 lights in the closed side room.
"$build/bin/caustics-scenegen" --out "$gen" --scene atrium --atrium-culled-lights 12 >/dev/null
mv "$gen/atrium" "$stage/scenes/atrium_c12"
bake "$stage/scenes/atrium_c12/atrium.gltf"
rm -rf "$gen"
tar -C "$stage" -cJf "$stage/scenes.tar.xz" scenes
rm -rf "$stage/scenes"
rm -rf "$out"
mv "$stage" "$out"

# What travels: tracked + untracked-not-ignored files, plus the carried .gl/ and .devicebin/.
limit=$((64 * 1024 * 1024))
# (du skips files git lists that another engineer deleted meanwhile: its status is ignored.)
tree=$(cd "$root" && git ls-files -co --exclude-standard -z |
  { du --files0-from=- -cb 2>/dev/null || true; } | tail -1 | cut -f1)
carried=$(du -sbc "$out" "$root/.gl" 2>/dev/null | tail -1 | cut -f1)
total=$((tree + carried))
echo "device_bundle: .devicebin $(du -sh "$out" | cut -f1); tree $((tree / 1024)) KiB + carried" \
  "$((carried / 1024)) KiB = $((total / 1024)) KiB of the 65536 KiB limit"
if [ "$total" -gt "$limit" ]; then
  echo "device_bundle: $total bytes exceed the device tool's 64 MiB carry limit" >&2
  exit 1
fi
[ -d "$root/.gl" ] || echo "device_bundle: note: .gl/ (the Vulkan loader) is missing;" \
  "docs/bench/README.md step 1 fetches it" >&2
