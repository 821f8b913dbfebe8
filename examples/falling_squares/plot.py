#!/usr/bin/env python3
"""Falling squares (paper 5.4) against the Archimedes equilibria.

usage: plot.py OUT_500 OUT_1000 OUT_2000   (outputs of falling_square.toml with
                                            --set body.0.density=500 / 1000 / 2000)
Writes squares.png into the first directory (centre height, tilt and, for 2000, the
contact force against (rho_s - rho_w) g V) and prints the measured equilibria as JSON.
"""
import json
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
from sph_post import squares  # noqa: E402
from sph_post.bodies import read_body_csv  # noqa: E402


def main(dirs):
    fig, (ay, aa, af) = plt.subplots(3, 1, figsize=(8, 10), sharex=True)
    for d in dirs:
        r = squares.equilibrium(d)
        b = read_body_csv(d, "square")
        label = f"rho_s = {r['density']:g}"
        ay.plot(b["t"], b["y"], label=label)
        aa.plot(b["t"], np.abs(squares.tilt_deg(b["angle_deg"])), label=label)
        if r["density"] > 1000:
            t, f = squares.smoothed_contact_force(b)
            af.plot(t, f, label=label + " contact force")
            af.axhline(r["expected_contact_force_N_per_m"], color="k", ls="--",
                       label="(rho_s - rho_w) g V")
        print(json.dumps(r))
    aa.axhline(45, color="k", ls=":", label="45 deg (stable for rho_s = 500)")
    ay.set_ylabel("centre height (m)")
    aa.set_ylabel("tilt from flat (deg)")
    af.set_ylabel("contact force (N/m)")
    af.set_xlabel("t (s)")
    for a in (ay, aa, af):
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(Path(dirs[0]) / "squares.png", dpi=110)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
