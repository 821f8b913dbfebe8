#!/usr/bin/env python3
"""Plot a run of the open channel (examples/open_channel/channel.toml) against the uniform
state it must keep: depth H, velocity U, bed pressure rho0 g H, mass flux rho0 U H.

    plot.py OUT_DIR [--H 0.4] [--U 0.5] [--window 8 12]

Writes OUT_DIR/channel.png (mid-channel depth and velocity against time, the mass rates
through the inflow and the outflow, the time-mean depth and velocity along the channel) and
OUT_DIR/channel.json (the errors of sph_post.open_channel.analyse_channel), and prints them.
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "python"))

from sph_post import outputs  # noqa: E402
from sph_post import plotting  # noqa: E402,F401  (selects the Agg backend)
from sph_post.open_channel import analyse_channel  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402


def along_channel(out_dir: Path, dx: float, window, bins):
    """Time-mean surface height and u_x in bins along x over the window's frames."""
    depth, vel, n = np.zeros(len(bins) - 1), np.zeros(len(bins) - 1), 0
    for t, path in outputs.read_pvd(out_dir / "fluid.pvd"):
        if not (window[0] - 1e-9 <= t <= window[1] + 1e-9):
            continue
        v = outputs.read_vtk(path)
        x, y, u = v["points"][:, 0], v["points"][:, 1], v["point_data"]["velocity"][:, 0]
        k = np.digitize(x, bins) - 1
        for b in range(len(bins) - 1):
            m = k == b
            depth[b] += y[m].max() + 0.5 * dx if m.any() else np.nan
            vel[b] += u[m].mean() if m.any() else np.nan
        n += 1
    return depth / max(n, 1), vel / max(n, 1)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("out_dir", type=Path)
    ap.add_argument("--H", type=float, default=0.4, help="inflow depth and outflow level [m]")
    ap.add_argument("--U", type=float, default=0.5, help="inflow speed [m/s]")
    ap.add_argument("--window", type=float, nargs=2, default=[8.0, 12.0],
                    help="time window of the means [s] (default 8 12: after the start-up, "
                         "one period of the channel's slowest standing wave, 4 L / sqrt(g H))")
    a = ap.parse_args(argv)
    r = analyse_channel(a.out_dir, a.H, a.U, window=tuple(a.window))
    fr = r["frames"]
    ob = outputs.read_csv(a.out_dir / "open_boundaries.csv")
    q = 1000.0 * a.U * a.H

    fig, ax = plt.subplots(2, 2, figsize=(11, 7))
    ax[0, 0].plot(fr["t"], fr["depth"] / a.H, label="depth at x = 0.9-1.1 m / H")
    ax[0, 0].plot(fr["t"], fr["velocity"] / a.U, label="mean u_x at x = 0.5-1.5 m / U")
    ax[0, 0].axhline(1.0, color="k", lw=0.8)
    ax[0, 0].axvspan(*a.window, color="0.9")
    ax[0, 0].set(xlabel="t (s)", ylabel="relative to the uniform state", ylim=(0.9, 1.1))
    ax[0, 0].legend(fontsize=8)
    t = np.asarray(ob["t"])
    for name, style in (("inlet", "-"), ("outlet", "--")):
        m = np.asarray(ob[f"{name}_mass"])
        rate = np.gradient(m, t)
        ax[0, 1].plot(t, np.convolve(rate, np.ones(5) / 5, mode="same") / q, style,
                      label=f"{name} (5-frame running mean)")
    ax[0, 1].axhline(1.0, color="k", lw=0.8)
    ax[0, 1].set(xlabel="t (s)", ylabel="mass rate / (rho0 U H)", ylim=(0.8, 1.2))
    ax[0, 1].legend(fontsize=8)
    bins = np.linspace(0.0, 2.0, 21)
    mid = 0.5 * (bins[1:] + bins[:-1])
    depth, vel = along_channel(a.out_dir, r["dx"], a.window, bins)
    ax[1, 0].plot(mid, depth / a.H, "o-")
    ax[1, 0].axhline(1.0, color="k", lw=0.8)
    ax[1, 0].set(xlabel="x (m)", ylabel=f"mean depth / H over {a.window[0]:g}-{a.window[1]:g} s",
                 ylim=(0.95, 1.05))
    ax[1, 1].plot(mid, vel / a.U, "o-")
    ax[1, 1].axhline(1.0, color="k", lw=0.8)
    ax[1, 1].set(xlabel="x (m)", ylabel="mean u_x / U", ylim=(0.9, 1.1))
    fig.suptitle(f"open channel, dx = {r['dx']:g} m: depth {100 * r['depth_mean_rel']:+.2f} %, "
                 f"velocity {100 * r['velocity_mean_rel']:+.2f} %, bed pressure "
                 f"{100 * r['bed_pressure_rel']:+.2f} %, inflow {100 * r['rate_in_rel']:+.2f} %, "
                 f"outflow {100 * r['rate_out_rel']:+.2f} % (means over the shaded window)",
                 fontsize=9)
    fig.tight_layout()
    png = a.out_dir / "channel.png"
    fig.savefig(png, dpi=110)
    plt.close(fig)
    report = {k: v for k, v in r.items() if k != "frames"}
    report["png"] = str(png)
    (a.out_dir / "channel.json").write_text(json.dumps(report, indent=2) + "\n")
    print(json.dumps(report, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
