#!/usr/bin/env bash
# Installs what the project needs, then builds it. Idempotent; run as root on Debian 12.
#   1. Debian packages, only those missing (apt-get update only when something must be
#      installed), all with --no-install-recommends: liggghts recommends paraview, whose
#      python3-vtk9 conflicts with libvtk9-dev.
#   2. A Python virtual environment in .venv with requirements.txt (pip is skipped while a
#      stamp file shows requirements.txt unchanged).
#   3. CMake configure (Ninja, Release) into build/ and build; executables go to build/bin/.
# Environment: JOBS (parallel build jobs, default 2).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
JOBS="${JOBS:-2}"

log() { printf '[setup] %s\n' "$*"; }

PACKAGES=(
  cmake g++ ninja-build pkg-config
  libeigen3-dev libvtk9-dev libopenmpi-dev openmpi-bin
  liggghts libliggghts-dev
  nlohmann-json3-dev libcli11-dev libtomlplusplus-dev libgtest-dev
  python3 python3-venv python3-pip
)

is_installed() {
  [ "$(dpkg-query -W -f='${Status}' "$1" 2>/dev/null || true)" = "install ok installed" ]
}

SUDO=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO=(sudo); fi
fi

# --- 1. Debian packages ---------------------------------------------------------------
missing=()
for p in "${PACKAGES[@]}"; do
  is_installed "$p" || missing+=("$p")
done
if is_installed paraview; then
  log "removing paraview (its python3-vtk9 conflicts with libvtk9-dev)"
  DEBIAN_FRONTEND=noninteractive "${SUDO[@]}" apt-get remove -y paraview
fi
if [ "${#missing[@]}" -gt 0 ]; then
  log "installing Debian packages: ${missing[*]}"
  if [ "$(id -u)" -ne 0 ] && [ "${#SUDO[@]}" -eq 0 ]; then
    echo "[setup] error: packages missing and not root (no sudo): ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${SUDO[@]}" apt-get update
  "${SUDO[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
else
  log "Debian packages: all present"
fi

# --- 2. Python virtual environment ----------------------------------------------------
# The Debian interpreter (python3-venv belongs to it); any python3 on PATH otherwise.
PY=/usr/bin/python3
[ -x "$PY" ] || PY="$(command -v python3)"
if [ ! -x .venv/bin/python ] || ! .venv/bin/python -c 'import sys' >/dev/null 2>&1; then
  log "creating .venv with $PY"
  rm -rf .venv
  "$PY" -m venv .venv
fi
STAMP=.venv/.requirements.sha256
want="$(sha256sum requirements.txt | cut -d' ' -f1)"
have="$(cat "$STAMP" 2>/dev/null || true)"
if [ "$want" != "$have" ]; then
  log "pip install -r requirements.txt"
  .venv/bin/python -m pip install -q -r requirements.txt
  printf '%s\n' "$want" > "$STAMP"
else
  log "Python requirements: unchanged since last install"
fi

# --- 3. Build -------------------------------------------------------------------------
if [ -f build/CMakeCache.txt ]; then
  # Keep the generator the build folder was made with (CMake refuses to switch it).
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
else
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release
fi
cmake --build build -j"$JOBS"
log "built: $(ls build/bin 2>/dev/null | tr '\n' ' ')"
