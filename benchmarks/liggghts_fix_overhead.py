#!/usr/bin/env python3
"""Cost of fix sph/ale: one fluid (examples/liggghts_falling_disk/water.toml, 2D, 1500
particles at dx 0.02 m) run (1) by the standalone driver, (2) through LIGGGHTS with the
fix and no atoms, (3) through LIGGGHTS with n floating disks coupled (in.fix_overhead).
All take the same fluid step (numerics.max_dt = the DEM step, every 1), so the
differences are the fix's and the bodies' cost. Prints wall time, the fix's share of
LIGGGHTS' run time and the ratios against the standalone fluid, in one invocation.

  liggghts_fix_overhead.py [--n 0 10 40] [--tend 0.2] [--dt 5e-4] [--repeat 2] [--out DIR]
"""
import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
from sph_post import liggghts  # noqa: E402

SCENE = ROOT / "examples" / "liggghts_falling_disk" / "water.toml"


def standalone(out, tend, dt):
    subprocess.run([str(ROOT / "build" / "bin" / "sph-ale"), "run", str(SCENE), "--out", str(out),
                    "--set", f"numerics.t_end={tend}", "--set", f"numerics.max_dt={dt}",
                    "--set", "output.vtk=false"], check=True, capture_output=True, text=True)
    return json.loads((out / "summary.json").read_text())


def through_fix(out, tend, dt, n):
    variables = {"scene": SCENE, "n": n, "dt": dt, "tend": tend}
    liggghts.run_liggghts(ROOT / "build" / "bin" / "liggghts-sph", Path(__file__).parent / "in.fix_overhead",
                          out, variables, expect=("summary.json",), screen="screen.txt")
    return json.loads((out / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, nargs="+", default=[0, 5, 10], help="disks (at most 11 fit the row)")
    ap.add_argument("--tend", type=float, default=0.2)
    ap.add_argument("--dt", type=float, default=5e-4)
    ap.add_argument("--repeat", type=int, default=2, help="best of N runs each")
    ap.add_argument("--out", default=str(ROOT / "out" / "bench_fix_overhead"))
    a = ap.parse_args()
    out = Path(a.out)
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    best = lambda runs: min(runs, key=lambda s: s["wall_s"])  # noqa: E731
    ref = best([standalone(out / "standalone", a.tend, a.dt) for _ in range(a.repeat)])
    rows = [("standalone fluid (sph-ale)", ref["wall_s"], ref["wall_s"], ref["steps"], 0, ref["surface_elements"])]
    for n in a.n:
        s = best([through_fix(out / f"fix_n{n}", a.tend, a.dt, n) for _ in range(a.repeat)])
        rows.append((f"LIGGGHTS + fix, {n} disks", s["wall_s"], s["fluid_wall_s"], s["steps"],
                     len(s["metrics"]["bodies"]), s["surface_elements"]))
    print(f"{'run':30s} {'wall s':>8s} {'fluid s':>8s} {'fix share':>9s} {'steps':>6s} {'bodies':>6s} "
          f"{'elements':>8s} {'wall / standalone':>17s}")
    for name, wall, fluid, steps, nb, ne in rows:
        print(f"{name:30s} {wall:8.2f} {fluid:8.2f} {fluid / wall:9.3f} {steps:6d} {nb:6d} {ne:8d} "
              f"{wall / rows[0][1]:17.3f}")
    (out / "overhead.json").write_text(json.dumps(rows, indent=1))


if __name__ == "__main__":
    main()
