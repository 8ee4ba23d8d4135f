#!/usr/bin/env bash
# Light maps: the rasterized mask against no mask (every texel traced), issue 15 §3.
set -uo pipefail
out=${OUT:-/tmp/o}; mkdir -p "$out"; log=$out/log.txt; : >"$log"
say() { echo "$*" | tee -a "$log"; }
source scripts/device_env.sh
b=.devicebin; S=$b/scenes
rm -rf /tmp/sp_NOMASK; cp -r $b/spirv /tmp/sp_NOMASK; cp .devicebin_exp/NOMASK/*.spv /tmp/sp_NOMASK/passes/
rm -rf /tmp/sp_base; cp -r $b/spirv /tmp/sp_base
echo "scene,variant,args,light_maps,caustic_trace,caustic_trace_only,gbuffer,first_segment_rays,rays_traced,trace_only_rays,deposits,total" > $out/nomask.csv
one() { # dir stem variant args...
  local d=$1 sc=$2 v=$3; shift 3
  LD_LIBRARY_PATH=$b/lib CAUSTICS_SPIRV_DIR=/tmp/sp_$v $b/bin/caustics-render $S/$d/$sc.gltf --package $S/$d/$sc.cbk \
    --out /tmp/x.png --timings /tmp/x.json --width 1920 --height 1080 --frames 32 --warmup 3 --last-frame-only "$@" > /tmp/x.log 2>&1 || { say "FAIL $sc $v $*"; tail -3 /tmp/x.log >> $log; return; }
  python3 - "$d" "$v" "$*" >> $out/nomask.csv <<'PY'
import json,sys
j=json.load(open('/tmp/x.json'))
p=j.get('passes') or {}
def g(k):
  v=p.get(k)
  return f"{v:.3f}" if isinstance(v,(int,float)) else str(v)
st=j.get('stats',{})
fr=j.get('frames',1)
def r(k):
  v=j.get(k, st.get(k))
  return f"{v/fr:.0f}" if isinstance(v,(int,float)) else str(v)
tot=sum(v for v in p.values() if isinstance(v,(int,float)))
print(",".join(sys.argv[1:4]).replace("--","")+","+",".join(g(k) for k in ("light_maps","caustic_trace","caustic_trace_only","gbuffer"))+","+",".join(r(k) for k in ("first_segment_rays","rays_traced","trace_only_rays","deposits"))+f",{tot:.3f}")
PY
}
C="--map-res 512 --rays-per-texel 1 --max-depth 3 --trace-only-baseline"
one atrium atrium base $C  # warm the clock
for v in base NOMASK base NOMASK; do
  one atrium atrium $v $C
  one glass_sphere glass_sphere $v $C
  one pool pool $v $C
  [ -d $S/atrium_k16 ] && one atrium_k16 atrium $v $C
done
python3 -c "import json;j=json.load(open('/tmp/x.json'));print(json.dumps(j.get('stats'))[:1500])" > $out/stats_sample.txt
cat $out/nomask.csv
