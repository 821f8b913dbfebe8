"""3D fluid loads on a body (issue 3): a sphere (r = 0.075 m, 6 particles across) held
fixed 0.2 m deep in a 0.4 m cube of still water, dx = 0.025 m, 0.1 s. The fluid force is the
buoyancy rho g V = 17.34 N. Measured over 0.1 s: mean +0.14 %, single rows up to 5.6 % off
(acoustic ringing of the start-up), lateral force up to 3.3 % of it (the Fibonacci surface
of the sphere is not symmetric)."""
import math

import numpy as np
import pytest

from sph_post.bodies import read_body_csv


def test_buoyancy_of_a_fixed_sphere(run_scene, repo_root, tmp_path):
    _, summary = run_scene(repo_root / "examples/submerged_sphere_3d/submerged_sphere.toml", tmp_path,
                           sets=["numerics.t_end=0.1", "output.vtk=false", "output.progress=false"])
    assert summary["metrics"]["fluid_particles_removed_inside_bodies"] > 0
    b = read_body_csv(tmp_path, "sphere")
    buoyancy = 1000.0 * 9.81 * 4.0 / 3.0 * math.pi * 0.075**3
    fz = np.asarray(b["fluid_fz"])
    assert fz.mean() == pytest.approx(buoyancy, rel=0.01)
    assert np.abs(fz / buoyancy - 1.0).max() < 0.08
    lateral = np.hypot(b["fluid_fx"], b["fluid_fy"])
    assert lateral.max() < 0.05 * buoyancy
