#!/usr/bin/env bash
# Soft-sphere (LIGGGHTS, model hooke, e = 0.8, step t_c/50; t_c = 1e-3 s and 1e-4 s) against
# the hard-sphere bouncing sphere (examples/bouncing_sphere) and the analytic rebound
# heights: runs all four cases, prints the table and writes docs/bounce_soft_vs_hard.png.
#
#   bash examples/bouncing_sphere_soft/run.sh [OUT]        (default OUT = out/bouncing_sphere_soft)
#
# LIGGGHTS: build/bin/liggghts-sph if present, else $LIGGGHTS_EXE, else liggghts on PATH.
# Each LIGGGHTS run is, in OUT/soft_tc<tc>/ as working directory,
#   $LIGGGHTS -in examples/bouncing_sphere_soft/in.bounce -var out OUT/soft_tc<tc> \
#             -var tc <tc> -var steps_per_tc 50 -var tend 2.6 -log OUT/soft_tc<tc>/log.liggghts -screen none
# (see compare.py and python/sph_post/soft_bounce.py). REPEAT (default 3) runs per case; the
# least wall time is reported.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
OUT="${1:-out/bouncing_sphere_soft}"
PY="python3"
[ -x .venv/bin/python ] && PY=.venv/bin/python

if [ ! -x build/bin/sph-ale ]; then
  cmake --build build -j2
fi
if [ -x build/bin/liggghts-sph ]; then
  LIGGGHTS=build/bin/liggghts-sph
elif [ -n "${LIGGGHTS_EXE:-}" ]; then
  LIGGGHTS="$LIGGGHTS_EXE"
else
  LIGGGHTS="$(command -v liggghts)" || { echo "no LIGGGHTS executable found" >&2; exit 1; }
fi
echo "LIGGGHTS: $LIGGGHTS"
mkdir -p "$OUT"
"$PY" examples/bouncing_sphere_soft/compare.py --run --out "$OUT" --liggghts "$LIGGGHTS" \
  --repeat "${REPEAT:-3}" --png docs/bounce_soft_vs_hard.png
