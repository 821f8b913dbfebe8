"""An existing LIGGGHTS workflow gains water by added fix lines only (issue 4):
examples/liggghts_workflow/in.tutorial is a tutorial-style DEM script (STL box of two
meshes, fix wall/gran, particletemplate/particledistribution, fix insert/pack refilling a
region every 0.1 s, hertz with tangential history, nve/sphere, dump, thermo) that runs on
its own; in.tutorial_water is the same script with lines added (a fix sph/ale with a
0.4 x 0.4 x 0.15 m pool at dx 0.02 m, the two meshes as fluid walls).

Both run through the liggghts_exe launcher to a short end time (dry 0.5 s, water 0.22 s:
the first spheres reach the bottom; spheres are inserted again at 0.1 and 0.2 s). Checks:
- `diff in.tutorial in.tutorial_water` has only added lines (among them the fix sph/ale);
- the dry script runs and inserts spheres that stay in the box;
- in the water run every atom (from the log's thermo and the last dump) is a body of the
  fix (summary.json metrics.bodies, tags = atom ids, all active);
- fluid mass: constant to 1e-9 relative between frames with the same particle count; each
  drop in count is fluid removed inside a new body (frame-0 count - removed = final count,
  exactly) and the mass lost per removed particle lies within the range of particle masses;
- no blow-up: exit 0, no ERROR, no blowup_last_good.vtu, every fluid particle in the box
  (container 0..0.4 m, with 1e-9 m slack) in every frame, |rho/rho0 - 1| < 0.1, speed < 5 m/s;
- a sphere that fell into the water feels an upward fluid force (metrics.bodies[*].fluid_force_N).
(stock LIGGGHTS 3.8 segfaults in fix mesh/surface with -screen none: the screen goes to a file)
"""
import json
import re
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest

from sph_post import outputs

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "liggghts_workflow"
L, H_WATER, RHO0 = 0.4, 0.15, 1000.0
TEND_DRY, TEND_WATER = 0.5, 0.22  # water: 1100 DEM steps, a multiple of the coupling (4) and dump (100) intervals


def _run(liggghts_exe, script, out: Path, tend):
    cmd = [str(liggghts_exe), "-in", str(EXAMPLE / script),
           "-var", "bottom", str(EXAMPLE / "bottom.stl"), "-var", "sides", str(EXAMPLE / "sides.stl"),
           "-var", "tend", str(tend),
           "-log", str(out / "log.liggghts"), "-screen", str(out / "screen.txt")]
    t0 = time.monotonic()
    cp = subprocess.run(cmd, cwd=out, capture_output=True, text=True, timeout=900)
    wall = time.monotonic() - t0
    log = (out / "log.liggghts").read_text(errors="replace")
    assert cp.returncode == 0 and "ERROR" not in log, log[-3000:] + cp.stderr[-2000:]
    print(f"{script}: {wall:.1f} s wall")
    return log


def _thermo_atoms(log: str) -> int:
    """Atoms column of the last thermo row (thermo_style custom step atoms ...)."""
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+[-+0-9.eE]+\s+[-+0-9.eE]+\s+[-+0-9.eE]+\s*$", log, re.M)
    assert rows, "no thermo rows in the log"
    return int(rows[-1][1])


def _last_dump(post: Path):
    files = sorted(post.glob("dump*.tutorial"), key=lambda p: int(re.search(r"dump(\d+)", p.name).group(1)))
    assert files, f"no dump in {post}"
    lines = files[-1].read_text().splitlines()
    n = int(lines[lines.index("ITEM: NUMBER OF ATOMS") + 1])
    head = next(i for i, l in enumerate(lines) if l.startswith("ITEM: ATOMS"))
    cols = lines[head].split()[2:]
    data = np.array([[float(v) for v in l.split()] for l in lines[head + 1:head + 1 + n]]).reshape(n, len(cols))
    return files[-1], {c: data[:, k] for k, c in enumerate(cols)}


@pytest.fixture(scope="module")
def dry(liggghts_exe, tmp_path_factory):
    out = tmp_path_factory.mktemp("workflow_dry")
    log = _run(liggghts_exe, "in.tutorial", out, TEND_DRY)
    return out, log


@pytest.fixture(scope="module")
def water(liggghts_exe, tmp_path_factory):
    out = tmp_path_factory.mktemp("workflow_water")
    log = _run(liggghts_exe, "in.tutorial_water", out, TEND_WATER)
    summary = outputs.read_summary(out / "post" / "water")
    return out, log, summary


def test_water_script_only_adds_lines():
    cp = subprocess.run(["diff", str(EXAMPLE / "in.tutorial"), str(EXAMPLE / "in.tutorial_water")],
                        capture_output=True, text=True)
    assert cp.returncode == 1, cp.stdout + cp.stderr  # 1: the files differ
    body = [l for l in cp.stdout.splitlines() if l[:1] in "<>"]
    assert body and all(l.startswith("> ") for l in body), cp.stdout
    commands = [l for l in cp.stdout.splitlines() if l[:1] not in "<>-"]
    assert commands and all(re.fullmatch(r"\d+a\d+(,\d+)?", l) for l in commands), cp.stdout  # a: add
    assert any("sph/ale" in l for l in body)


def test_dry_script_runs_and_inserts(dry):
    out, log = dry
    n = _thermo_atoms(log)
    path, atoms = _last_dump(out / "post")
    assert n >= 10 and len(atoms["id"]) == n, (n, path)
    assert "sph/ale" not in log
    r = atoms["radius"]
    assert np.all(atoms["x"] - r > -0.01) and np.all(atoms["x"] + r < L + 0.01)
    assert np.all(atoms["y"] - r > -0.01) and np.all(atoms["y"] + r < L + 0.01)
    assert np.all(atoms["z"] - r > -0.01)
    print(f"dry: {n} spheres inserted by t = {TEND_DRY} s")


def test_every_atom_is_a_body(water):
    out, log, summary = water
    n = _thermo_atoms(log)
    _, atoms = _last_dump(out / "post")
    bodies = summary["metrics"]["bodies"]
    assert n > 6, "later insertions (t = 0.1, 0.2 s) should have added spheres"
    assert len(bodies) == n == len(atoms["id"])
    assert all(b["active"] for b in bodies)
    assert sorted(b["tag"] for b in bodies) == sorted(int(i) for i in atoms["id"])
    assert summary["dem_steps"] == round(TEND_WATER / 2e-4)
    print(f"water: {n} spheres, all bodies; {summary['particles']} fluid particles, "
          f"{summary['metrics']['fluid_particles_removed_inside_bodies']} removed inside bodies; "
          f"wall {summary['wall_s']:.1f} s, fix share {summary['fix_share_of_wall_time']:.3f}")


def test_fluid_mass_conserved_except_removed_inside_bodies(water):
    out, log, summary = water
    m = summary["metrics"]
    start = re.search(r"fix sph/ale: (\d+) fluid particles .* (\d+) bodies \((\d+) fluid particles inside", log)
    assert start, "no start-up line of fix sph/ale in the log"
    frames = [outputs.read_vtk(f) for _, f in outputs.read_pvd(out / "post" / "water" / "fluid.pvd")]
    counts = [len(f["points"]) for f in frames]
    masses = [f["point_data"]["mass"].sum() for f in frames]
    removed = m["fluid_particles_removed_inside_bodies"]
    assert start.group(2) == "0" and counts[0] == int(start.group(1))  # no body yet at the start
    assert counts[0] - removed == summary["particles"]
    assert all(b <= a for a, b in zip(counts, counts[1:]))
    for k in range(1, len(frames)):
        lost_n, lost_m = counts[k - 1] - counts[k], masses[k - 1] - masses[k]
        if lost_n == 0:
            assert abs(lost_m) <= 1e-9 * masses[0], (k, lost_m)
        else:  # the removed particles' masses lie within the range of the particle masses
            pm = frames[k - 1]["point_data"]["mass"]
            assert lost_n * pm.min() * (1 - 1e-3) <= lost_m <= lost_n * pm.max() * (1 + 1e-3), (k, lost_n, lost_m)
    if counts[-1] == summary["particles"]:
        assert m["fluid_mass"] == pytest.approx(masses[-1], rel=1e-9)
    else:
        pm = frames[-1]["point_data"]["mass"]
        lost_n, lost_m = counts[-1] - summary["particles"], masses[-1] - m["fluid_mass"]
        assert lost_n * pm.min() * (1 - 1e-3) <= lost_m <= lost_n * pm.max() * (1 + 1e-3)
    print(f"fluid mass {masses[0]:.9g} -> {m['fluid_mass']:.9g} kg, {removed} particles removed "
          f"inside bodies (mean {(masses[0] - m['fluid_mass']) / max(removed, 1):.4g} kg each, "
          f"rho0 dx^3 = {RHO0 * 0.02 ** 3:.4g} kg)")


def test_no_blow_up_and_fluid_stays_in_the_box(water):
    out, _, summary = water
    d = out / "post" / "water"
    assert not (d / "blowup_last_good.vtu").exists()
    m = summary["metrics"]
    assert summary["simulated_time_s"] == pytest.approx(TEND_WATER, abs=1e-9)
    assert m["max_speed_seen_m_s"] < 5.0
    eps = 1e-9
    for t, f in outputs.read_pvd(d / "fluid.pvd"):
        v = outputs.read_vtk(f)
        x, rho = v["points"], v["point_data"]["density"]
        assert np.all(np.isfinite(x)) and np.all(np.isfinite(rho)), t
        assert x[:, :2].min() >= -eps and x[:, :2].max() <= L + eps and x[:, 2].min() >= -eps, (t, x.min(0), x.max(0))
        assert np.abs(rho / RHO0 - 1).max() < 0.1, t
    print(f"max speed seen {m['max_speed_seen_m_s']:.2f} m/s, wall penetrations reflected {m['wall_penetrations']}")


def test_sphere_in_the_water_is_pushed_up(water):
    _, _, summary = water
    wet = [b for b in summary["metrics"]["bodies"] if b["position_m"][2] < H_WATER]
    assert wet, "no sphere reached the water"
    fz = [b["fluid_force_N"][2] for b in wet]
    print("fluid force z on spheres with centre below the still surface:", np.round(fz, 2))
    assert max(fz) > 0.0
    assert sum(fz) > 0.0
