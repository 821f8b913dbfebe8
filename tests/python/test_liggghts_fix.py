"""The LIGGGHTS side (issue 4): the liggghts-sph launcher, the style registration (it
survives `clear`; the LD_PRELOAD library gives the stock /usr/bin/liggghts the fix), and
fix sph/ale against the standalone driver.

Falling disk (examples/liggghts_falling_disk): a 2D disk, r 0.05 m, 1500 kg/m^3, released
0.1 m above 0.6 m of still water (dx 0.02 m), as a LIGGGHTS atom through the fix and as a
standalone rigid body on the same scene file. Target (issue 4): trajectories within 1 %,
measured as max |y - y_standalone| over the run relative to the distance travelled
(measured 0.24 % over 0.6 s). The coupling interval `every` lets LIGGGHTS sub-cycle: every
4 (1 ms, above the fluid's own step of 0.7 ms, so the fluid takes 2 steps per coupling)
stays within 1 % (measured 0.25 %); every 16 (4 ms) reaches 0.98 % (docs/liggghts.md).
"""
import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

from sph_post import bodies, liggghts

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "liggghts_falling_disk"
TEND = 0.4


def disk_input(tmp_path, extra=""):
    """The falling-disk input with `extra` commands appended before its `run`."""
    text = (EXAMPLE / "in.falling_disk").read_text()
    if extra:
        text = text.replace("run           ${nsteps}", extra + "\nrun           ${nsteps}")
    p = tmp_path / "in.case"
    p.write_text(text)
    return p


def fix_vars(**kw):
    v = {"scene": EXAMPLE / "water.toml", "tend": TEND}
    v.update(kw)
    return v


@pytest.fixture(scope="module")
def standalone(sph_ale_exe, tmp_path_factory):
    out = tmp_path_factory.mktemp("standalone")
    cmd = [str(sph_ale_exe), "run", str(EXAMPLE / "water.toml"), "--out", str(out),
           "--set", f"numerics.t_end={TEND}", "--set", "body.0.type=circle", "--set", "body.0.name=disk",
           "--set", "body.0.radius=0.05", "--set", "body.0.position=[0.5,0.7]",
           "--set", "body.0.density=1500"]
    subprocess.run(cmd, check=True, capture_output=True, text=True, timeout=300)
    return bodies.read_body_csv(out, "disk")


@pytest.mark.parametrize("every", [1, 4])
def test_falling_disk_through_the_fix_matches_the_standalone_body(liggghts_exe, standalone, tmp_path, every):
    out = tmp_path / "fix"
    liggghts.run_liggghts(liggghts_exe, EXAMPLE / "in.falling_disk", out, fix_vars(every=every),
                          expect=("disk.csv", "summary.json"), timeout=600)
    traj = liggghts.read_print_csv(out / "disk.csv")
    summary = json.loads((out / "summary.json").read_text())
    assert traj["t"][-1] == pytest.approx(TEND, abs=1e-9)
    assert summary["couplings"] == summary["dem_steps"] // every
    assert summary["simulated_time_s"] == pytest.approx(TEND, rel=1e-9)
    # the disk went into the water and the fluid slowed it
    assert standalone["y"][-1] < 0.6
    assert summary["metrics"]["bodies"][0]["fluid_force_N"][1] > 0.0
    dev = liggghts.trajectory_deviation(traj["t"], traj["y"], standalone["t"], standalone["y"], 0.7)
    print(f"every {every}: max |dy| / travel = {dev:.4f}, fluid steps {summary['steps']}")
    assert dev < 0.01


def test_styles_survive_clear(liggghts_exe, tmp_path):
    """`clear` rebuilds LIGGGHTS' Modify; the interposed constructor registers the fix again."""
    text = (EXAMPLE / "in.falling_disk").read_text()
    # variables survive `clear` (index variables are not redefined), the rest is rebuilt
    twice = text + "\nclear\n" + text
    p = tmp_path / "in.twice"
    p.write_text(twice)
    out = tmp_path / "o"
    _, log, _ = liggghts.run_liggghts(liggghts_exe, p, out, fix_vars(tend=0.002), expect=("summary.json",))
    assert log.count("fix sph/ale: ") >= 2, log[-2000:]


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="stock liggghts not installed")
def test_preload_library_gives_the_stock_liggghts_the_fix(repo_root, tmp_path):
    lib = repo_root / "build" / "lib" / "libliggghts_sph_preload.so"
    assert lib.is_file(), f"{lib} not built"
    env = dict(os.environ, LD_PRELOAD=str(lib))
    out = tmp_path / "o"
    out.mkdir()
    cmd = [shutil.which("liggghts"), "-in", str(EXAMPLE / "in.falling_disk"), "-var", "out", str(out),
           "-var", "scene", str(EXAMPLE / "water.toml"), "-var", "tend", "0.002",
           "-log", str(out / "log.liggghts"), "-screen", "none"]
    cp = subprocess.run(cmd, cwd=out, env=env, capture_output=True, text=True, timeout=120)
    log = (out / "log.liggghts").read_text(errors="replace")
    assert cp.returncode == 0 and "ERROR" not in log, log[-2000:] + cp.stderr
    assert (out / "summary.json").is_file()
    # and without the preload the stock executable does not know the style
    cp = subprocess.run(cmd, cwd=out, capture_output=True, text=True, timeout=120)
    # LIGGGHTS may write stray bytes after its error message: read leniently
    assert "Invalid fix style" in (out / "log.liggghts").read_text(errors="replace") + cp.stdout + cp.stderr
