"""Falling squares (paper 5.4; issue 3) with the scheme's default numerics at dx = 0.02 m
(5 particles across the square), 4 s (the last second is evaluated: the heavy square
settles flat on its film by 2.5 s), on the example's scene (a 0.1 m square released 5 cm
above a 0.5 m x 0.5 m water column, tilted 10 deg, all three degrees of freedom free) with
its particle shifting and constant masses switched off. test_falling_squares_example.py
runs the example as it is at dx 0.01 m (the light and neutral squares meet their targets).

Targets (issue 3): density 500 settles at the Archimedes draft within 2 % in its stable
corner-down orientation (45 deg) within 3 deg; 1000 stays submerged and nearly at rest;
2000 rests on the bed with the contact force (rho_s - rho_w) g V = 98.1 N/m within 2 %.
What is met is asserted; what is missed is a strict xfail with the measured number (see
docs/bodies.md for the causes: the fluid keeps a gap of about one dx from moving bodies,
and no fluid stays under a face resting flat on the bed)."""
import numpy as np
import pytest

from sph_post import squares
from sph_post.bodies import read_body_csv
from sph_post.outputs import read_summary, read_vtk

# the solver's defaults: the example scene sets numerics.particle_shifting and
# numerics.constant_mass, which these tests (pinned before them, at a resolution where the
# shifting holds the light square flat) switch off
DEFAULTS = ["numerics.particle_shifting=0", "numerics.constant_mass=false"]
SETS = ["numerics.dx=0.02", "numerics.t_end=4.0", "output.progress=false", "output.interval=0.05"] + DEFAULTS


@pytest.fixture(scope="module")
def runs(run_scene, repo_root, tmp_path_factory):
    out = {}
    for rho in (500, 1000, 2000):
        d = tmp_path_factory.mktemp(f"square{rho}")
        cp, _ = run_scene(repo_root / "examples/falling_squares/falling_square.toml", d,
                          sets=SETS + [f"body.0.density={rho}"])
        (d / "stderr.txt").write_text(cp.stderr)
        out[rho] = d
    # the heavy square released at x = 0.4 m instead of 0.25 m: it lands 1.8 dx from the
    # left wall, after crossing the tank
    d = tmp_path_factory.mktemp("square2000_x04")
    run_scene(repo_root / "examples/falling_squares/falling_square.toml", d,
              sets=SETS + ["body.0.density=2000", "body.0.position=[0.4, 0.6]"])
    out["2000_x04"] = d
    return out


def last_second(d):
    b = read_body_csv(d, "square")
    m = b["t"] >= b["t"][-1] - 1.0
    return b, m


def test_light_square_turns_corner_down(runs):
    b, m = last_second(runs[500])
    tilt = np.abs(squares.tilt_deg(b["angle_deg"][m])).mean()
    # the flat orientation is unstable for s = 0.5: it must leave it (> 30 deg) ...
    assert tilt > 30.0, f"mean tilt {tilt:.1f} deg"


def test_light_square_tilt_within_3_deg(runs):
    """Measured: 44.1 deg over 3-4 s at dx = 0.02 m (2026-12-18, dry elements no longer seed
    the clusters of wall normals; 44.0 with the dry body elements of 2026-12-17, fifth session;
    43.6 deg before them, 41.7 deg with a first version of them: the landing is sensitive,
    the square still rocks); 40.5 deg over 5-6 s at dx 0.01 m
    (40.7 before)."""
    b, m = last_second(runs[500])
    assert abs(np.abs(squares.tilt_deg(b["angle_deg"][m])).mean() - 45.0) < 3.0


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "floats on the cushion its landing leaves: draft -13.3 % at dx 0.02 m over 3-4 s with the "
    "dry body elements (-33.4 % before; fluid clearance 1.21 dx, 1.79 before), -13.4 % at dx 0.01 m "
    "over 5-6 s (-19.3 % before)"))
def test_light_square_archimedes_draft_within_2_percent(runs):
    b, m = last_second(runs[500])
    level = 0.5 + 0.5 * 0.1 * 0.1 / 0.5  # still level plus the displaced area over the width
    centre = b["y"][m].mean()
    draft = level - (centre - 0.05 * np.sqrt(2.0))  # corner-down: apex half a diagonal below
    assert draft == pytest.approx(squares.corner_down_draft(0.5), rel=0.02)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason="the neutrally buoyant square floats at the surface (top above the water line)")
def test_neutral_square_stays_submerged_nearly_at_rest(runs):
    b, m = last_second(runs[1000])
    top = b["y"][m] + 0.05 * np.sqrt(2.0)
    assert top.max() < 0.51
    assert np.hypot(b["vx"][m], b["vy"][m]).max() < 0.05


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "with numerics.free_surface_images (the default since 2026-12-17) the square released at "
    "x = 0.25 m is still moving near the left wall at 3-4 s (x = 0.16 m, tilted 6.5 deg, up to "
    "0.29 m/s; 2026-12-18, dry elements no longer seed the wall clusters): contact 0 N/m over "
    "3-4 s (6.7 N/m the day before, 29.1 before the dry body elements, lodged against the right "
    "wall; 97.9 N/m, flat, at rest, without the key); "
    "released at six places it read within 2 % in none with the key and in one (this one) "
    "without: mean |error| 58 / 61 % (docs/bodies.md)"))
def test_heavy_square_rests_on_the_bed(runs):
    b, m = last_second(runs[2000])
    assert np.hypot(b["vx"][m], b["vy"][m]).max() < 2e-2  # measured 8e-3 m/s without the key
    lowest = b["y"][m] - 0.05 * (np.abs(np.cos(np.radians(b["angle_deg"][m]))) +
                                 np.abs(np.sin(np.radians(b["angle_deg"][m]))))
    assert np.abs(lowest).max() < 0.1 * 0.02  # touching the bed (within 0.1 dx)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "contact 0 N/m against 98.1 on 2026-12-18, still moving (6.7 N/m the day before, 29.1 before "
    "the dry body elements) with numerics.free_surface_images: the square lands tilted near a "
    "wall; 97.9 N/m without the "
    "images, from this release only (docs/bodies.md, six releases)"))
def test_heavy_square_contact_force_balances_submerged_weight(runs):
    """Measured 97.9 N/m (-0.2 %) over 3-4 s at dx 0.02 without numerics.free_surface_images
    (the wall renormalisation accepting corrections up to x4 where walls face each other);
    103.6 N/m (+5.6 %) before that, 561 N/m without the film pressure."""
    b, m = last_second(runs[2000])
    f = np.asarray(b["contact_fy"])[m].mean()
    assert f == pytest.approx((2000 - 1000) * 9.81 * 0.01, rel=0.02)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "landing history: released at x = 0.4 m the square lands tilted 30 deg at x = 0.14 m, "
    "contact 54.9 N/m (-44 %) on 2026-12-18 (54.2 N/m the day before; 107.7 N/m, +10 %, tilted 31 deg at "
    "x = 0.36 m before them) and numerics.free_surface_images; without the images it lands 1.8 "
    "dx from the left wall, held by the fluid (193.8 N/m, contact 3.7 N/m), the disordered "
    "fluid beside its lower half at 1.2-1.26 x hydrostatic (docs/bodies.md)"))
def test_heavy_square_contact_force_wherever_it_lands(runs):
    b, m = last_second(runs["2000_x04"])
    f = np.asarray(b["contact_fy"])[m].mean()
    assert f == pytest.approx((2000 - 1000) * 9.81 * 0.01, rel=0.02)


def test_square_resting_on_the_bed_from_the_start_feels_its_buoyancy(run_scene, repo_root, tmp_path):
    """The same square held flat on the bed (all degrees of freedom locked) in a fluid at
    rest from t = 0: its load is the film pressure under it plus the pressure around it.
    Measured 97.4-97.6 N/m in every half second to 2 s (-0.6 %), the fluid beside it within
    0.3 % of hydrostatic: without a landing the reading is right (the dropped square's
    error above is the fluid's state after the landing, not the load model)."""
    sets = ["numerics.dx=0.02", "numerics.t_end=2.0", "output.progress=false", "output.interval=0.05",
            "body.0.density=2000", "body.0.position=[0.25, 0.05]", "body.0.angle_deg=0",
            'body.0.locks=["x", "y", "rz"]'] + DEFAULTS
    run_scene(repo_root / "examples/falling_squares/falling_square.toml", tmp_path, sets=sets)
    b = read_body_csv(tmp_path, "square")
    t = np.asarray(b["t"])
    for lo in (0.5, 1.0, 1.5):
        m = (t >= lo) & (t < lo + 0.5)
        f = np.asarray(b["fluid_fy"])[m].mean()
        assert f == pytest.approx(1000 * 9.81 * 0.01, rel=0.01), f"{lo}-{lo + 0.5} s: {f:.2f} N/m"


def test_light_square_released_at_its_archimedes_position_keeps_it(run_scene, repo_root, tmp_path):
    """The density-500 square released free (no locks) at its floating equilibrium, corner
    down (45 deg) with its centre at the still level (the draft a sqrt(s) = half a
    diagonal), the fluid inside it removed: the scheme must hold that state. Measured over
    the last second of 3 s at dx 0.02 m: draft -0.5 % against the level read from the fluid
    (the still level 0.5 m), tilt 45.0 deg, fluid force 49.05 N/m (its weight 49.05), the
    nearest particles 0.7-0.9 dx from its faces and the element loads within 1-3 % of
    hydrostatic. Dropped from 5 cm instead (the tests above) it floats on a cushion of
    over-pressured fluid left by the impact (docs/bodies.md): the excess is the landing's,
    not the equilibrium's."""
    sets = ["numerics.dx=0.02", "numerics.t_end=3.0", "output.progress=false", "output.interval=0.5",
            "body.0.density=500", "body.0.position=[0.25, 0.5]", "body.0.angle_deg=45"] + DEFAULTS
    cp, summary = run_scene(repo_root / "examples/falling_squares/falling_square.toml", tmp_path, sets=sets)
    # the fluid touches it: clearance 0.76 dx, no void (a dropped square: 1.79 dx, all void)
    body = summary["metrics"]["bodies"]["square"]
    assert body["fluid_clearance_dx_mean_last_fifth"] < 1.0
    assert body["void_fraction_mean_last_fifth"] == 0.0
    assert "stands off" not in cp.stderr
    b = read_body_csv(tmp_path, "square")
    m = np.asarray(b["t"]) >= b["t"][-1] - 1.0
    level = squares.water_level(tmp_path)
    assert level == pytest.approx(0.5, abs=0.01)
    lowest = np.asarray(b["y"])[m].mean() - 0.05 * np.sqrt(2.0)
    assert level - lowest == pytest.approx(squares.corner_down_draft(0.5), rel=0.02)
    assert abs(np.abs(squares.tilt_deg(b["angle_deg"][m])).mean() - 45.0) < 3.0
    assert np.asarray(b["fluid_fy"])[m].mean() == pytest.approx(500 * 9.81 * 0.01, rel=0.02)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "measured at dx 0.02 m over 3 s with the dry body elements (the default since 2026-12-17, "
    "fifth session): the fluid facing the dry face is drawn in, the void shrinks from 1.5 to "
    "1.12 dx (before them it grew to 1.75 dx), but it arrives pressed against the face: the "
    "load reads 82.9 N/m against rho g a (level - bottom) = 58.8 N/m (+41 %; +8.6 % before). "
    "With numerics.wall_gap_closure = 0.03 and numerics.particle_shifting = 0.03 as well: "
    "gap 0.5 dx, load -1.3 % (docs/bodies.md, 'the landing, not the equilibrium')"))
def test_void_under_a_fixed_body_closes(run_scene, repo_root, tmp_path):
    """The cushion of a dropped body in its simplest form: the square held flat (all
    degrees of freedom locked) with its bottom 6 cm below the still level, the fluid
    around it on the lattice (0.5 dx from its sides) but one row missing under it, so that
    the nearest particles start 1.5 dx below its bottom face. Hydrostatic pressure should
    push the fluid into the void (it is at zero pressure, 6 cm under the surface): asserted
    are the gap at the end below 1 dx and the load within 2 % of the buoyancy of the
    immersed part at the level the fluid then stands at."""
    scene = (repo_root / "examples/falling_squares/falling_square.toml").read_text()
    block = "[[fluid_block]]\nmin = [0.0, 0.0]\nmax = [0.5, 0.5]\n"
    assert block in scene
    blocks = "".join(f"[[fluid_block]]\nmin = [{a}, {b}]\nmax = [{c}, {d}]\n\n" for a, b, c, d in
                     ((0.0, 0.0, 0.5, 0.42), (0.0, 0.42, 0.2, 0.5), (0.3, 0.42, 0.5, 0.5)))
    path = tmp_path / "void.toml"
    path.write_text(scene.replace(block, blocks))
    sets = ["numerics.dx=0.02", "numerics.t_end=3.0", "output.progress=false", "output.interval=0.5",
            "body.0.density=500", "body.0.position=[0.25, 0.49]", "body.0.angle_deg=0",
            'body.0.locks=["x", "y", "rz"]'] + DEFAULTS
    out = tmp_path / "out"
    run_scene(path, out, sets=sets)
    frames = sorted(out.glob("fluid_*.vtu"))
    X = read_vtk(frames[-1])["points"]
    under = (np.abs(X[:, 0] - 0.25) < 0.04) & (X[:, 1] < 0.44)
    level = squares.water_level(out)
    b = read_body_csv(out, "square")
    m = np.asarray(b["t"]) >= b["t"][-1] - 1.0
    load = np.asarray(b["fluid_fy"])[m].mean()
    gap = (0.44 - X[under, 1].max()) / 0.02
    buoyancy = 1000 * 9.81 * 0.1 * (level - 0.44)
    assert gap < 1.0, f"gap {gap:.2f} dx"
    assert load == pytest.approx(buoyancy, rel=0.02), f"load {load:.2f} N/m, buoyancy {buoyancy:.2f} N/m"


def test_void_diagnostic_of_the_dropped_squares(runs):
    """Every body row carries the fluid clearance of its wetted surface (area-weighted mean,
    in dx) and the fraction of it facing a void (clearance > 1.25 dx); summary.json has
    their means over the last fifth, and the run warns where voids cover more than a
    quarter of the wetted surface. Measured at dx 0.02 m: the dropped light square 1.79 dx,
    all of it void (the warning is printed); released at its equilibrium 0.76 dx, none
    (test above)."""
    for rho in (500, 1000, 2000):
        body = read_summary(runs[rho])["metrics"]["bodies"]["square"]
        clearance, voids = body["fluid_clearance_dx_mean_last_fifth"], body["void_fraction_mean_last_fifth"]
        assert 0.0 < clearance < 3.0 and 0.0 <= voids <= 1.0
        warned = "stands off" in (runs[rho] / "stderr.txt").read_text()
        assert warned == (voids > 0.25), (rho, clearance, voids, warned)
        b = read_body_csv(runs[rho], "square")
        assert "clearance_dx" in b and "void_fraction" in b
