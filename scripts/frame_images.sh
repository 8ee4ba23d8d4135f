#!/usr/bin/env bash
# Issue 14 §3: the frame a player sees, per scene: one raw frame, one denoised frame (the first,
# no history) and the converged image (CONVERGED raw frames of the same pose), as PNGs of the
# composite at SIZE (default 480x270), side by side in docs/results.md.
#
# On the device machine (carry .gl and .devicebin; scripts/device_bundle.sh):
#   OUT=/tmp/frames bash scripts/frame_images.sh
# Locally (lavapipe, any built caustics-render and baked scenes):
#   RENDER=build/bin/caustics-render SCENES_DIR=/tmp/baked OUT=/tmp/frames \
#     SCENES="metal_ring cornell_box" bash scripts/frame_images.sh
# SCENES_DIR/<scene>/<scene>.gltf and .cbk (the bundle's layout). Writes
# $OUT/<scene>_{raw1,denoised1,converged}.png and log.txt.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root" || exit 1
out=${OUT:-/tmp/frames}
mkdir -p "$out"
log="$out/log.txt"
: >"$log"
say() { echo "$*" | tee -a "$log"; }
if [ -z "${RENDER:-}" ]; then
  # shellcheck source=scripts/device_env.sh
  source "$root/scripts/device_env.sh"
  export CAUSTICS_SPIRV_DIR=$PWD/.devicebin/spirv
  export LD_LIBRARY_PATH=$PWD/.devicebin/lib
  RENDER=.devicebin/bin/caustics-render
  SCENES_DIR=${SCENES_DIR:-.devicebin/scenes}
fi
size=${SIZE:-480x270}
W=${size%x*}
H=${size#*x}
converged=${CONVERGED:-256}
failed=0
for s in ${SCENES:-glass_sphere atrium pool}; do
  base=(--width "$W" --height "$H" --map-res "${MAP:-512}" --rays-per-texel 1 --seed 3)
  pkg=(--package "$SCENES_DIR/$s/$s.cbk")
  for spec in "raw1:--frames 1" "denoised1:--frames 1 --denoise" "converged:--frames $converged"; do
    name=${spec%%:*}
    # shellcheck disable=SC2086  # the spec's options are a list
    if ! "$RENDER" "$SCENES_DIR/$s/$s.gltf" "${pkg[@]}" "${base[@]}" ${spec#*:} \
      --out "$out/${s}_$name.png" >>"$log" 2>&1; then
      say "frame_images: $s $name FAILED"
      failed=$((failed + 1))
    else
      say "frame_images: $s $name"
    fi
  done
done
exit $((failed > 0))
