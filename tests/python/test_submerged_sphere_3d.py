"""3D fluid loads on a body (issue 3): a sphere (r = 0.075 m, 6 particles across) held
fixed 0.2 m deep in a 0.4 m cube of still water, dx = 0.025 m, 0.1 s. The fluid force is the
buoyancy rho g V = 17.34 N. Measured over 0.1 s with numerics.free_surface_images (the
default since 2026-12-17): mean -1.8 %, single rows up to 2.5 % off, lateral force up to
3.2 % of it (the Fibonacci surface of the sphere is not symmetric); without the key mean
+0.14 %, rows up to 5.6 % (acoustic ringing of the start-up): there the tank's own
contact-line error (the level sags at the walls) compensated the sphere's near-field error.
Asserted: every row within 8 %; the mean within 1 % is a strict xfail. Run for 2 s the load
drifts to 0.955-0.97 of the buoyancy: near-wall particles slide down along the sphere and
the wall's impulsive pressure rho c (u_w - u).n of that slow circulation loads its top and
unloads its bottom (docs/bodies.md, "What a fixed body's load drifts with")."""
import math

import numpy as np
import pytest

from sph_post.bodies import read_body_csv


@pytest.fixture(scope="module")
def fixed_sphere(run_scene, repo_root, tmp_path_factory):
    out = tmp_path_factory.mktemp("fixed_sphere")
    _, summary = run_scene(repo_root / "examples/submerged_sphere_3d/submerged_sphere.toml", out,
                           sets=["numerics.t_end=0.1", "output.vtk=false", "output.progress=false"])
    b = read_body_csv(out, "sphere")
    buoyancy = 1000.0 * 9.81 * 4.0 / 3.0 * math.pi * 0.075**3
    lateral = np.hypot(b["fluid_fx"], b["fluid_fy"]) / buoyancy
    return summary, np.asarray(b["fluid_fz"]) / buoyancy, lateral


def test_buoyancy_of_a_fixed_sphere_every_row_within_8_percent(fixed_sphere):
    summary, fz, lateral = fixed_sphere
    assert summary["metrics"]["fluid_particles_removed_inside_bodies"] > 0
    assert np.abs(fz - 1.0).max() < 0.08  # measured 2.5 %
    assert lateral.max() < 0.05  # measured 3.2 % (asserted before the test was split)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "mean -1.7 % over 0.1 s (2026-12-18; -1.8 % before the dry body elements and the front-only "
    "loads; -2.5 % with the clusters of wall normals seeded by weight, tried that day; +0.14 % "
    "without numerics.free_surface_images, where the tank's contact-line error compensated the "
    "sphere's own)"))
def test_buoyancy_of_a_fixed_sphere_within_1_percent(fixed_sphere):
    _, fz, _ = fixed_sphere
    assert fz.mean() == pytest.approx(1.0, rel=0.01)
