#!/usr/bin/env python3
"""Floating and sinking spheres through fix sph/ale (in.floating): the centre height
against time for the three densities with their Archimedes equilibrium lines, and the
contact force of the sinking sphere on the LIGGGHTS mesh bottom against its submerged
weight (rho_s - rho_w) g V.

  plot.py OUT [OUT2 ...] [--png docs/floating_spheres.png] [--json OUT/results.json]
          [--window 0.5]

Each OUT holds one folder per density, rho<rho>/ (as run.sh writes it), each a run of
in.floating (sphere.csv, fluid.pvd, walls.pvd, summary.json, and run.json with the
variables it was run with). Several OUT (e.g. one per dx) are drawn side by side. The
measures are taken over the last `window` seconds of each run (sph_post.floating.analyse_run)
and printed as a table.
"""
import argparse
import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sph_post import floating  # noqa: E402

COLORS = {500: "tab:orange", 920: "tab:blue", 2000: "tab:red"}


def load(out: Path, window: float):
    runs = {}
    for d in sorted(out.glob("rho*")):
        meta = json.loads((d / "run.json").read_text())
        r = 0.5 * float(meta["d"])
        sph = floating._read_sphere_csv(d)
        res = floating.analyse_run(d, float(meta["rho"]), r, float(meta["H"]), float(meta["L"]),
                                   float(meta["dx"]), sph["t"][-1] - window)
        summary = json.loads((d / "summary.json").read_text())
        res.update({"wall_s": meta.get("wall_s", summary["wall_s"]), "cpu_s": meta.get("cpu_s"),
                    "particles": summary["particles"], "release": meta.get("release", "surface"),
                    "fluid_steps": summary["steps"], "every": int(meta["every"]),
                    "particle_steps_per_s": summary["particle_steps_per_s"]})
        runs[int(float(meta["rho"]))] = (sph, res, meta)
    if not runs:
        raise SystemExit(f"{out}: no rho*/ run folders")
    return runs


def table(all_runs):
    print(f"{'dx':>6s} {'rho':>5s} {'z_mean':>8s} {'level':>7s} {'draft':>7s} {'Archim.':>7s} {'err':>7s} "
          f"{'err(lev.exp)':>12s} {'err(p lev.)':>11s} {'F_fluid/W':>9s} {'contact':>8s} {'sub.W':>7s} {'err':>7s} {'wall s':>7s}")
    for dx, runs in all_runs:
        for rho, (_, res, _) in sorted(runs.items()):
            if "draft" in res:
                dr = res["draft"]
                print(f"{dx:6.4f} {rho:5d} {res['z']['mean']:8.4f} {res['level']:7.4f} {dr['draft']:7.4f} "
                      f"{dr['archimedes']:7.4f} {100 * dr['relative_error']:6.1f}% "
                      f"{100 * res['draft_vs_expected_level']['relative_error']:11.1f}% "
                      f"{100 * res['draft_vs_pressure_level']['relative_error']:10.1f}% "
                      f"{res['fluid_fz'] / res['weight']:9.4f} {'-':>8s} {'-':>7s} {'-':>7s} {res['wall_s']:7.0f}")
            else:
                print(f"{dx:6.4f} {rho:5d} {res['z']['mean']:8.4f} {res['level']:7.4f} {'-':>7s} {'-':>7s} {'-':>7s} "
                      f"{'-':>12s} {'-':>11s} {res['fluid_fz'] / res['weight']:9.4f} {res['contact_fz']:8.2f} "
                      f"{res['submerged_weight']:7.2f} {100 * res['contact_vs_submerged_weight']:6.1f}% "
                      f"{res['wall_s']:7.0f}")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", nargs="+", type=Path)
    ap.add_argument("--png", type=Path, default=ROOT / "docs" / "floating_spheres.png")
    ap.add_argument("--json", type=Path, default=None, help="default: OUT/results.json of the first OUT")
    ap.add_argument("--window", type=float, default=0.5, help="averaging window at the end of each run (s)")
    a = ap.parse_args()

    all_runs = []
    for out in a.out:
        runs = load(out, a.window)
        dx = float(next(iter(runs.values()))[2]["dx"])
        all_runs.append((dx, runs))
    table(all_runs)
    results = [{"dx": dx, "runs": {str(k): v[1] for k, v in runs.items()}} for dx, runs in all_runs]
    jpath = a.json or (a.out[0] / "results.json")
    jpath.write_text(json.dumps(results, indent=2))
    print(f"wrote {jpath}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = len(all_runs)
    fig, ax = plt.subplots(2, n, figsize=(5.2 * n, 8.0), squeeze=False)
    for j, (dx, runs) in enumerate(all_runs):
        a0, a1 = ax[0][j], ax[1][j]
        for rho, (sph, res, meta) in sorted(runs.items()):
            c = COLORS.get(rho, None)
            d = float(meta["d"])
            a0.plot(sph["t"], sph["z"], "-", color=c, lw=1.6, label=f"rho = {rho} kg/m^3")
            a0.axhline(res["z_equilibrium"], color=c, ls="--", lw=1.0)
            if res["density_ratio"] < 1.0:
                # Archimedes with the level expected from volume conservation (dotted)
                z_exp = floating.equilibrium_centre(res["level_expected"], 0.5 * d, res["density_ratio"])
                a0.axhline(z_exp, color=c, ls=":", lw=1.0)
            else:
                a1.plot(sph["t"], sph["contact_fz"], "-", color=c, lw=1.2,
                        label=f"contact force of the bottom (rho = {rho})")
                a1.axhline(res["submerged_weight"], color="k", ls="--", lw=1.2,
                           label=f"submerged weight (rho_s - rho_w) g V = {res['submerged_weight']:.1f} N")
                a1.axhline(res["contact_fz"], color=c, ls=":", lw=1.0,
                           label=f"mean of the last {a.window:g} s: {res['contact_fz']:.1f} N "
                                 f"({100 * res['contact_vs_submerged_weight']:+.0f} %)")
                a1.axhline(res["weight"] - res["fluid_fz"], color="tab:green", ls="-.", lw=1.0,
                           label=f"m g - fluid force (fix): {res['weight'] - res['fluid_fz']:.1f} N")
        any_run = next(iter(runs.values()))[2]
        a0.axhline(float(any_run["H"]), color="0.6", lw=0.8, label="still water level")
        a0.plot([], [], "k--", lw=1.0, label="Archimedes equilibrium (measured level)")
        a0.plot([], [], "k:", lw=1.0, label="Archimedes, level from volume conservation")
        a0.set(xlabel="t (s)", ylabel="centre height z (m)",
               title=f"spheres d = {float(any_run['d']):g} m, dx = {dx:g} m (d/dx = {float(any_run['d']) / dx:.0f})")
        a1.set(xlabel="t (s)", ylabel="vertical contact force (N)")
        heavy = [res for _, res, _ in runs.values() if res["density_ratio"] >= 1.0]
        if heavy:  # the landing peak (up to 50 x the load) is cut off
            a1.set_ylim(0.0, 2.5 * max(h["submerged_weight"] for h in heavy))
        a0.set_ylim(0.0, None)
        for x, loc in ((a0, "lower left"), (a1, "lower right")):
            x.grid(alpha=0.3)
            if x.get_legend_handles_labels()[0]:
                x.legend(fontsize=7, loc=loc)
    fig.tight_layout()
    a.png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.png, dpi=110)
    print(f"wrote {a.png}")


if __name__ == "__main__":
    main()
