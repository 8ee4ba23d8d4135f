#!/usr/bin/env bash
# The a-trous stages, four builds (issue 14 §4, issue 15 §3; NOTES.md):
#   base b736760 (the last stop): the pair weights as floats, a frozen pixel's W_p from its own
#        texels (c508b6b) and direct_sampled denoised only with a Monte Carlo light (1a1710b),
#        neither timed before;
#   u16  1896225: the pair weights as two 16-bit unorm a uint;
#   tile 4557ef5: + the tile-skip test's flags read side by side by the workgroup;
#   new  the working tree: the stages dispatched indirectly over denoise_tile_lists' lists.
# Call 1 ran base, u16 and new = 4557ef5 (NOTES.md). Carry .gl .devicebin (new) and the
# variants' .devicebin_<name>: each bin/caustics-render + spirv (scripts/device_bundle.sh's, at
# that commit). VARIANTS picks builds (default: tile new), AB_REPS the repetitions (2).
set -uo pipefail
out=${OUT:-/tmp/o}; mkdir -p "$out"; log=$out/log.txt; : >"$log"
say() { echo "$*" | tee -a "$log"; }
source scripts/device_env.sh
b=.devicebin; S=$b/scenes
declare -A bin=([base]=.devicebin_base [u16]=.devicebin_u16 [tile]=.devicebin_tile [new]=.devicebin)
variants=${VARIANTS:-tile new}
echo "scene,variant,args,denoise_temporal,denoise_atrous,total" > $out/ab.csv
one() { # dir stem variant args...
  local d=$1 sc=$2 v=$3; shift 3
  local vb=${bin[$v]}
  [ -x $vb/bin/caustics-render ] || { say "MISSING $vb"; return; }
  LD_LIBRARY_PATH=$b/lib CAUSTICS_SPIRV_DIR=$PWD/$vb/spirv $vb/bin/caustics-render $S/$d/$sc.gltf --package $S/$d/$sc.cbk \
    --out /tmp/x_$v.png --timings /tmp/x.json --width 1920 --height 1080 --frames ${F:-32} --warmup 3 --last-frame-only "$@" > /tmp/x.log 2>&1 || { say "FAIL $sc $v $*"; tail -3 /tmp/x.log >> $log; return; }
  python3 - "$d" "$v" "$*" >> $out/ab.csv <<'PY'
import json,sys
j=json.load(open('/tmp/x.json'))
p=j.get('passes') or {}
def g(k):
  v=p.get(k)
  return f"{v:.3f}" if isinstance(v,(int,float)) else str(v)
tot=sum(v for v in p.values() if isinstance(v,(int,float)))
print(",".join(sys.argv[1:4]).replace("--","")+","+",".join(g(k) for k in ("denoise_temporal","denoise_atrous"))+f",{tot:.3f}")
PY
  echo "$sc $v $* $(md5sum < /tmp/x_$v.png | cut -c1-16)" >> $out/png_md5.txt
}
C="--map-res 512 --rays-per-texel 1 --max-depth 3 --denoise"
one atrium atrium ${variants%% *} $C  # warm the clock
for r in $(seq 1 ${AB_REPS:-2}); do
  for v in $variants; do
    one atrium atrium $v $C
    one glass_sphere glass_sphere $v $C
    one pool pool $v $C
    one atrium atrium $v $C --denoise-no-tile-skip
  done
done
# Same image? (--deterministic: the caustic words in fixed point; u16 differs from base by the
# weights' rounding, tile and new must equal u16.)
for v in $variants; do
  F=4 one atrium atrium $v --map-res 512 --max-depth 3 --denoise --deterministic
  F=4 one pool pool $v --map-res 512 --max-depth 3 --denoise --deterministic
done
cat $out/ab.csv $out/png_md5.txt
