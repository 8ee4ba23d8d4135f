#!/usr/bin/env bash
# caustics-bench's full sweep (issue 5 §3) on the device machine (H100), over a working tree that
# carries .devicebin/ (scripts/device_bundle.sh: caustics-bench, its SPIR-V and libraries, the
# pre-baked scenes) and .gl/ (the Vulkan loader; docs/bench/README.md):
#
#   run(command="bash scripts/bench_sweep.sh", carry=[".gl", ".devicebin"])
#
# The full sweep is 1920x1080 and includes the denoise sweep (rays per texel 0.25..4 x {raw,
# denoised}, 32 frames) and the flicker rows (12 poses, 2 degrees apart) of every error scene.
# Writes to $OUT: the bench's CSVs (settings, pareto, lights, culled, denoise, denoise_summary,
# flicker) and SVG plots, summary.json,
# the reference PNGs, and bench.tar.gz (all of it plus the reference EXRs), gpu.txt, log.txt.
# Copy them into docs/bench/ afterwards. The device tool stops a command at 10 minutes: the sweep
# is bounded by SWEEP_LIMIT seconds (default 510; caustics-bench starts no setting after
# SWEEP_LIMIT - 90 s, --deadline) so the collection below always happens.
#
# Locally (lavapipe, small): OUT=/tmp/sweep SWEEP_ARGS="--quick" bash scripts/bench_sweep.sh
# SWEEP_ARGS adds caustics-bench options (e.g. "--only glass_sphere|lights --frames 8").
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root" || exit 1
out=${OUT:-/tmp/bench_sweep}
mkdir -p "$out"
log="$out/log.txt"
: >"$log"
say() { echo "$*" | tee -a "$log"; }

# Vulkan loader, NVIDIA ICD, gpu.txt.
# shellcheck source=scripts/device_env.sh
source "$root/scripts/device_env.sh"

B=.devicebin/bin/caustics-bench
if [ ! -x "$B" ]; then
  say "bench_sweep: $B is missing: run scripts/device_bundle.sh first (and carry .devicebin)"
  exit 1
fi
export CAUSTICS_SPIRV_DIR=$PWD/.devicebin/spirv
work=$(mktemp -d)
LIMIT=${SWEEP_LIMIT:-510}
say "== $B --out $work/bench --scenes .devicebin/scenes --tools .devicebin/bin ${SWEEP_ARGS:-}"
t0=$SECONDS
# shellcheck disable=SC2086  # SWEEP_ARGS is a list of options
LD_LIBRARY_PATH=$PWD/.devicebin/lib timeout "$LIMIT" "$B" --out "$work/bench" \
  --scenes .devicebin/scenes --tools .devicebin/bin --deadline $((LIMIT - 90)) ${SWEEP_ARGS:-} 2>&1 |
  tee -a "$log"
rc=${PIPESTATUS[0]}
say "bench_sweep: caustics-bench exit $rc after $((SECONDS - t0)) s"

# Collect: the headline files one by one, all of it in one archive. The device tool returns at
# most 8 files: these 4 + bench.tar.gz, gpu.txt, clocks.csv, log.txt (pareto, lights, culled,
# light_cost and denoise_summary CSVs, the SVGs and PNGs are in the archive; the EXRs are not).
if [ -d "$work/bench" ]; then
  # The reference EXRs (1080p, several MB each) stay out: the tool returns files of <= 16 MiB.
  tar -C "$work/bench" --exclude=scenes --exclude='*.exr' -czf "$out/bench.tar.gz" . 2>>"$log"
  for f in "$work"/bench/{settings,denoise,flicker}.csv "$work"/bench/summary.json; do
    [ -f "$f" ] && cp "$f" "$out/"
  done
fi
rm -rf "$work"
say "bench_sweep: files in $out: $(cd "$out" && echo *)"
exit "$rc"
