# Sourced by the device-side benchmark scripts (bench_gpu.sh, bench_sweep.sh) after they define
# `out` (the results folder) and `say` (echo + log): makes the Vulkan loader available (the
# carried .gl/ debs, only where the system has none: the device machine has no Debian packages),
# points it at NVIDIA's ICD where one exists (else the loader's default: lavapipe on CPU machines),
# and records the card in $out/gpu.txt.
if ! ldconfig -p 2>/dev/null | grep -q 'libvulkan\.so\.1'; then
  for f in .gl/*.deb; do dpkg -x "$f" /; done
  ldconfig
fi
for icd in /usr/local/nvidia/share/vulkan/icd.d/nvidia_icd.json \
  /usr/share/vulkan/icd.d/nvidia_icd.json /etc/vulkan/icd.d/nvidia_icd.json; do
  if [ -f "$icd" ]; then
    export VK_DRIVER_FILES=$icd
    break
  fi
done
say "$(basename "$0"): VK_DRIVER_FILES=${VK_DRIVER_FILES:-<loader default>}"
if command -v nvidia-smi >/dev/null; then
  nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm,temperature.gpu,power.draw \
    --format=csv >"$out/gpu.txt" 2>&1
else
  echo "no nvidia-smi" >"$out/gpu.txt"
fi
tee -a "$log" <"$out/gpu.txt"

# The bundle's scenes travel packed (scripts/device_bundle.sh): unpack them once per machine.
if [ -f .devicebin/scenes.tar.xz ] && [ ! -d .devicebin/scenes ]; then
  python3 -c 'import sys, tarfile; tarfile.open(sys.argv[1]).extractall(sys.argv[2])' \
    .devicebin/scenes.tar.xz .devicebin
  say "$(basename "$0"): unpacked .devicebin/scenes.tar.xz"
fi
# The GPU's clocks and load while the benchmark runs (read-only queries, every 250 ms): an idle
# GPU drops its SM clock, which a timing must show (docs/bench/README.md). Stopped on exit.
if command -v nvidia-smi >/dev/null; then
  nvidia-smi --query-gpu=timestamp,clocks.sm,clocks.mem,utilization.gpu,power.draw,temperature.gpu \
    --format=csv -lms 250 >"$out/clocks.csv" 2>&1 &
  clockLogger=$!
  trap 'kill "$clockLogger" 2>/dev/null' EXIT
fi
