#!/usr/bin/env bash
# The main job end to end on a shipped scene: setup if needed, build, bake, and (once the runtime
# exists) render. Prints where the outputs are. Usage: scripts/demo.sh [SCENE]  (default: atrium)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${CAUSTICS_BUILD_DIR:-$root/build}
scene=${1:-atrium}
gltf="$root/scenes/$scene/$scene.gltf"
[ -f "$gltf" ] || { echo "demo.sh: no shipped scene '$scene' (see scenes/README.md)" >&2; exit 1; }

bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" -j "$(nproc)"

out="$build/demo/$scene"
mkdir -p "$out"
"$build/bin/caustics-bake" "$gltf" -o "$out/$scene.cbk" --report "$out/$scene.report.json"
if [ -x "$build/bin/caustics-render" ]; then
  "$build/bin/caustics-render" "$gltf" --package "$out/$scene.cbk" --out "$out/$scene.png" \
    --width 480 --height 270 --frames 4 --timings "$out/$scene.timings.json"
fi
echo
echo "demo outputs in $out:"
ls -1 "$out" | sed 's/^/  /'
