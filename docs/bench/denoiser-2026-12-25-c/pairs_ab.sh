#!/usr/bin/env bash
# The a-trous stages with each pair weight evaluated once (new: denoise_pairs stores w(p, q) for
# the forward half of the kernel, denoise_weights and denoise_atrous read it) against the two
# stages evaluating every pair from both ends (old: the tree at d154978). Issue 14 §4, issue 15
# §3. Results and what `new` and `exp` were in each device call: NOTES.md.
# VARIANTS="old new exp" picks builds; AB_QUICK=1 runs only the three scenes' default rows.
# Carry .gl .devicebin (new) .devicebin_old .devicebin_exp: each bin/caustics-render + spirv.
set -uo pipefail
out=${OUT:-/tmp/o}; mkdir -p "$out"; log=$out/log.txt; : >"$log"
say() { echo "$*" | tee -a "$log"; }
source scripts/device_env.sh
b=.devicebin; S=$b/scenes
declare -A bin=([old]=.devicebin_old [new]=.devicebin [exp]=.devicebin_exp)
variants=${VARIANTS:-old new exp}
quick=${AB_QUICK:-0}
echo "scene,variant,args,denoise_temporal,denoise_atrous,total" > $out/pairs.csv
one() { # dir stem variant args...
  local d=$1 sc=$2 v=$3; shift 3
  local vb=${bin[$v]}
  LD_LIBRARY_PATH=$b/lib CAUSTICS_SPIRV_DIR=$PWD/$vb/spirv $vb/bin/caustics-render $S/$d/$sc.gltf --package $S/$d/$sc.cbk \
    --out /tmp/x_$v.png --timings /tmp/x.json --width 1920 --height 1080 --frames ${F:-32} --warmup 3 --last-frame-only "$@" > /tmp/x.log 2>&1 || { say "FAIL $sc $v $*"; tail -3 /tmp/x.log >> $log; return; }
  python3 - "$d" "$v" "$*" >> $out/pairs.csv <<'PY'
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
one atrium atrium old $C  # warm the clock
for r in 1 2; do
  for v in $variants; do
    one atrium atrium $v $C
    one glass_sphere glass_sphere $v $C
    one pool pool $v $C
    [ "$quick" = 1 ] && continue
    one atrium atrium $v $C --denoise-no-tile-skip
    [ $r = 1 ] && one atrium atrium $v $C --denoise-iterations 1
  done
done
# Same image? The caustic words in fixed point (--deterministic), 4 frames of history.
for v in $variants; do
  F=4 one atrium atrium $v --map-res 512 --max-depth 3 --denoise --deterministic
  F=4 one pool pool $v --map-res 512 --max-depth 3 --denoise --deterministic
done
cat $out/pairs.csv $out/png_md5.txt
