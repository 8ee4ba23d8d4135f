#!/usr/bin/env bash
# The GPU runtime benchmark of issue 3 §7 in one call. Runs on the device machine (H100) over a
# working tree that carries .devicebin/ (scripts/device_bundle.sh) and .gl/ (the Vulkan loader;
# docs/bench/README.md):
#
#   run(command="bash scripts/bench_gpu.sh", carry=[".gl", ".devicebin"])
#
# Configurations (1920x1080, 512^2 light maps, 1 ray per texel unless scaled down):
#   atrium_d1, atrium_d3    atrium, camera 0, depth 1 / 3, with the trace-only baseline
#   vis_k{4,8,12,16}        atrium with K lights (4 fixed + K-4 aisle lights), camera 0, depth 1
#   oov_k{4,8,12,16}        the same scenes, a camera that sees none of the caustics (--look-at)
#   atrium_nocaustics       atrium without the caustic passes
#   pool_d3                 pool, depth 3, with the trace-only baseline
#   glass_sphere_d1, _d3    glass_sphere, depth 1 / 3, with the trace-only baseline (issue 15 §1)
#   glass_sphere_env        glass_sphere_d3 + a constant environment (issue 12 §4)
#   glass_sphere_area       glass_sphere_d3 with the point light as a 5 cm emissive disc
#   gbuffer_ray_*           atrium_d3, pool_d3, glass_sphere_d3, oov_k4 with --gbuffer ray
#   *_nomaps, {vis,oov}_nomaps_k*   the same with --light-maps off (no light_maps pass: every
#                           texel of a view traced; issue 15 §3)
#   frame_fast_*            the whole frame (both caustic layers, denoised) with --gbuffer ray
#                           --light-maps off: the passes this card runs fastest
#   *_nomixed               with --no-mixed and the baseline: caustic_trace and caustic_trace_only
#                           over exactly the same rays (the baseline replays every segment)
#   obs_budget_<B>_<scene>  atrium / glass_sphere without caustics, --observation-budget B
#   denoise_atrium(_half)   atrium, depth 3, --denoise at 1 / 0.5 rays per texel (issue 6 §6)
#   denoise_*_noskip        the same without the denoiser's tile skip (issue 14 §4; same image)
#   denoise_glass_sphere, denoise_pool   the denoiser on scenes whose caustics cover little
# Each run: WARMUP frames (neither timed nor averaged), then FRAMES timed frames; pass ms in the
# JSON are the mean per timed frame, every frame's value in passes_per_frame.
#
# Writes to $OUT (the device tool returns at most 8 files): summary.md (scripts/bench_report.py's
# table), results.json (every run's timings and command, the card, the date), runs.tar.gz (the
# per-run JSONs and logs), images*.tar (the PNGs), gpu.txt (nvidia-smi), clocks.csv (SM clock,
# load and power every 250 ms through the whole script), log.txt.
#
# Locally (lavapipe; falls back to the system's Vulkan driver when NVIDIA's ICD is absent):
#   FRAMES=1 WARMUP=0 BENCH_SIZE=160x90 BENCH_MAP=32 OUT=/tmp/bench bash scripts/bench_gpu.sh
# BENCH_ONLY=REGEX runs only the configurations whose name matches.
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
out=${OUT:-/tmp/bench}
mkdir -p "$out"
work=$(mktemp -d)
log="$out/log.txt"
: >"$log"
say() { echo "$*" | tee -a "$log"; }

# Vulkan loader, NVIDIA ICD, gpu.txt.
# shellcheck source=scripts/device_env.sh
source "$root/scripts/device_env.sh"

B=.devicebin/bin/caustics-render
S=.devicebin/scenes
if [ ! -x "$B" ]; then
  say "bench_gpu: $B is missing: run scripts/device_bundle.sh first (and carry .devicebin)"
  exit 1
fi
# The bundle's libraries only for the renderer (python3 keeps the system's libstdc++).
export CAUSTICS_SPIRV_DIR=$PWD/.devicebin/spirv
FRAMES=${FRAMES:-32}
WARMUP=${WARMUP:-3}
size=${BENCH_SIZE:-1920x1080}
W=${size%x*}
H=${size#*x}
MAP=${BENCH_MAP:-512}
RPT=${BENCH_RPT:-1}
ONLY=${BENCH_ONLY:-.}
# A camera that sees none of the atrium's caustics: in the court's west end, looking straight up
# through the open roof at the sky (the G-buffer is empty, every deposit fails), so the caustic
# passes trace every ray and deposit nothing. ex,ey,ez,tx,ty,tz,fov_degrees.
OOV=${BENCH_OOV:--5,1.7,0,-5,50,0,20}
# The device tool stops a command at 10 minutes and then returns only what is in $OUT: stop
# starting runs after DEADLINE seconds and bound each run, so the collection below always happens.
DEADLINE=${BENCH_DEADLINE:-420}
RUN_LIMIT=${BENCH_RUN_LIMIT:-120}
failed=0
run() {  # name scene-dir gltf-stem extra-args...
  local name=$1 dir=$2 stem=$3
  shift 3
  [[ $name =~ $ONLY ]] || return 0
  local left=$((DEADLINE - SECONDS))
  if [ "$left" -le 10 ]; then
    say "bench_gpu: $name SKIPPED: past the ${DEADLINE} s deadline"
    failed=$((failed + 1))
    return 0
  fi
  [ "$left" -gt "$RUN_LIMIT" ] && left=$RUN_LIMIT
  # --last-frame-only: no per-frame readback of the 1080p layers, so the GPU is not left idle
  # between frames (the first run, docs/bench/h200-2026-12-22, lost its clock that way).
  local cmd=("$B" "$S/$dir/$stem.gltf" --package "$S/$dir/$stem.cbk" --out "$work/$name.png"
    --timings "$work/$name.json" --width "$W" --height "$H" --frames "$FRAMES" --warmup "$WARMUP"
    --last-frame-only "$@")
  say "== $name: ${cmd[*]}"
  echo "$name" >>"$work/order.txt"
  local t0=$SECONDS
  if ! LD_LIBRARY_PATH=$PWD/.devicebin/lib timeout "$left" "${cmd[@]}" >"$work/$name.log" 2>&1; then
    say "bench_gpu: $name FAILED:"
    tail -5 "$work/$name.log" | tee -a "$log"
    failed=$((failed + 1))
  fi
  say "   $((SECONDS - t0)) s wall"
}
C=(--map-res "$MAP" --rays-per-texel "$RPT")
run atrium_d1 atrium atrium "${C[@]}" --max-depth 1 --trace-only-baseline
run atrium_d3 atrium atrium "${C[@]}" --max-depth 3 --trace-only-baseline
# Issue 6 §6: the denoiser's cost at 1920x1080 (denoise_temporal + denoise_atrous, both layers),
# beside NRD's ~5 ms; at 1 and at 0.5 rays per texel (the paper's filtered setting).
run denoise_atrium atrium atrium "${C[@]}" --max-depth 3 --denoise
run denoise_atrium_half atrium atrium --map-res "$MAP" --rays-per-texel 0.5 --max-depth 3 --denoise
# Issue 14 §4: the tile skip (same image): its ratio in one run, on a caustic layer that covers
# much of the frame (atrium) and one that covers little (glass_sphere, pool).
run denoise_atrium_noskip atrium atrium "${C[@]}" --max-depth 3 --denoise --denoise-no-tile-skip
run denoise_glass_sphere glass_sphere glass_sphere "${C[@]}" --max-depth 3 --denoise
run denoise_glass_sphere_noskip glass_sphere glass_sphere "${C[@]}" --max-depth 3 --denoise \
  --denoise-no-tile-skip
run denoise_pool pool pool "${C[@]}" --max-depth 3 --denoise
for k in 4 8 12 16; do
  d="atrium_k$k"
  [ -d "$S/$d" ] || d=atrium  # device_bundle.sh: K = 4 is the shipped atrium
  run "vis_k$k" "$d" atrium "${C[@]}" --max-depth 1
  run "oov_k$k" "$d" atrium "${C[@]}" --max-depth 1 --look-at "$OOV"
  # Issue 4 §7: the sphere test's cost per light = the slope of (vis - vis_nomixed) caustic ms.
  run "vis_nomixed_k$k" "$d" atrium "${C[@]}" --max-depth 1 --no-mixed
  # Issue 15 §3: without the rasterized light maps (every texel of a view traced).
  run "vis_nomaps_k$k" "$d" atrium "${C[@]}" --max-depth 1 --light-maps off
  run "oov_nomaps_k$k" "$d" atrium "${C[@]}" --max-depth 1 --look-at "$OOV" --light-maps off
done
run atrium_nocaustics atrium atrium --no-caustics
run pool_d3 pool pool "${C[@]}" --max-depth 3 --trace-only-baseline
run glass_sphere_d1 glass_sphere glass_sphere "${C[@]}" --max-depth 1 --trace-only-baseline
run glass_sphere_d3 glass_sphere glass_sphere "${C[@]}" --max-depth 3 --trace-only-baseline
# Issue 15 §3: the ray-traced G-buffer (--gbuffer ray) against the raster one of the rows above
# (atrium_d3, pool_d3, glass_sphere_d3, atrium_nocaustics): the same texels, another pass.
run gbuffer_ray_atrium_d3 atrium atrium "${C[@]}" --max-depth 3 --gbuffer ray
run gbuffer_ray_pool_d3 pool pool "${C[@]}" --max-depth 3 --gbuffer ray
run gbuffer_ray_glass_sphere_d3 glass_sphere glass_sphere "${C[@]}" --max-depth 3 --gbuffer ray
run gbuffer_ray_oov_k4 atrium atrium "${C[@]}" --max-depth 1 --look-at "$OOV" --gbuffer ray
# Issue 15 §3: no light_maps pass (--light-maps off: every texel of a view with rays is traced,
# the rays of texels the map would drop end on their first hit), with the trace-only baseline
# over the same rays; then the whole frame with both fast paths.
run atrium_d3_nomaps atrium atrium "${C[@]}" --max-depth 3 --trace-only-baseline --light-maps off
run pool_d3_nomaps pool pool "${C[@]}" --max-depth 3 --trace-only-baseline --light-maps off
run glass_sphere_d3_nomaps glass_sphere glass_sphere "${C[@]}" --max-depth 3 --trace-only-baseline \
  --light-maps off
for s in atrium pool glass_sphere; do
  run "frame_fast_$s" "$s" "$s" "${C[@]}" --max-depth 3 --denoise --gbuffer ray --light-maps off
done
# Issue 15 §3: caustic_trace against the trace-only pass over the same rays (every segment) with
# no photon-sphere tests (--no-mixed), which the baseline does not replay: the same ray count.
run atrium_d3_nomixed atrium atrium "${C[@]}" --max-depth 3 --trace-only-baseline --no-mixed
run atrium_d3_nomaps_nomixed atrium atrium "${C[@]}" --max-depth 3 --trace-only-baseline --no-mixed \
  --light-maps off
run glass_sphere_d3_nomixed glass_sphere glass_sphere "${C[@]}" --max-depth 3 --trace-only-baseline \
  --no-mixed
# Issue 14 §4: the observation's cost against its split budget (--observation-budget; the
# default 24), without the caustic passes: the one-frame error per budget is
# RenderTest.ObservationBudgetTradesSegmentsForNoiseNotLight's.
for budget in 2 6 12 24; do
  run "obs_budget_${budget}_atrium" atrium atrium --no-caustics --observation-budget "$budget"
  run "obs_budget_${budget}_glass_sphere" glass_sphere glass_sphere --no-caustics \
    --observation-budget "$budget"
done
# Issue 12 §4: what the environment and an area light cost (ratios to glass_sphere_d3).
run glass_sphere_env glass_sphere glass_sphere "${C[@]}" --max-depth 3 --environment 0.3
run glass_sphere_area glass_sphere_area glass_sphere "${C[@]}" --max-depth 3

# ---- Issue 4 §7: mixed caustics (photon_map + photon spheres; docs/runtime.md, "Mixed caustics").
# BENCH_ONLY=mixed runs only these. mixed_*_nomixed repeat a run with --no-mixed: the difference
# of their caustic_trace ms is the sphere test's extra cost (per light: divide by lights_traced);
# photon_map / photon_spheres are their own passes; photon_records is in each JSON. mixed_atrium_oov
# sees no specular pixel (the court's open roof): photon_map's cost with nothing to record, and
# no sphere build or test.
run mixed_atrium atrium atrium "${C[@]}" --max-depth 3
run mixed_atrium_nomixed atrium atrium "${C[@]}" --max-depth 3 --no-mixed
run mixed_atrium_oov atrium atrium "${C[@]}" --max-depth 3 --look-at "$OOV"
run mixed_pool_top pool pool "${C[@]}" --max-depth 3 --camera 1
run mixed_pool_top_nomixed pool pool "${C[@]}" --max-depth 3 --camera 1 --no-mixed
run mixed_pool pool pool "${C[@]}" --max-depth 3
# The sphere-test variants (docs/runtime.md, "Mixed caustics"), each run on its own: the second
# trace per light hit vs the spheres in the scene traversal (candidate list, filtered by the
# closest hit; photon_candidate_overflows in the JSON), and the second trace without the Morton
# sort of the sphere slices (the sort's cost in photon_spheres, its effect in caustic_trace).
run mixed_atrium_second_trace atrium atrium "${C[@]}" --max-depth 3 --photon-test second-trace
run mixed_atrium_same_traversal atrium atrium "${C[@]}" --max-depth 3 --photon-test same-traversal
run mixed_pool_top_second_trace pool pool "${C[@]}" --max-depth 3 --camera 1 --photon-test second-trace
run mixed_pool_top_same_traversal pool pool "${C[@]}" --max-depth 3 --camera 1 \
  --photon-test same-traversal
run mixed_atrium_nosort atrium atrium "${C[@]}" --max-depth 3 --photon-test second-trace \
  --photon-sort off
run mixed_atrium_sort atrium atrium "${C[@]}" --max-depth 3 --photon-test second-trace \
  --photon-sort on
# ---- end of issue 4 §7

# Collect: results.json, summary.md, the per-run files and images (the device tool brings back at
# most 8 files of at most 16 MiB each).
python3 - "$work" "$out" <<'PY'
import datetime, glob, json, os, sys, tarfile
work, out = sys.argv[1], sys.argv[2]
runs = []
order = open(os.path.join(work, "order.txt")).read().split() if os.path.exists(
    os.path.join(work, "order.txt")) else []
for name in order:  # the order they ran in; a failed run has no JSON
    f = os.path.join(work, name + ".json")
    if os.path.exists(f):
        with open(f) as fh:
            runs.append({"name": name, "timings": json.load(fh)})
gpu = open(os.path.join(out, "gpu.txt")).read().strip()
res = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
       "nvidia_smi": gpu, "device_call":
       'run(command="bash scripts/bench_gpu.sh", carry=[".gl", ".devicebin"])',
       "env": {k: os.environ.get(k, "") for k in
               ("FRAMES", "WARMUP", "BENCH_SIZE", "BENCH_MAP", "BENCH_RPT", "BENCH_OOV",
                "BENCH_ONLY", "VK_DRIVER_FILES")},
       "runs": runs}
with open(os.path.join(out, "results.json"), "w") as fh:
    json.dump(res, fh, indent=1)
with tarfile.open(os.path.join(out, "runs.tar.gz"), "w:gz") as t:
    for f in sorted(glob.glob(os.path.join(work, "*.json")) + glob.glob(os.path.join(work, "*.log"))):
        t.add(f, arcname=os.path.basename(f))
# PNGs into at most 2 tars of <= 15 MiB each (clocks.csv is the 8th file the tool returns); what
# does not fit stays out (named in log.txt).
limit, tars, cur, size = 15 << 20, [], [], 0
for f in sorted(glob.glob(os.path.join(work, "*.png")), key=os.path.getsize):
    s = os.path.getsize(f)
    if cur and size + s > limit:
        tars.append(cur); cur, size = [], 0
    if s <= limit:
        cur.append(f); size += s
if cur:
    tars.append(cur)
for i, group in enumerate(tars[:2]):
    with tarfile.open(os.path.join(out, f"images{i}.tar"), "w") as t:
        for f in group:
            t.add(f, arcname=os.path.basename(f))
left = [os.path.basename(f) for g in tars[2:] for f in g]
if left:
    print("bench_gpu: images left out (size):", " ".join(left))
PY
python3 scripts/bench_report.py "$out/results.json" | tee "$out/summary.md" | tee -a "$log"
rm -rf "$work"
say "bench_gpu: $failed failed run(s); files in $out: $(cd "$out" && echo *)"
[ "$failed" -eq 0 ]
