#!/usr/bin/env python3
"""Standalone sph-ale: MPI ranks against OpenMP threads on one 2D dam break (the
`examples/dambreak_2d` scene with the domain cut to x <= 2 m so that the grid's cut at
x = 0.95 m splits the column), in one invocation: 1 rank x 1 thread, 1 rank x 2 threads,
2 ranks x 1 thread. Prints wall time, particle-steps/s and speed-up against 1 x 1, and
checks that all runs end with the same kinetic energy.

  mpi_scaling.py [--dx 0.02] [--tend 0.2] [--out DIR]
"""
import argparse
import json
import os
import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(out, ranks, threads, dx, tend):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMP_NUM_THREADS=str(threads))
    cmd = [shutil.which("mpirun"), "-np", str(ranks), "--oversubscribe", "--bind-to", "none",
           str(ROOT / "build" / "bin" / "sph-ale"), "run", str(ROOT / "examples" / "dambreak_2d" / "dambreak.toml"),
           "--out", str(out)]
    for s in [f"numerics.dx={dx}", f"numerics.t_end={tend}", f"numerics.threads={threads}",
              "domain.max=[2.0,2.5]", "wall.0.max=[2.0,2.4]", "output.vtk=false"]:
        cmd += ["--set", s]
    subprocess.run(cmd, check=True, capture_output=True, text=True, env=env)
    return json.loads((out / "summary.json").read_text())


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dx", type=float, default=0.02)
    ap.add_argument("--tend", type=float, default=0.2)
    ap.add_argument("--out", default=str(ROOT / "out" / "bench_mpi"))
    a = ap.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f} (2 cores: above ~0.5 the numbers are not clean)")
    rows = []
    for ranks, threads in [(1, 1), (1, 2), (2, 1)]:
        s = run(Path(a.out) / f"np{ranks}_t{threads}", ranks, threads, a.dx, a.tend)
        rows.append((ranks, threads, s))
    base = rows[0][2]["wall_s"]
    ke0 = None
    print(f"{'ranks':>5s} {'threads':>7s} {'particles':>9s} {'steps':>6s} {'wall s':>8s} {'p-steps/s':>10s} {'speed-up':>8s} {'KE end':>12s}")
    for ranks, threads, s in rows:
        ke = s["metrics"]["kinetic_energy_J"]
        ke0 = ke if ke0 is None else ke0
        print(f"{ranks:5d} {threads:7d} {s['particles']:9d} {s['steps']:6d} {s['wall_s']:8.2f} "
              f"{s['particle_steps_per_s']:10.3g} {base / s['wall_s']:8.2f} {ke:12.6g}")
    assert all(abs(s["metrics"]["kinetic_energy_J"] - ke0) <= 1e-6 * abs(ke0) for _, _, s in rows)


if __name__ == "__main__":
    main()
