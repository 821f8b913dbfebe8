"""Mean element loads between frames (`force_mean`, `pressure_mean` in walls_*.vtp).

Each frame of the surface elements holds, besides the loads of that instant, the mean load
since the previous frame: the impulse of the three Runge-Kutta stages weighted as the
state is, dt (F_0 + F_1 + 4 F_2) / 6, over the time between the frames. A single frame
samples the acoustic ringing of the fluid (the 2D tank's wall force by up to 1.4 % between
frames 0.05 s apart without the wall renormalisation; a square resting on the bed, dx
0.005 m, by +-14 % at 22 Hz, the quarter-wave mode of the 0.5 m column); the mean does not.

Pinned here on the 2D tank at rest (the example: H = 1 m, dx = 0.02 m, 0.3 s, frames every
0.05 s):
- without the wall renormalisation the fluid exchanges momentum with the walls exactly, so
  the mean loads of all elements times the span equal -(M g dt) - dP of the fluid
  (fluid.csv) to the CSV's ten digits (measured 1.1e-10 of M g dt);
- with it (the default) the same balance holds within 0.2 % (measured 1.8e-3: the
  renormalisation does not conserve momentum exactly, docs/validation.md), and the mean
  wall force lies within 0.5 % of M g in every interval (measured +0.12 to +0.26 %).
"""
import numpy as np
import pytest

from sph_post.outputs import read_csv, read_pvd, read_vtk

G = 9.81
SETS = ["numerics.t_end=0.3", "output.interval=0.05", "output.progress=false"]


def _balance(out):
    fluid = read_csv(out / "fluid.csv")
    frames = read_pvd(out / "walls.pvd")
    rows = []
    for (t0, _), (t1, path) in zip(frames, frames[1:]):
        w = read_vtk(path)
        mean, inst = w["point_data"]["force_mean"], w["point_data"]["force"]
        i0, i1 = (int(np.argmin(np.abs(fluid["t"] - t))) for t in (t0, t1))
        mass = fluid["mass"][i1]
        dp = fluid["momentum_y"][i1] - fluid["momentum_y"][i0]
        span = t1 - t0
        rows.append(dict(impulse=mean[:, 1].sum() * span, expected=-mass * G * span - dp, weight=mass * G,
                         mean=mean[:, 1].sum(), inst=inst[:, 1].sum(), span=span,
                         pressure_mean=w["point_data"]["pressure_mean"], normal=w["point_data"]["normal"],
                         area=w["point_data"]["area"], mean_force=mean))
    return rows


@pytest.fixture(scope="module")
def tank_runs(run_scene, repo_root, tmp_path_factory):
    scene = repo_root / "examples/hydrostatic_2d/hydrostatic.toml"
    runs = {}
    for renorm in (False, True):
        out = tmp_path_factory.mktemp(f"mean_loads_renorm_{renorm}")
        run_scene(scene, out, sets=SETS + [f"numerics.wall_renormalisation={str(renorm).lower()}"])
        runs[renorm] = out
    return runs


def test_walls_csv_holds_the_mean_force_of_each_wall(tank_runs):
    out = tank_runs[True]
    walls = read_csv(out / "walls.csv")
    frames = read_pvd(out / "walls.pvd")
    assert len(walls["t"]) == len(frames)
    for k, (t, path) in enumerate(frames):
        w = read_vtk(path)
        assert walls["t"][k] == pytest.approx(t, abs=1e-9)
        total = w["point_data"]["force_mean"][:, 1].sum()
        assert walls["sides_fy_mean"][k] + walls["bottom_fy_mean"][k] == pytest.approx(total, rel=1e-8)


def test_first_frame_mean_is_the_instantaneous_load(tank_runs):
    w = read_vtk(read_pvd(tank_runs[True] / "walls.pvd")[0][1])
    assert np.array_equal(w["point_data"]["force_mean"], w["point_data"]["force"])


def test_mean_loads_balance_the_fluid_momentum_exactly_without_renormalisation(tank_runs):
    rows = _balance(tank_runs[False])
    assert len(rows) == 6
    for r in rows:
        assert abs(r["impulse"] - r["expected"]) < 1e-8 * r["weight"] * r["span"]  # measured 1.1e-10


def test_mean_loads_with_the_default_renormalisation(tank_runs):
    rows = _balance(tank_runs[True])
    assert len(rows) == 6
    for r in rows:
        assert abs(r["impulse"] - r["expected"]) < 2e-3 * r["weight"] * r["span"]  # measured 1.8e-3
        assert -r["mean"] == pytest.approx(r["weight"], rel=5e-3)  # measured +0.12 .. +0.26 %
        # pressure_mean is the mean normal load per unit area
        pm = -(r["mean_force"] * r["normal"]).sum(axis=1) / r["area"]
        assert np.allclose(r["pressure_mean"], pm, rtol=1e-9, atol=1e-6)
