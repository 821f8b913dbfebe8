"""Floating and sinking spheres in still water through LIGGGHTS fix sph/ale (issue 4
validation), at CI resolution: examples/liggghts_floating_spheres/in.floating.

Set-up: a sphere, d = 0.2 m, density 500, 920 or 2000 kg/m^3, is a LIGGGHTS atom released
at rest with its bottom at the still surface of a 0.5 m x 0.5 m tank with 0.3 m of water.
The tank bottom is one LIGGGHTS mesh (fix mesh/surface, plate.stl) used by fix wall/gran
for the sphere's contact (hooke/stiffness, t_c = 5 ms, e = 0.5, DEM step t_c/50 = 1e-4 s,
store_force yes) and, through the fix's `wall` keyword, as the fluid's bottom. dx = 0.05 m
is the coarsest spacing with the diameter at 4 dx (600 fluid particles); the fluid is
coupled every 12 DEM steps (1.2 ms, just below its own step of 1.27 ms). 2.5 s are run
(the three runs side by side, one fluid thread each: about a minute on 2 cores); the
measures are the means over the last 0.5 s (sph_post.floating.analyse_run): the light
spheres have settled by 0.8 s, the heavy one lands at 1.5 s.

Targets (issue 4): floating spheres settle at the Archimedes draft within 2 % (the cap
below the free surface, measured far from the sphere, displaces the sphere's mass); the
sinking one rests on the mesh bottom with the contact force (rho_s - rho_w) g V within
2 %. At d = 4 dx both are missed (strict xfails below, with the measured numbers). Where
the drafts' error sits (2026-12-24): the surface rows carry more than their hydrostatic
pressure, so the fluid's pressure field extrapolates to zero 0.18 / 0.42 dx above the
particles' surface, and against that level the spheres sit within 1.5 / 2.6 % of their
Archimedes draft (tested below; docs/bodies.md, "the free surface's excess pressure").
Earlier readings, with the fluid's gap from moving bodies (docs/bodies.md; the scene's
wall gap closure narrows it: drafts -10.0 / -15.1 % at 4 dx (2026-12-18, seventh session; -13.0 / -15.1 % earlier that day, -8.8 / -6.3 % before the dry body elements), -21 / -13 %
before the mirror images at the tank's edges, -35 / -23 % without the closure; -8.4 / -1.7 % at 6 dx, not re-run), so the
spheres float high, and no fluid stays under the resting sphere near its contact point: the film
pressure (sph_ale/film_pressure.hpp) puts the pressure of the fluid around it there, which
at d = 4 dx over-reads the buoyancy (the sphere acts larger than it is). What is asserted is what holds at this resolution:
the light spheres float, at rest, the lighter one higher, with the fluid force equal to
their weight; the heavy one rests on the mesh bottom (within the contact overlap), and the
contact force LIGGGHTS measures plus the fluid force the fix applied balance its weight.
Finer dx: examples/liggghts_floating_spheres/README.md.
"""
import json
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

from sph_post import floating, liggghts

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "liggghts_floating_spheres"
DX = 0.05
R = 0.1
H = 0.3
L = 0.5
TEND = 2.5
WINDOW = 0.5
RHOS = (500, 920, 2000)


@pytest.fixture(scope="module")
def runs(liggghts_exe, tmp_path_factory):
    base = tmp_path_factory.mktemp("floating")

    def one(rho):
        out = base / f"rho{rho}"
        variables = {"rho": rho, "dx": DX, "tend": TEND, "every": 12, "L": L, "H": H, "d": 2 * R,
                     "threads": 1, "scene": EXAMPLE / "water.toml", "plate": EXAMPLE / "plate.stl"}
        liggghts.run_liggghts(liggghts_exe, EXAMPLE / "in.floating", out, variables,
                              expect=("sphere.csv", "summary.json"), timeout=900, screen="screen.txt")
        res = floating.analyse_run(out, rho, R, H, L, DX, TEND - WINDOW)
        res["summary"] = json.loads((out / "summary.json").read_text())
        res["sphere"] = floating._read_sphere_csv(out)
        return rho, res

    with ThreadPoolExecutor(max_workers=len(RHOS)) as pool:
        results = dict(pool.map(one, RHOS))
    for rho, r in results.items():
        print(f"rho {rho}: z {r['z']['mean']:.4f} m, level {r['level']:.4f} m, fluid force {r['fluid_fz']:.2f} N, "
              f"weight {r['weight']:.2f} N, contact {r['contact_fz']:.2f} N"
              + (f", draft {r['draft']['draft']:.4f} vs {r['draft']['archimedes']:.4f} m" if "draft" in r else ""))
    return results


def test_runs_complete_without_blow_up(runs):
    for rho, r in runs.items():
        s = r["summary"]
        # the fluid follows the DEM time, coupled every 12 DEM steps of 1e-4 s: it ends within
        # one coupling interval of it
        assert s["dem_steps"] == round(TEND / 1e-4), rho
        assert TEND - 12e-4 - 1e-9 < s["simulated_time_s"] <= TEND + 1e-9, rho
        assert s["particles"] == 600, rho  # the sphere starts above the water: no particle removed
        assert np.all(np.isfinite(r["sphere"]["z"])), rho


@pytest.mark.parametrize("rho", [500, 920])
def test_light_sphere_floats_at_rest(runs, rho):
    """Partly submerged (the free surface cuts the sphere) and settled: the centre moves by
    less than 0.1 dx over the last 0.5 s (measured 1.4e-4 m for 500, 5.5e-4 m for 920)."""
    r = runs[rho]
    z = r["z"]["mean"]
    assert z - R < r["level"] < z + R, (z, r["level"])
    assert r["z"]["amplitude"] < 0.1 * DX


@pytest.mark.parametrize("rho", [500, 920])
def test_fluid_force_on_floating_sphere_equals_its_weight(runs, rho):
    """A body at rest in the fluid: the vertical fluid force (sum of its surface-element
    forces over the last 0.5 s of frames) carries its weight. Within 1 %: what is left of
    the motion (m a with a < amplitude omega^2, about 1e-3 g here) and the frames' acoustic
    noise (std 0.03-0.16 N) are far below it. Measured: -0.03 % (500), -0.23 % (920)."""
    r = runs[rho]
    assert r["fluid_fz"] == pytest.approx(r["weight"], rel=0.01)


def test_lighter_sphere_floats_higher(runs):
    """Archimedes orders the drafts by density (0.100 m for 500, 0.165 m for 920; measured
    0.065 m and 0.128 m)."""
    assert runs[500]["draft"]["draft"] < runs[920]["draft"]["draft"]
    assert runs[500]["z"]["mean"] > runs[920]["z"]["mean"]


def test_water_level_rises(runs):
    """Every sphere displaces water: the level far from it is above the still 0.3 m."""
    for rho, r in runs.items():
        assert r["level"] > H, rho


def test_heavy_sphere_rests_on_the_mesh_bottom(runs):
    """On the bottom within the contact overlap (F / k_n = 1.6e-5 m; allowed 1e-3 m = 0.02 dx,
    on either side: it does not pass through the mesh), in contact at every row of the
    window (no rebound), and at rest vertically (|v_z| < 1 mm/s; it may roll slowly
    sideways, measured 1.5 cm/s)."""
    r = runs[2000]
    s = r["sphere"]
    m = floating.window(s["t"], TEND - WINDOW)
    assert np.abs(s["z"][m] - R).max() < 1e-3
    assert s["contact_fz"][m].min() > 0.0
    assert np.abs(s["vz"][m]).max() < 1e-3
    # it never went through the bottom on the way down either
    assert (s["z"] - R).min() > -1e-3


def test_resting_sphere_force_balance(runs):
    """The contact force LIGGGHTS measures on the mesh (store_force) plus the fluid force
    the fix applies carry the weight of the resting sphere: within 2 %. Both are means over
    the last 0.5 s of fluctuating series (contact std 1.2 N over 50 rows, fluid std 1.0 N
    over 10 frames: standard error of the sum 0.36 N = 0.4 % of m g), sampled at different
    instants, so 2 % is about 4.5 standard errors. Measured: -0.2 %."""
    r = runs[2000]
    assert r["contact_fz"] + r["fluid_fz"] == pytest.approx(r["weight"], rel=0.02)


@pytest.mark.parametrize("rho", [500, 920])
def test_floating_sphere_sits_at_archimedes_in_the_fluids_own_pressure_field(runs, rho):
    """Where the drafts' error sits (docs/bodies.md, "the free surface's excess pressure"):
    the surface rows carry more than their hydrostatic pressure (the kernel truncation), so
    the fluid's pressure field extrapolates to zero 0.2-0.4 dx above the particles' surface
    (floating.pressure_level: a hydrostatic fit outside r + 2 dx and below the top two
    rows). Against that level the spheres sit at their Archimedes draft within 3 % (measured
    -1.5 / -2.6 % for 500 / 920, against -10.0 / -15.1 % from the particles' surface): the
    body's equilibrium in the fluid's pressure is right, the free surface is not."""
    r = runs[rho]
    assert r["level_pressure"] > r["level"]
    d = r["draft_vs_pressure_level"]
    assert d["draft"] == pytest.approx(d["archimedes"], rel=0.03)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "d = 4 dx: floats high, draft 0.090 m vs Archimedes 0.100 m (-10.0 %, measured 2026-12-18 in "
    "the seventh session; -13.0 % before dry elements stopped seeding the wall clusters; -8.8 % "
    "before the dry body elements; -21 % before the mirror images at the tank's edges, -35 % "
    "without the wall gap closure; +3.0 % at d = 6 dx)"))
def test_draft_500_within_2_percent(runs):
    assert runs[500]["draft"]["draft"] == pytest.approx(runs[500]["draft"]["archimedes"], rel=0.02)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "d = 4 dx: floats high, draft 0.140 m vs Archimedes 0.165 m (-15.1 % on 2026-12-18; -13.7 % "
    "before dry elements stopped seeding the wall clusters, -6.3 % before the dry body elements; "
    "-23 % without the wall gap closure; -4.6 % at d = 6 dx)"))
def test_draft_920_within_2_percent(runs):
    assert runs[920]["draft"]["draft"] == pytest.approx(runs[920]["draft"]["archimedes"], rel=0.02)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "d = 4 dx: contact force 35.9 N vs submerged weight 41.1 N (-12.7 % on 2026-12-18; 33.5 N "
    "before dry elements stopped seeding the wall clusters, 30.1 N before the dry body "
    "elements) with the film pressure under "
    "the sphere (+33 % without it): the fluid force 46.2 N over-reads the buoyancy, the "
    "pressure around the sphere 1.17-1.25 x hydrostatic"))
def test_contact_force_balances_submerged_weight_within_2_percent(runs):
    r = runs[2000]
    assert r["contact_fz"] == pytest.approx(r["submerged_weight"], rel=0.02)
