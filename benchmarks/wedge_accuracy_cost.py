#!/usr/bin/env python3
"""Wedge entry: L2 error of the vertical force (paper eq. 13, against Zhao et al. 1997)
against wall time, across resolutions and first/second order (issue 3).

usage: wedge_accuracy_cost.py [--dx 0.01,0.005] [--orders 1,2] [--out out/wedge_cost] [--reuse]
                              [--include DIR ...]
Runs examples/wedge_entry/wedge.toml for every (dx, order) pair (an existing run with a
summary.json is reused with --reuse), prints one row per run (dx, order, particles, steps,
wall s, particle-steps/s, L2 force, L2 velocity, peak force), the convergence rate between
successive resolutions, and writes OUT/wedge_accuracy_cost.png and .csv. --include adds
finished runs made elsewhere (e.g. the fine resolutions in the smaller tank of the scene's
header): read, not run, and marked as such in the chart. Wall times are only comparable
within one invocation on one machine.
"""
import argparse
import csv
import math
import subprocess
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))
sys.path.insert(0, str(ROOT / "examples/wedge_entry"))
from plot import analyse  # noqa: E402  (examples/wedge_entry/plot.py)


def report(out_dir, included=False):
    """Analyse one run, print its row and return it (marked when it was read, not run)."""
    *_, r = analyse(out_dir)
    if included:
        r["included"] = True
    print(f"order {r['order']}  dx {r['dx']:<7g} particles {r['particles']:>7}  steps {r['steps']:>5}  "
          f"wall {r['wall_s']:8.1f} s  {r['particle_steps_per_s']:.3g} p-steps/s  "
          f"L2 force {r['L2_force']:.3f}  L2 velocity {r['L2_velocity']:.4f}  "
          f"peak {r['peak_force_N_per_m']:.0f} N/m at {1e3 * r['peak_time_s']:.1f} ms"
          + (f"  (included run {out_dir})" if included else ""), flush=True)
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dx", default="0.01,0.005")
    ap.add_argument("--orders", default="1,2")
    ap.add_argument("--out", default="out/wedge_cost")
    ap.add_argument("--reuse", action="store_true")
    ap.add_argument("--include", nargs="*", default=[], help="finished run directories to add (not run)")
    a = ap.parse_args()
    root = Path(a.out)
    rows = []
    for order in [int(o) for o in a.orders.split(",")]:
        for dx in [float(d) for d in a.dx.split(",")]:
            d = root / f"order{order}_dx{dx:g}"
            if not (a.reuse and (d / "summary.json").is_file()):
                subprocess.run([str(ROOT / "build/bin/sph-ale"), "run", str(ROOT / "examples/wedge_entry/wedge.toml"),
                                "--out", str(d), "--set", f"numerics.dx={dx}", "--set", f"numerics.order={order}",
                                "--set", "output.vtk=false", "--set", "output.progress=false"], check=True)
            rows.append(report(d))
    for d in a.include:
        rows.append(report(Path(d), included=True))
    for order in sorted({r["order"] for r in rows}):
        rs = sorted((r for r in rows if r["order"] == order), key=lambda r: -r["dx"])
        for p, q in zip(rs, rs[1:]):
            rate = math.log(p["L2_force"] / q["L2_force"]) / math.log(p["dx"] / q["dx"])
            print(f"order {order}: convergence rate of the L2 force error {p['dx']:g} -> {q['dx']:g} m: {rate:.2f}")
    root.mkdir(parents=True, exist_ok=True)
    with open(root / "wedge_accuracy_cost.csv", "w", newline="") as f:
        fields = list(dict.fromkeys(k for r in rows for k in r))  # every key, first-seen order
        w = csv.DictWriter(f, fieldnames=fields, restval=False)
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(7, 5))
    for order, mk in ((1, "s--"), (2, "o-")):
        rs = sorted((r for r in rows if r["order"] == order), key=lambda r: r["wall_s"])
        if rs:
            ax.loglog([r["wall_s"] for r in rs], [r["L2_force"] for r in rs], mk, label=f"order {order}")
            for r in rs:
                ax.annotate(f"dx {r['dx']:g}" + (" (included run)" if r.get("included") else ""),
                            (r["wall_s"], r["L2_force"]), fontsize=8, xytext=(4, 4), textcoords="offset points")
    rs = sorted((r for r in rows if r["order"] == 2), key=lambda r: r["wall_s"])
    if rs:  # the same runs against Zhao's own 2-D computation (no 3-D end effects)
        ax.loglog([r["wall_s"] for r in rs], [r["L2_force_2d_computation"] for r in rs], "^:", color="0.5",
                  label="order 2 against Zhao's 2-D computation")
    ax.axhline(0.10, color="k", ls=":", label="target L2 = 0.10")
    ax.set_xlabel("wall time (s), this machine")
    ax.set_ylabel("L2 error of the vertical force vs Zhao et al. (1997)")
    ax.set_title("wedge entry: accuracy against cost")
    ax.legend()
    fig.tight_layout()
    fig.savefig(root / "wedge_accuracy_cost.png", dpi=110)


if __name__ == "__main__":
    main()
