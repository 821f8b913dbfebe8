#!/usr/bin/env bash
# The tutorial-style LIGGGHTS workflow without and with water: runs in.tutorial (plain
# DEM) into OUT_DIR/dry and in.tutorial_water (the same script plus the fix sph/ale lines)
# into OUT_DIR/water, shows `diff in.tutorial in.tutorial_water`, and prints the spheres
# inserted, the fluid particles, the wall times and the fix's share of the wall time.
# usage: examples/liggghts_workflow/run.sh [OUT_DIR] [-var NAME VALUE ...]
#   OUT_DIR defaults to out/liggghts_workflow; further arguments go to both LIGGGHTS runs
#   (e.g. -var tend 0.5; the water run also takes -var dx 0.025).
# The executable is build/bin/liggghts-sph (LIGGGHTS_EXE overrides it); stock LIGGGHTS 3.8
# segfaults in fix mesh/surface with -screen none, so the screen goes to OUT/screen.txt.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-out/liggghts_workflow}
shift || true
exe=$(realpath "${LIGGGHTS_EXE:-build/bin/liggghts-sph}")
ex=$(pwd)/examples/liggghts_workflow
py=python3
[ -x .venv/bin/python ] && py=.venv/bin/python

echo "diff in.tutorial in.tutorial_water:"
diff "$ex/in.tutorial" "$ex/in.tutorial_water" || true

for case in dry water; do
  input=$ex/in.tutorial; [ $case = water ] && input=$ex/in.tutorial_water
  d=$out/$case
  mkdir -p "$d"
  d=$(cd "$d" && pwd)
  echo "running $exe on $input in $d"
  start=$(date +%s%N)
  (cd "$d" && "$exe" -in "$input" -var bottom "$ex/bottom.stl" -var sides "$ex/sides.stl" \
     -log "$d/log.liggghts" -screen "$d/screen.txt" "$@") || { tail -20 "$d/log.liggghts"; exit 1; }
  echo "$case: wall time $(( ($(date +%s%N) - start) / 1000000 )) ms" | tee "$d/wall_ms.txt"
done

$py - "$out" <<'EOF'
import json, re, sys
from pathlib import Path
out = Path(sys.argv[1])
for case in ("dry", "water"):
    log = (out / case / "log.liggghts").read_text()
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+\S+\s+\S+\s+\S+\s*$", log, re.M)
    print(f"{case}: {rows[-1][1]} spheres at step {rows[-1][0]}; {(out / case / 'wall_ms.txt').read_text().strip()}")
s = json.loads((out / "water" / "post" / "water" / "summary.json").read_text())
m = s["metrics"]
wet = [b for b in m["bodies"] if b["position_m"][2] < 0.15]
print(f"water: {len(m['bodies'])} bodies, {s['particles']} fluid particles "
      f"({m['fluid_particles_removed_inside_bodies']} removed inside new bodies), fluid mass {m['fluid_mass']:.6g} kg, "
      f"{s['steps']} fluid steps, {s['couplings']} couplings, fix wall {s['fluid_wall_s']:.1f} s of "
      f"{s['wall_s']:.1f} s (fix_share_of_wall_time {s['fix_share_of_wall_time']:.3f}), "
      f"{s['particle_steps_per_s']:.0f} particle-steps/s on {s['threads']} threads, "
      f"max speed seen {m['max_speed_seen_m_s']:.2f} m/s, wall penetrations reflected {m['wall_penetrations']}")
print("fluid force z on spheres with centre below 0.15 m:", [round(b["fluid_force_N"][2], 2) for b in wet])
EOF
