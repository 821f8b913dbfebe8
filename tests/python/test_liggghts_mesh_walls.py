"""LIGGGHTS meshes as fluid walls (issue 4): a `fix mesh/surface` plate moved by
`fix move/mesh` is the bottom of a water column (examples/liggghts_moving_mesh, 0.2 m cube
of water, dx 0.025 m, plate rising at 0.05 m/s for 0.5 s).

Checks, with their tolerances:
- the fluid rises with the plate: mean particle height up by vz t within 5 %;
- the time-mean fluid load on the plate (t > 0.1 s, after the start-up pressure wave has
  crossed the column a few times) equals the water's weight within 5 % (measured 1.5 %;
  the plate is lifted at constant speed, so no inertial load; the static column at this
  coarse resolution reads +3.7 %, the kernel-sum error of P_b);
- the per-triangle loads of OUT/mesh_plate.csv add up to the plate's total in summary.json;
- the mean loads between frames (fx_mean.. of mesh_plate.csv, Solver::element_mean_loads):
  the first frame's equal its snapshot; over t > 0.1 s their average is the weight within
  3 % (measured -0.9 %) and they scatter from frame to frame by less than 0.1 of it
  (measured 0.047; the snapshots 0.26: single frames sample the column's acoustic ringing).
(stock LIGGGHTS 3.8 segfaults in fix mesh/surface with -screen none: the screen goes to a file)
"""
import json
from pathlib import Path

import numpy as np
import pytest

from sph_post import liggghts, outputs

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "liggghts_moving_mesh"
VZ, STEPS, DT = 0.05, 1000, 5e-4


@pytest.fixture(scope="module")
def piston(liggghts_exe, tmp_path_factory):
    out = tmp_path_factory.mktemp("piston")
    liggghts.run_liggghts(liggghts_exe, EXAMPLE / "in.piston", out,
                          {"vz": VZ, "steps": STEPS, "stl": EXAMPLE / "plate.stl"},
                          expect=("summary.json", "mesh_plate.csv"), timeout=600, screen="screen.txt")
    return out


def test_fluid_rises_with_the_moving_mesh(piston):
    frames = outputs.read_pvd(piston / "fluid.pvd")
    z0 = outputs.read_vtk(frames[0][1])["points"][:, 2].mean()
    z1 = outputs.read_vtk(frames[-1][1])["points"][:, 2].mean()
    t = frames[-1][0]
    assert t == pytest.approx(STEPS * DT, rel=1e-9)
    assert (z1 - z0) == pytest.approx(VZ * t, rel=0.05)


def plate_loads(piston, *columns):
    """(summary, the water's weight, mesh_plate.csv's rows, frame times, and per column the
    plate's total per frame)."""
    summary = json.loads((piston / "summary.json").read_text())
    rows = np.genfromtxt(piston / "mesh_plate.csv", delimiter=",", names=True)
    times = np.unique(rows["t"])
    totals = [np.array([rows[c][rows["t"] == t].sum() for t in times]) for c in columns]
    return summary, summary["metrics"]["fluid_mass"] * 9.81, rows, times, *totals


def test_mean_plate_load_is_the_weight_and_triangles_add_up(piston):
    summary, weight, rows, times, total = plate_loads(piston, "fz")
    assert set(rows["triangle"].astype(int)) == {0, 1}
    mean = -total[times > 0.1].mean()  # the load on the plate points down
    print(f"mean plate load {mean:.2f} N, weight {weight:.2f} N")
    assert mean == pytest.approx(weight, rel=0.05)
    assert total[-1] == pytest.approx(summary["metrics"]["walls"]["plate"]["force_N"][2], rel=1e-6)


def test_mean_plate_loads_between_frames_are_steady(piston):
    _, weight, rows, times, snap, mean = plate_loads(piston, "fz", "fz_mean")
    first = rows["t"] == times[0]
    assert np.allclose(rows["fz_mean"][first], rows["fz"][first], rtol=1e-12)
    late = times > 0.1
    print(f"mean loads: {-mean[late].mean() / weight:.4f} of the weight, scatter "
          f"{mean[late].std() / weight:.3f}; snapshots {-snap[late].mean() / weight:.4f}, "
          f"scatter {snap[late].std() / weight:.3f}")
    assert -mean[late].mean() == pytest.approx(weight, rel=0.03)
    assert mean[late].std() < 0.1 * weight
    assert mean[late].std() < snap[late].std()
