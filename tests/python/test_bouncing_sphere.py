"""Bouncing sphere without fluid (paper 5.1; issue 3): hard-sphere impulse contact with a
plane, e = 0.8, radius 0.05 m, bottom 0.5 m above the plane, dx = 0.005 m.

Target: every rebound height and every impact time within 1 % of the analytic values
e^(2n) h0 and t_0 (1 + 2 e (1 - e^n)/(1 - e)) until the rebound drops below dx. Measured:
impact times to 1e-12 (the time of impact is solved inside the step), rebound heights to
5e-5 relative (the apex falls between output rows)."""
import math

import pytest

from sph_post.bodies import bounce_reference, read_body_csv, read_contacts_csv, rebound_heights

H0, E, G, R, DX = 0.5, 0.8, 9.81, 0.05, 0.005


@pytest.fixture(scope="module")
def bounce(run_scene, repo_root, tmp_path_factory):
    out = tmp_path_factory.mktemp("bouncing_sphere")
    _, summary = run_scene(repo_root / "examples/bouncing_sphere/bouncing_sphere.toml", out,
                           sets=["output.vtk=false"])
    return out, summary


def test_runs_without_fluid_cost(bounce):
    _, summary = bounce
    assert summary["status"] == "completed"
    assert summary["particles"] == 0


def test_impact_times_and_rebound_heights_within_1_percent(bounce):
    out, _ = bounce
    impacts = [r["t_impact"] for r in read_contacts_csv(out)]
    # rebounds above dx: h0 e^(2n) >= dx  ->  n <= ln(dx/h0) / (2 ln e)
    n_resolved = int(math.floor(math.log(DX / H0) / (2 * math.log(E))))
    assert n_resolved == 10
    assert len(impacts) >= n_resolved + 1, f"only {len(impacts)} impacts recorded"
    t_ref, h_ref = bounce_reference(H0, E, G, n_resolved + 1)
    for n in range(n_resolved + 1):
        assert impacts[n] == pytest.approx(t_ref[n], rel=0.01), f"impact {n}"
    b = read_body_csv(out, "sphere")
    heights = rebound_heights(b["t"], b["z"] - R, impacts[: n_resolved + 1])
    assert len(heights) == n_resolved
    for n, h in enumerate(heights):
        assert h == pytest.approx(h_ref[n], rel=0.01), f"rebound {n + 1}"


def test_step_size_does_not_change_the_bounce(run_scene, repo_root, tmp_path):
    """The time of impact is solved inside the step: a 10x larger step gives the same
    impacts (within 1e-6 s) as long as it resolves the flight between two impacts."""
    _, _ = run_scene(repo_root / "examples/bouncing_sphere/bouncing_sphere.toml", tmp_path,
                     sets=["output.vtk=false", "numerics.max_dt=0.01", "numerics.t_end=2.0"])
    impacts = [r["t_impact"] for r in read_contacts_csv(tmp_path)]
    t_ref, _ = bounce_reference(H0, E, G, 5)
    for n in range(5):
        assert impacts[n] == pytest.approx(t_ref[n], abs=1e-6)


def test_sphere_settles_on_the_plane(run_scene, repo_root, tmp_path):
    """The resting-contact limit of the hard-sphere model: impacts slower than
    v_r = sqrt(2 g 0.1 dx) = 0.099 m/s no longer bounce, and the sphere comes to rest on the
    plane (analytic end of the bouncing: t_0 (1 + e)/(1 - e) = 2.87 s) with the mean contact
    force equal to its weight and an overlap of the slop (1e-3 dx)."""
    _, summary = run_scene(repo_root / "examples/bouncing_sphere/bouncing_sphere.toml", tmp_path,
                           sets=["output.vtk=false", "numerics.t_end=4.0"])
    impacts = read_contacts_csv(tmp_path)
    assert all(r["approach_speed"] > math.sqrt(2 * G * 0.1 * DX) for r in impacts)
    t_rest = math.sqrt(2 * H0 / G) * (1 + E) / (1 - E)
    assert impacts[-1]["t_impact"] < t_rest
    b = read_body_csv(tmp_path, "sphere")
    rest = b["t"] > 3.5
    assert abs(b["vz"][rest]).max() < 1e-9
    assert abs(b["z"][rest] - R).max() <= 1e-3 * DX + 1e-12
    body = summary["metrics"]["bodies"]["sphere"]
    weight = body["mass_kg"] * G
    assert body["contact_force_mean_last_fifth_N"][2] == pytest.approx(weight, rel=1e-6)
