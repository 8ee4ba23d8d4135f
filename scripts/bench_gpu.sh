#!/usr/bin/env bash
# Runs on the device machine (H100) over a working tree that carries .devicebin/ (made by
# scripts/device_bundle.sh) and .gl/ (the Vulkan loader; docs/bench/README.md). Writes each
# run's --timings JSON and PNG into $OUT and prints a summary table.
set -uo pipefail
for f in .gl/*.deb; do dpkg -x "$f" /; done
ldconfig
icd=/usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json
[ -f "$icd" ] && export VK_DRIVER_FILES=$icd
export LD_LIBRARY_PATH=$PWD/.devicebin/lib CAUSTICS_SPIRV_DIR=$PWD/.devicebin/spirv
out=${OUT:-/tmp/bench}
mkdir -p "$out"
nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm --format=csv | tee "$out/gpu.txt"
B=.devicebin/bin/caustics-render
S=.devicebin/scenes
run() {  # name scene extra-args...
  local name=$1 scene=$2
  shift 2
  echo "== $name: $*"
  "$B" "$S/$scene/$scene.gltf" --package "$S/$scene/$scene.cbk" --out "$out/$name.png" \
    --timings "$out/$name.json" "$@" 2>&1 | tail -2
}
FRAMES=${FRAMES:-16}
run atrium_d1 atrium --width 1920 --height 1080 --map-res 512 --rays-per-texel 1 --max-depth 1 --frames "$FRAMES"
run atrium_d3 atrium --width 1920 --height 1080 --map-res 512 --rays-per-texel 1 --max-depth 3 --frames "$FRAMES"
run atrium_nocaustics atrium --width 1920 --height 1080 --no-caustics --frames "$FRAMES"
run pool_d3 pool --width 1920 --height 1080 --map-res 512 --rays-per-texel 1 --max-depth 3 --frames "$FRAMES"
python3 - "$out" <<'PY'
import json, sys, glob, os
for f in sorted(glob.glob(os.path.join(sys.argv[1], "*.json"))):
    t = json.load(open(f))
    p = t.get("passes", {})
    print(os.path.basename(f), t.get("device"), "frames", t.get("frames"),
          " ".join(f"{k}={v:.3f}" for k, v in p.items()), "rays", t.get("rays_traced"))
PY
