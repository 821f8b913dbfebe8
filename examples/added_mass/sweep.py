#!/usr/bin/env python3
"""Added-mass stability sweep: the light circle of light_circle.toml at several density
ratios and resolutions, with and without the added-mass stabilisation.

usage: sweep.py [OUT_ROOT]   (default out/added_mass)
Prints one row per run: density ratio, dx, stabilisation coefficient, outcome
(blow-up / oscillating / stable), the largest step-to-step jump of the lateral velocity
(a symptom of the instability: a circle rising in the middle of the tank has none) and
the rise velocity at t = 0.1 s; writes OUT_ROOT/sweep.csv and sweep.png.
"""
import csv
import subprocess
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))
from sph_post.bodies import read_body_csv  # noqa: E402

SCENE = ROOT / "examples/added_mass/light_circle.toml"
EXE = ROOT / "build/bin/sph-ale"
OSCILLATION = 0.05  # m/s jump of the lateral velocity between output rows


def run(out, density, dx, ca):
    sets = [f"body.0.density={density}", f"numerics.dx={dx}", f"body.0.added_mass_coefficient={ca}",
            "output.progress=false"]
    cmd = [str(EXE), "run", str(SCENE), "--out", str(out)] + sum((["--set", s] for s in sets), [])
    p = subprocess.run(cmd, capture_output=True, text=True)
    row = {"density_ratio": density / 1000.0, "dx": dx, "added_mass_coefficient": ca, "exit": p.returncode}
    try:
        b = read_body_csv(out, "circle")
        row["max_lateral_jump"] = float(np.abs(np.diff(b["vx"])).max()) if len(b["t"]) > 1 else float("nan")
        row["rise_velocity_0.1s"] = float(np.interp(0.1, b["t"], b["vy"])) if b["t"][-1] >= 0.1 else float("nan")
        row["t_reached"] = float(b["t"][-1])
    except Exception:  # no rows: blew up at once
        row.update(max_lateral_jump=float("nan"), **{"rise_velocity_0.1s": float("nan")}, t_reached=0.0)
    row["outcome"] = ("blow-up" if p.returncode == 3 else
                      "oscillating" if row["max_lateral_jump"] > OSCILLATION else "stable")
    return row


def main(root):
    root = Path(root)
    rows = []
    for dx in (0.02, 0.01):
        for density in (10, 20, 50, 100, 200):
            for ca in (0.0, 1.0):
                if ca > 0 and density > 50:
                    continue
                r = run(root / f"rho{density}_dx{dx}_ca{ca}", density, dx, ca)
                rows.append(r)
                print(", ".join(f"{k} = {v:.4g}" if isinstance(v, float) else f"{k} = {v}" for k, v in r.items()),
                      flush=True)
    with open(root / "sweep.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    marker = {"stable": "o", "oscillating": "^", "blow-up": "x"}
    for r in rows:
        ax.scatter(r["density_ratio"], r["dx"] * (1.08 if r["added_mass_coefficient"] > 0 else 1.0),
                   marker=marker[r["outcome"]], color="tab:green" if r["added_mass_coefficient"] > 0 else "k", s=60)
    ax.set_xscale("log")
    ax.set_xlabel("density ratio rho_s / rho_w")
    ax.set_ylabel("dx (m)")
    ax.set_title("light circle: o stable, ^ oscillating, x blow-up; green = added-mass stabilisation")
    fig.tight_layout()
    fig.savefig(root / "sweep.png", dpi=110)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "out/added_mass")
