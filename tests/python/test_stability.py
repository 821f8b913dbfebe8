"""Stability where methods fail (issue 2): a CFL above the scheme's limit and a sound speed
below 10 u_max. The driver must detect a blow-up at the step it happens, keep the last good
state, and stop with a message naming the step, the particle and the quantity.

Measured limit (2D dam break, dx = 0.04 m, h/dx = 1.5, SSP-RK3, MUSCL): stable at
numerics.cfl = 2.0, blow-up at 2.5 within 40 steps (the CFL is on h = 1.5 dx, so the
limit is ~3 dx/(c + |u|)). Above ~3 the body-force limit takes over as the instability
grows and shrinks dt, which hides the acoustic limit, so the pinned pair is 2.0 / 2.5.
"""
import json
import re

DAM = "examples/dambreak_2d/dambreak.toml"
BASE = ["numerics.dx=0.04", "numerics.t_end=0.3", "output.vtk=false", "output.interval=0.05"]


def test_cfl_below_limit_runs(run_scene, repo_root, tmp_path):
    _, s = run_scene(repo_root / DAM, tmp_path, sets=BASE + ["numerics.cfl=2.0"])
    assert s["status"] == "completed"


def test_cfl_above_limit_is_detected(run_scene, repo_root, tmp_path):
    proc, s = run_scene(repo_root / DAM, tmp_path, sets=BASE + ["numerics.cfl=2.5"], check=False)
    assert proc.returncode == 3
    err = [l for l in proc.stderr.splitlines() if l.startswith("error:")]
    assert len(err) == 1
    assert re.search(r"blow-up at step \d+ .*particle \d+ .*(density|speed|NaN|position)", err[0])
    assert s["status"] == "blow_up"
    assert s["blow_up"]["quantity"] in ("density", "speed", "NaN", "position", "volume")
    assert (tmp_path / "blowup_last_good.vtu").stat().st_size > 0


def test_low_sound_speed_warns(run_scene, repo_root, tmp_path):
    """c0 = 20 m/s while the surge runs at ~2 sqrt(g H) = 8.9 m/s: the run warns."""
    proc, s = run_scene(repo_root / DAM, tmp_path, sets=BASE + ["fluid.c0=20"], check=False)
    assert "exceeds c0/10" in proc.stderr
    assert s["c0_warning"] is True
