"""Stability where methods fail (issue 2): a CFL above the scheme's limit and a sound speed
below 10 u_max. The driver must detect a blow-up at the step it happens, keep the last good
state, and stop with a message naming the step, the particle and the quantity.

Measured limit (2D dam break, dx = 0.04 m, h/dx = 1.5, SSP-RK3, MUSCL, c0 = 88.6 m/s) with
the body-force limit switched off (numerics.force_cfl = 100): stable at numerics.cfl = 1.0,
blow-up at 1.2 (step 119), 1.35 (step 39) and 1.5 (step 11). The CFL is on h = 1.5 dx, so
the limit is ~1.5 dx/(c + |u|); the default 0.6 keeps a margin of 1.7. With the default
body-force limit (0.25 sqrt(h/|a|)) the step shrinks as soon as accelerations grow, and
runs at cfl up to 5 complete: that limit, not the acoustic one, then sets the cost.
"""
import json
import re

DAM = "examples/dambreak_2d/dambreak.toml"
BASE = ["numerics.dx=0.04", "numerics.t_end=0.3", "output.vtk=false", "output.interval=0.05"]
NO_FORCE_LIMIT = ["numerics.force_cfl=100"]


def test_cfl_below_limit_runs(run_scene, repo_root, tmp_path):
    _, s = run_scene(repo_root / DAM, tmp_path, sets=BASE + NO_FORCE_LIMIT + ["numerics.cfl=1.0"])
    assert s["status"] == "completed"


def test_cfl_above_limit_is_detected(run_scene, repo_root, tmp_path):
    proc, s = run_scene(repo_root / DAM, tmp_path, sets=BASE + NO_FORCE_LIMIT + ["numerics.cfl=1.5"], check=False)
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


def test_body_force_limit_stabilises_a_large_cfl(run_scene, repo_root, tmp_path):
    """cfl = 3 with the default body-force limit completes, because dt drops below the
    acoustic value once accelerations grow (measured dt_min 1.5e-4 s vs 2.0e-3 s)."""
    _, s = run_scene(repo_root / DAM, tmp_path, sets=BASE + ["numerics.cfl=3.0"])
    assert s["status"] == "completed"
    assert s["dt_min_s"] < 0.5 * 3.0 * 0.06 / s["c0"]


def test_wall_damping_limit_lifts_the_cfl_limit(run_scene, repo_root, tmp_path):
    """numerics.wall_damping_limit = 1 caps lambda dt of the walls' acoustic relaxation
    (solver_fluxes.cpp, wall_damping_factor): the first rows beside the walls, which blow up
    first without it, stay stable at cfl 1.2, and the front keeps its place (measured at
    dx 0.04 m, c0 88.6 m/s, 0.3 s: without the key blow-up at step 119; with it the front
    within 1 mm of the cfl 0.6 run)."""
    sets = BASE + NO_FORCE_LIMIT + ["output.interval=0.3"]
    proc, s = run_scene(repo_root / DAM, tmp_path / "off", sets=sets + ["numerics.cfl=1.2"], check=False)
    assert proc.returncode == 3 and s["status"] == "blow_up"
    _, on = run_scene(repo_root / DAM, tmp_path / "on",
                      sets=sets + ["numerics.cfl=1.2", "numerics.wall_damping_limit=1"])
    _, ref = run_scene(repo_root / DAM, tmp_path / "ref", sets=sets)
    assert on["status"] == "completed"
    assert on["steps"] < 0.6 * ref["steps"]
    assert abs(on["metrics"]["front_x_m"] - ref["metrics"]["front_x_m"]) < 0.002
