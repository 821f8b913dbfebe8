#!/usr/bin/env python3
"""The same disk (2D, r 0.05 m, 1500 kg/m^3, released 0.1 m above still water) as a
LIGGGHTS atom through fix sph/ale and as a standalone rigid body of sph-ale, with one
fluid (water.toml): trajectories side by side, and the fix's coupling interval `every`
swept to show how far the DEM may sub-cycle inside one fluid update.

  compare.py [--dx 0.02] [--tend 0.6] [--every 1 4 16] [--out out/liggghts_falling_disk]

Writes OUT/compare.png, OUT/compare.json and prints a table: for each run the largest
|y - y_standalone| relative to the distance the standalone disk travelled, the wall time
and the fluid steps.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sph_post import bodies, liggghts  # noqa: E402

DISK = {"radius": 0.05, "density": 1500.0, "x": 0.5, "y0": 0.7}


def run_standalone(exe, out, dx, tend):
    sets = [f"numerics.dx={dx}", f"numerics.t_end={tend}", "body.0.type=circle", "body.0.name=disk",
            f"body.0.radius={DISK['radius']}", f"body.0.position=[{DISK['x']},{DISK['y0']}]",
            f"body.0.density={DISK['density']}"]
    cmd = [str(exe), "run", str(HERE / "water.toml"), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return bodies.read_body_csv(out, "disk"), json.loads((Path(out) / "summary.json").read_text())


def run_fix(exe, out, dx, tend, every):
    variables = {"dx": dx, "tend": tend, "every": every, "y0": DISK["y0"], "rho": DISK["density"],
                 "scene": HERE / "water.toml"}
    liggghts.run_liggghts(exe, HERE / "in.falling_disk", out, variables, expect=("disk.csv", "summary.json"))
    return liggghts.read_print_csv(Path(out) / "disk.csv"), json.loads((Path(out) / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--tend", type=float, default=0.6)
    ap.add_argument("--every", type=int, nargs="+", default=[1, 4, 16])
    ap.add_argument("--out", default=str(ROOT / "out" / "liggghts_falling_disk"))
    a = ap.parse_args()
    out = Path(a.out)
    ref, ref_summary = run_standalone(ROOT / "build" / "bin" / "sph-ale", out / "standalone", a.dx, a.tend)
    rows = [{"run": "standalone rigid body", "deviation": 0.0, "wall_s": ref_summary["wall_s"],
             "fluid_steps": ref_summary["steps"], "every": None}]
    runs = {}
    for every in a.every:
        traj, summary = run_fix(ROOT / "build" / "bin" / "liggghts-sph", out / f"fix_every{every}", a.dx, a.tend, every)
        runs[every] = traj
        dev = liggghts.trajectory_deviation(traj["t"], traj["y"], ref["t"], ref["y"], DISK["y0"])
        rows.append({"run": f"LIGGGHTS atom, every {every}", "deviation": dev, "wall_s": summary["wall_s"],
                     "fluid_steps": summary["steps"], "every": every,
                     "coupling_interval_s": every * summary["simulated_time_s"] / max(summary["dem_steps"], 1)})
    print(f"{'run':32s} {'max |dy|/travel':>16s} {'wall s':>8s} {'fluid steps':>12s}")
    for r in rows:
        print(f"{r['run']:32s} {r['deviation']:16.4f} {r['wall_s']:8.1f} {r['fluid_steps']:12d}")
    (out / "compare.json").write_text(json.dumps({"dx": a.dx, "tend": a.tend, "rows": rows}, indent=2))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].plot(ref["t"], ref["y"], "k-", lw=2.5, label="standalone rigid body (sph-ale)")
    for every, traj in runs.items():
        ax[0].plot(traj["t"], traj["y"], "--", label=f"LIGGGHTS atom + fix sph/ale, every {every}")
        ax[1].plot(traj["t"], traj["vy"], "--", label=f"every {every}")
    ax[1].plot(ref["t"], ref["vy"], "k-", lw=2.5, label="standalone")
    ax[0].axhline(0.6 + DISK["radius"], color="b", lw=0.8, ls=":", label="touches the surface")
    ax[0].set(xlabel="t (s)", ylabel="centre height y (m)", title=f"falling disk, dx = {a.dx} m")
    ax[1].set(xlabel="t (s)", ylabel="vertical velocity (m/s)")
    for x in ax:
        x.grid(alpha=0.3)
        x.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "compare.png", dpi=120)
    print(f"wrote {out / 'compare.png'}")


if __name__ == "__main__":
    main()
