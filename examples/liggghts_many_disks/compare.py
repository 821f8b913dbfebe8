#!/usr/bin/env python3
"""The many-disks case (in.many_disks: 264 disks rain into a 2D tank, heavy ones sink,
light ones float) run by liggghts-sph on 1 rank and under mpirun on N ranks (the
processor grid N x 1: the cut at x = 0.5 m, where heavy and light disks meet).

  compare.py [--ranks 2] [--tend 0.4] [--dx 0.01] [--out out/liggghts_many_disks]

Writes OUT/compare.png (left: the disks at the end, coloured by density, the cut dashed;
right: the largest distance between the same disk in the two runs against time) and
OUT/compare.json, and prints the deviation and both wall times. Threads: 1 per rank for
the N-rank run, N for the 1-rank run (the same cores).
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sph_post import liggghts  # noqa: E402


def run(exe, out, ranks, tend, dx, threads):
    variables = {"tend": tend, "dx": dx, "threads": threads, "scene": HERE / "water.toml", "px": ranks, "py": 1}
    _, _, wall = liggghts.run_liggghts(exe, HERE / "in.many_disks", out, variables,
                                       ranks=ranks if ranks > 1 else None,
                                       expect=("disks.dump", "summary.json"), screen="screen.txt")
    steps, dump = liggghts.read_dump(Path(out) / "disks.dump")
    order = np.lexsort((np.round(dump["x"][0], 9), np.round(dump["y"][0], 9)))  # ids differ with ranks
    return steps, {k: v[:, order] for k, v in dump.items()}, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--tend", type=float, default=0.4)
    ap.add_argument("--dx", type=float, default=0.01)
    ap.add_argument("--exe", default=str(ROOT / "build" / "bin" / "liggghts-sph"))
    ap.add_argument("--out", default=str(ROOT / "out" / "liggghts_many_disks"))
    args = ap.parse_args()
    out = Path(args.out)
    steps, one, wall1 = run(args.exe, out / "np1", 1, args.tend, args.dx, args.ranks)
    _, many, walln = run(args.exe, out / f"np{args.ranks}", args.ranks, args.tend, args.dx, 1)
    dt = 2.5e-5  # in.many_disks' DEM step
    t = steps * dt
    dev = np.hypot(one["x"] - many["x"], one["y"] - many["y"]).max(axis=1)
    result = {"ranks": args.ranks, "tend_s": args.tend, "dx_m": args.dx, "disks": int(one["x"].shape[1]),
              "max_deviation_m": float(dev.max()), "wall_s_1_rank": wall1, f"wall_s_{args.ranks}_ranks": walln,
              "speed_up": wall1 / walln}
    (out / "compare.json").write_text(json.dumps(result, indent=2) + "\n")
    print(json.dumps(result, indent=2))

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
    heavy = one["x"][0] < 0.5 - 1e-9
    r = 0.0125
    for sel, colour, label in ((heavy, "tab:red", "2000 kg/m^3"), (~heavy, "tab:blue", "600 kg/m^3")):
        for x, y in zip(one["x"][-1][sel], one["y"][-1][sel]):
            ax.add_patch(plt.Circle((x, y), r, color=colour, alpha=0.8))
        ax.plot([], [], "o", color=colour, label=label)
    ax.axvline(0.5, ls="--", color="k", lw=0.8, label="rank cut")
    ax.axhline(0.4, color="tab:cyan", lw=0.8, label="still water")
    ax.set(xlim=(0, 1), ylim=(0, 1), aspect="equal", xlabel="x [m]", ylabel="y [m]",
           title=f"disks at t = {t[-1]:.2f} s (1 rank)")
    ax.legend(loc="upper right", fontsize=8)
    bx.semilogy(t, np.maximum(dev, 1e-17), "k.-")
    bx.set(xlabel="t [s]", ylabel="max |x_1 - x_N| [m]",
           title=f"{args.ranks} ranks vs 1: wall {walln:.0f} s vs {wall1:.0f} s")
    bx.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "compare.png", dpi=120)
    print(f"wrote {out / 'compare.png'}")


if __name__ == "__main__":
    main()
