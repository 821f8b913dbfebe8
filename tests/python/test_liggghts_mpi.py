"""fix sph/ale under mpirun (issue 4, "MPI: the floating-sphere case and a few-hundred-sphere
case under mpirun -np 2 against -np 1: body trajectories within a stated tolerance").

Under mpirun the fluid lives on LIGGGHTS' own sub-boxes (liggghts_fix/src/fix_sph_ale.hpp):
halo particles between ranks, spheres of ghost atoms, element pressure sums completed
between ranks that hold the same element. The two ranks split the domain with the
`processors` command so that the cut runs through the bodies and the water:

- the floating sphere of examples/liggghts_floating_spheres (3D, d = 0.2 m, 920 kg/m^3,
  dx = 0.05 m, 0.5 s) with the cut through the sphere's centre (x = 0.25 m);
- examples/liggghts_moving_mesh (a plate moved by fix move/mesh lifts a water column),
  the cut through the plate and the column;
- examples/liggghts_many_disks (2D, 264 disks of 2.5 dx rain into the tank, heavy ones
  sink, light ones float and collide, dx = 0.01 m, 0.3 s) with the cut at x = 0.5 m,
  where heavy and light disks meet.

Tolerance: the runs differ only by the order of floating-point sums (each rank adds its
own particles' parts), so positions agree to round-off amplified by the dynamics; the
measured deviations are 1e-15 m (sphere) and 7e-13 m (disks at 0.3 s, 1.4e-11 m at 0.4 s).
Two causes of larger ones were found this way: the clusters of wall normals are seeded in
list order, which followed the atoms' tags, and LIGGGHTS numbers atoms in the ranks'
creation order (1.5 cm before the order was made canonical; with the dry body elements,
whose zero-weight elements took up the seeds, 6.5e-3 m at 0.3 s, until body keys put the
element number first and dry elements stopped seeding); and the ghost cutoff was too short for LIGGGHTS' granular ghost slabs
(cutghost/2 + skin/2 + radius), so a disk 0.039 m from the cut was missing on the other
rank while its fluid was 0.027 m from it (7e-9 m at 0.3 s). Asserted: 1e-9 m, 4e-8 of the
disk diameter. The LIGGGHTS DEM alone is bit-for-bit the same on 1 and 2 ranks for this
script.
"""
import json
from pathlib import Path

import numpy as np
import pytest

from sph_post import liggghts, outputs

ROOT = Path(__file__).resolve().parents[2]
FLOATING = ROOT / "examples" / "liggghts_floating_spheres"
DISKS = ROOT / "examples" / "liggghts_many_disks"
TOL_M = 1e-9


def floating_run(exe, out, ranks):
    variables = {"rho": 920, "tend": 0.5, "threads": 1, "scene": FLOATING / "water.toml",
                 "plate": FLOATING / "plate.stl", "px": ranks, "py": 1, "pz": 1}
    liggghts.run_liggghts(exe, FLOATING / "in.floating", out, variables, ranks=ranks,
                          expect=("sphere.csv", "summary.json"), timeout=600, screen="screen.txt")
    return liggghts.read_print_csv(out / "sphere.csv"), json.loads((out / "summary.json").read_text())


def disks_run(exe, out, ranks):
    variables = {"tend": 0.3, "threads": 1, "scene": DISKS / "water.toml", "px": ranks, "py": 1}
    liggghts.run_liggghts(exe, DISKS / "in.many_disks", out, variables, ranks=ranks,
                          expect=("disks.dump", "summary.json"), timeout=900, screen="screen.txt")
    steps, dump = liggghts.read_dump(out / "disks.dump")
    # atom ids follow the ranks' creation order: match the disks by their release position
    order = np.lexsort((np.round(dump["x"][0], 9), np.round(dump["y"][0], 9)))
    return steps, {k: v[:, order] for k, v in dump.items()}, json.loads((out / "summary.json").read_text())


@pytest.fixture(scope="module")
def floating(liggghts_exe, tmp_path_factory):
    base = tmp_path_factory.mktemp("mpi_floating")
    return {n: floating_run(liggghts_exe, base / f"np{n}", n) for n in (1, 2)}


@pytest.fixture(scope="module")
def disks(liggghts_exe, tmp_path_factory):
    base = tmp_path_factory.mktemp("mpi_disks")
    return {n: disks_run(liggghts_exe, base / f"np{n}", n) for n in (1, 2)}


def test_floating_sphere_two_ranks_match_one(floating):
    (a, sa), (b, sb) = floating[1], floating[2]
    assert sb["mpi_ranks"] == 2 and sa["mpi_ranks"] == 1
    assert len(a["t"]) == len(b["t"]) == 50
    dev = max(np.max(np.abs(a[k] - b[k])) for k in ("x", "y", "z"))
    print(f"floating sphere: largest position deviation np2 vs np1 {dev:.2e} m")
    assert dev < TOL_M
    # the fluid force on the sphere (in fz: weight + fluid) and the walls' loads
    np.testing.assert_allclose(b["fz"], a["fz"], rtol=1e-9, atol=1e-9 * np.max(np.abs(a["fz"])))
    assert sb["particles"] == sa["particles"]
    for wall in ("plate", "sides"):
        np.testing.assert_allclose(sb["metrics"]["walls"][wall]["force_N"], sa["metrics"]["walls"][wall]["force_N"],
                                   rtol=1e-9, atol=1e-9)
    fa, fb = sa["metrics"]["bodies"][0]["fluid_force_N"], sb["metrics"]["bodies"][0]["fluid_force_N"]
    np.testing.assert_allclose(fb, fa, rtol=1e-9, atol=1e-9)
    # the sphere is in the water: a fluid force of the order of its weight
    assert 20.0 < fa[2] < 60.0


def test_many_disks_two_ranks_match_one(disks):
    (sa, a, ma), (sb, b, mb) = disks[1], disks[2]
    dev = np.hypot(a["x"] - b["x"], a["y"] - b["y"]).max(axis=1)
    print("many disks: largest deviation np2 vs np1 per 0.05 s [m]:", " ".join(f"{d:.1e}" for d in dev[::5]))
    assert dev.max() < TOL_M


def test_many_disks_on_two_ranks_keep_their_bookkeeping(disks):
    (sa, a, ma), (sb, b, mb) = disks[1], disks[2]
    assert a["x"].shape == b["x"].shape == (31, 264)
    np.testing.assert_array_equal(sa, sb)
    # the disks moved: they fell into the water, the heavy ones below the light ones
    assert np.max(a["y"][0] - a["y"][-1]) > 0.1
    heavy = a["x"][0] < 0.5 - 1e-9
    assert np.mean(a["y"][-1][heavy]) < np.mean(a["y"][-1][~heavy])
    assert mb["mpi_ranks"] == 2
    assert mb["particles"] == ma["particles"] == 4000
    assert mb["metrics"]["fluid_mass"] == pytest.approx(ma["metrics"]["fluid_mass"], rel=1e-12)
    assert len(mb["metrics"]["bodies"]) == len(ma["metrics"]["bodies"]) == 264


def test_moving_mesh_two_ranks_match_one(liggghts_exe, tmp_path):
    """The piston of examples/liggghts_moving_mesh (a fix move/mesh plate lifting a water
    column, 0.25 s) with the processor grid 2 x 1 x 1 cutting the plate and the column: the
    moving mesh is gathered whole on every rank at each coupling."""
    example = ROOT / "examples" / "liggghts_moving_mesh"
    loads = {}
    for ranks in (1, 2):
        out = tmp_path / f"np{ranks}"
        liggghts.run_liggghts(liggghts_exe, example / "in.piston", out,
                              {"stl": example / "plate.stl", "steps": 500, "px": ranks, "py": 1, "pz": 1},
                              ranks=ranks, expect=("summary.json", "mesh_plate.csv"), timeout=600,
                              screen="screen.txt")
        rows = np.genfromtxt(out / "mesh_plate.csv", delimiter=",", names=True)
        summary = json.loads((out / "summary.json").read_text())
        loads[ranks] = (rows, summary)
    (a, sa), (b, sb) = loads[1], loads[2]
    assert sb["mpi_ranks"] == 2
    assert len(a) == len(b) > 2
    np.testing.assert_array_equal(a["triangle"], b["triangle"])
    scale = np.max(np.abs(a["fz"]))
    assert scale > 10.0  # the column's weight, 0.2^3 m^3 of water: 78.5 N on two triangles
    dev = np.max(np.abs(a["fz"] - b["fz"])) / scale
    dev_mean = np.max(np.abs(a["fz_mean"] - b["fz_mean"])) / scale
    print(f"moving mesh: largest triangle load deviation np2 vs np1 {dev:.1e} of {scale:.1f} N, "
          f"of the mean loads between frames {dev_mean:.1e}")
    assert dev < 1e-9
    assert dev_mean < 1e-9
    # the elements' mean loads in the last VTK frame, gathered from both ranks, sum to the
    # same per wall (plate and sides) as on one rank
    sums = {}
    for ranks in (1, 2):
        frame = outputs.read_pvd(tmp_path / f"np{ranks}" / "walls.pvd")[-1][1]
        e = outputs.read_vtk(frame)
        owner = e["point_data"]["owner"].astype(int)
        sums[ranks] = np.array([e["point_data"]["force_mean"][owner == k].sum(axis=0) for k in (0, 1)])
    np.testing.assert_allclose(sums[2], sums[1], rtol=1e-9, atol=1e-9 * scale)
    np.testing.assert_allclose(sb["metrics"]["walls"]["plate"]["force_N"], sa["metrics"]["walls"]["plate"]["force_N"],
                               rtol=1e-9, atol=1e-9 * scale)
