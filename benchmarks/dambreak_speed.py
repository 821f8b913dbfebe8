#!/usr/bin/env python3
"""Speed and accuracy of the 2D dam break: sph-ale against LIGGGHTS' built-in SPH.

In one invocation, for every resolution dx, this runs

  * our driver:   build/bin/sph-ale run examples/dambreak_2d/dambreak.toml --out DIR
                  --set numerics.dx=DX --set numerics.t_end=T --set output.interval=0.01
                  --set output.vtk=false
                  once per thread count in --ours-threads (default: 2 = the machine's
                  default OpenMP threads, and 1 for a single-core comparison);
  * LIGGGHTS 3.8: /usr/bin/liggghts -in benchmarks/liggghts_sph/in.dambreak_2d
                  -var dx DX ... (atom_style sph, pair sph/artVisc/tensCorr with the 2D
                  cubic-spline kernel, wall boundary particles; one MPI rank, no OpenMP
                  in LIGGGHTS' SPH);

then prints particles, steps, wall time, particle-steps/s, wall s per simulated s and the
surge-front error against Martin & Moyce (``sph_post.dambreak.front_errors``: raw, and
after one fitted time shift), the self-convergence difference (each run against the finest
run of the same code) and the difference between the codes, the ratios ours/LIGGGHTS at
each dx, and the wall time each code needs to reach a 2 % front error (interpolated on its
error-wall time curve).  Writes OUT/benchmark.json and OUT/dambreak_speed.png.

Speed figures are only meaningful on an otherwise idle machine: the script records the
load average before each run and warns when something else was running.

    .venv/bin/python benchmarks/dambreak_speed.py                     # 0.05 0.04 0.025 0.02
    .venv/bin/python benchmarks/dambreak_speed.py --resolutions 0.04 0.02 0.01   # ~30+ min
    .venv/bin/python benchmarks/dambreak_speed.py --resolutions 0.04 0.02 --skip-liggghts
    .venv/bin/python benchmarks/dambreak_speed.py --reuse             # re-analyse only
    .venv/bin/python benchmarks/dambreak_speed.py --baseline-exe OLD/bin/sph-ale  # before/after
    .venv/bin/python benchmarks/dambreak_speed.py --ours-cfl 0.6 0.8  # equal margins
    .venv/bin/python benchmarks/dambreak_speed.py --ours-threads 2 --ours-cfl 0.6 0.8 \
        1.05,numerics.wall_damping_limit=1   # and with the walls' damping capped
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

from sph_post.dambreak import front_errors, nondimensional_front  # noqa: E402

LIGGGHTS_TEMPLATE = REPO / "benchmarks" / "liggghts_sph" / "in.dambreak_2d"
SCENE = REPO / "examples" / "dambreak_2d" / "dambreak.toml"
EXE = REPO / "build" / "bin" / "sph-ale"

A = 1.0          # column width [m]
G = 9.81
T_MAX = 2.5      # errors are evaluated for T <= 2.5 (as front_errors does)
TARGET = 0.02    # "2 % front error"


# ----------------------------------------------------------------------------- helpers

LIGGGHTS_C0 = 62.64  # m/s, `variable c0` of liggghts_sph/in.dambreak_2d

def log(msg: str) -> None:
    print(msg, flush=True)


def loadavg() -> float | None:
    try:
        return os.getloadavg()[0]
    except OSError:
        return None


def others_running(samples: int = 10, interval: float = 0.05) -> float | None:
    """Mean number of other runnable tasks just before a run (from /proc/loadavg's
    'running/total' field, minus this process), unlike the 1-min load average not
    polluted by this benchmark's own previous run."""
    vals = []
    try:
        for _ in range(samples):
            running = int(Path("/proc/loadavg").read_text().split()[3].split("/")[0])
            vals.append(max(0, running - 1))
            time.sleep(interval)
    except (OSError, ValueError, IndexError):
        return None
    return sum(vals) / len(vals)


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def fmt_dx(dx: float) -> str:
    return f"{dx:g}"


def front_curve_errors(t, x) -> dict:
    T, Z = nondimensional_front(t, x, a=A, g=G)
    try:
        return front_errors(T, Z, reference="martin_moyce")
    except ValueError as e:  # e.g. a run too short to reach the first reference point
        nan = float("nan")
        return {"raw_max_rel": nan, "raw_mean_abs": nan, "shift": nan,
                "shifted_mean_abs": nan, "shifted_max_rel": nan, "n_points": 0,
                "note": str(e)}


def curve_difference(t1, x1, t2, x2, t_end: float) -> dict:
    """Difference between two front curves Z1(T), Z2(T) on a common grid T in
    (0, min(T_MAX, T_end)] (step 0.01 in t): max |dZ|/Z2 and mean |dZ|; Z2 is the
    comparison run (the finest run, or the other code)."""
    T1, Z1 = nondimensional_front(t1, x1, a=A, g=G)
    T2, Z2 = nondimensional_front(t2, x2, a=A, g=G)
    Tend = min(T_MAX, T1.max(), T2.max())
    grid = np.linspace(0.0, Tend, int(round(Tend / 0.0443)) + 1)[1:]
    z1 = np.interp(grid, T1, Z1)
    z2 = np.interp(grid, T2, Z2)
    d = np.abs(z1 - z2)
    return {"max_rel": float(np.max(d / np.abs(z2))), "mean_abs": float(np.mean(d)),
            "n_points": int(grid.size), "T_max": float(Tend)}


def time_to_target(points: list[tuple[float, float]], target: float) -> dict:
    """points: (wall_s, error) of one code at its resolutions.  Sorted by wall time, the
    first crossing of `target` is interpolated linearly in (log wall, log error)."""
    pts = sorted((w, e) for w, e in points if w > 0 and e is not None and math.isfinite(e))
    if not pts:
        return {"reached": False, "note": "no data"}
    best = min(pts, key=lambda p: p[1])
    if pts[0][1] <= target:
        return {"reached": True, "wall_s": pts[0][0], "bound": "upper",
                "note": f"already at the cheapest run (error {pts[0][1]:.4f}); "
                        f"{pts[0][0]:.3g} s is an upper bound"}
    for (w0, e0), (w1, e1) in zip(pts, pts[1:]):
        if e1 <= target < e0:
            f = (math.log(target) - math.log(e0)) / (math.log(e1) - math.log(e0))
            w = math.exp(math.log(w0) + f * (math.log(w1) - math.log(w0)))
            return {"reached": True, "wall_s": w, "bound": "interpolated",
                    "note": f"interpolated between {w0:.3g} s (error {e0:.4f}) and "
                            f"{w1:.3g} s (error {e1:.4f})"}
    return {"reached": False, "best_error": best[1], "best_wall_s": best[0],
            "note": f"not reached; best {best[1]:.4f} at {best[0]:.3g} s"}


# ------------------------------------------------------------------------- LIGGGHTS run
def liggghts_version(exe: str) -> str:
    try:
        # -h still opens log.liggghts in the working directory: run it in a scratch one
        import tempfile
        with tempfile.TemporaryDirectory() as tmp:
            cp = subprocess.run([exe, "-log", "none", "-h"], capture_output=True, text=True,
                                timeout=30, cwd=tmp)
        m = re.search(r"LIGGGHTS \(Version ([^)]*)\)", cp.stdout)
        return m.group(1) if m else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def run_liggghts(dx: float, t_end: float, out: Path, args, extra_vars: dict) -> dict:
    d = out / f"liggghts_dx{fmt_dx(dx)}"
    front = d / "front.dat"
    logf = d / "log.liggghts"
    vars_ = {"dx": fmt_dx(dx), "tend": f"{t_end:g}", "outint": f"{args.interval:g}",
             "front": str(front)}
    np_ = args.liggghts_np
    if np_ > 1:
        vars_["px"] = str(np_)
        vars_["py"] = "1"
    vars_.update(extra_vars)
    cmd = [args.liggghts]
    for k, v in vars_.items():
        cmd += ["-var", k, str(v)]
    cmd += ["-in", str(d / "in.dambreak_2d"), "-log", str(logf), "-echo", "none",
            "-screen", "none"]
    if np_ > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(np_)] + cmd
    env = dict(os.environ, OMP_NUM_THREADS="1")
    rec = {"code": "liggghts", "label": "LIGGGHTS-SPH" + (f" np={np_}" if np_ > 1 else ""),
           "dx": dx, "threads": 1, "mpi_ranks": np_, "dir": str(d),
           "command": " ".join(cmd), "vars": vars_}
    if args.reuse and logf.exists() and "BENCH_DONE" in logf.read_text(errors="replace"):
        rec["reused"] = True
        rec["process_wall_s"] = None
        old = d / "run.json"
        if old.exists():
            rec.update({k: v for k, v in json.loads(old.read_text()).items()
                        if k in ("process_wall_s", "load_before",
                                 "others_running_before")})
    else:
        if d.exists():
            shutil.rmtree(d)
        d.mkdir(parents=True)
        shutil.copy(LIGGGHTS_TEMPLATE, d / "in.dambreak_2d")
        rec["load_before"] = loadavg()
        rec["others_running_before"] = others_running()
        log(f"  LIGGGHTS dx={fmt_dx(dx)}: {' '.join(cmd)}")
        t0 = time.perf_counter()
        cp = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=d)
        rec["process_wall_s"] = time.perf_counter() - t0
        rec["returncode"] = cp.returncode
        (d / "run.json").write_text(json.dumps(
            {k: rec[k] for k in ("process_wall_s", "load_before", "others_running_before")}))
        if cp.returncode != 0:
            tail = (cp.stdout + cp.stderr).strip().splitlines()[-5:]
            if logf.exists():
                tail += logf.read_text(errors="replace").strip().splitlines()[-5:]
            rec["error"] = "exit %d: %s" % (cp.returncode, " | ".join(tail))
            log(f"  LIGGGHTS dx={fmt_dx(dx)} FAILED: {rec['error']}")
            return rec
    text = logf.read_text(errors="replace")
    m = re.search(r"^BENCH (.*)$", text, re.M)
    info = dict(kv.split("=", 1) for kv in m.group(1).split()) if m else {}
    loops = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps "
                       r"with (\d+) atoms", text)
    if not loops or "BENCH_DONE" not in text:
        rec["error"] = "no 'Loop time' / BENCH_DONE in the log"
        return rec
    loop, procs, steps, atoms_end = loops[-1]
    data = np.loadtxt(front, comments="#", ndmin=2)
    t, x, nfl = data[:, 0], data[:, 1], data[:, 2]
    n_total = int(info.get("natoms", atoms_end))
    n_fluid0 = int(nfl[0]) if nfl.size else None
    # t = 0: the front is the last particle column, at a - dx/2 (fix print starts at t > 0)
    t = np.r_[0.0, t]
    x = np.r_[A - 0.5 * dx, x]
    rec.update({
        "particles": n_total, "fluid_particles": n_fluid0,
        "wall_particles": n_total - n_fluid0 if n_fluid0 is not None else None,
        "fluid_particles_end": int(nfl[-1]), "steps": int(steps),
        "dt": float(info.get("dt", "nan")), "h": float(info.get("h", "nan")),
        "simulated_time_s": int(steps) * float(info.get("dt", "nan")),
        "wall_s": float(loop), "t": t.tolist(), "front_x": x.tolist(),
        "settings": info,
    })
    if rec["fluid_particles_end"] != n_fluid0:
        rec["warning"] = (f"{n_fluid0 - rec['fluid_particles_end']} fluid particles lost "
                          f"(left the box): the run was unstable")
    return rec


# ----------------------------------------------------------------------------- ours run
def parse_variant(text: str) -> tuple[float, list[str]]:
    """--ours-cfl entry "CFL" or "CFL,KEY=VALUE,...": the cfl and extra --set words."""
    head, *sets = text.split(",")
    try:
        cfl = float(head)
    except ValueError:
        raise argparse.ArgumentTypeError(f"--ours-cfl: {head!r} is not a number") from None
    if not cfl > 0:
        raise argparse.ArgumentTypeError(f"--ours-cfl: cfl must be positive, got {head}")
    for kv in sets:
        if "=" not in kv:
            raise argparse.ArgumentTypeError(f"--ours-cfl: {kv!r} is not KEY=VALUE")
    return cfl, sets


def short_set(kv: str) -> str:
    """numerics.wall_damping_limit=0.5 -> wall_damping_limit=0.5 (labels, folder names)."""
    key, _, value = kv.partition("=")
    return key.rsplit(".", 1)[-1] + "=" + value


def run_ours(dx: float, t_end: float, threads: int, out: Path, args,
             exe: Path | None = None, code: str = "ours", cfl: float | None = None,
             extra: list[str] | None = None) -> dict:
    """Our driver at one dx and thread count; exe/code "baseline" run another build of
    sph-ale (--baseline-exe) on the same settings, for before/after comparisons; cfl set
    numerics.cfl (None: the scene's, i.e. the default 0.6), extra more --set words of
    this variant."""
    exe = Path(exe or args.exe)
    extra = list(extra or [])
    tag = "" if cfl is None else f"_cfl{cfl:g}"
    tag += "".join("_" + short_set(kv).replace("=", "") for kv in extra)
    d = out / f"{code}_t{threads}{tag}_dx{fmt_dx(dx)}"
    # the same sound speed in both codes (the LIGGGHTS input's c0), so the comparison is
    # of methods, not of weak-compressibility settings; --ours-set can override it
    sets = [f"numerics.dx={dx:g}", f"numerics.t_end={t_end:g}", f"fluid.c0={LIGGGHTS_C0:g}",
            f"output.interval={args.interval:g}", "output.vtk=false", *args.ours_set]
    if cfl is not None:
        sets.append(f"numerics.cfl={cfl:g}")
    sets += extra
    cmd = [str(exe), "run", str(args.scene), "--out", str(d)]
    for s in sets:
        cmd += ["--set", s]
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    name = "sph-ale" if code == "ours" else "baseline"
    label = f"{name} {threads} thread" + ("s" if threads > 1 else "")
    if cfl is not None:
        label += f" cfl {cfl:g}"
    for kv in extra:
        label += " " + short_set(kv)
    rec = {"code": code, "label": label, "cfl": cfl, "variant_sets": extra,
           "dx": dx, "threads": threads, "mpi_ranks": 1, "dir": str(d),
           "command": f"OMP_NUM_THREADS={threads} " + " ".join(cmd)}
    summ = d / "summary.json"
    if args.reuse and summ.exists() and (d / "fluid.csv").exists():
        rec["reused"] = True
        old = d / "run.json"
        if old.exists():
            rec.update(json.loads(old.read_text()))
    else:
        if not exe.exists():
            rec["error"] = f"{exe} not found (build the project first)"
            return rec
        if d.exists():
            shutil.rmtree(d)
        rec["load_before"] = loadavg()
        rec["others_running_before"] = others_running()
        log(f"  {code} dx={fmt_dx(dx)} threads={threads}: {rec['command']}")
        t0 = time.perf_counter()
        cp = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=REPO)
        rec["process_wall_s"] = time.perf_counter() - t0
        rec["returncode"] = cp.returncode
        d.mkdir(parents=True, exist_ok=True)
        (d / "run.json").write_text(json.dumps(
            {k: rec[k] for k in ("process_wall_s", "load_before", "others_running_before")}))
        if cp.returncode != 0 or not summ.exists():
            tail = (cp.stdout + cp.stderr).strip().splitlines()[-6:]
            rec["error"] = "exit %d: %s" % (cp.returncode, " | ".join(tail))
            log(f"  {code} dx={fmt_dx(dx)} FAILED: {rec['error']}")
            return rec
    s = json.loads(summ.read_text())
    from sph_post.outputs import read_fluid_csv
    f = read_fluid_csv(d)
    t, x = np.asarray(f["t"], float), np.asarray(f["front_x"], float)
    rec.update({
        "particles": int(s.get("particles")), "fluid_particles": int(s.get("particles")),
        "steps": int(s.get("steps")), "simulated_time_s": float(s.get("simulated_time_s")),
        "wall_s": float(s.get("wall_s")),
        "particle_steps_per_s_reported": s.get("particle_steps_per_s"),
        "t": t.tolist(), "front_x": x.tolist(),
        "summary": {k: v for k, v in s.items() if not isinstance(v, (list, dict))},
    })
    return rec


# ------------------------------------------------------------------------------ analysis
def analyse(runs: list[dict], t_end: float) -> dict:
    ok = [r for r in runs if "error" not in r]
    for r in ok:
        t, x = np.asarray(r["t"]), np.asarray(r["front_x"])
        r["front"] = front_curve_errors(t, x)
        r["particle_steps_per_s"] = r["particles"] * r["steps"] / r["wall_s"]
        if r.get("fluid_particles"):
            r["fluid_particle_steps_per_s"] = r["fluid_particles"] * r["steps"] / r["wall_s"]
        r["wall_per_sim_s"] = r["wall_s"] / r["simulated_time_s"]
    # self-convergence: against the finest run of the same code configuration
    groups: dict[str, list[dict]] = {}
    for r in ok:
        groups.setdefault(r["label"], []).append(r)
    for label, rs in groups.items():
        finest = min(rs, key=lambda r: r["dx"])
        for r in rs:
            if r is finest:
                r["vs_finest"] = None
            else:
                r["vs_finest"] = curve_difference(r["t"], r["front_x"], finest["t"],
                                                  finest["front_x"], t_end)
                r["vs_finest"]["finest_dx"] = finest["dx"]
    # between the codes at the same dx (and finest vs finest)
    lig = {r["dx"]: r for r in ok if r["code"] == "liggghts"}
    cross = []
    for r in ok:
        if r["code"] != "ours" or r["dx"] not in lig:
            continue
        l = lig[r["dx"]]
        c = {"dx": r["dx"], "ours": r["label"], "liggghts": l["label"]}
        c["front_difference"] = curve_difference(r["t"], r["front_x"], l["t"], l["front_x"],
                                                 t_end)
        c["wall_s_ratio"] = r["wall_s"] / l["wall_s"]
        c["wall_per_sim_s_ratio"] = r["wall_per_sim_s"] / l["wall_per_sim_s"]
        c["particle_steps_per_s_ratio"] = r["particle_steps_per_s"] / l["particle_steps_per_s"]
        c["shifted_mean_abs_ratio"] = (r["front"]["shifted_mean_abs"]
                                       / l["front"]["shifted_mean_abs"])
        cross.append(c)
    # the baseline build against ours, same dx and thread count
    ours = {(r["dx"], r["threads"], r.get("cfl"), tuple(r.get("variant_sets", []))): r
            for r in ok if r["code"] == "ours"}
    baseline = []
    for r in ok:
        key = (r["dx"], r["threads"], r.get("cfl"), tuple(r.get("variant_sets", [])))
        o = ours.get(key) if r["code"] == "baseline" else None
        if o is None:
            continue
        baseline.append({
            "dx": r["dx"], "threads": r["threads"], "baseline_wall_s": r["wall_s"],
            "ours_wall_s": o["wall_s"], "speedup": r["wall_s"] / o["wall_s"],
            "steps": (r["steps"], o["steps"]),
            "front_difference": curve_difference(o["t"], o["front_x"], r["t"], r["front_x"],
                                                 t_end)})
    finest_cross = None
    if lig:
        lf = lig[min(lig)]
        for label, rs in groups.items():
            if rs[0]["code"] != "ours":
                continue
            of = min(rs, key=lambda r: r["dx"])
            finest_cross = finest_cross or {}
            finest_cross[label] = {"ours_dx": of["dx"], "liggghts_dx": lf["dx"],
                                   **curve_difference(of["t"], of["front_x"], lf["t"],
                                                      lf["front_x"], t_end)}
    # wall time to reach the target error
    reach = {}
    for label, rs in groups.items():
        conv = [r for r in rs if r["vs_finest"]]
        reach[label] = {
            "shifted_mean_abs": time_to_target(
                [(r["wall_s"], r["front"]["shifted_mean_abs"]) for r in rs], TARGET),
            "shifted_max_rel": time_to_target(
                [(r["wall_s"], r["front"]["shifted_max_rel"]) for r in rs], TARGET),
            "raw_mean_abs": time_to_target(
                [(r["wall_s"], r["front"]["raw_mean_abs"]) for r in rs], TARGET),
            "raw_max_rel": time_to_target(
                [(r["wall_s"], r["front"]["raw_max_rel"]) for r in rs], TARGET),
            "self_convergence_mean_abs": time_to_target(
                [(r["wall_s"], r["vs_finest"]["mean_abs"]) for r in conv], TARGET),
            "self_convergence_max_rel": time_to_target(
                [(r["wall_s"], r["vs_finest"]["max_rel"]) for r in conv], TARGET),
        }
    return {"cross": cross, "finest_cross": finest_cross, "reach": reach,
            "baseline": baseline}


# -------------------------------------------------------------------------------- output
def print_table(runs: list[dict], res: dict) -> None:
    hdr = (f"{'code':<18} {'dx':>6} {'particles':>15} {'steps':>7} {'wall_s':>9} "
           f"{'p-steps/s':>10} {'wall/sim_s':>10} {'raw_max':>8} {'raw_|dZ|':>8} "
           f"{'shift':>6} {'sh_|dZ|':>8} {'sh_max':>7} {'vsFine':>7}")
    log("\n" + hdr)
    log("-" * len(hdr))
    for r in sorted(runs, key=lambda r: (r["label"], -r["dx"])):
        if "error" in r:
            log(f"{r['label']:<18} {r['dx']:>6g}  FAILED: {r['error'][:90]}")
            continue
        f = r["front"]
        parts = (f"{r['fluid_particles']}/{r['particles']}" if r["code"] == "liggghts"
                 else f"{r['particles']}")
        vf = f"{r['vs_finest']['max_rel']:.4f}" if r.get("vs_finest") else "   -"
        log(f"{r['label']:<18} {r['dx']:>6g} {parts:>15} {r['steps']:>7} "
            f"{r['wall_s']:>9.2f} {r['particle_steps_per_s']:>10.3g} "
            f"{r['wall_per_sim_s']:>10.2f} {f['raw_max_rel']:>8.4f} {f['raw_mean_abs']:>8.4f} "
            f"{f['shift']:>6.3f} {f['shifted_mean_abs']:>8.4f} {f['shifted_max_rel']:>7.4f} "
            f"{vf:>7}" + ("  WARNING: " + r["warning"] if r.get("warning") else ""))
    log("particles: LIGGGHTS fluid/total (total includes the wall boundary particles, "
        "which it computes every step);\n  p-steps/s = total particles x steps / loop wall "
        "time; errors vs Martin & Moyce for T <= 2.5: raw max |dZ|/Z, raw mean |dZ|, fitted "
        "shift in T,\n  shifted mean |dZ|, shifted max |dZ|/Z; vsFine = max |dZ|/Z against "
        "the finest run of the same code.")
    if res["cross"]:
        log("\nours / LIGGGHTS at the same dx (ratios < 1: ours is faster / smaller):")
        log(f"{'ours':<18} {'dx':>6} {'wall_s':>8} {'wall/sim_s':>10} {'p-steps/s':>10} "
            f"{'sh_|dZ|':>8} {'front diff max_rel':>19} {'mean|dZ|':>9}")
        for c in res["cross"]:
            fd = c["front_difference"]
            log(f"{c['ours']:<18} {c['dx']:>6g} {c['wall_s_ratio']:>8.3f} "
                f"{c['wall_per_sim_s_ratio']:>10.3f} {c['particle_steps_per_s_ratio']:>10.3f} "
                f"{c['shifted_mean_abs_ratio']:>8.3f} {fd['max_rel']:>19.4f} "
                f"{fd['mean_abs']:>9.4f}")
    if res["baseline"]:
        log("\nbaseline build / this build at the same dx and threads (speed-up > 1: this "
            "build is faster):")
        log(f"{'dx':>6} {'threads':>7} {'baseline_s':>10} {'ours_s':>8} {'speed-up':>8} "
            f"{'steps':>11} {'front diff max_rel':>19}")
        for c in res["baseline"]:
            log(f"{c['dx']:>6g} {c['threads']:>7} {c['baseline_wall_s']:>10.2f} "
                f"{c['ours_wall_s']:>8.2f} {c['speedup']:>8.2f} "
                f"{c['steps'][0]:>5}/{c['steps'][1]:<5} "
                f"{c['front_difference']['max_rel']:>19.2e}")
    if res["finest_cross"]:
        for label, c in res["finest_cross"].items():
            log(f"finest {label} (dx {c['ours_dx']:g}) vs finest LIGGGHTS (dx "
                f"{c['liggghts_dx']:g}): max |dZ|/Z {c['max_rel']:.4f}, mean |dZ| "
                f"{c['mean_abs']:.4f}")
    log(f"\nwall time to reach {TARGET:.0%} front error (interpolated in log-log between "
        "resolutions;\n  *_mean_abs: mean |dZ| <= 0.02, i.e. 2 % of the column width a; "
        "*_max_rel: max |dZ|/Z <= 2 %;\n  self_convergence_*: against the finest run of the "
        "same code, so the finest run itself is not a point):")
    for label, d in res["reach"].items():
        for metric, v in d.items():
            s = (f"{v['wall_s']:.3g} s ({v['note']})" if v.get("reached") else v["note"])
            log(f"  {label:<18} {metric:<25} {s}")
    log("  (raw: Martin & Moyce's front lags an inviscid model by ~0.2 in T -- gate opening "
        "and bed friction -- so 2 % raw is out of reach for any inviscid solver; the "
        "peers reach 13-19 %.)")


def make_chart(runs: list[dict], res: dict, path: Path) -> bool:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        log("matplotlib not available: no chart written")
        return False
    from sph_post.dambreak import reference_front
    ok = [r for r in runs if "error" not in r]
    groups: dict[str, list[dict]] = {}
    for r in ok:
        groups.setdefault(r["label"], []).append(r)
    colors = {}
    palette = ["tab:blue", "tab:cyan", "tab:red", "tab:orange", "tab:green", "tab:purple"]
    for i, lab in enumerate(sorted(groups, key=lambda s: (not s.startswith("sph-ale"), s))):
        colors[lab] = palette[i % len(palette)]
    fig, ax = plt.subplots(1, 3, figsize=(17, 5.2))
    for lab, rs in groups.items():
        rs = sorted(rs, key=lambda r: r["wall_s"])
        w = [r["wall_s"] for r in rs]
        c = colors[lab]
        ax[0].plot(w, [r["front"]["shifted_mean_abs"] for r in rs], "o-", color=c,
                   label=f"{lab}: shifted mean |dZ|")
        ax[0].plot(w, [r["front"]["raw_mean_abs"] for r in rs], "s--", color=c, alpha=0.6,
                   label=f"{lab}: raw mean |dZ|")
        ax[1].plot(w, [r["front"]["shifted_max_rel"] for r in rs], "o-", color=c,
                   label=f"{lab}: shifted max |dZ|/Z")
        ax[1].plot(w, [r["front"]["raw_max_rel"] for r in rs], "s--", color=c, alpha=0.6,
                   label=f"{lab}: raw max |dZ|/Z")
        vf = [(r["wall_s"], r["vs_finest"]["max_rel"]) for r in rs if r.get("vs_finest")]
        if vf:
            ax[1].plot(*zip(*vf), "^:", color=c, alpha=0.8,
                       label=f"{lab}: vs own finest, max |dZ|/Z")
        for r in rs:
            ax[0].annotate(f"dx {r['dx']:g}", (r["wall_s"], r["front"]["shifted_mean_abs"]),
                           textcoords="offset points", xytext=(4, 4), fontsize=7, color=c)
            T, Z = nondimensional_front(np.asarray(r["t"]), np.asarray(r["front_x"]), a=A, g=G)
            ax[2].plot(T, Z, "-", color=c, lw=1.0 + 1.5 * (r["dx"] == min(x["dx"] for x in rs)),
                       alpha=0.5 + 0.5 * (r["dx"] == min(x["dx"] for x in rs)),
                       label=f"{lab} dx {r['dx']:g}")
    Tr, Zr = reference_front("martin_moyce")
    ax[2].plot(Tr, Zr, "ko", ms=4, label="Martin & Moyce 1952")
    for a_ in ax[:2]:
        a_.set_xscale("log")
        a_.set_yscale("log")
        a_.axhline(TARGET, color="k", lw=0.8, ls=":")
        a_.annotate("target 0.02" if a_ is ax[0] else "target 2 %", (0.01, TARGET),
                    xycoords=("axes fraction", "data"), va="bottom", fontsize=8)
        a_.set_xlabel("wall time [s] (loop)")
        a_.grid(True, which="both", alpha=0.3)
        a_.legend(fontsize=6.5)
    ax[0].set_ylabel("front error, mean |dZ| (T <= 2.5)")
    ax[1].set_ylabel("front error, max |dZ| / Z (T <= 2.5)")
    ax[0].set_title("2D dam break: mean front error vs wall time")
    ax[1].set_title("relative front error vs wall time")
    ax[2].set_xlabel("T = t sqrt(2g/a)")
    ax[2].set_ylabel("Z = x_front / a")
    ax[2].set_xlim(0, 3.0)
    ax[2].set_title("surge front")
    ax[2].grid(True, alpha=0.3)
    ax[2].legend(fontsize=6.5)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return True


# ---------------------------------------------------------------------------------- main
def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    # dx = 1/n keeps the column (1 x 2) and the tank (5 x 3) whole multiples of dx.  The
    # default keeps the whole benchmark near 10 min on the 2-core machine; 0.01 adds about
    # 3 min of LIGGGHTS and ~15+ min of sph-ale per thread count (measured; README.md).
    p.add_argument("--resolutions", type=float, nargs="+", default=[0.05, 0.04, 0.025, 0.02],
                   help="particle spacings dx [m] (default 0.05 0.04 0.025 0.02)")
    p.add_argument("--t-end", type=float, default=0.6, help="end time [s] (default 0.6)")
    p.add_argument("--interval", type=float, default=0.01, help="front output interval [s]")
    p.add_argument("--out", type=Path, default=REPO / "out" / "bench_dambreak")
    p.add_argument("--skip-liggghts", action="store_true")
    p.add_argument("--skip-ours", action="store_true")
    p.add_argument("--ours-threads", type=int, nargs="+", default=[2, 1],
                   help="OMP_NUM_THREADS values for our driver (default 2 1)")
    p.add_argument("--ours-cfl", type=parse_variant, nargs="+", default=None,
                   metavar="CFL[,KEY=VALUE...]",
                   help="run our driver at each of these numerics.cfl values, each with "
                        "its own extra --set words after commas, e.g. "
                        "1.05,numerics.wall_damping_limit=1 (one group each; default: the "
                        "scene's cfl, 0.6). LIGGGHTS runs at dt = 0.15 h/c0, "
                        "stable at 0.175, blowing up at 0.2; ours (c0 62.64 m/s, body-force "
                        "limit off) is stable at 1.0 and blows up at 1.1, so 0.8 keeps at "
                        "least LIGGGHTS' margin (docs/validation.md, Speed)")
    p.add_argument("--ours-set", action="append", default=[], metavar="KEY=VALUE",
                   help="extra --set for our driver (repeatable)")
    p.add_argument("--exe", type=Path, default=EXE)
    p.add_argument("--baseline-exe", type=Path, default=None,
                   help="another sph-ale build (e.g. of an earlier commit) run on the same "
                        "settings right after ours at every dx and thread count; prints "
                        "its speed-up table")
    p.add_argument("--scene", type=Path, default=SCENE)
    p.add_argument("--liggghts", default=shutil.which("liggghts") or "/usr/bin/liggghts")
    p.add_argument("--liggghts-np", type=int, default=1,
                   help="MPI ranks for LIGGGHTS (default 1; >1 uses mpirun)")
    p.add_argument("--liggghts-var", action="append", default=[], metavar="NAME=VALUE",
                   help="override a variable of the LIGGGHTS input, e.g. alpha=0.1")
    p.add_argument("--reuse", action="store_true",
                   help="reuse finished runs found in --out instead of rerunning them")
    args = p.parse_args(argv)

    out = args.out if args.out.is_absolute() else (Path.cwd() / args.out)
    args.out = out
    out.mkdir(parents=True, exist_ok=True)
    extra_vars = {}
    for kv in args.liggghts_var:
        k, _, v = kv.partition("=")
        if not k or not v:
            p.error(f"--liggghts-var needs NAME=VALUE, got {kv!r}")
        extra_vars[k] = v
    res_sorted = sorted(set(args.resolutions), reverse=True)
    if len(res_sorted) < 3:
        log("note: fewer than 3 resolutions; the issue asks for >= 3")

    runs: list[dict] = []
    t_start = time.perf_counter()
    for dx in res_sorted:
        log(f"dx = {dx:g}")
        if not args.skip_liggghts:
            runs.append(run_liggghts(dx, args.t_end, out, args, extra_vars))
        if not args.skip_ours:
            for th in args.ours_threads:
                for cfl, extra in args.ours_cfl or [(None, [])]:
                    runs.append(run_ours(dx, args.t_end, th, out, args, cfl=cfl, extra=extra))
                    if args.baseline_exe:
                        runs.append(run_ours(dx, args.t_end, th, out, args,
                                             exe=args.baseline_exe, code="baseline", cfl=cfl,
                                             extra=extra))
    total = time.perf_counter() - t_start

    res = analyse(runs, args.t_end)
    print_table(runs, res)
    busy = [(r["label"], r["dx"], r["others_running_before"]) for r in runs
            if (r.get("others_running_before") or 0) >= 0.5]
    if busy:
        log(f"\nWARNING: other processes were runnable just before {len(busy)} of the runs "
            f"(up to {max(b[2] for b in busy):.1f} on {os.cpu_count()} CPUs): those timings "
            "are not clean: " + ", ".join(f"{b[0]} dx {b[1]:g}" for b in busy))
    else:
        log("\nno other runnable process seen just before any run (/proc/loadavg)")
    chart = out / "dambreak_speed.png"
    have_chart = make_chart(runs, res, chart)
    meta = {
        "benchmark": "2D dam break, 1 m x 2 m column, tank 5 m x 3 m, t_end %g s" % args.t_end,
        "date": time.strftime("%Y-%m-%d %H:%M:%S"),
        "host": platform.node(), "cpu": cpu_model(), "cpus": os.cpu_count(),
        "liggghts_version": None if args.skip_liggghts else liggghts_version(args.liggghts),
        "liggghts_template": str(LIGGGHTS_TEMPLATE.relative_to(REPO)),
        "liggghts_vars": extra_vars, "liggghts_mpi_ranks": args.liggghts_np,
        "ours_exe": str(args.exe), "scene": str(args.scene), "ours_set": args.ours_set,
        "ours_threads": args.ours_threads,
        "ours_cfl": [[c, e] for c, e in args.ours_cfl] if args.ours_cfl else None,
        "resolutions": res_sorted,
        "t_end": args.t_end, "target_error": TARGET, "reference": "martin_moyce",
        "T_max": T_MAX, "total_benchmark_wall_s": total,
        "chart": str(chart) if have_chart else None,
    }
    slim = [{k: v for k, v in r.items() if k not in ("t", "front_x")} for r in runs]
    fronts = [{"label": r["label"], "dx": r["dx"], "t": r.get("t"), "front_x": r.get("front_x")}
              for r in runs if "error" not in r]
    (out / "benchmark.json").write_text(json.dumps(
        {"meta": meta, "runs": slim, "analysis": res, "fronts": fronts}, indent=1))
    log(f"\nwrote {out / 'benchmark.json'}" + (f" and {chart}" if have_chart else ""))
    log(f"total benchmark wall time {total:.0f} s")
    return 1 if any("error" in r for r in runs) else 0


if __name__ == "__main__":
    sys.exit(main())
