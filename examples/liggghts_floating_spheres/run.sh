#!/usr/bin/env bash
# Floating and sinking spheres (3D, d = 0.2 m; densities 500, 920, 2000 kg/m^3) through
# LIGGGHTS fix sph/ale: runs in.floating for each density at each dx, then plot.py (the
# centre heights with the Archimedes equilibria, the contact force of the heavy sphere
# against its submerged weight; table of the measures).
#
#   bash examples/liggghts_floating_spheres/run.sh [OUT] [DX ...]
#       OUT defaults to out/liggghts_floating_spheres, DX to 0.05 (the CI resolution).
#   Environment: TEND (simulated time, default 2.5 s), JOBS (runs at a time, default 1;
#   with JOBS > 1 each run's fluid gets one thread), RHOS (default "500 920 2000"),
#   PNG (figure, default docs/floating_spheres.png), EXTRA (more "-var NAME VALUE" words),
#   SCENE (the fluid's scene file, default water.toml beside this script),
#   RELEASE: "surface" (default: every sphere starts with its bottom at the still surface)
#   or "archimedes" (a floating sphere starts with its centre at its Archimedes equilibrium
#   below the still level, gap = -draft; the fluid inside it is removed at the start, so
#   it settles within a fraction of a second instead of oscillating for seconds at fine
#   dx; the heavy sphere still starts at the surface).
#
# Each run is, in OUT/dx<DX>/rho<RHO>/ as working directory,
#   liggghts-sph -in in.floating -var out DIR -var rho RHO -var dx DX -var tend TEND \
#       -var every N -var scene water.toml -var plate plate.stl -log DIR/log.liggghts -screen DIR/screen.txt
# (-screen FILE, not -screen none: stock LIGGGHTS 3.8 segfaults in fix mesh/surface
# without a screen). N = floor(dt_fluid / dt_DEM), dt_fluid = 0.6 * 1.5 dx / (c0 + 1 m/s)
# with c0 = 20 sqrt(g H), dt_DEM = tc / 50: the DEM sub-cycles N steps per fluid step.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
HERE=examples/liggghts_floating_spheres
OUT="${1:-out/liggghts_floating_spheres}"
shift || true
DXS=("$@")
[ ${#DXS[@]} -eq 0 ] && DXS=(0.05)
TEND="${TEND:-2.5}"
JOBS="${JOBS:-1}"
RHOS="${RHOS:-500 920 2000}"
PNG="${PNG:-docs/floating_spheres.png}"
RELEASE="${RELEASE:-surface}"
SCENE="$(realpath "${SCENE:-$HERE/water.toml}")"
PY=python3
[ -x .venv/bin/python ] && PY=.venv/bin/python
EXE="${LIGGGHTS_EXE:-build/bin/liggghts-sph}"
[ -x "$EXE" ] || { echo "no launcher $EXE: run scripts/setup.sh first" >&2; exit 1; }
EXE="$(realpath "$EXE")"
H=0.3; TC=5e-3; L=0.5; D=0.2
threads=0
[ "$JOBS" -gt 1 ] && threads=1

run_one() {  # dx rho
  local dx=$1 rho=$2
  local dir every wall user sys rc=0
  dir="$(realpath -m "$OUT/dx$dx/rho$rho")"
  mkdir -p "$dir"
  every=$($PY -c "import math; dt=0.6*1.5*$dx/(20*math.sqrt(9.81*$H)+1.0); print(max(1, int(dt/($TC/50))))")
  local gap=0.0
  if [ "$RELEASE" = archimedes ]; then
    gap=$(PYTHONPATH=python $PY -c "from sph_post import floating as f; s=$rho/1000.0; print(-f.archimedes_draft($D/2, s) if s < 1 else 0.0)")
  fi
  local TIMEFORMAT='%R %U %S'
  { time (cd "$dir" && "$EXE" -in "$ROOT/$HERE/in.floating" -var out "$dir" -var rho "$rho" -var dx "$dx" \
      -var tend "$TEND" -var every "$every" -var L $L -var H $H -var d $D -var tc $TC -var threads $threads -var gap "$gap" \
      -var scene "$SCENE" -var plate "$ROOT/$HERE/plate.stl" ${EXTRA:-} \
      -log "$dir/log.liggghts" -screen "$dir/screen.txt" > "$dir/stdout.txt" 2>&1) || rc=$? ; } 2> "$dir/time.txt"
  read -r wall user sys < "$dir/time.txt"
  if [ $rc -ne 0 ] || grep -q ERROR "$dir/log.liggghts" "$dir/screen.txt"; then
    echo "run dx $dx rho $rho failed (exit $rc):" >&2
    tail -20 "$dir/screen.txt" >&2
    return 1
  fi
  $PY -c "import json,sys; json.dump(dict(rho=$rho, dx=$dx, tend=$TEND, release='$RELEASE', gap=$gap, every=$every, L=$L, H=$H, d=$D, tc=$TC,
threads=$threads, jobs=$JOBS, wall_s=$wall, cpu_s=$user+$sys), open('$dir/run.json','w'), indent=1)"
  echo "dx $dx rho $rho: every $every, wall $wall s, cpu $user s"
}

outs=()
failed="$(mktemp)"
for dx in "${DXS[@]}"; do
  for rho in $RHOS; do
    (run_one "$dx" "$rho" || echo "dx $dx rho $rho" >> "$failed") &
    while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do sleep 1; done
  done
  outs+=("$OUT/dx$dx")
done
wait
if [ -s "$failed" ]; then echo "failed runs: $(tr '\n' ';' < "$failed")" >&2; rm -f "$failed"; exit 1; fi
rm -f "$failed"
$PY $HERE/plot.py "${outs[@]}" --png "$PNG"
