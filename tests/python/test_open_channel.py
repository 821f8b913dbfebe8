"""Open boundaries (DESIGN.md 3; sph_ale/src/solver_open_boundaries.cpp): uniform flow in a
2D open channel, examples/open_channel/channel.toml (depth H = 0.4 m, U = 0.5 m/s, bed 2 m
long, frictionless, dx = 0.02 m, 10 s: five flushes of the channel; the example runs 12 s).

The inviscid steady state is the uniform state itself, so the references are exact: depth H,
velocity U, bed pressure rho0 g H, mass flux rho0 U H = 200 kg/(m s). Means are taken over
6-10 s, after the start-up and more than one period of the channel's slowest standing wave
(4 L / sqrt(g H) = 4.0 s: the inflow imposes a velocity and reflects it; the absorbing outflow
lets it leave). Measured 2026-12-25 (twenty-first session; 8-12 s of a 12 s run until then,
which read the same within the tolerances: depth -0.06 %, velocity -0.37 %, bed -0.94 %).
"""
import json
import subprocess

import numpy as np
import pytest

from sph_post import runner
from sph_post.open_channel import analyse_channel
from sph_post.outputs import read_csv, read_fluid_csv

H, U = 0.4, 0.5


@pytest.fixture(scope="module")
def channel(run_scene, repo_root, tmp_path_factory):
    out = tmp_path_factory.mktemp("open_channel")
    _, summary = run_scene(repo_root / "examples/open_channel/channel.toml", out,
                           sets=["output.progress=false", "numerics.t_end=10.0"])
    assert summary["status"] == "completed"
    return analyse_channel(out, H, U, window=(6.0, 10.0)), summary


def test_mass_changes_only_by_the_particles_created_and_removed(channel):
    r, summary = channel
    # final = initial + created - removed, to round-off (no mass crosses an element)
    assert abs(r["mass_balance_error"]) < 1e-10, r["mass_balance_error"]
    ob = summary["metrics"]["open_boundaries"]
    assert ob["inlet"]["kind"] == "inflow" and ob["outlet"]["kind"] == "outflow"
    # one row of 20 particles each dx / U = 0.04 s: 5000 in 10 s (measured 4987)
    assert abs(ob["inlet"]["particles"] - 5000) <= 30, ob


def test_mass_fluxes_match_rho_u_h(channel):
    r, _ = channel
    # measured +0.22 % in, +0.02 % out (the hydrostatic compression at c0 = 20 m/s is +0.49 %)
    assert abs(r["rate_in_rel"]) < 0.01, r["rate_in"]
    assert abs(r["rate_out_rel"]) < 0.01, r["rate_out"]
    # the particle count stays within 1.5 % of the initial 2000 (measured -0.6 / -0.1 %)
    assert -0.015 < r["particles_min_rel"] and r["particles_max_rel"] < 0.015, r


def test_depth_velocity_and_pressure_stay_uniform(channel):
    r, _ = channel
    # means over 6-10 s: depth -0.35 %, velocity -0.68 %, bed pressure -0.47 % (measured)
    assert abs(r["depth_mean_rel"]) < 0.01, r["depth_mean"]
    assert abs(r["velocity_mean_rel"]) < 0.01, r["velocity_mean"]
    assert abs(r["bed_pressure_rel"]) < 0.01, r["bed_pressure"]
    # every frame of 6-10 s: depth within 0.81 %, velocity within 1.60 % (what is left of the start-up)
    assert r["depth_max_rel"] < 0.02, r["depth_max_rel"]
    assert r["velocity_max_rel"] < 0.03, r["velocity_max_rel"]


def channel_2d(dx: float, t_end: float, body: str) -> str:
    """A 2D scene over the channel's domain (x -0.1..2.1 m) with `body` (blocks, walls, open
    boundaries) appended; no VTK, no progress line."""
    return f"""
dimension = 2
[domain]
min = [-0.1, -0.1]
max = [2.1, 1.0]
[fluid]
c0 = 20.0
[numerics]
dx = {dx}
t_end = {t_end}
[output]
interval = 0.05
vtk = false
progress = false
{body}"""


OUTLET = """
[[open_boundary]]
name = "outlet"
type = "outflow"
min = [2.0, 0.0]
max = [2.0, 0.9]
normal = "-x"
level = 0.4
"""

WAVE = channel_2d(0.02, 4.0, """
[[fluid_block]]
min = [0.0, 0.0]
max = [2.0, 0.4]
[[fluid_block]]
min = [0.2, 0.4]
max = [1.4, 0.44]
[[wall]]
name = "channel"
type = "box"
min = [0.0, 0.0]
max = [2.0, 0.9]
open_faces = ["+x", "+y"]
""" + OUTLET)


def test_absorbing_outflow_lets_a_long_wave_leave(run_scene, tmp_path):
    """Still water 0.4 m deep behind a wall, with a hump 1.2 m long and 4 cm high on it, and
    an outflow at the level 0.4 m: the hump runs out as long waves (one directly, one after
    its reflection at the wall). Where the waves leave without reflection the channel keeps
    the water below the outflow's level: at 3-4 s its mass is that of the 0.4 m layer
    (measured -0.93 %, the hump's nonlinearity). The fixed level (absorbing = false)
    reflects the hump as a depression that the outflow cannot refill, as it only removes
    particles: -6.9 % (measured), the reason absorbing is the default."""
    scene = tmp_path / "wave.toml"
    scene.write_text(WAVE)
    masses = {}
    for absorbing in (True, False):
        out = tmp_path / f"absorbing_{absorbing}"
        _, s = run_scene(scene, out, sets=[f"open_boundary.0.absorbing={str(absorbing).lower()}"])
        f = read_fluid_csv(out)
        t, m = f["t"], f["mass"]
        layer = m[0] * 0.4 / (0.4 + 1.2 * 0.04 / 2.0)  # the 0.4 m layer alone
        masses[absorbing] = float(m[t >= 3.0].mean() / layer - 1)
        assert abs(s["metrics"]["open_boundary_mass_balance_error"]) < 1e-10
    print(masses)
    assert abs(masses[True]) < 0.015, masses
    assert masses[False] < masses[True] - 0.02, masses


def test_open_boundaries_3d_run_and_balance_mass(run_scene, repo_root, tmp_path):
    """The same channel in 3D, coarse and short: 0.4 m wide between two side walls."""
    scene = tmp_path / "channel3d.toml"
    scene.write_text("""
dimension = 3
[domain]
min = [-0.1, -0.1, -0.1]
max = [1.1, 0.5, 0.6]
[fluid]
c0 = 20.0
[numerics]
dx = 0.05
t_end = 0.6
[output]
interval = 0.1
progress = false
vtk = false
[[fluid_block]]
min = [0.0, 0.0, 0.0]
max = [1.0, 0.4, 0.3]
velocity = [0.5, 0.0, 0.0]
[[wall]]
name = "channel"
type = "box"
min = [0.0, 0.0, 0.0]
max = [1.0, 0.4, 0.5]
open_faces = ["-x", "+x", "+z"]
[[open_boundary]]
name = "inlet"
type = "inflow"
min = [0.0, 0.0, 0.0]
max = [0.0, 0.4, 0.3]
normal = "+x"
speed = 0.5
[[open_boundary]]
name = "outlet"
type = "outflow"
min = [1.0, 0.0, 0.0]
max = [1.0, 0.4, 0.5]
normal = "-x"
level = 0.3
""")
    _, s = run_scene(scene, tmp_path / "out", sets=[])
    m = s["metrics"]
    assert s["status"] == "completed"
    assert abs(m["open_boundary_mass_balance_error"]) < 1e-10
    # 8 x 6 slots, one row each dx / U = 0.1 s: 6 rows by 0.6 s (the first at 0.1 s)
    assert abs(m["open_boundaries"]["inlet"]["particles"] - 6 * 48) <= 48, m["open_boundaries"]
    assert abs(m["mass_relative_change"]) < 0.05, m["mass_relative_change"]


BASE = channel_2d(0.05, 0.01, """
[[fluid_block]]
min = [0.0, 0.0]
max = [2.0, 0.4]
""" + OUTLET)


@pytest.mark.parametrize("edit,needle", [
    (("max = [2.0, 0.9]", "max = [2.1, 0.9]"), "open_boundary[0].max"),       # not flat
    (('normal = "-x"', 'normal = "-z"'), "open_boundary[0].normal"),         # z in 2D
    (('normal = "-x"', 'normal = "left"'), "left"),                           # no such normal
    (("level = 0.4", ""), "open_boundary[0].level"),                          # outflow without level
    (('type = "outflow"', 'type = "inflow"'), "speed"),                       # inflow without speed
    (("max = [2.0, 0.9]", "max = [2.0, 1.5]"), "open_boundary[0].max"),       # outside the domain
])
def test_bad_open_boundary_is_refused(tmp_path, sph_ale_exe, edit, needle):
    scene = tmp_path / "bad.toml"
    scene.write_text(BASE.replace(*edit))
    out = tmp_path / "out"
    cp = subprocess.run([str(sph_ale_exe), "run", str(scene), "--out", str(out)],
                        capture_output=True, text=True, timeout=60)
    assert cp.returncode > 0, cp.stdout + cp.stderr
    last = [ln for ln in cp.stderr.splitlines() if ln.strip()][-1]
    assert last.startswith("error:") and needle in last, cp.stderr
    assert not (out / "summary.json").exists()


def test_two_ranks_match_one_rank(tmp_path, sph_ale_exe, repo_root):
    """Under mpirun the regular grid cuts the channel at x = 1 m: the inflow is on rank 0, the
    outflow on rank 1. Particles are created by the rank whose box holds them, after a halo
    exchange at the end of the step, so the decisions are those of one rank (measured: the
    same totals, front and momentum to the 10 digits written at 1 s)."""
    try:
        exe, env = runner.mpirun_env()
    except RuntimeError as e:
        pytest.fail(str(e), pytrace=False)
    sets = ["numerics.t_end=1.0", "output.vtk=false", "output.progress=false", "numerics.threads=1"]
    scene = repo_root / "examples/open_channel/channel.toml"
    totals = {}
    for ranks in (1, 2):
        out = tmp_path / f"np{ranks}"
        cmd = [exe, "-np", str(ranks), str(sph_ale_exe), "run", str(scene), "--out", str(out)]
        for s_ in sets:
            cmd += ["--set", s_]
        cp = subprocess.run(cmd, capture_output=True, text=True, timeout=300, env=env)
        assert cp.returncode == 0, cp.stdout + cp.stderr
        summary = json.loads((out / "summary.json").read_text())
        assert summary["mpi_ranks"] == ranks
        m = summary["metrics"]
        assert abs(m["open_boundary_mass_balance_error"]) < 1e-10
        totals[ranks] = (m["open_boundaries"], m["momentum_final"], m["front_x_m"], summary["particles"])
    (ob1, mom1, front1, n1), (ob2, mom2, front2, n2) = totals[1], totals[2]
    assert n1 == n2
    for name in ("inlet", "outlet"):
        assert ob1[name]["particles"] == ob2[name]["particles"] > 0
        assert ob2[name]["mass_kg"] == pytest.approx(ob1[name]["mass_kg"], rel=1e-9)
    assert front2 == pytest.approx(front1, rel=1e-9)
    assert mom2[0] == pytest.approx(mom1[0], rel=1e-6)


def test_particle_shifting_leaves_the_open_boundaries_alone(run_scene, repo_root, tmp_path):
    """numerics.particle_shifting (off by default) does not shift particles within a kernel
    support of an open boundary: there the inflow creates rows at the spacing dx, and a
    shift moved them against the flow. Measured over the full 12 s (2026-12-24): before,
    5386 particles created instead of 6000, depth and fluxes 12-13 % off; after, 5990,
    inflow +0.44 %, outflow +0.54 %, depth -0.21 %, velocity -0.32 %, bed -0.15 %. Here
    3 s: one row each dx / U = 0.04 s is 1500 particles (measured 1492), the mass balance
    to round-off (2.6e-13), depth -0.23 % and inflow +0.75 % over 2-3 s (2026-12-25)."""
    _, summary = run_scene(repo_root / "examples/open_channel/channel.toml", tmp_path,
                           sets=["output.progress=false", "numerics.t_end=3.0",
                                 "numerics.particle_shifting=0.03"])
    assert summary["status"] == "completed"
    ob = summary["metrics"]["open_boundaries"]
    assert abs(ob["inlet"]["particles"] - 1500) <= 15, ob
    r = analyse_channel(tmp_path, H, U, window=(2.0, 3.0))
    assert abs(r["mass_balance_error"]) < 1e-10, r["mass_balance_error"]
    assert abs(r["depth_mean_rel"]) < 0.01 and abs(r["rate_in_rel"]) < 0.01, r



COVERED = channel_2d(0.02, 4.0, """
[[fluid_block]]
min = [0.0, 0.0]
max = [1.0, 0.4]
velocity = [0.5, 0.0]
[[fluid_block]]
min = [1.0, 0.0]
max = [2.0, 0.3]
velocity = [0.6667, 0.0]
[[wall]]
name = "bed"
type = "box"
min = [0.0, 0.0]
max = [2.0, 0.9]
open_faces = ["-x", "+x", "+y"]
[[wall]]
name = "cover"
type = "box"
min = [1.0, 0.3]
max = [2.05, 0.6]
fluid_inside = false
open_faces = ["+x"]
[[open_boundary]]
name = "inlet"
type = "inflow"
min = [0.0, 0.0]
max = [0.0, 0.4]
normal = "+x"
speed = 0.5
[[open_boundary]]
name = "outlet"
type = "outflow"
min = [2.0, 0.0]
max = [2.0, 0.3]
normal = "-x"
level = 0.4
""")


def test_absorbing_outflow_under_a_cover_keeps_its_level(run_scene, tmp_path):
    """The channel's second half under a fixed cover whose underside lies 0.1 m below the
    water level (as beneath an ice cover): the outflow, 0.3 m high under the cover, is wetted
    over all of its height, so the steady outflow velocity its absorbing level refers to is
    U H / 0.3 m = 0.667 m/s, and in the steady state the level is the configured 0.4 m.
    Bernoulli without losses puts the upstream surface (U^2 H^2 / 0.3^2 - U^2) / 2g = 9.9 mm
    above it. Measured 2026-12-25 (dx 0.02 m): level at 4 s 0.3985 m, rates over 3-4 s in
    -1.10 %, out -0.38 % of rho U H (6 s until the twenty-first session: 0.4024 m, -1.05 /
    -0.07 % over 3-6 s). Before the wetted part was capped at the outflow's
    height, the absorbing outflow took U H / 0.4 m = 0.5 m/s as steady and raised its level
    against the flow: 0.4302 m at 6 s, in -1.4 %, out -1.3 % (the upstream level rising with
    it; not re-run at 4 s)."""
    scene = tmp_path / "covered.toml"
    scene.write_text(COVERED)
    out = tmp_path / "out"
    _, s = run_scene(scene, out, sets=[])
    assert s["status"] == "completed"
    ob = read_csv(out / "open_boundaries.csv")
    t = np.asarray(ob["t"])
    i0, i1 = np.searchsorted(t, 3.0 - 1e-9), len(t) - 1
    rates = {k: (ob[f"{k}_mass"][i1] - ob[f"{k}_mass"][i0]) / (t[i1] - t[i0]) / (1000.0 * 0.5 * 0.4) - 1
             for k in ("inlet", "outlet")}
    level = s["metrics"]["open_boundaries"]["outlet"]["level_final_m"]
    print(rates, level)
    assert abs(level - 0.4) < 0.005, level
    assert abs(rates["inlet"]) < 0.02 and abs(rates["outlet"]) < 0.02, rates
