#!/usr/bin/env bash
# The main job: installs and builds (setup.sh), runs the 2D dam break and plots its surge
# front against Martin & Moyce (1952) and Koshizuka & Oka (1996).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"

bash scripts/setup.sh

OUT=out/dambreak_2d
build/bin/sph-ale run examples/dambreak_2d/dambreak.toml --out "$OUT"
.venv/bin/python examples/dambreak_2d/plot.py "$OUT"

echo
echo "Results of the 2D dam break:"
echo "  summary:        $ROOT/$OUT/summary.json"
echo "  VTK (ParaView): $ROOT/$OUT/fluid.pvd (particles), $ROOT/$OUT/walls.pvd (surface elements)"
echo "  plot:           $ROOT/$OUT/front.png"
