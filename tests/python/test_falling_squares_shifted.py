"""Falling squares (paper 5.4; issue 3) with the example's numerics at its resolution:
dx = 0.01 m (10 particles across the square, the coarsest the issue names) and the particle
shifting of `falling_square.toml` (numerics.particle_shifting = 0.03), 8 s, the last second
evaluated. test_falling_squares.py has the scheme's defaults at dx 0.02 m.

Measured 2026-12-24 (docs/bodies.md, "Particle shifting at dx 0.01 m over 8 s"):
- density 500, released at x = 0.25 m (the example) / 0.2 m: tilt over 7-8 s 44.4 / 44.5
  deg, draft +0.5 / +1.2 % against the level averaged over the same second; the square turns
  slowly towards 45 deg (38.6 / 40.5 deg over 3-4 s, 43.3 / 42.2 over 5-6 s), so a 4 s run
  misses the tilt;
- density 1000: submerged (centre 0.227 m, top 0.30 m over 7-8 s), speed at most 0.024 m/s;
- density 2000 (not run here; test_falling_squares.py keeps its strict xfails): it hydroplanes
  0.07-0.09 dx above the bed on a film carrying nearly its weight, contact 8-16 N/m of 98.1.
The two runs go side by side on one thread each (about 300 s on the 2-core CI machine)."""
import tomllib
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from sph_post import squares
from sph_post.bodies import read_body_csv

SCENE = "examples/falling_squares/falling_square.toml"
SETS = ["numerics.dx=0.01", "numerics.t_end=8.0", "numerics.threads=1", "output.progress=false",
        "output.interval=0.1"]


def test_the_example_scene_sets_the_shifting(repo_root):
    scene = tomllib.loads((repo_root / SCENE).read_text())
    assert scene["numerics"]["particle_shifting"] == 0.03


@pytest.fixture(scope="module")
def runs(run_scene, repo_root, tmp_path_factory):
    dirs = {rho: tmp_path_factory.mktemp(f"square{rho}_dx001") for rho in (500, 1000)}

    def one(rho):
        cp, summary = run_scene(repo_root / SCENE, dirs[rho], sets=SETS + [f"body.0.density={rho}"])
        assert summary["status"] == "completed"
        return rho

    with ThreadPoolExecutor(max_workers=2) as pool:
        list(pool.map(one, dirs))
    return dirs


def last_second(d):
    b = read_body_csv(d, "square")
    m = b["t"] >= b["t"][-1] - 1.0
    return b, m


def test_light_square_settles_corner_down_within_3_deg(runs):
    b, m = last_second(runs[500])
    tilt = np.abs(squares.tilt_deg(b["angle_deg"][m])).mean()
    assert abs(tilt - 45.0) < 3.0, f"mean tilt {tilt:.1f} deg"  # measured 44.4 deg


def test_light_square_archimedes_draft_within_2_percent(runs):
    b, m = last_second(runs[500])
    t_from = b["t"][-1] - 1.0
    level = squares.mean_water_level(runs[500], t_from)
    # corner down: the lowest point half a diagonal below the centre
    th = np.radians(np.asarray(b["angle_deg"])[m])
    half_extent = 0.05 * (np.abs(np.cos(th)) + np.abs(np.sin(th)))
    lowest = (np.asarray(b["y"])[m] - half_extent).mean()
    draft = level - lowest
    assert draft == pytest.approx(squares.corner_down_draft(0.5), rel=0.02), f"draft {draft:.4f} m"  # +0.5 %


def test_light_square_at_rest_carried_by_the_fluid(runs):
    b, m = last_second(runs[500])
    assert np.hypot(b["vx"][m], b["vy"][m]).max() < 0.05  # measured 0.035 m/s
    # its weight 49.05 N/m: measured 49.07 (x = 0.25 m) and 48.94 (x = 0.2 m) over the last second
    assert np.asarray(b["fluid_fy"])[m].mean() == pytest.approx(500 * 9.81 * 0.01, rel=0.01)


def test_neutral_square_stays_submerged_nearly_at_rest(runs):
    b, m = last_second(runs[1000])
    top = np.asarray(b["y"])[m] + 0.05 * np.sqrt(2.0)  # its highest point at any tilt
    assert top.max() < 0.51, f"top {top.max():.3f} m"  # measured 0.30 m
    assert np.hypot(b["vx"][m], b["vy"][m]).max() < 0.05  # measured 0.024 m/s
