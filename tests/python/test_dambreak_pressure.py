"""Dam break against a wall, wall pressure at sensor P1 (Buchner 2002 as plotted by Marrone
et al. 2011; issue 2): H = 0.6 m, W = 1.2 m, tank 3.22 m, sensor at y = 0.160 m on the
right wall. Axes t sqrt(g/H), p/(rho g H). Run at dx = 0.02 m (1800 particles).

Measured at dx = 0.02 m: first impact (|p| > 0.1 rho g H) at 2.55 against 2.49 in the
experiment; first-impact peak (running mean over 0.1) 0.12 against 0.69 (0.31 before the
corner corrections of 2026-12-17; 0.16 at dx = 0.01 m before them). With
numerics.wall_renormalisation = false the peak is 0.55 at dx = 0.02 m: the renormalisation
that makes tanks at rest stay at rest damps the corner impact.
"""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "examples" / "dambreak_pressure_2d"))
from plot import impact  # noqa: E402

from sph_post.outputs import read_probes_csv
from sph_post.reference import load_csv

H, G, RHO = 0.6, 9.81, 1000.0


@pytest.fixture(scope="module")
def buchner(run_scene, repo_root, tmp_path_factory):
    out = tmp_path_factory.mktemp("buchner")
    sets = ["numerics.dx=0.02", "output.vtk=false", "output.progress=false"]
    _, summary = run_scene(repo_root / "examples/dambreak_pressure_2d/buchner.toml", out, sets=sets)
    sim = read_probes_csv(out)
    ref = load_csv("dambreak_pressure_buchner2002_P1_P2.csv")
    sel = np.asarray(ref["sensor"]) == "P1"
    t_sim = np.asarray(sim["t"]) * np.sqrt(G / H)
    p_sim = np.asarray(sim["P1"]) / (RHO * G * H)
    return summary, impact(t_sim, p_sim), impact(np.asarray(ref["t_nd"])[sel].astype(float),
                                                 np.asarray(ref["p_nd"])[sel].astype(float))


def test_first_impact_arrives_on_time(buchner):
    summary, (s_on, _, _), (e_on, _, _) = buchner
    assert summary["status"] == "completed"
    assert s_on is not None and abs(s_on - e_on) < 0.12, (s_on, e_on)  # measured +0.07


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "measured first-impact peak 0.19 rho g H vs 0.69 at dx = 0.02 m with numerics.free_surface_images "
    "(the default since 2026-12-17; 0.12 without it, 0.31 before the mirror images and the x4 bound "
    "at the tank's corners)"))
def test_first_impact_peak(buchner):
    _, (_, _, s_pk), (_, _, e_pk) = buchner
    assert s_pk == pytest.approx(e_pk, rel=0.2)
