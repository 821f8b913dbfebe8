"""Open boundaries through the LIGGGHTS fix (examples/liggghts_drifting_disk): a light disk
(2D, r 0.05 m, 500 kg/m^3) released 5 cm above a channel flow (0.4 m deep, 0.5 m/s; inflow
at x = 0 creates particles, outflow at x = 2 m removes them) drifts downstream, as a
LIGGGHTS atom through fix sph/ale and as a standalone rigid body on the same scene file.
Target (issue 4, "the same falling sphere as a LIGGGHTS atom and as a standalone rigid
body: trajectories within 1 %"), here with the fluid flowing in and out: max
|x - x_standalone| within 1 % of the drift, with the fix's default coupling (every 1: one
fluid step per DEM step, the paper's rule; measured 0.40 % over 1 s on 2026-12-18). The
sub-cycled coupling (every 4) adds its own error: 1.87 % (0.60 % before dry body elements
stopped seeding the clusters of wall normals; test_liggghts_fix.py pins every 1 / 4 / 16 on
the falling disk). Under `mpirun -np 2` (LIGGGHTS cuts the channel at x = 1 m, inflow and
outflow on different ranks) the every-4 run gives the same trajectory as on one rank
(measured: 4e-11 m at 1 s).
"""
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from sph_post import bodies, liggghts

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "liggghts_drifting_disk"
TEND = 1.0
X0, Y0 = 0.4, 0.5


def fix_run(liggghts_exe, out, every, ranks=None):
    liggghts.run_liggghts(liggghts_exe, EXAMPLE / "in.drifting_disk", out,
                          {"scene": EXAMPLE / "water.toml", "tend": TEND, "every": every},
                          expect=("disk.csv", "summary.json"), timeout=600, ranks=ranks)
    return liggghts.read_print_csv(out / "disk.csv"), json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def one_rank(liggghts_exe, tmp_path_factory):
    return fix_run(liggghts_exe, tmp_path_factory.mktemp("fix_np1"), every=4)


def test_drifting_disk_through_the_fix_matches_the_standalone_body(liggghts_exe, run_scene, tmp_path):
    traj, summary = fix_run(liggghts_exe, tmp_path / "fix", every=1)
    _, s = run_scene(EXAMPLE / "water.toml", tmp_path / "standalone",
                     sets=[f"numerics.t_end={TEND}", "body.0.type=circle", "body.0.name=disk",
                           "body.0.radius=0.05", f"body.0.position=[{X0},{Y0}]", "body.0.density=500",
                           "output.progress=false", "output.vtk=false"])
    ref = bodies.read_body_csv(tmp_path / "standalone", "disk")
    assert traj["t"][-1] == pytest.approx(TEND, abs=1e-9)
    # the disk drifted with the current (0.33 m in 1 s) and floats
    assert 0.2 < ref["x"][-1] - X0 < 0.5 * TEND
    assert 0.38 < ref["y"][-1] < 0.46
    dev = liggghts.trajectory_deviation(traj["t"], traj["x"], ref["t"], ref["x"], X0)
    print(f"max |dx| / drift = {dev:.5f}")
    assert dev < 0.01
    # the open boundaries passed the same particles in both (to the rows that differ by
    # the fluid steps: one per DEM step in the fix)
    ob_fix = summary["metrics"]["open_boundaries"]
    ob_ref = s["metrics"]["open_boundaries"]
    for name in ("inlet", "outlet"):
        assert ob_fix[name]["particles"] == pytest.approx(ob_ref[name]["particles"], rel=0.02)
    assert abs(s["metrics"]["open_boundary_mass_balance_error"]) < 1e-10


def test_drifting_disk_two_ranks_match_one_rank(one_rank, liggghts_exe, tmp_path):
    if shutil.which("mpirun") is None:
        pytest.fail("mpirun not found: scripts/setup.sh installs openmpi-bin", pytrace=False)
    traj1, s1 = one_rank
    traj2, s2 = fix_run(liggghts_exe, tmp_path / "fix_np2", every=4, ranks=2)
    assert s2["mpi_ranks"] == 2
    np.testing.assert_allclose(traj2["t"], traj1["t"], rtol=0, atol=1e-12)
    assert np.max(np.abs(np.asarray(traj2["x"]) - traj1["x"])) < 1e-9
    assert np.max(np.abs(np.asarray(traj2["y"]) - traj1["y"])) < 1e-9
    for name in ("inlet", "outlet"):
        assert s2["metrics"]["open_boundaries"][name]["particles"] == s1["metrics"]["open_boundaries"][name]["particles"]
