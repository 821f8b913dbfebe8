#!/usr/bin/env python3
"""Granular column collapse (paper case 5.2): time sequence, bed load and energy.

usage: plot.py RUN_DIR [--figure PNG] [--times T1,T2,...]

RUN_DIR is the output directory of in.collapse (``-var out RUN_DIR``). Writes the figure
(default RUN_DIR/granular_collapse.png): snapshots of the disks at the given times after
the release (the last one is the final state, with the disks outside the pile in blue and
the scaling-law band of the run-out shaded), the vertical load on the bed over the weight
against time, and the kinetic energy against time with the rest threshold. Prints the
measured numbers (sph_post.collapse.summary) as JSON.
"""
import argparse
import json
import sys
from pathlib import Path

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.collections import EllipseCollection  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "python"))
from sph_post import collapse  # noqa: E402


def draw_disks(ax, snap, colours):
    d = 2.0 * snap["radius"]
    ax.add_collection(EllipseCollection(d, d, np.zeros_like(d), units="xy",
                                        offsets=np.c_[snap["x"], snap["y"]],
                                        offset_transform=ax.transData, facecolors=colours,
                                        edgecolors="k", linewidths=0.15))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--figure", default=None)
    ap.add_argument("--times", default="0,0.5,1,1.5,2.5,4")
    args = ap.parse_args()
    run = Path(args.run_dir)
    s = collapse.summary(run)
    st = s["setup"]
    dt = float(st["dt"])
    files = collapse.dump_files(run)
    steps = np.array([collapse.read_dump(f)["step"] for f in files])
    times = steps * dt
    want = [float(v) for v in args.times.split(",")]
    pick = sorted({int(np.argmin(np.abs(times - w))) for w in want})
    if pick[-1] != len(files) - 1:
        pick.append(len(files) - 1)

    xside = float(st.get("xside", 10.0))
    r0 = float(st["r0"])
    lo, hi = s["band_runout"]
    nrow = len(pick) + 2
    fig = plt.figure(figsize=(11, 1.25 * len(pick) + 5.5))
    gs = fig.add_gridspec(nrow, 1, height_ratios=[1] * len(pick) + [2.2, 2.2], hspace=0.75)
    for k, i in enumerate(pick):
        ax = fig.add_subplot(gs[k])
        snap = collapse.read_dump(files[i])
        last = i == len(files) - 1
        if last:
            pm = collapse.pile_mask(snap)
            colours = np.where(pm, "tab:orange", "tab:blue")
            for sgn in (-1, 1):
                ax.axvspan(sgn * r0 * (1 + lo), sgn * r0 * (1 + hi), color="0.85", zorder=0)
                ax.axvline(sgn * collapse.PAPER["r_inf"], color="tab:green", ls="--", lw=0.8)
            ax.axhline(collapse.PAPER["h_inf"], color="tab:green", ls=":", lw=0.8)
            dep = s["deposit"]
            title = (f"t = {times[i]:.2f} s (final): r_inf = {dep['r_inf']:.2f} m, h_inf = "
                     f"{dep['h_inf']:.2f} m; grey: quasi-2D laws {r0 * (1 + lo):.2f}-"
                     f"{r0 * (1 + hi):.2f} m; green: paper 4.3 m / 0.93 m; blue: not in the pile")
        else:
            colours = "tab:orange"
            title = f"t = {times[i]:.2f} s"
        draw_disks(ax, snap, colours)
        ax.set_xlim(-xside, xside)
        ax.set_ylim(0, float(st["h0"]) + 0.1)
        ax.set_aspect("equal")
        ax.set_title(title, fontsize=8, loc="left")
        ax.tick_params(labelsize=7)
        if k < len(pick) - 1:
            ax.set_xticklabels([])
    ax.set_xlabel("x (m)", fontsize=8)

    ser = collapse.read_series(run)
    af = fig.add_subplot(gs[-2])
    af.plot(ser["t"], ser["fy_bed"] / ser["weight"], lw=0.8, label="vertical load on the bed / weight")
    af.axhline(1.0, color="k", lw=0.6)
    af.axhspan(0.99, 1.01, color="0.85", label="+-1 %")
    p = s["plate"]
    af.set_ylabel("F_y / (sum m g)")
    af.set_title(f"bed load over the last second: mean/weight - 1 = {p['rel_err']:.1e}, "
                 f"largest deviation {p['rel_dev']:.1e}", fontsize=8, loc="left")
    af.legend(fontsize=7, loc="upper left")
    af.set_ylim(0.5, 1.5)
    # zoom on the end: the +-1 % band
    t_zoom = max(0.0, float(ser["t"][-1]) - 0.5 * float(ser["t"][-1]))
    z = ser["t"] >= t_zoom
    ins = af.inset_axes([0.55, 0.52, 0.43, 0.44])
    ins.plot(ser["t"][z], ser["fy_bed"][z] / ser["weight"][z], lw=0.8)
    ins.axhspan(0.99, 1.01, color="0.85")
    ins.axhline(1.0, color="k", lw=0.6)
    ins.set_ylim(0.985, 1.015)
    ins.tick_params(labelsize=6)
    ins.set_title("zoom: +-1 % band", fontsize=6)

    ae = fig.add_subplot(gs[-1], sharex=af)
    ae.semilogy(ser["t"], ser["ke"] + ser["kerot"], lw=0.8, label="kinetic energy (all disks)")
    ae.axhline(s["ke_threshold"], color="k", ls="--", lw=0.8,
               label="rest: 0.5 M (1 mm/s)^2")
    if np.isfinite(s["time_to_rest"]):
        ae.axvline(s["time_to_rest"], color="tab:red", lw=0.6,
                   label=f"at rest from t = {s['time_to_rest']:.2f} s")
    ae.set_xlabel("t after the release (s)")
    ae.set_ylabel("E_kin (J/m)")
    ae.legend(fontsize=7, loc="upper right")

    out = Path(args.figure) if args.figure else run / "granular_collapse.png"
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110, bbox_inches="tight")
    s.pop("laws")
    print(json.dumps(s, indent=1, default=str))
    print(f"figure: {out}", file=sys.stderr)


if __name__ == "__main__":
    main()
