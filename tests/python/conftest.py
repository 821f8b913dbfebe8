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
"""
import os
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "python"))

from sph_post import runner  # noqa: E402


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
