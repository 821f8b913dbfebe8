#!/usr/bin/env python3
"""Bouncing sphere without fluid: soft sphere (LIGGGHTS 3.8, model hooke, e = 0.8, step
t_c/50, two stiffnesses) against the project's hard-sphere impulse model and the analytic
rebound heights e^(2n) h0.

    python3 examples/bouncing_sphere_soft/compare.py --run [--out DIR] [--liggghts EXE]
    python3 examples/bouncing_sphere_soft/compare.py [--out DIR]      # read earlier runs

Runs (each in its own folder under DIR, default out/bouncing_sphere_soft):
  hard_dx0.005  examples/bouncing_sphere/bouncing_sphere.toml as shipped (plane of 7657
                surface elements), one thread
  hard_dx0.05   the same scene with numerics.dx = 0.05 (84 surface elements), one thread
  soft_tc1e-3   in.bounce with contact time 1e-3 s (dt 2e-5 s)
  soft_tc1e-4   in.bounce with contact time 1e-4 s (dt 2e-6 s)
Rebound heights n = 1..10 from the apexes of each flight (bottom + vz^2/2g at the sign
change of vz), against e^(2n) h0 and against the continuous spring-dashpot with gravity
during contact (sph_post.soft_bounce.spring_dashpot_heights). Wall times: the process
(start-up included) and the time-stepping loop the solver reports (sph-ale summary.json
wall_s; LIGGGHTS "Loop time"), each the least of --repeat runs (DIR/<case>/timing.json). Writes the PNG
(default docs/bounce_soft_vs_hard.png) and DIR/compare.json.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import shutil
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
REPO = HERE.parents[1]
sys.path.insert(0, str(REPO / "python"))

import numpy as np  # noqa: E402

from sph_post import runner  # noqa: E402
from sph_post import soft_bounce as sb  # noqa: E402
from sph_post.bodies import read_body_csv  # noqa: E402

H0, E, G, R = 0.5, 0.8, 9.81, 0.05
N_REBOUNDS = 10
T_END = 2.6  # as examples/bouncing_sphere/bouncing_sphere.toml
STEPS_PER_TC = 50
SCENE = REPO / "examples" / "bouncing_sphere" / "bouncing_sphere.toml"

HARD = {"hard_dx0.005": 0.005, "hard_dx0.05": 0.05}
SOFT = {"soft_tc1e-3": 1e-3, "soft_tc1e-4": 1e-4}


def default_liggghts() -> str:
    exe = REPO / "build" / "bin" / "liggghts-sph"
    if exe.is_file() and os.access(exe, os.X_OK):
        return str(exe)
    return os.environ.get("LIGGGHTS_EXE") or shutil.which("liggghts") or "liggghts"


def _record(d: Path, process: list, loop: list) -> None:
    (d / "timing.json").write_text(json.dumps({"process_s": min(process), "loop_s": min(loop),
                                               "repeats": len(process)}))


def run_all(out: Path, liggghts: str, sph_ale: Path, repeat: int) -> None:
    for name, dx in HARD.items():
        d = out / name
        process, loop = [], []
        for _ in range(repeat):
            t0 = time.perf_counter()
            _, s = runner.run_scene(SCENE, d, exe=sph_ale,
                                    sets=["output.vtk=false", "output.progress=false",
                                          f"numerics.dx={dx}", "numerics.threads=1",
                                          f"numerics.t_end={T_END}"])
            process.append(time.perf_counter() - t0)
            loop.append(s["wall_s"])
        _record(d, process, loop)
        print(f"ran {name}: {min(process):.3f} s", flush=True)
    for name, tc in SOFT.items():
        d = out / name
        process, loop = [], []
        for _ in range(repeat):
            process.append(sb.run_liggghts(liggghts, d, {"tc": tc, "steps_per_tc": STEPS_PER_TC,
                                                         "tend": T_END}))
            loop.append(sb.read_liggghts_log(d / "log.liggghts")["loop_s"])
        _record(d, process, loop)
        print(f"ran {name} with {liggghts}: {min(process):.3f} s", flush=True)


def _timing(d: Path, loop_s: float) -> tuple[float, float | None]:
    """(loop_s, process_s): the least of the --run repeats when timing.json is there, else
    the solver's timer of the run on disk and no process time."""
    p = d / "timing.json"
    if p.exists():
        t = json.loads(p.read_text())
        return t["loop_s"], t["process_s"]
    return loop_s, None


def analyse(out: Path) -> dict:
    ref = sb.analytic_heights(H0, E, N_REBOUNDS)
    res = {"h0_m": H0, "e": E, "g": G, "analytic_heights_m": ref.tolist(), "runs": {}}
    for name, dx in HARD.items():
        d = out / name
        b = read_body_csv(d, "sphere")
        h = sb.apex_heights(b["t"], b["z"] - R, b["vz"], G)[:N_REBOUNDS]
        s = json.loads((d / "summary.json").read_text())
        res["runs"][name] = {
            "model": "hard", "dx_m": dx, "surface_elements": s.get("surface_elements"),
            "steps": s["steps"], "dt_s": s["dt_max_s"],
            **dict(zip(("loop_s", "process_s"), _timing(d, s["wall_s"]))), "heights_m": h.tolist(),
            "rel_error": (h / ref[: len(h)] - 1.0).tolist()}
    for name, tc in SOFT.items():
        d = out / name
        x = sb.read_bounce_csv(d)
        h = sb.apex_heights(x["t"], x["z"] - R, x["vz"], G)[:N_REBOUNDS]
        log = sb.read_liggghts_log(d / "log.liggghts")
        pred = sb.spring_dashpot_heights(H0, E, log["tc_s"], G, N_REBOUNDS)
        hs = np.r_[H0, h]
        ps = np.r_[H0, pred[: len(h)]]
        res["runs"][name] = {
            "model": "soft", "tc_s": log["tc_s"], "dt_s": log["dt_s"], "kn_N_m": log["kn_N_m"],
            "youngs_modulus_Pa": log["Y_Pa"], "steps": log["steps"],
            **dict(zip(("loop_s", "process_s"), _timing(d, log["loop_s"]))), "heights_m": h.tolist(),
            "rel_error": (h / ref[: len(h)] - 1.0).tolist(),
            "predicted_heights_m": pred.tolist(),
            "predicted_rel_error": (pred / ref - 1.0).tolist(),
            # per-impact restitution against the continuous spring-dashpot with gravity
            "restitution_rel_to_predicted": (np.sqrt(hs[1:] / hs[:-1])
                                             / np.sqrt(ps[1:] / ps[:-1]) - 1.0).tolist()}
    return res


LABELS = {"hard_dx0.005": "hard (ours), dx 0.005", "hard_dx0.05": "hard (ours), dx 0.05",
          "soft_tc1e-3": "soft (LIGGGHTS), $t_c$ = 1e-3 s", "soft_tc1e-4": "soft (LIGGGHTS), $t_c$ = 1e-4 s"}
STYLE = {"hard_dx0.005": dict(marker="s", color="tab:blue", mfc="none", ms=9),
         "hard_dx0.05": dict(marker="x", color="tab:cyan", ms=7),
         "soft_tc1e-3": dict(marker="o", color="tab:red", mfc="none", ms=6),
         "soft_tc1e-4": dict(marker="^", color="tab:green", mfc="none", ms=6)}


def plot(res: dict, png: Path) -> None:
    from sph_post import plotting  # noqa: F401  (selects the Agg backend)
    import matplotlib.pyplot as plt

    ref = np.array(res["analytic_heights_m"])
    n = np.arange(1, len(ref) + 1)
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(13, 5.2), gridspec_kw=dict(width_ratios=[1.15, 1]))
    nf = np.linspace(0, len(ref), 200)
    ax.semilogy(nf, H0 * E ** (2 * nf), "k-", lw=1, label="analytic $e^{2n} h_0$")
    for name, r in res["runs"].items():
        h = np.array(r["heights_m"])
        ax.semilogy(n[: len(h)], h, ls="none", label=LABELS[name], **STYLE[name])
    ax.set_xlabel("rebound n")
    ax.set_ylabel("rebound height of the sphere's bottom (m)")
    ax.set_title("Bouncing sphere, e = 0.8, $h_0$ = 0.5 m, no fluid")
    ax.set_xticks(n)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="lower left", fontsize=8)
    ins = ax.inset_axes([0.56, 0.55, 0.41, 0.36])
    for name, r in res["runs"].items():
        err = 100 * np.array(r["rel_error"])
        ins.plot(n[: len(err)], err, lw=0.8, **{**STYLE[name], "ms": STYLE[name]["ms"] * 0.6})
        if "predicted_rel_error" in r:
            ins.plot(n, 100 * np.array(r["predicted_rel_error"]), "-", lw=0.8,
                     color=STYLE[name]["color"], alpha=0.5)
    ins.axhline(0, color="k", lw=0.6)
    ins.set_ylabel("vs analytic (%)", fontsize=7)
    ins.text(0.03, 0.04, "thin lines: continuous spring-dashpot\nwith gravity during contact",
             transform=ins.transAxes, fontsize=6.5, va="bottom")
    ins.tick_params(labelsize=7)
    ins.set_xticks(n[::3])

    names = list(res["runs"])
    x = np.arange(len(names))
    loop = [res["runs"][k]["loop_s"] for k in names]
    proc = [res["runs"][k]["process_s"] for k in names]
    colors = [STYLE[k]["color"] for k in names]
    w = 0.38
    if all(p is not None for p in proc):
        bx.bar(x - w / 2, proc, w, color=colors, alpha=0.45, label="process (start-up included)")
    bx.bar(x + w / 2, loop, w, color=colors, hatch="//", edgecolor="k", lw=0.5,
           label="time-stepping loop (solver's own timer)")
    for i, k in enumerate(names):
        r = res["runs"][k]
        top = max(v for v in (loop[i], proc[i]) if v is not None)
        extra = f"\n{r['surface_elements']} surf. el." if r["model"] == "hard" else ""
        bx.text(x[i], top * 1.15, f"{r['steps']:,} steps\ndt {r['dt_s']:.0e} s{extra}",
                ha="center", va="bottom", fontsize=8)
    bx.set_yscale("log")
    bx.set_ylim(top=max(v for v in proc + loop if v is not None) * 6)
    bx.set_xticks(x)
    bx.set_xticklabels([LABELS[k].replace(", ", "\n") for k in names], fontsize=8)
    bx.set_ylabel("wall time for 2.6 s simulated, one core (s)")
    bx.set_title("Cost: hard step 1e-3 s; soft step $t_c$/50")
    bx.grid(True, axis="y", which="both", alpha=0.3)
    bx.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=130)
    plt.close(fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=REPO / "out" / "bouncing_sphere_soft")
    ap.add_argument("--run", action="store_true", help="run the four cases first")
    ap.add_argument("--liggghts", default=None,
                    help="LIGGGHTS executable (default build/bin/liggghts-sph, else $LIGGGHTS_EXE, else liggghts)")
    ap.add_argument("--sph-ale", type=Path, default=REPO / "build" / "bin" / "sph-ale")
    ap.add_argument("--repeat", type=int, default=3, help="runs per case with --run; the least wall time counts")
    ap.add_argument("--png", type=Path, default=REPO / "docs" / "bounce_soft_vs_hard.png")
    a = ap.parse_args(argv)
    out = a.out.resolve()
    if a.run:
        run_all(out, a.liggghts or default_liggghts(), a.sph_ale, max(1, a.repeat))
    res = analyse(out)
    (out / "compare.json").write_text(json.dumps(res, indent=1))
    plot(res, a.png)

    print(f"{'n':>3} {'analytic':>9} " + " ".join(f"{k:>14}" for k in res["runs"]))
    for i, h in enumerate(res["analytic_heights_m"]):
        row = []
        for r in res["runs"].values():
            row.append(f"{100 * r['rel_error'][i]:+13.4f}%" if i < len(r["rel_error"]) else f"{'-':>14}")
        print(f"{i + 1:>3} {h:9.5f} " + " ".join(row))
    for k, r in res["runs"].items():
        extra = (f", predicted with gravity in contact {100 * r['predicted_rel_error'][-1]:+.3f}% at n=10,"
                 f" per-impact e vs predicted {100 * min(r['restitution_rel_to_predicted']):+.3f}%"
                 f" .. {100 * max(r['restitution_rel_to_predicted']):+.3f}%") if r["model"] == "soft" else ""
        proc = f"{r['process_s']:.3f}" if r["process_s"] is not None else "n/a"
        print(f"{k}: max |error| {max(abs(v) for v in r['rel_error']):.2e} (relative) over n=1..{len(r['rel_error'])},"
              f" steps {r['steps']}, loop {r['loop_s']:.3f} s, process {proc} s{extra}")
    print(f"wrote {a.png} and {out / 'compare.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
