#!/usr/bin/env bash
# Stages what the GPU benchmark needs on the device machine (which has no Debian packages and no
# network) into .devicebin/ (git-ignored via .git/info/exclude): the runtime binaries, their SPIR-V,
# the non-libc shared libraries they link, and baked packages of the benchmark scenes.
# Then, on the device: scripts/bench_gpu.sh (see docs/bench/README.md).
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${CAUSTICS_BUILD_DIR:-$root/build}
out="$root/.devicebin"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)" --target caustics-render caustics-bake caustics-scenegen
rm -rf "$out"
mkdir -p "$out/bin" "$out/lib" "$out/scenes"
cp "$build/bin/caustics-render" "$out/bin/"
[ -x "$build/bin/caustics-bench" ] && cp "$build/bin/caustics-bench" "$out/bin/"
cp -r "$build/spirv" "$out/spirv"
# Shared libraries except the C runtime and the Vulkan loader (carried separately as .gl/).
for exe in "$out"/bin/*; do
  ldd "$exe" | awk '/=> \// {print $3}' | while read -r lib; do
    case "$(basename "$lib")" in
      libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|ld-linux*|libvulkan.so*) ;;
      *) cp -n "$lib" "$out/lib/" ;;
    esac
  done
done
# Benchmark scenes and their packages (baked here: the device has no Embree).
for s in atrium pool glass_sphere; do
  mkdir -p "$out/scenes/$s"
  cp "$root/scenes/$s/"* "$out/scenes/$s/"
  "$build/bin/caustics-bake" "$out/scenes/$s/$s.gltf" -o "$out/scenes/$s/$s.cbk" --quiet
done
"$build/bin/caustics-scenegen" --out "$out/scenes/gen" --scene atrium --atrium-lights 16 >/dev/null
for g in "$out"/scenes/gen/atrium/*.gltf; do
  "$build/bin/caustics-bake" "$g" -o "${g%.gltf}.cbk" --quiet
done
du -sh "$out"
