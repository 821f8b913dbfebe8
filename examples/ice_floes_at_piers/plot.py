"""Plots runs of examples/ice_floes_at_piers side by side (one column per run): the floes'
tracks in plan view with the piers, the floes upstream of the piers and passed against time,
and the loads on the piers (the fluid's, and the floes' contact) against time. Writes
OUT.png and OUT.csv (one row of headline numbers per run).

    .venv/bin/python examples/ice_floes_at_piers/plot.py RUN_DIR [RUN_DIR ...] [--out docs/ice_floes_at_piers]
"""
from __future__ import annotations

import argparse
import csv
import json
import sys
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Rectangle  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python"))

from sph_post import piers  # noqa: E402
from sph_post.liggghts import read_dump_frames  # noqa: E402


def tracks(out: Path) -> dict[int, list]:
    _, frames = read_dump_frames(out / "floes.dump")
    by_id: dict[int, list] = {}
    for f in frames:
        for i, x, y in zip(f["id"].astype(int), f["x"], f["y"]):
            by_id.setdefault(i, []).append((x, y))
    return by_id


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("runs", nargs="+", type=Path, help="run directories written by run.py")
    p.add_argument("--out", type=Path, default=Path("out/ice_floes_at_piers"),
                   help="output path without suffix (.png and .csv are written)")
    a = p.parse_args(argv)
    results = [piers.analyse(r) for r in a.runs]
    fig, axes = plt.subplots(3, len(results), figsize=(5.5 * len(results), 11), squeeze=False)
    rows = []
    for k, (run, r) in enumerate(zip(a.runs, results)):
        prm = r["params"]
        d, g = prm["floe_diameter"], prm["gap"]
        title = (f"d = {d} m, gap {g} m (d/g = {d / g:.2f}), {r['floes']} floes: {r['outcome']}")
        ax = axes[0, k]
        for lo, hi in prm["pier_boxes"]:
            ax.add_patch(Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1], color="k"))
        for path in tracks(run).values():
            xy = list(zip(*path))
            ax.plot(xy[0], xy[1], lw=0.6, color="tab:blue")
            ax.add_patch(plt.Circle(path[-1], 0.5 * d, fill=False, color="tab:blue", lw=0.8))
        ax.axvline(prm["sink_x"], color="grey", ls=":", lw=1)
        ax.set_xlim(0, prm["length"])
        ax.set_ylim(0, prm["width"])
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(title, fontsize=9)
        ax = axes[1, k]
        ax.plot(r["t_dump"], r["upstream"], label="floes not past the piers (centre < downstream faces + d/2)")
        ax.plot(r["loads"]["t"], r["loads"]["passed"], label="floes passed (sink)")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("floes")
        ax.legend(fontsize=8)
        ax = axes[2, k]
        ax.plot(r["t_fluid"], r["pier_fluid"][:, :, 0].sum(axis=1), label="fluid on the piers, x (frame means)")
        ax.plot(r["loads"]["t"], r["ice_load_x"], label="floes' contact on the piers (ice load), x", lw=0.8)
        ax.axhline(prm["piers"] * r["pier_drag_estimate"], color="grey", ls="--", lw=1,
                   label="n 0.5 rho Cd b H U^2, Cd = 2")
        # the first half second holds the start's water hammer (rho0 c0 U on the upstream faces)
        late = r["t_fluid"] >= 0.5
        top = max(float(np.max(r["pier_fluid"][late, :, 0].sum(axis=1), initial=0.0)),
                  float(np.max(r["ice_load_x"], initial=0.0)), prm["piers"] * r["pier_drag_estimate"])
        ax.set_ylim(min(0.0, float(np.min(r["ice_load_x"], initial=0.0))), 1.3 * top)
        ax.set_xlabel("t (s)")
        ax.set_ylabel("force (N)")
        ax.set_title("from 0.5 s (the start's water hammer is off the scale)", fontsize=8)
        ax.legend(fontsize=8)
        h = piers.headline(r)
        h["run"] = str(run)
        rows.append(h)
    fig.tight_layout()
    a.out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(a.out.with_suffix(".png"), dpi=110)
    keys = ["run", "floe_gap_ratio", "floes", "passed", "final_upstream", "outcome", "t_end",
            "fluid_fx_mean", "ice_fx_mean", "ice_fx_max", "pier_drag_estimate",
            "level_up_mean", "level_down_mean"]
    with open(a.out.with_suffix(".csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for h in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in h.items()})
    for h in rows:
        print(json.dumps(h))
    print(f"wrote {a.out.with_suffix('.png')} and .csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
