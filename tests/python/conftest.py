"""Shared pytest fixtures. Tests import the post-processing package as ``sph_post``
(``<repo>/python`` is put on sys.path here).

Fixtures
--------
repo_root    the repository root (Path)
sph_ale_exe  build/bin/sph-ale; the test fails (never skips) when it is missing
run_scene    run_scene(scene_path, out_dir, sets=[...], check=True, timeout=None)
             -> (completed_process, summary dict or None); runs
             ``sph-ale run SCENE --out DIR --set k=v ...``
liggghts_exe build/bin/liggghts-sph (the project's LIGGGHTS launcher); the environment
             variable LIGGGHTS_EXE overrides it (e.g. /usr/bin/liggghts for a peer run)

Order: the files in SLOWEST_FIRST run first, the rest after them in their usual order, so
that scripts/run-tests.sh's two workers (pytest-xdist, whole files) finish together.
"""
import os
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "python"))

from sph_post import runner  # noqa: E402

# The slowest files, longest first: seconds of each on the 2-core machine (pytest
# --durations=0, 2026-12-25, one worker, two threads per run). Keep in step with the
# --durations list that scripts/run-tests.sh prints.
SLOWEST_FIRST = (
    "test_falling_squares_example.py",  # 563 s (three runs side by side)
    "test_open_channel.py",  # 283 s before its runs were cut to 10 / 4 / 3 s (2026-12-25)
    "test_hydrostatic.py",  # 281 s
    "test_falling_squares.py",  # 140 s
    "test_liggghts_floating_spheres.py",  # 92 s
    "test_wedge.py",  # 87 s
    "test_liggghts_mpi.py",  # 77 s
    "test_liggghts_drifting_disk.py",  # 54 s
    "test_ice_block_at_cover.py",  # 44 s (2026-12-25)
    "test_dambreak_pressure.py",  # 39 s
    "test_liggghts_workflow.py",  # 35 s
)


def pytest_collection_modifyitems(config, items):
    """Slowest files first (stable: the order within a file and among the others is kept)."""
    rank = {name: k for k, name in enumerate(SLOWEST_FIRST)}
    items.sort(key=lambda item: rank.get(Path(str(item.fspath)).name, len(rank)))


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def sph_ale_exe(repo_root) -> Path:
    exe = repo_root / "build" / "bin" / "sph-ale"
    if not (exe.is_file() and exe.stat().st_mode & 0o111):
        pytest.fail(f"driver not built: {exe} is missing; run `bash scripts/setup.sh` first",
                    pytrace=False)
    return exe


@pytest.fixture(scope="session")
def run_scene(sph_ale_exe):
    """run_scene(scene_path, out_dir, sets=[...], check=True, timeout=None, extra_args=())
    -> (subprocess.CompletedProcess, summary dict or None)."""

    def _run(scene_path, out_dir, sets=(), check=True, timeout=None, extra_args=()):
        return runner.run_scene(scene_path, out_dir, sets=sets, check=check, exe=sph_ale_exe,
                                timeout=timeout, extra_args=extra_args)

    return _run


@pytest.fixture(scope="session")
def liggghts_exe(repo_root) -> Path:
    override = os.environ.get("LIGGGHTS_EXE")
    exe = Path(override) if override else repo_root / "build" / "bin" / "liggghts-sph"
    if not (exe.is_file() and exe.stat().st_mode & 0o111):
        pytest.fail(f"LIGGGHTS launcher not built: {exe} is missing; run `bash scripts/setup.sh` first",
                    pytrace=False)
    return exe
