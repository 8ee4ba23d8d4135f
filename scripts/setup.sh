#!/usr/bin/env bash
# Installs every Debian package the project needs, on Debian 12 (bookworm) as root. Idempotent: a
# second run installs nothing and exits 0.
#
# Mesa >= 24.1 is needed for lavapipe's ray tracing pipelines; bookworm ships 22.3, so we enable
# bookworm-backports. The backports entry is derived from this machine's own apt sources (the mirror
# URI and keyring it already uses for bookworm), so no host name lives in this repository.
set -euo pipefail

log() { printf '[setup] %s\n' "$*"; }

export DEBIAN_FRONTEND=noninteractive

PACKAGES=(
  # build
  build-essential cmake ninja-build pkg-config git clang libclang-rt-14-dev clang-format
  # bake/
  libtinygltf-dev libopenmesh-dev libembree-dev libglm-dev nlohmann-json3-dev libstb-dev
  libcli11-dev libxxhash-dev
  # formats/ (the AS instance layout checked against D3D12's)
  directx-headers-dev
  # runtime/ + shaders/
  libvulkan-dev glslang-tools spirv-tools vulkan-validationlayers libopenexr-dev
  libglfw3-dev libimgui-dev xvfb xauth
  # tests, benchmarks, negative corpus
  libgtest-dev libgmock-dev libbenchmark-dev assimp-testmodels python3
)
BACKPORT_PACKAGES=(mesa-vulkan-drivers libvulkan1)

# --- bookworm-backports, derived from the existing sources --------------------------------------
BP_FILE=/etc/apt/sources.list.d/caustics-backports.sources
derive_backports() {
  local uri="" keyring=""
  # deb822 files first (Debian 12's default), then the one-line format.
  for f in /etc/apt/sources.list.d/*.sources; do
    [ -f "$f" ] || continue
    [ "$f" = "$BP_FILE" ] && continue
    # Split into stanzas; take the first stanza whose Suites include bookworm.
    local stanza
    stanza=$(awk -v RS= '/(^|\n)Suites:[^\n]*(^| )bookworm( |\n|$)/ {print; exit}' "$f")
    if [ -n "$stanza" ]; then
      uri=$(printf '%s\n' "$stanza" | awk '/^URIs:/ {print $2; exit}')
      keyring=$(printf '%s\n' "$stanza" | awk '/^Signed-By:/ {print $2; exit}')
      [ -n "$uri" ] && break
    fi
  done
  if [ -z "$uri" ]; then
    for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list; do
      [ -f "$f" ] || continue
      uri=$(awk '$1=="deb" && $0 ~ / bookworm / {for (i=2;i<=NF;i++) if ($i ~ /:\/\//) {print $i; exit}}' "$f")
      [ -n "$uri" ] && break
    done
  fi
  if [ -z "$uri" ]; then
    echo "setup.sh: no bookworm entry in /etc/apt/sources*: cannot derive bookworm-backports" >&2
    exit 1
  fi
  {
    echo "# Written by caustics scripts/setup.sh: backports for Mesa >= 24.1 (lavapipe ray tracing)."
    echo "Types: deb"
    echo "URIs: $uri"
    echo "Suites: bookworm-backports"
    echo "Components: main"
    [ -n "$keyring" ] && echo "Signed-By: $keyring"
  } >"$BP_FILE.tmp"
  mv "$BP_FILE.tmp" "$BP_FILE"
  log "enabled bookworm-backports from $uri"
}

have_backports() {
  grep -rqs 'bookworm-backports' /etc/apt/sources.list /etc/apt/sources.list.d/ 2>/dev/null
}

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done

mesa_ok() {
  local v
  v=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
  [ -n "$v" ] && dpkg --compare-versions "$v" ge 24.1
}

if [ ${#missing[@]} -eq 0 ] && mesa_ok; then
  log "all packages present"
  exit 0
fi

if [ "$(id -u)" != 0 ]; then
  echo "setup.sh: packages are missing and installing them needs root (apt-get): run as root" >&2
  exit 1
fi
have_backports || derive_backports
apt-get update -qq
if [ ${#missing[@]} -gt 0 ]; then
  log "installing: ${missing[*]}"
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
if ! mesa_ok; then
  log "installing Mesa's Vulkan drivers from bookworm-backports"
  apt-get install -y -qq --no-install-recommends -t bookworm-backports "${BACKPORT_PACKAGES[@]}"
fi
mesa_ok || { echo "setup.sh: mesa-vulkan-drivers >= 24.1 could not be installed" >&2; exit 1; }
log "done"
