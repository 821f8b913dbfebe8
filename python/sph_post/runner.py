"""Running the standalone driver: ``sph-ale run SCENE --out DIR --set key=value ...``."""
from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path
from typing import Iterable, Mapping

from . import SPH_ALE_EXE


def mpirun_env() -> tuple[str, dict]:
    """(mpirun executable, environment) for Open MPI runs as root and on more ranks than
    cores; RuntimeError when mpirun is missing."""
    exe = shutil.which("mpirun")
    if exe is None:
        raise RuntimeError("mpirun not found: scripts/setup.sh installs openmpi-bin")
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    return exe, env


def _set_args(sets) -> list[str]:
    if sets is None:
        return []
    if isinstance(sets, Mapping):
        items = [f"{k}={v}" for k, v in sets.items()]
    elif isinstance(sets, str):
        items = [sets]
    else:
        items = [str(s) for s in sets]
    args = []
    for s in items:
        if "=" not in s:
            raise ValueError(f"--set needs key=value, got {s!r}")
        args += ["--set", s]
    return args


def run_scene(scene_path, out_dir, sets: Iterable[str] | Mapping | None = (), check: bool = True,
              exe: str | Path | None = None, timeout: float | None = None,
              extra_args: Iterable[str] = ()):
    """Run ``exe run SCENE --out OUT_DIR [--set k=v ...]``.

    ``sets``: ["numerics.dx=0.05", ...] or {"numerics.dx": 0.05}. Returns
    ``(completed_process, summary)``, summary being the dict from OUT_DIR/summary.json when
    this run wrote it, else None. With ``check`` a non-zero exit raises AssertionError
    carrying the command and the tail of its output."""
    exe = Path(exe) if exe is not None else SPH_ALE_EXE
    out_dir = Path(out_dir)
    summary_path = out_dir / "summary.json"
    before = summary_path.stat().st_mtime_ns if summary_path.exists() else None
    cmd = [str(exe), "run", str(scene_path), "--out", str(out_dir), *_set_args(sets),
           *map(str, extra_args)]
    cp = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    if check and cp.returncode != 0:
        tail = "\n".join((cp.stdout + "\n" + cp.stderr).strip().splitlines()[-40:])
        raise AssertionError(f"{' '.join(cmd)}\nexited with {cp.returncode}:\n{tail}")
    summary = None
    if summary_path.exists() and summary_path.stat().st_mtime_ns != before:
        with open(summary_path, encoding="utf-8") as f:
            summary = json.load(f)
    return cp, summary
