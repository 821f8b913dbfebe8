#!/usr/bin/env bash
# Runs the falling square at densities 500, 1000 and 2000 kg/m^3 and plots them.
# usage: examples/falling_squares/run_all.sh [DX] [T_END] [OUT_ROOT]   (defaults 0.01 8.0 out/falling_squares)
set -euo pipefail
cd "$(dirname "$0")/../.."
dx=${1:-0.01}; t_end=${2:-8.0}; root=${3:-out/falling_squares}
dirs=()
for rho in 500 1000 2000; do
  out="$root/rho${rho}_dx${dx}"
  build/bin/sph-ale run examples/falling_squares/falling_square.toml --out "$out" \
    --set body.0.density=$rho --set numerics.dx=$dx --set numerics.t_end=$t_end --set output.progress=false
  dirs+=("$out")
done
py=python3
[ -x .venv/bin/python ] && py=.venv/bin/python   # scripts/setup.sh makes it, with matplotlib
"$py" examples/falling_squares/plot.py "${dirs[@]}"
