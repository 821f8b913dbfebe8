"""2D granular column collapse without fluid (paper case 5.2), LIGGGHTS alone.

``examples/granular_collapse/in.collapse`` is run once (module fixture) with the project's
LIGGGHTS launcher (fixture ``liggghts_exe``; ``LIGGGHTS_EXE=/usr/bin/liggghts`` for the stock
one) into a temporary directory, 24 s of simulated time after the release (about 101 000
steps of t_c/50; about 20 s of wall time on one core).

Set-up: 32 x 32 disks of 2.83 kg per metre depth in a column 2.5 m wide and 2.5 m high
(half-width r0 = L0 = 1.25 m, a = h0/r0 = 2), full column released on both sides from rest
at t = 0 (no gate), on a rough bed (a row of fixed disks of the lattice pitch, touching,
their tops at y = 0); k_n = 1e5 N/m, e = 0.8, mu = tan 20 deg, dt = t_c/50. Disk diameters
in [0.98, 1] x the lattice pitch and an in-cell position jitter, with fixed seeds. Far
frictionless side walls at x = +-10 m keep disks that roll away in the box.

What is asserted
- set-up: 1024 disks of 2.83 kg, dt = t_c/50 with t_c = sqrt((pi^2 + ln^2 e) m_eff/k_n),
  m_eff = m/2, and a = 2;
- rest: the kinetic energy (translation + rotation, all disks and the pile alone) at the
  end is below 0.5 M (1 mm/s)^2 = 1.45e-3 J per metre depth (M = 2898 kg/m: an rms disk
  speed of 1 mm/s), and stays below it from some time before the end;
- plate force: the vertical load of the disks on the bed (the force of the disks on the
  fixed bed grains) stays within 1 % of the weight sum(m) g on every output row of the last
  second;
- run-out and height against the quasi-2D deposit laws of
  ``data/reference/granular_collapse_scaling_laws.csv`` evaluated at a = 2
  (``sph_post.collapse.scaling_law_band``: per reference the branch whose a-range holds a,
  else the nearest one), with the spread between the references as the band:
    (r_inf - r0)/r0 in [2.4, 3.6]   (Lube et al. 2005: 1.2 a; Lajeunesse et al. 2005: 1.8 a)
        -> r_inf in [4.25, 5.75] m, checked on each side;
    h_inf/r0 in [1.26, 1.32]         (Lajeunesse 2005: a^(1/3); Lube 2005: a^0.4)
        -> h_inf in [1.575, 1.65] m.
  r_inf: distance from the centre line to the outer edge of the farthest disk of the pile
  (the largest set of disks connected by disk-disk contacts, centre distance < (r_i + r_j)
  (1 + 1e-3); isolated disks and small clusters are left out); h_inf: top of the highest
  pile disk that the centre line crosses. Both are measured on the last snapshot (t = 24 s).
  Both miss their bands on this seed (strict xfails with the measured values; see
  examples/granular_collapse/README.md): the run-out on the left side only (5.90 m; the
  right 5.35 m and the mean 5.63 m lie in the band), the height for every seed tried
  (0.975-1.19 m, between the paper's 0.93 m and the quasi-2D laws' 1.575-1.65 m).
"""
import math
import time

import numpy as np
import pytest

from sph_post import collapse

T_END = 24.0


@pytest.fixture(scope="module")
def collapse_run(liggghts_exe, repo_root, tmp_path_factory):
    out = tmp_path_factory.mktemp("granular_collapse")
    t0 = time.perf_counter()
    collapse.run_liggghts(liggghts_exe, repo_root / "examples" / "granular_collapse" / "in.collapse",
                          out, {"tend": T_END}, timeout=600)
    wall = time.perf_counter() - t0
    s = collapse.summary(out)
    s["wall_s"] = wall
    s["dir"] = out
    print(f"granular collapse: {s['steps']} steps, {wall:.1f} s wall, rest at "
          f"{s['time_to_rest']:.2f} s, plate/weight - 1 = {s['plate']['rel_err']:.2e}, "
          f"r_inf = {s['deposit']['r_inf']:.3f} m, h_inf = {s['deposit']['h_inf']:.3f} m")
    return s


def test_setup(collapse_run):
    st = collapse_run["setup"]
    snap = collapse.read_dump(collapse.dump_files(collapse_run["dir"])[0])
    assert len(snap["x"]) == 1024 and st["natoms"] == 1024
    assert np.allclose(snap["mass"], 2.83, rtol=0, atol=1e-9)
    e, kn, meff = st["e"], st["kn"], 0.5 * 2.83
    tc = math.sqrt((math.pi ** 2 + math.log(e) ** 2) * meff / kn)
    assert st["tc"] == pytest.approx(tc, rel=1e-9)
    assert st["dt"] == pytest.approx(tc / 50.0, rel=1e-9)
    eta = -2.0 * math.log(e) * math.sqrt(meff * kn) / math.sqrt(math.pi ** 2 + math.log(e) ** 2)
    assert st["etapp"] == pytest.approx(eta, rel=1e-9)
    assert st["mu"] == pytest.approx(math.tan(math.radians(20.0)), rel=1e-9)
    assert collapse_run["aspect_ratio"] == pytest.approx(2.0)
    assert st["rough"] == 1.0  # the default bed: fixed grains
    # the column as created: 2.5 m wide, 2.5 m high, centred on x = 0
    assert np.max(snap["x"] + snap["radius"]) <= 1.25 + 1e-9
    assert np.min(snap["x"] - snap["radius"]) >= -1.25 - 1e-9
    assert np.max(snap["y"] + snap["radius"]) <= 2.5 + 1e-9
    # the run reached its end time
    assert collapse_run["t_end"] == pytest.approx(T_END, abs=0.02)


def test_pile_at_rest(collapse_run):
    thr = collapse_run["ke_threshold"]
    assert thr == pytest.approx(0.5 * 1024 * 2.83 * 1e-6, rel=1e-9)
    assert collapse_run["ke_final"] < thr
    assert collapse_run["ke_pile_final"] < thr
    # below the threshold for good before the end (not a momentary minimum)
    assert collapse_run["time_to_rest"] < T_END - 0.5


def test_plate_force_equals_weight_at_rest(collapse_run):
    p = collapse_run["plate"]
    assert p["weight"] == pytest.approx(1024 * 2.83 * 9.81, rel=1e-9)
    assert p["t_from"] >= collapse_run["time_to_rest"]
    assert abs(p["rel_err"]) < 0.01, p
    assert p["rel_dev"] < 0.01, p


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "measured r_left = 5.90 m ((r - r0)/r0 = 3.72; band 2.4-3.6, i.e. 4.25-5.75 m; paper "
    "4.3 m), r_right = 5.35 m (in the band), mean 5.63 m; two other seeds 5.74 / 5.74 m and "
    "5.20 / 5.59 m (in the band). On a flat bed instead (-var rough 0) 10.0 m: the disks "
    "roll out to the side walls"))
def test_runout_in_scaling_law_band(collapse_run):
    lo, hi = collapse_run["band_runout"]
    assert (lo, hi) == pytest.approx((2.4, 3.6))
    r0 = collapse_run["setup"]["r0"]
    d = collapse_run["deposit"]
    for side in ("r_left", "r_right"):
        x = (d[side] - r0) / r0
        assert lo <= x <= hi, f"{side} = {d[side]:.3f} m, (r - r0)/r0 = {x:.3f}"


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "measured h_inf = 1.192 m (h_inf/r0 = 0.954; band 1.26-1.32 of the quasi-2D channel "
    "experiments, i.e. 1.575-1.65 m; paper 0.93 m; the 2D continuum law of Lagree et al. "
    "2011 1.04 m; two other seeds 0.975 m)"))
def test_height_in_scaling_law_band(collapse_run):
    lo, hi = collapse_run["band_height"]
    assert (lo, hi) == pytest.approx((2.0 ** (1 / 3), 2.0 ** 0.4))
    h = collapse_run["normalised"]["height"]
    assert lo <= h <= hi, f"h_inf = {collapse_run['deposit']['h_inf']:.3f} m, h/r0 = {h:.3f}"


# ---------------------------------------------------------------- post-processing alone

def test_deposit_measures_on_a_made_up_pile():
    r = 0.05
    # a pile: three disks on the bed in a row touching, one on top in the middle;
    # an isolated disk far right, a touching pair far left (a separate cluster)
    x = np.array([-2 * r, 0.0, 2 * r, 0.0, 1.0, -1.0, -1.0 - 2 * r])
    y = np.array([r, r, r, r + 2 * r * 0.999, r, r, r])
    snap = {"x": x, "y": y, "radius": np.full(len(x), r), "mass": np.ones(len(x)),
            "vx": np.zeros(len(x)), "vy": np.zeros(len(x)), "omegaz": np.zeros(len(x))}
    snap["x"][0] -= 0.0005 * r           # within the contact tolerance (1e-3)
    pm = collapse.pile_mask(snap)
    assert pm.tolist() == [True, True, True, True, False, False, False]
    d = collapse.deposit(snap)
    assert d["r_right"] == pytest.approx(3 * r)
    assert d["r_left"] == pytest.approx(3 * r + 0.0005 * r)
    assert d["h_inf"] == pytest.approx(r + 2 * r * 0.999 + r)
    assert d["n_pile"] == 4 and d["n_out"] == 3
    assert d["x_far"] == pytest.approx(1.0 + 3 * r)
    snap["vx"][4] = 2.0
    assert collapse.kinetic_energy(snap) == pytest.approx(2.0)
    assert collapse.pile_kinetic_energy(snap) == 0.0


def test_contact_pairs_against_brute_force():
    rng = np.random.default_rng(15485863)
    n = 400
    x = rng.uniform(0, 3, n)
    y = rng.uniform(0, 1, n)
    r = rng.uniform(0.03, 0.05, n)
    pairs = collapse.contact_pairs(x, y, r, tol=0.0)
    dx = x[:, None] - x[None, :]
    dy = y[:, None] - y[None, :]
    touch = np.hypot(dx, dy) < r[:, None] + r[None, :]
    i, j = np.nonzero(np.triu(touch, 1))
    assert sorted(map(tuple, pairs.tolist())) == sorted(zip(i.tolist(), j.tolist()))


def test_time_to_rest():
    t = np.arange(10.0)
    e = np.array([5, 4, 3, 0.5, 2, 0.5, 0.4, 0.3, 0.2, 0.1])
    assert collapse.time_to_rest(t, e, 1.0) == 5.0
    assert math.isnan(collapse.time_to_rest(t, e + 10, 1.0))
