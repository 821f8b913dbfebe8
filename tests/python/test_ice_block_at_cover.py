"""A floating block at the upstream edge of a stationary cover (examples/ice_block_at_cover;
DESIGN.md section 6): the criteria as coded against the reference table, and the block at
CI resolution on either side of them.

The criteria (python/sph_post/ice_cover.py) are those of
data/reference/ice_block_stability_criteria.csv, whose caveat says they are quoted from
memory of the literature; the example therefore checks only that a block well below both
stays and one well above both is drawn under, and reports where between them ours changes.
"""
import importlib.util

import numpy as np
import pytest

from sph_post import ice_cover
from sph_post.bodies import read_body_csv


def test_criteria_match_the_reference_table():
    ref = ice_cover.reference_table()
    for th, fa, fp in zip(ref["t_over_H"], ref["FD_Ashton_1974"], ref["FD_Pariset_Hausser_1961"]):
        assert ice_cover.froude_ashton(th) == pytest.approx(fa, abs=1e-4)
        assert ice_cover.froude_pariset_hausser(th) == pytest.approx(fp, abs=1e-4)
    # the velocities the table derives for s = 0.92: V / sqrt(g H) = F_D sqrt((1 - s) t/H)
    th = ref["t_over_H"]
    assert np.allclose(ref["FD_Ashton_1974"] * np.sqrt(0.08 * th), ref["V_over_sqrt_gH_Ashton_s0.92"], atol=1e-4)
    assert ice_cover.densimetric_froude(ice_cover.velocity_for_froude(0.8, 0.06, 0.5), 0.06, 0.5) == pytest.approx(0.8)


def test_classify_reads_the_outcome_from_the_trajectory():
    t = np.linspace(0.0, 1.0, 11)
    still = {"t": t, "x": np.full_like(t, 0.41), "y": np.full_like(t, 0.2), "angle_deg": 5.0 * np.sin(t)}
    assert ice_cover.classify(still, 0.5, 0.12)["outcome"] == "stays"
    turned = dict(still, angle_deg=np.linspace(0.0, 80.0, 11))
    assert ice_cover.classify(turned, 0.5, 0.12)["outcome"] == "under-turned"
    drawn = dict(turned, x=np.linspace(0.41, 0.6, 11))
    r = ice_cover.classify(drawn, 0.5, 0.12)
    assert r["outcome"] == "entrained" and r["t_entrained_s"] == pytest.approx(0.8)


def _sweep_module(repo_root):
    spec = importlib.util.spec_from_file_location("ice_sweep", repo_root / "examples/ice_block_at_cover/sweep.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("fd,expected", [(0.5, "stays"), (1.5, "entrained")])
def test_block_below_the_criteria_stays_and_above_is_drawn_under(repo_root, sph_ale_exe, tmp_path, fd, expected):
    """s = 0.5 (the example's density ratio), t/H = 0.3: the criteria put the change at
    F_D 0.745 (Ashton) to 0.99 (Pariset & Hausser); the example at dx 0.01 m puts it
    between 1.1 and 1.25. Here dx 0.015 m (4 particles across the block), held 2 s while
    the flow spins up, to 5 s. Measured (2026-12-25): F_D 0.5 stays, turned by at most
    0.7 deg, at x = 0.440 m; F_D 1.5 is drawn under 0.36 s after its release (turned
    107.5 deg), where the run stops (its stop box). 24 + 19 s."""
    sweep = _sweep_module(repo_root)
    row = sweep.run_case(sph_ale_exe, tmp_path / "out", fd, 0.5, 0.015, 5.0, 0, hold=2.0)
    print(row)
    assert row["status"] in ("completed", "stopped"), row
    assert row["outcome"] == expected, row
    if expected == "entrained":
        assert row["status"] == "stopped" and row["t_entrained_s"] > 2.0, row  # after its release
    if expected == "stays":
        assert row["max_turn_deg"] < 30.0, row
        body = read_body_csv(tmp_path / "out", "block")
        assert body["x"][-1] < sweep.X_EDGE, row
