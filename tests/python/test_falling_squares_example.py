"""Falling squares (paper 5.4; issue 3) with the example's numerics at its resolution:
dx = 0.01 m (10 particles across the square, the coarsest the issue names), the particle
shifting and the constant particle masses of `falling_square.toml`, all three degrees of
freedom free, released 5 cm above the water tilted 10 deg. test_falling_squares.py has the
solver's defaults at dx 0.02 m.

Measured 2026-12-24 (docs/bodies.md, "Constant particle masses"), frames every 0.1 s:
- density 500: tilt 44.4 deg from 2-3 s on, 44.7 deg over 4-5 s, at most 0.024 m/s,
  draft +0.1 % over 4-5 s against the level averaged over that second, fluid force 49.02
  N/m against its weight 49.05;
- density 1000: submerged (centre 0.25 m over 4-5 s), at most 0.030 m/s over 4-5 s;
- density 2000: flat on the bed from 1.5 s; contact force over successive seconds 99.2 /
  98.5 / 107.8 / 109.3 / 104.9 / 98.0 N/m from 2 s, against (rho_s - rho_w) g V = 98.1
  N/m: +7.2 % over 3-6 s, the window asserted here (a strict xfail), +5.7 % over 3-8 s.
  The last second of 8 s alone, -0.1 %, was this test's window until 2026-12-25, when the
  same run continued to 19 s read +9.2 / +17.9 / +1.4 / +15.5 / ... / +37.2 % over the
  seconds from 8 s: the error grows (docs/bodies.md "The heavy square run on"); 3 particles
  removed by 6 s (4, 0.16 % of the mass, by 8 s) where the square closed on the bed.
The three runs go side by side, one thread each (5, 5 and 6 s; about 8 min on the 2-core
CI machine alone, 14 min beside the other pytest worker of scripts/run-tests.sh)."""
import tomllib
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from sph_post import squares
from sph_post.bodies import read_body_csv

SCENE = "examples/falling_squares/falling_square.toml"
SETS = ["numerics.dx=0.01", "numerics.threads=1", "output.progress=false", "output.interval=0.1"]
T_END = {500: 5.0, 1000: 5.0, 2000: 6.0}
HEAVY_WINDOW_START = 3.0  # s: the heavy square's contact is read from here to T_END


def test_the_example_scene_sets_the_numerics(repo_root):
    scene = tomllib.loads((repo_root / SCENE).read_text())
    assert scene["numerics"]["particle_shifting"] == 0.03
    assert scene["numerics"]["constant_mass"] is True


@pytest.fixture(scope="module")
def runs(run_scene, repo_root, tmp_path_factory):
    dirs = {rho: tmp_path_factory.mktemp(f"square{rho}_dx001") for rho in T_END}
    summaries = {}

    def one(rho):
        _, summary = run_scene(repo_root / SCENE, dirs[rho],
                               sets=SETS + [f"body.0.density={rho}", f"numerics.t_end={T_END[rho]}"])
        assert summary["status"] == "completed"
        summaries[rho] = summary

    with ThreadPoolExecutor(max_workers=len(T_END)) as pool:
        for future in [pool.submit(one, rho) for rho in T_END]:
            future.result()
    return dirs, summaries


def since(d, t0):
    """The square's time series and the mask of its rows from t0 on."""
    b = read_body_csv(d, "square")
    return b, np.asarray(b["t"]) >= t0


def last_second(d):
    b, _ = since(d, 0.0)
    return b, np.asarray(b["t"]) >= b["t"][-1] - 1.0


def test_light_square_settles_corner_down_within_3_deg(runs):
    b, m = last_second(runs[0][500])
    tilt = np.abs(squares.tilt_deg(b["angle_deg"][m])).mean()
    assert abs(tilt - 45.0) < 3.0, f"mean tilt {tilt:.1f} deg"  # measured 44.7 deg


def test_light_square_archimedes_draft_within_2_percent(runs):
    d = runs[0][500]
    b, m = last_second(d)
    level = squares.mean_water_level(d, b["t"][-1] - 1.0)
    th = np.radians(np.asarray(b["angle_deg"])[m])
    half_extent = 0.05 * (np.abs(np.cos(th)) + np.abs(np.sin(th)))  # centre to lowest corner
    draft = level - (np.asarray(b["y"])[m] - half_extent).mean()
    assert draft == pytest.approx(squares.corner_down_draft(0.5), rel=0.02), f"draft {draft:.4f} m"  # +0.1 %


def test_light_square_at_rest_carried_by_the_fluid(runs):
    b, m = last_second(runs[0][500])
    assert np.hypot(b["vx"][m], b["vy"][m]).max() < 0.05  # measured 0.024 m/s
    assert np.asarray(b["fluid_fy"])[m].mean() == pytest.approx(500 * 9.81 * 0.01, rel=0.01)  # -0.07 %


def test_neutral_square_stays_submerged_nearly_at_rest(runs):
    b, m = last_second(runs[0][1000])
    top = np.asarray(b["y"])[m] + 0.05 * np.sqrt(2.0)  # its highest point at any tilt
    assert top.max() < 0.51, f"top {top.max():.3f} m"  # measured 0.33 m
    assert np.hypot(b["vx"][m], b["vy"][m]).max() < 0.05  # measured 0.030 m/s


def test_heavy_square_lies_flat_on_the_bed(runs):
    b, m = last_second(runs[0][2000])
    lowest = np.asarray(b["y"])[m] - 0.05
    assert np.abs(lowest).max() < 0.1 * 0.01  # flat on the bed (within 0.1 dx; measured 5e-6 m)
    assert np.abs(squares.tilt_deg(b["angle_deg"][m])).max() < 1.0  # measured 0.006 deg
    assert np.hypot(b["vx"][m], b["vy"][m]).max() < 0.03  # measured 0.018 m/s (contact jitter)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "contact 105.2 N/m over 3-6 s against 98.1 (+7.2 %; +5.7 % over 3-8 s, single seconds -0.1 to +11.4 %), and "
    "growing when the run goes on: +29.5 / +37.2 % over 13-14 / 18-19 s (2026-12-25): the "
    "fluid's particles pack closer than their volumes (kernel sum 1.02 -> 1.06) and the element "
    "loads' local-pressure reading drifts from the momentum the fluid exchanges (the tank's by "
    "90 -> 290 N/m, 4-12 % of the fluid's weight); docs/bodies.md"))
def test_heavy_square_contact_force_balances_submerged_weight(runs):
    """Over 3-6 s, the seconds after the landing: the mean over three seconds, not one second,
    so that the reading does not depend on where the tank's swings stand at the end."""
    b, m = since(runs[0][2000], HEAVY_WINDOW_START)
    f = np.asarray(b["contact_fy"])[m].mean()
    assert f == pytest.approx((2000 - 1000) * 9.81 * 0.01, rel=0.02), f"contact {f:.1f} N/m"  # 105.2


def test_heavy_square_removes_few_trapped_particles(runs):
    """Particles caught where the square closes on the bed are removed (constant masses cannot
    drain them); the mass that goes is reported and small (measured 3 particles by 6 s, 0.12 %)."""
    metrics = runs[1][2000]["metrics"]
    assert 0 < metrics["particles_removed_in_closing_films"] < 20
    assert abs(metrics["mass_relative_change"]) < 0.005
    assert metrics["mass_removed_in_closing_films_kg"] == pytest.approx(-metrics["mass_relative_change"] * 250.0, rel=0.05)
