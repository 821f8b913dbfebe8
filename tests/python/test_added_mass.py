"""Added-mass instability of the explicit coupling (issue 3), measured with
examples/added_mass/light_circle.toml at dx = 0.02 m: a circle of density ratio 0.02
released in water blows up within a few steps (the blow-up is detected and reported);
with body.added_mass_coefficient = 1 it rises smoothly. The full sweep (density ratio
0.01-0.2, dx 0.02 and 0.01) is examples/added_mass/sweep.py; numbers in docs/bodies.md."""
import numpy as np

from sph_post.bodies import read_body_csv

SETS = ["numerics.dx=0.02", "body.0.density=20", "numerics.t_end=0.2", "output.progress=false"]


def test_light_body_blows_up_with_a_message_and_a_warning(run_scene, repo_root, tmp_path):
    proc, summary = run_scene(repo_root / "examples/added_mass/light_circle.toml", tmp_path,
                              sets=SETS, check=False)
    assert proc.returncode == 3
    assert "added_mass_coefficient" in proc.stderr  # the set-up warning names the remedy
    assert "blow-up at step" in proc.stderr
    assert summary["status"] == "blow_up"


def test_added_mass_stabilisation_rises_smoothly(run_scene, repo_root, tmp_path):
    _, summary = run_scene(repo_root / "examples/added_mass/light_circle.toml", tmp_path,
                           sets=SETS + ["body.0.added_mass_coefficient=1"])
    assert summary["status"] == "completed"
    b = read_body_csv(tmp_path, "circle")
    assert np.abs(np.diff(b["vx"])).max() < 0.01  # no lateral oscillation
    # it rises: buoyancy (1 - 0.02) rho g V against (m + m_a) ~ 1.02 rho V -> a <= ~0.96 g;
    # the measured rise velocity at 0.1 s is 0.25 m/s (confined tank, added mass > rho V)
    v = np.interp(0.1, b["t"], b["vy"])
    assert 0.1 < v < 0.96 * 9.81 * 0.1
