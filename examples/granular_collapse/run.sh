#!/usr/bin/env bash
# Granular column collapse without fluid (paper case 5.2): runs in.collapse with LIGGGHTS
# and plots it.
# usage: examples/granular_collapse/run.sh [OUT_DIR] [-var NAME VALUE ...]
#   OUT_DIR defaults to out/granular_collapse; further arguments go to LIGGGHTS
#   (e.g. -var tend 12 -var seed 15485867). The figure goes to OUT_DIR/granular_collapse.png
#   and, for a default run (no extra arguments), also to docs/granular_collapse.png.
# The executable is build/bin/liggghts-sph when it is built, else liggghts from PATH
# (LIGGGHTS_EXE overrides both).
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/granular_collapse}
shift || true
exe=${LIGGGHTS_EXE:-}
if [ -z "$exe" ]; then
  if [ -x build/bin/liggghts-sph ]; then exe=build/bin/liggghts-sph; else exe=$(command -v liggghts); fi
fi
exe=$(realpath "$exe")
py=python3
[ -x .venv/bin/python ] && py=.venv/bin/python
mkdir -p "$out"
out=$(cd "$out" && pwd)
input=$(pwd)/examples/granular_collapse/in.collapse
echo "running $exe on $input into $out"
start=$(date +%s%N)
(cd "$out" && "$exe" -in "$input" -var out "$out" -log "$out/log.liggghts" "$@" > "$out/screen.txt") 2>&1 \
  || { tail -20 "$out/screen.txt"; exit 1; }
echo "wall time $(( ($(date +%s%N) - start) / 1000000 )) ms"
$py examples/granular_collapse/plot.py "$out" --figure "$out/granular_collapse.png" | tee "$out/summary.json"
if [ $# -eq 0 ]; then cp "$out/granular_collapse.png" docs/granular_collapse.png; fi
