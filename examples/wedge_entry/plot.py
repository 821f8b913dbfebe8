#!/usr/bin/env python3
"""Wedge entry against Zhao et al. (1997): vertical force per metre and velocity.

usage: plot.py OUT_DIR [OUT_DIR ...]   (outputs of `sph-ale run examples/wedge_entry/wedge.toml`
                                        at one or more resolutions)
Writes wedge.png into the first OUT_DIR and prints, per run, dx, the L2 errors of force
and velocity (paper eq. 13), the force's L2 error against Zhao's own 2-D computation, the
peak force and its time, and the cost, as JSON lines.
The force curve is smoothed over 0.5 ms (acoustic ringing of the weakly compressible
fluid) before it is compared; the raw curve is drawn faintly.
"""
import json
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
from sph_post import wedge  # noqa: E402
from sph_post.bodies import read_body_csv, running_mean  # noqa: E402
from sph_post.outputs import read_summary  # noqa: E402


def smoothed(t, f, width=5e-4):
    return running_mean(t, f, width)


def analyse(out_dir):
    b = read_body_csv(out_dir, "wedge")
    s = read_summary(out_dir)
    t, fy, vy = b["t"], smoothed(b["t"], b["fluid_fy"]), -np.asarray(b["vy"])
    r = wedge.errors(t, fy, vy)
    r.update(dx=s["dx"], order=s["order"], particles=s["particles"], steps=s["steps"],
             wall_s=s["wall_s"], particle_steps_per_s=s["particle_steps_per_s"])
    return t, np.asarray(b["fluid_fy"]), fy, vy, r


def main(dirs):
    fig, (af, av) = plt.subplots(2, 1, figsize=(8, 8), sharex=True)
    tf, ff = wedge.zhao_force()
    tv, vv = wedge.zhao_velocity()
    tt = np.linspace(0, 0.0149, 50)
    af.plot(tf, ff, "ko", label="Zhao et al. (1997), measured (by eye, +-1250 N/m)")
    tb, fb = wedge.zhao_bem_force()
    af.plot(tb, fb, "s--", color="0.5", mfc="none", label="Zhao et al. (1997), their 2-D computation with separation")
    af.plot(tt, wedge.von_karman_force(tt), "k:", label="von Karman, constant V")
    af.plot(tt, wedge.wagner_force(tt), "k--", label="Wagner, constant V")
    av.plot(tv, vv, "ko", label="Zhao et al. (1997)")
    for d in dirs:
        t, raw, fy, vy, r = analyse(d)
        line, = af.plot(t, fy, label=f"SPH-ALE dx = {r['dx']:g} m (L2 = {r['L2_force']:.3f})")
        af.plot(t, raw, color=line.get_color(), alpha=0.2, lw=0.8)
        av.plot(t, vy, color=line.get_color(), label=f"dx = {r['dx']:g} m (L2 = {r['L2_velocity']:.4f})")
        print(json.dumps(r))
    af.set_ylabel("vertical force per metre (N/m)")
    af.set_ylim(0, 50000)
    af.legend(fontsize=8)
    av.set_xlabel("t (s)")
    av.set_ylabel("downward velocity (m/s)")
    av.legend(fontsize=8)
    af.set_title("30 deg wedge, free drop at 6.15 m/s, 241 kg/m")
    fig.tight_layout()
    fig.savefig(Path(dirs[0]) / "wedge.png", dpi=120)


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1:])
