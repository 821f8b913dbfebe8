#!/usr/bin/env python3
"""A light disk (2D, r 0.05 m, 500 kg/m^3) released 5 cm above a channel flow (0.4 m deep,
0.5 m/s, open boundaries: water.toml) as a LIGGGHTS atom through fix sph/ale, on 1 and 2
MPI ranks, and as a standalone rigid body of sph-ale on the same scene file: trajectories
side by side.

  compare.py [--tend 1.5] [--every 4] [--out out/liggghts_drifting_disk]

Writes OUT/compare.png and OUT/compare.json and prints, for each run, the largest
|x - x_standalone| and |y - y_standalone| relative to the distance the standalone disk
drifted, the wall time and the particles the inflow created and the outflow removed.
"""
import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sph_post import bodies, liggghts  # noqa: E402

DISK = {"radius": 0.05, "density": 500.0, "x0": 0.4, "y0": 0.5}


def run_standalone(exe, out, tend):
    sets = [f"numerics.t_end={tend}", "body.0.type=circle", "body.0.name=disk",
            f"body.0.radius={DISK['radius']}", f"body.0.position=[{DISK['x0']},{DISK['y0']}]",
            f"body.0.density={DISK['density']}", "output.progress=false"]
    cmd = [str(exe), "run", str(HERE / "water.toml"), "--out", str(out)]
    for s in sets:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return bodies.read_body_csv(out, "disk"), json.loads((Path(out) / "summary.json").read_text())


def run_fix(exe, out, tend, every, ranks=1):
    variables = {"tend": tend, "every": every, "x0": DISK["x0"], "y0": DISK["y0"], "rho": DISK["density"],
                 "scene": HERE / "water.toml"}
    liggghts.run_liggghts(exe, HERE / "in.drifting_disk", out, variables, expect=("disk.csv", "summary.json"),
                          ranks=ranks if ranks > 1 else None)
    return liggghts.read_print_csv(Path(out) / "disk.csv"), json.loads((Path(out) / "summary.json").read_text())


def deviations(traj, ref):
    travel_x = max(abs(x - DISK["x0"]) for x in ref["x"])
    dx_ = liggghts.trajectory_deviation(traj["t"], traj["x"], ref["t"], ref["x"], DISK["x0"])
    # y relative to the same drift distance (the disk's vertical travel is a few cm only)
    dy_ = liggghts.trajectory_deviation(traj["t"], traj["y"], ref["t"], ref["y"], DISK["y0"])
    travel_y = max(abs(y - DISK["y0"]) for y in ref["y"])
    return dx_, dy_ * travel_y / travel_x


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tend", type=float, default=1.5)
    ap.add_argument("--every", type=int, default=4)
    ap.add_argument("--out", default=str(ROOT / "out" / "liggghts_drifting_disk"))
    a = ap.parse_args()
    out = Path(a.out)
    ref, ref_summary = run_standalone(ROOT / "build" / "bin" / "sph-ale", out / "standalone", a.tend)
    om = ref_summary["metrics"]["open_boundaries"]
    rows = [{"run": "standalone rigid body", "dev_x": 0.0, "dev_y": 0.0, "wall_s": ref_summary["wall_s"],
             "created": om["inlet"]["particles"], "removed": om["outlet"]["particles"]}]
    runs = {}
    ranks_list = [1, 2] if shutil.which("mpirun") else [1]
    for ranks in ranks_list:
        traj, summary = run_fix(ROOT / "build" / "bin" / "liggghts-sph", out / f"fix_np{ranks}", a.tend, a.every, ranks)
        runs[ranks] = traj
        dx_, dy_ = deviations(traj, ref)
        fo = summary["metrics"]["open_boundaries"]
        rows.append({"run": f"LIGGGHTS atom, every {a.every}, {ranks} rank" + ("s" if ranks > 1 else ""),
                     "dev_x": dx_, "dev_y": dy_, "wall_s": summary["wall_s"],
                     "created": fo["inlet"]["particles"], "removed": fo["outlet"]["particles"]})
    print(f"{'run':36s} {'max|dx|/drift':>14s} {'max|dy|/drift':>14s} {'wall s':>7s} {'created':>8s} {'removed':>8s}")
    for r in rows:
        print(f"{r['run']:36s} {r['dev_x']:14.5f} {r['dev_y']:14.5f} {r['wall_s']:7.1f} {r['created']:8d} {r['removed']:8d}")
    (out / "compare.json").write_text(json.dumps({"tend": a.tend, "every": a.every, "rows": rows}, indent=2))

    from sph_post import plotting  # noqa: F401  (selects the Agg backend)
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 2, figsize=(11, 4.2))
    ax[0].plot(ref["t"], ref["x"], "k-", lw=2.5, label="standalone rigid body (sph-ale)")
    ax[1].plot(ref["t"], ref["y"], "k-", lw=2.5, label="standalone")
    for ranks, traj in runs.items():
        ax[0].plot(traj["t"], traj["x"], "--", label=f"LIGGGHTS atom + fix sph/ale, {ranks} rank(s)")
        ax[1].plot(traj["t"], traj["y"], "--", label=f"fix, {ranks} rank(s)")
    t = [0.0, a.tend]
    ax[0].plot(t, [DISK["x0"], DISK["x0"] + 0.5 * a.tend], "b:", lw=1, label="drift at the current, 0.5 m/s")
    ax[1].axhline(0.4, color="b", lw=0.8, ls=":", label="water line (centre of a floating 500 kg/m^3 disk)")
    ax[0].set(xlabel="t (s)", ylabel="centre x (m)", title="light disk in a channel flow, dx = 0.02 m")
    ax[1].set(xlabel="t (s)", ylabel="centre height y (m)")
    for x in ax:
        x.grid(alpha=0.3)
        x.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "compare.png", dpi=120)
    print(f"wrote {out / 'compare.png'}")


if __name__ == "__main__":
    main()
