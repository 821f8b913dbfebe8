"""Ice floes at a row of bridge piers (examples/ice_floes_at_piers; DESIGN.md section 6): the
example's geometry, and its LIGGGHTS pipeline (fix sph/ale with the piers as a mesh wall) at
the instant the current starts, where the loads on the piers have closed forms.

At t = 0 the water stands at the hydrostatic pressure rho0 g (H - z) and moves at U towards
the piers. Each side face of a pier (parallel to the current) carries the hydrostatic thrust
0.5 rho0 g H^2 b. The upstream face meets the current head on: the boundary Riemann problem
(linearised, DESIGN.md 3) raises its pressure by the acoustic impedance, p* = p + rho0 c0 U,
so the face carries (0.5 rho0 g H^2 + rho0 c0 U H) b. The downstream face, from which the
water moves away, reads p - rho0 c0 U < 0, clipped at wall_min_pressure = 0: nothing.
Measured 2026-12-25 (dx 0.04 m, H 0.24 m, b 0.12 m, c0 16 m/s, U 0.4 m/s): side faces
33.82 N against 33.90 (-0.25 %), upstream face 229.4 N against 218.2 (+5.1 %: the corner
particles see the side faces too), downstream 0.

The full run (floes drifting onto the piers for seconds) costs tens of minutes on this
machine; its numbers are in docs/validation.md.
"""
import importlib.util
import json
import os

import numpy as np
import pytest

from sph_post import piers
from sph_post.outputs import read_csv

RHO0, G, C0 = 1000.0, 9.81, 16.0


@pytest.fixture(scope="module")
def run_py(repo_root):
    spec = importlib.util.spec_from_file_location("piers_run", repo_root / "examples/ice_floes_at_piers/run.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_pier_boxes_open_at_the_foot_face_outwards(run_py):
    tris = run_py.box_triangles((1.0, 2.0, 0.0), (1.2, 2.1, 0.5), bottom=False)
    assert len(tris) == piers.TRIANGLES_PER_PIER
    centre = np.array([1.1, 2.05, 0.25])
    for a, b, c in tris:
        n = np.cross(b - a, c - a)
        assert np.dot(n, (a + b + c) / 3.0 - centre) > 0.0  # outward
    # closed (with its bottom) it encloses its volume: sum of signed tetrahedra
    vol = sum(np.dot(a, np.cross(b, c)) / 6.0 for a, b, c in run_py.box_triangles((1.0, 2.0, 0.0), (1.2, 2.1, 0.5)))
    assert vol == pytest.approx(0.2 * 0.1 * 0.5, rel=1e-12)


@pytest.mark.parametrize("s", [0.5, 0.92, 0.3])
def test_floes_start_at_their_archimedes_draft(run_py, s):
    d, H = 0.2, 0.3
    R = 0.5 * d
    z = run_py.floating_centre_height(H, d, s)
    h = H - (z - R)  # submerged cap
    assert h * h * (3 * R - h) / (4 * R ** 3) == pytest.approx(s, rel=1e-10)
    if s == 0.5:
        assert z == pytest.approx(H, abs=1e-12)


@pytest.fixture(scope="module")
def start(repo_root, liggghts_exe, tmp_path_factory):
    """Two piers, one row of floes appearing at 0.01 s, run to 0.02 s."""
    out = tmp_path_factory.mktemp("piers_start")
    env = dict(os.environ, LIGGGHTS_EXE=str(liggghts_exe), OMP_NUM_THREADS="1")
    import subprocess
    import sys
    cmd = [sys.executable, str(repo_root / "examples/ice_floes_at_piers/run.py"), "--out", str(out),
           "--piers", "2", "--rows", "1", "--t-end", "0.02", "--spin-up", "0.01", "--frame", "0.01",
           "--dtout", "0.005"]
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-3000:]
    return out, json.loads((out / "params.json").read_text())


def test_the_fluid_inside_the_piers_is_removed(start):
    out, prm = start
    summary = json.loads((out / "summary.json").read_text())
    dx, H, W, L = prm["dx"], prm["depth"], prm["width"], prm["length"]
    # the lattice of the water block, and the points inside a pier or within dx/4 of it
    x = (np.arange(round(L / dx)) + 0.5) * dx
    y = (np.arange(round(W / dx)) + 0.5) * dx
    z = (np.arange(round(H / dx)) + 0.5) * dx
    X, Y, Z = np.meshgrid(x, y, z, indexing="ij")
    p = np.stack([X.ravel(), Y.ravel(), Z.ravel()], axis=1)
    inside = np.zeros(len(p), bool)
    for lo, hi in prm["pier_boxes"]:
        lo, hi = np.array(lo), np.array(hi)
        outside = np.maximum(np.maximum(lo - p, p - hi), 0.0)  # distance to the box, per axis
        inside |= np.linalg.norm(outside, axis=1) < 0.25 * dx
    expected = int(inside.sum())
    assert expected == 2 * 4 * 3 * 6  # 4 x 3 lattice columns per pier, 6 layers
    assert summary["metrics"]["fluid_particles_removed_inside_walls"] == expected


def test_loads_on_the_piers_when_the_current_starts(start):
    out, prm = start
    m = read_csv(out / "mesh_piers.csv")
    first = m["t"] == 0.0
    tri = m["triangle"][first].astype(int)
    fx, fy = m["fx"][first], m["fy"][first]
    H, b, U = prm["depth"], prm["pier_width"], prm["speed"]
    side = 0.5 * RHO0 * G * H * H * b
    front = side + RHO0 * C0 * U * H * b
    # run.py's faces, 2 triangles each: +z (0, 1), -y (2, 3), +y (4, 5), -x (6, 7), +x (8, 9)
    for k in range(prm["piers"]):
        face = lambda j: (tri >= 10 * k + j) & (tri < 10 * k + j + 2)  # noqa: E731
        assert fy[face(2)].sum() == pytest.approx(side, rel=0.01)
        assert fy[face(4)].sum() == pytest.approx(-side, rel=0.01)
        assert fx[face(6)].sum() == pytest.approx(front, rel=0.08)
        assert abs(fx[face(8)].sum()) < 1e-9 * front
        assert np.all(fx[face(0)] == 0.0) and np.all(fy[face(0)] == 0.0)  # the top is dry


def test_the_floes_appear_floating_on_the_surface(start):
    out, prm = start
    r = piers.analyse(out, levels=False)
    assert r["floes"] == prm["floes"] > 0
    assert r["loads"]["floes"][-1] == prm["floes"]
    assert r["passed"] == 0 and r["final_upstream"] == prm["floes"]
    summary = json.loads((out / "summary.json").read_text())
    assert summary["metrics"]["fluid_particles_removed_inside_bodies"] > 0
