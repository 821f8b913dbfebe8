"""The speed benchmark's plumbing (benchmarks/dambreak_speed.py), not its figures: speed is
never asserted in a test. A tiny dam break (dx 0.1 and 0.08 m, 0.1 s, one thread, no
LIGGGHTS) at two time-step margins (--ours-cfl 0.6 0.8,numerics.wall_damping_limit=1) must
give one group per variant, pass the cfl and the variant's own keys to the driver (the acoustic step, which sets dt in the first 0.1 s at these
resolutions, scales with it: steps in the ratio 0.8 / 0.6 within 10 %), leave the front
unchanged by the step (mean |dZ| between the two below 0.01) and write benchmark.json
and the chart."""
import json
import subprocess
import sys

import numpy as np


def test_benchmark_runs_one_group_per_cfl(repo_root, sph_ale_exe, tmp_path):
    out = tmp_path / "bench"
    cmd = [sys.executable, str(repo_root / "benchmarks" / "dambreak_speed.py"),
           "--skip-liggghts", "--ours-threads", "1", "--ours-cfl", "0.6", "0.8,numerics.wall_damping_limit=1",
           "--resolutions", "0.1", "0.08", "--t-end", "0.1", "--exe", str(sph_ale_exe),
           "--out", str(out)]
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-2000:]
    data = json.loads((out / "benchmark.json").read_text())
    runs = {(r["cfl"], r["dx"]): r for r in data["runs"]}
    assert set(runs) == {(0.6, 0.1), (0.8, 0.1), (0.6, 0.08), (0.8, 0.08)}
    fast_label = "sph-ale 1 thread cfl 0.8 wall_damping_limit=1"
    assert {r["label"] for r in data["runs"]} == {"sph-ale 1 thread cfl 0.6", fast_label}
    for dx in (0.1, 0.08):
        slow, fast = runs[(0.6, dx)], runs[(0.8, dx)]
        assert "numerics.cfl=0.8" in fast["command"] and "numerics.cfl=0.6" in slow["command"]
        assert "numerics.wall_damping_limit=1" in fast["command"]
        assert "wall_damping_limit" not in slow["command"]
        ratio = fast["steps"] / slow["steps"]
        assert abs(ratio - 0.6 / 0.8) < 0.075, (dx, slow["steps"], fast["steps"])
    fronts = {(f["label"], f["dx"]): f for f in data["fronts"]}
    a = fronts[("sph-ale 1 thread cfl 0.6", 0.08)]
    b = fronts[(fast_label, 0.08)]
    xb = np.interp(a["t"], b["t"], b["front_x"])
    assert np.mean(np.abs(np.asarray(a["front_x"]) - xb)) < 0.01
    assert (out / "dambreak_speed.png").exists()
