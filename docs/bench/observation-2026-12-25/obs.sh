#!/usr/bin/env bash
# Observation cost breakdown (issue 14 §4): variants of observation.rgen and CLI knobs.
set -uo pipefail
out=${OUT:-/tmp/o}; mkdir -p "$out"; log=$out/log.txt; : >"$log"
say() { echo "$*" | tee -a "$log"; }
source scripts/device_env.sh
b=.devicebin; S=$b/scenes
for v in base S05 S10 L25 L101 S05L25 S10L25; do
  rm -rf /tmp/sp_$v; cp -r $b/spirv /tmp/sp_$v; cp .devicebin_exp/$v/observation.rgen.spv /tmp/sp_$v/passes/
done
echo "scene,variant,args,observation_ms,shading_ms,gbuffer_ms,temporal_ms,atrous_ms" > $out/obs.csv
one() { # scene variant args...
  local sc=$1 v=$2; shift 2
  LD_LIBRARY_PATH=$b/lib CAUSTICS_SPIRV_DIR=/tmp/sp_$v $b/bin/caustics-render $S/$sc/$sc.gltf --package $S/$sc/$sc.cbk \
    --out /tmp/x.png --timings /tmp/x.json --width 1920 --height 1080 --frames 32 --warmup 3 --last-frame-only "$@" > /tmp/x.log 2>&1 || { say "FAIL $sc $v $*"; tail -3 /tmp/x.log >> $log; return; }
  python3 - "$sc" "$v" "$*" >> $out/obs.csv <<'PY'
import json,sys
j=json.load(open('/tmp/x.json'))
p=j.get('passes') or j.get('passes_ms') or {}
def g(k):
  v=p.get(k); 
  return f"{v:.3f}" if isinstance(v,(int,float)) else str(v)
print(",".join(sys.argv[1:4]).replace("--","")+","+",".join(g(k) for k in ("observation","shading","gbuffer","denoise_temporal","denoise_atrous")))
PY
}
one atrium base --no-caustics  # warm the clock
for sc in atrium glass_sphere pool; do
  for v in base S05 S10 L25 L101 S05L25 S10L25; do one $sc $v --no-caustics; done
  one $sc base --no-caustics --observation-budget 12
  one $sc L25 --no-caustics --observation-budget 12
done
head -c 3000 /tmp/x.json > $out/sample.json
cat $out/obs.csv
