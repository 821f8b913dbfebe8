"""Bouncing sphere without fluid, soft-sphere contact in LIGGGHTS (model hooke, tangential
history, e = 0.8, step t_c/50), run through the project's launcher (fixture liggghts_exe):
radius 0.05 m, density 7800 kg/m^3, bottom h0 = 0.5 m above a wall/gran plane, g = 9.81.

Tolerance, from the physics of the contact model and its time step:
- Gravity during the contact: LIGGGHTS derives the damping so that a linear spring-dashpot
  gives e without gravity. With gravity the continuous model gives e_eff(v) < e
  (sph_post.soft_bounce.spring_dashpot_restitution; exact solution of the damped oscillator
  with constant load): h_pred,n / (e^(2n) h0) - 1 = -0.06, -0.14, -0.24 % for n = 1..3 at
  t_c = 1e-3 s, ten times less at 1e-4 s.
- Time step: the damping force jumps to gamma v at both ends of the contact, so the number of
  steps the contact is sampled with (about t_c/dt, one more or one less depending on the phase
  of the impact on the step grid) decides whether one step of the exit damping force
  gamma v_out dt is applied: a relative change of e by gamma dt / m = 2 |ln e| dt / t_c
  (0.89 % at dt = t_c/50). Velocity Verlet adds an amplitude error of order (w dt)^2/8 at
  entry and exit, (pi dt/t_c)^2/4 = 0.10 % together. Per impact
      |e_n / e_eff,n - 1| <= delta_e = 2 |ln e| dt/t_c + (pi dt/t_c)^2 / 4 = 0.99 %.
  A velocity-Verlet model of the same force law, scanned over 101 phases and 30 impact speeds
  0.3..3.2 m/s, gives at most 0.91 %.
- Rebound n compounds n impacts: |h_n / (e^(2n) h0) - 1| <= |h_pred,n / (e^(2n) h0) - 1|
  + (1 + delta_e)^(2n) - 1 = 2.1, 4.2, 6.3 % for n = 1..3 (t_c = 1e-3 s; 2.0, 4.0, 6.1 % at 1e-4 s).
Measured (t_c = 1e-3 s / 1e-4 s): heights -0.29/-0.29, -0.61/-0.58, +0.90/-0.85 %; per-impact
restitution against e_eff -0.15 .. +0.81 % (the bimodal one-step effect: -0.14 % or +0.80 %).
"""
import math

import numpy as np
import pytest

from sph_post import soft_bounce as sb

H0, E, G, R, RHO = 0.5, 0.8, 9.81, 0.05, 7800.0
STEPS_PER_TC = 50
T_END = 1.6  # past the third apex (analytic impacts 0.319, 0.830, 1.239, 1.564 s)
N_TESTED = 3


def delta_e(steps_per_tc=STEPS_PER_TC, e=E):
    """Per-impact bound on the relative restitution error from the time step (module doc)."""
    return 2.0 * abs(math.log(e)) / steps_per_tc + (math.pi / steps_per_tc) ** 2 / 4.0


@pytest.fixture(scope="module", params=[1e-3, 1e-4], ids=["tc1e-3", "tc1e-4"])
def soft(request, liggghts_exe, tmp_path_factory):
    tc = request.param
    out = tmp_path_factory.mktemp(f"soft_bounce_tc{tc:g}")
    sb.run_liggghts(liggghts_exe, out, {"tc": tc, "steps_per_tc": STEPS_PER_TC, "tend": T_END},
                    timeout=120)
    x = sb.read_bounce_csv(out)
    return tc, sb.read_liggghts_log(out / "log.liggghts"), \
        sb.apex_heights(x["t"], x["z"] - R, x["vz"], G)


def test_contact_set_up_from_tc(soft):
    """in.bounce inverts LIGGGHTS' hooke stiffness for the Young's modulus that gives the
    requested contact time; the step is t_c/50."""
    tc, log, _ = soft
    mass = 4.0 / 3.0 * math.pi * R ** 3 * RHO
    assert log["mass_kg"] == pytest.approx(mass, rel=1e-12)
    assert log["kn_N_m"] == pytest.approx(sb.contact_stiffness(mass, E, tc)[0], rel=1e-9)
    assert log["dt_s"] == pytest.approx(tc / STEPS_PER_TC, rel=1e-12)
    assert log["steps"] == round(T_END / log["dt_s"])


def test_first_three_rebound_heights(soft):
    tc, _, h = soft
    assert len(h) >= N_TESTED, f"only {len(h)} rebounds found"
    ref = sb.analytic_heights(H0, E, N_TESTED)
    pred = sb.spring_dashpot_heights(H0, E, tc, G, N_TESTED)
    for n in range(1, N_TESTED + 1):
        tol = abs(pred[n - 1] / ref[n - 1] - 1.0) + (1.0 + delta_e()) ** (2 * n) - 1.0
        assert h[n - 1] == pytest.approx(ref[n - 1], rel=tol), f"rebound {n}"


def test_per_impact_restitution(soft):
    """Each impact separately (sqrt of consecutive heights) against the continuous model with
    gravity: within delta_e = 0.99 %."""
    tc, _, h = soft
    hs = np.r_[H0, h[:N_TESTED]]
    ps = np.r_[H0, sb.spring_dashpot_heights(H0, E, tc, G, N_TESTED)]
    rel = np.sqrt(hs[1:] / hs[:-1]) / np.sqrt(ps[1:] / ps[:-1]) - 1.0
    assert np.abs(rel).max() <= delta_e(), rel


def test_continuous_model_without_gravity_gives_e_and_tc():
    for tc in (1e-3, 1e-4):
        for v in (0.3, 3.13):
            e_eff, t = sb.spring_dashpot_restitution(E, tc, 0.0, v)
            assert e_eff == pytest.approx(E, rel=1e-10)
            assert t == pytest.approx(tc, rel=1e-10)
    # gravity lowers it, more for slower impacts
    e_fast = sb.spring_dashpot_restitution(E, 1e-3, G, 3.13)[0]
    e_slow = sb.spring_dashpot_restitution(E, 1e-3, G, 0.3)[0]
    assert e_slow < e_fast < E


def test_apex_heights_exact_for_ballistic_samples():
    """Rows on either side of the apex give the apex exactly (bottom + vz^2/2g), whatever the
    output interval."""
    g, v0, b0 = 9.81, 2.0, 0.01
    t = np.arange(0.0, 2 * v0 / g, 0.0137)
    b, vz = b0 + v0 * t - 0.5 * g * t ** 2, v0 - g * t
    h = sb.apex_heights(t, b, vz, g)
    assert len(h) == 1
    assert h[0] == pytest.approx(b0 + v0 ** 2 / (2 * g), rel=1e-12)
