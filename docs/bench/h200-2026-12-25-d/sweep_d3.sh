#!/usr/bin/env bash
# Per-light caustic cost at depth 3 (issue 15 §3's target: <= 0.25 ms per visible light, 512^2
# map, depth 3, 1080p): atrium with K lights, camera 0, raster maps and --light-maps off.
set -uo pipefail
out=${OUT:-/tmp/o}; mkdir -p "$out"; log=$out/log.txt; : >"$log"
say() { echo "$*" | tee -a "$log"; }
source scripts/device_env.sh
b=.devicebin; S=$b/scenes
export CAUSTICS_SPIRV_DIR=$PWD/$b/spirv
echo "k,maps,light_maps,photon_map,photon_spheres,caustic_trace,lights_traced,rays_traced" > $out/sweep_d3.csv
one() { # dir maps
  LD_LIBRARY_PATH=$b/lib $b/bin/caustics-render $S/$1/atrium.gltf --package $S/$1/atrium.cbk --out /tmp/x.png \
    --timings /tmp/x.json --width 1920 --height 1080 --frames 32 --warmup 3 --last-frame-only \
    --map-res 512 --rays-per-texel 1 --max-depth 3 --light-maps $2 > /tmp/x.log 2>&1 || { say "FAIL $1 $2"; return; }
  python3 - "$1" "$2" >> $out/sweep_d3.csv <<'PY'
import json, sys
j = json.load(open('/tmp/x.json')); p = j['passes']
k = sys.argv[1].replace('atrium_k', '') if '_k' in sys.argv[1] else '4'
print(','.join([k, sys.argv[2]] + ['%.3f' % p.get(n, 0.0) for n in ('light_maps', 'photon_map', 'photon_spheres', 'caustic_trace')] + ['%d' % j['lights_traced'], '%d' % (j['rays_traced'] / j['frames'])]))
PY
}
one atrium raster  # warm the clock
for m in raster off; do for k in 4 8 12 16; do d=atrium_k$k; [ -d $S/$d ] || d=atrium; one $d $m; done; done
cat $out/sweep_d3.csv
