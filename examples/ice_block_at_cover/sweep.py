#!/usr/bin/env python3
"""Stability of a floating block at the edge of a cover against the densimetric Froude
number F_D = V / sqrt(g t (1 - s)) (block_at_cover.toml; criteria in
python/sph_post/ice_cover.py).

For each F_D: the upstream velocity V, the cover's draft s t, the flow under it
V H / (H - s t) and the block's floating position follow from s and F_D and are passed to
sph-ale as --set keys. The block is held at the edge (body.release_time) while the flow
spins up around it (--hold, 2 s: the start-up surge runs to the inflow and back several
times), then released; each run ends at t_end or when the block has been drawn under the
cover (its stop box). Writes results.csv, results.json and stability.png (the outcome of
each run on the F_D - t/H plane with the Ashton and Pariset-Hausser curves, and the block's
turn and position against time).

    .venv/bin/python examples/ice_block_at_cover/sweep.py --out out/ice_cover
    .venv/bin/python examples/ice_block_at_cover/sweep.py --depth 0.3 --fd 0.8 1.0 1.2 1.4 --out out/ice_th02
    .venv/bin/python examples/ice_block_at_cover/sweep.py --combine out/ice_block_at_cover out/ice_th02 --out out/ice_all
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(ROOT / "python"))

from sph_post import ice_cover  # noqa: E402
from sph_post.bodies import read_body_csv  # noqa: E402
from sph_post.runner import run_scene  # noqa: E402

G = 9.81
H, T, L = 0.2, 0.06, 0.12          # upstream depth (the scene's; --depth), block thickness and length (m)
X_EDGE, X_OUT = 0.5, 0.9           # the cover's upstream edge, the outflow (m)
GAP = 0.005                        # the block starts at rest this far upstream of the edge (m)


def scene_sets(fd: float, s: float, dx: float, t_end: float, threads: int, hold: float,
               depth: float = H) -> tuple[list[str], dict]:
    v = ice_cover.velocity_for_froude(fd, T, s)
    depth_under = depth - s * T
    if not depth_under > math.hypot(L, T):  # room for the block to turn under the cover
        raise ValueError(f"depth {depth} m leaves {depth_under:.3f} m under the cover, less than the "
                         f"block's diagonal {math.hypot(L, T):.3f} m: it would jam there")
    u_under = v * depth / depth_under
    c0 = max(20.0, math.ceil(10.0 * (1.5 * u_under + math.sqrt(G * depth))))
    x_block = X_EDGE - GAP - 0.5 * L
    y_block = depth - s * T + 0.5 * T
    sets = [
        f"fluid_block.0.max=[{X_EDGE},{depth}]", f"open_boundary.0.max=[0,{depth}]",
        f"open_boundary.1.level={depth}", f"wall.1.max=[0.95,{depth + 0.1}]",
        f"numerics.dx={dx}", f"numerics.t_end={t_end}", f"fluid.c0={c0}",
        f"open_boundary.0.speed={v}",
        f"fluid_block.0.velocity=[{v},0]",
        f"fluid_block.1.max=[{X_OUT},{depth_under}]", f"fluid_block.1.velocity=[{u_under},0]",
        f"wall.1.min=[{X_EDGE},{depth_under}]",
        f"open_boundary.1.max=[{X_OUT},{depth_under}]",
        f"body.0.density={1000.0 * s}", f"body.0.position=[{x_block},{y_block}]",
        f"body.0.release_time={hold}",
        "output.progress=false",
    ]
    if threads > 0:
        sets.append(f"numerics.threads={threads}")
    return sets, {"V_m_s": v, "u_under_m_s": u_under, "c0_m_s": c0}


def run_case(exe: Path, out: Path, fd: float, s: float, dx: float, t_end: float, threads: int,
             hold: float = 2.0, depth: float = H) -> dict:
    sets, derived = scene_sets(fd, s, dx, t_end, threads, hold, depth)
    _, summary = run_scene(HERE / "block_at_cover.toml", out, sets, check=False, exe=exe)
    if summary is None:
        raise RuntimeError(f"F_D {fd}: sph-ale wrote no summary in {out}")
    body = read_body_csv(out, "block")
    row = {"F_D": fd, "s": s, "t_over_H": T / depth, "dx_m": dx, "hold_s": hold, **derived, **ice_cover.classify(body, X_EDGE, L),
           "status": summary["status"], "wall_s": summary["wall_s"], "steps": summary["steps"]}
    return row


def plot(rows: list[dict], path: Path, s: float) -> None:
    """Outcomes on the F_D - t/H plane (every row at its own t/H) and the turn against time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    ref = ice_cover.reference_table()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    th = np.linspace(0.02, 0.7, 100)
    ax.plot(th, [ice_cover.froude_ashton(x) for x in th], "b-", label="Ashton 1974 (under-turning)")
    ax.plot(th, [ice_cover.froude_pariset_hausser(x) for x in th], "k--", label="Pariset & Hausser 1961")
    ax.plot(ref["t_over_H"], ref["FD_Ashton_1974"], "b.", ms=4)
    ax.plot(ref["t_over_H"], ref["FD_Pariset_Hausser_1961"], "k.", ms=4)
    style = {"stays": ("o", "tab:green"), "under-turned": ("^", "tab:orange"), "entrained": ("x", "tab:red")}
    seen = set()
    for r in rows:
        m, c = style[r["outcome"]]
        ax.plot(r.get("t_over_H", T / H), r["F_D"], m, color=c, ms=9, mew=2,
                label=None if r["outcome"] in seen else f"ours: {r['outcome']}")
        seen.add(r["outcome"])
    ax.set_xlabel("t / H")
    ax.set_ylabel("F_D = V / sqrt(g t (1 - s))")
    ax.set_title(f"block at a cover edge, s = {s:g}, L/t = {L / T:g}")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    for r in rows:
        body = read_body_csv(Path(r["out"]), "block")
        bx.plot(body["t"], np.abs(body["angle_deg"]),
                label=f"t/H {r.get('t_over_H', T / H):.2g}, F_D {r['F_D']:g}: {r['outcome']}")
    bx.set_xlabel("t (s)")
    bx.set_ylabel("|turn| (deg)")
    bx.set_title("the block's turn (runs end once it is drawn under)")
    bx.legend(fontsize=8)
    bx.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", type=Path, default=ROOT / "build/bin/sph-ale")
    ap.add_argument("--out", type=Path, default=ROOT / "out/ice_block_at_cover")
    ap.add_argument("--density-ratio", type=float, default=0.5, help="s of the block and the cover (default 0.5)")
    ap.add_argument("--fd", type=float, nargs="+", default=[0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.25, 1.5],
                    help="densimetric Froude numbers to run (default 0.5 0.6 ... 1.0 1.25 1.5)")
    ap.add_argument("--dx", type=float, default=0.01, help="particle spacing, m (default 0.01)")
    ap.add_argument("--depth", type=float, default=H, help=f"upstream depth H, m (default {H}: t/H = {T / H:g})")
    ap.add_argument("--hold", type=float, default=2.0,
                    help="the block is held at the edge while the flow spins up, s (default 2)")
    ap.add_argument("--t-end", type=float, default=6.0, help="simulated time per run, s (default 6)")
    ap.add_argument("--threads", type=int, default=0, help="OpenMP threads per run (0 = default)")
    ap.add_argument("--combine", type=Path, nargs="+", metavar="DIR",
                    help="run nothing: plot the results.json of earlier sweeps together into --out")
    a = ap.parse_args()
    a.out.mkdir(parents=True, exist_ok=True)
    if a.combine:
        rows = [r for d in a.combine for r in json.loads((d / "results.json").read_text())]
        plot(rows, a.out / "stability.png", rows[0]["s"])
        print(f"wrote {a.out / 'stability.png'} ({len(rows)} runs)")
        return 0
    rows = []
    for fd in a.fd:
        out = a.out / f"s{a.density_ratio:g}_tH{T / a.depth:.3g}_fd{fd:g}"
        row = run_case(a.exe, out, fd, a.density_ratio, a.dx, a.t_end, a.threads, a.hold, a.depth)
        row["out"] = str(out)
        rows.append(row)
        print(f"F_D {fd:5.2f}  V {row['V_m_s']:.3f} m/s  {row['outcome']:12s}  max turn {row['max_turn_deg']:6.1f} deg"
              f"  entrained at {row['t_entrained_s']:.2f} s  ({row['status']}, {row['wall_s']:.0f} s wall)", flush=True)
    keys = list(rows[0].keys())
    with open(a.out / "results.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    (a.out / "results.json").write_text(json.dumps(rows, indent=2))
    plot(rows, a.out / "stability.png", a.density_ratio)
    th = T / a.depth
    fa, fp = ice_cover.froude_ashton(th), ice_cover.froude_pariset_hausser(th)
    stays = [r["F_D"] for r in rows if r["outcome"] == "stays"]
    goes = [r["F_D"] for r in rows if r["outcome"] != "stays"]
    print(f"t/H = {th:.3g}: Ashton F_D {fa:.3f}, Pariset-Hausser {fp:.3f}; "
          f"ours: stays up to {max(stays) if stays else float('nan'):g}, "
          f"leaves from {min(goes) if goes else float('nan'):g}")
    print(f"wrote {a.out / 'results.csv'} and {a.out / 'stability.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
