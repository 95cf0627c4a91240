#!/usr/bin/env bash
# Installs what deconflict needs from Debian's archive and npm. Idempotent: packages already present are
# skipped, and `apt-get update` runs only when something is missing.
set -euo pipefail

packages=(
  g++ cmake make pkg-config ccache
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libboost-math-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libtbb-dev libopenmpi-dev openmpi-bin
  libgeographiclib-dev libnanoflann-dev
  python3 python3-dev pybind11-dev python3-numpy python3-pytest python3-matplotlib
  clang libclang-rt-14-dev
  nodejs chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

# The machine's npm may come from npm itself rather than Debian; take Debian's only when there is none.
command -v npm >/dev/null 2>&1 || missing+=(npm)

if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
  export DEBIAN_FRONTEND=noninteractive
  "${sudo_cmd[@]}" apt-get update -qq
  "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# Front-end parts (Plotly for reports, playwright-core for the browser test), pinned by package-lock.json.
here=$(cd "$(dirname "$0")/.." && pwd)
# Again when the lock file is newer than what npm last installed.
if [ -f "$here/package.json" ] && { [ ! -d "$here/node_modules" ] ||
  [ "$here/package-lock.json" -nt "$here/node_modules/.package-lock.json" ]; }; then
  (cd "$here" && npm ci --no-audit --no-fund --loglevel=error)
fi
