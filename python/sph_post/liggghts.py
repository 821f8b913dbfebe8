"""Running LIGGGHTS input scripts (through build/bin/liggghts-sph or a stock ``liggghts``)
from tests, examples and benchmarks, and reading what they write."""
from __future__ import annotations

import subprocess
import time
from pathlib import Path

import numpy as np

from .runner import mpirun_env


def run_liggghts(exe, input_file, out_dir, variables: dict | None = None, expect=(),
                 timeout=None, check=True, screen=None, ranks: int | None = None):
    """Run ``exe -in input_file -var out OUT -var k v ... -log OUT/log.liggghts -screen none``
    with OUT as the working directory (nothing is written beside the input file).
    screen: a file name (relative to OUT) to write the screen output to instead of
    ``-screen none`` (stock LIGGGHTS 3.8 segfaults in fix mesh/surface without a screen);
    it is checked for ERROR lines as the log is. ranks: run under ``mpirun -np ranks``
    (as root too, oversubscribing the cores if need be).

    Returns (completed_process, log_text, wall_seconds). With check=True raises
    RuntimeError with the command and the tail of log + output when LIGGGHTS exits non-zero,
    logs an ERROR, or a file named in ``expect`` (relative to OUT) is missing."""
    out = Path(out_dir).resolve()
    out.mkdir(parents=True, exist_ok=True)
    exe = str(exe)
    if "/" in exe:  # a path relative to the caller's directory, not to OUT
        exe = str(Path(exe).resolve())
    cmd = [exe, "-in", str(Path(input_file).resolve()), "-var", "out", str(out)]
    for k, v in (variables or {}).items():
        cmd += ["-var", str(k), str(v)]
    env = None
    if ranks is not None:
        mpirun, env = mpirun_env()
        cmd = [mpirun, "-np", str(ranks)] + cmd
    screen_path = None if screen is None else out / screen
    cmd += ["-log", str(out / "log.liggghts"), "-screen", "none" if screen_path is None else str(screen_path)]
    t0 = time.perf_counter()
    cp = subprocess.run(cmd, cwd=out, capture_output=True, text=True, timeout=timeout, env=env)
    wall = time.perf_counter() - t0
    log = out / "log.liggghts"
    text = log.read_text(errors="replace") if log.exists() else ""
    screen_text = screen_path.read_text(errors="replace") if screen_path and screen_path.exists() else ""
    missing = [f for f in expect if not (out / f).exists()]
    if check and (cp.returncode != 0 or "ERROR" in text or "ERROR" in screen_text or missing):
        tail = "\n".join((text + screen_text + cp.stdout + cp.stderr).strip().splitlines()[-30:])
        raise RuntimeError(f"{' '.join(cmd)}\nexited with {cp.returncode}"
                           f"{', missing ' + ', '.join(missing) if missing else ''}:\n{tail}")
    return cp, text, wall


def read_print_csv(path) -> dict[str, np.ndarray]:
    """A CSV written by ``fix print ... file F title "a,b,c"``: columns by name."""
    data = np.genfromtxt(path, delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def trajectory_deviation(t, y, t_ref, y_ref, y_start) -> float:
    """Largest |y - y_ref| over the common time range (y_ref interpolated to t), relative to
    the distance the reference travelled from y_start: the falling-disk comparison of a
    LIGGGHTS atom through fix sph/ale against the standalone rigid body."""
    t = np.asarray(t, float)
    keep = t <= np.max(t_ref) + 1e-12
    yr = np.interp(t[keep], t_ref, y_ref)
    travel = np.max(np.abs(np.asarray(y_ref) - y_start))
    return float(np.max(np.abs(np.asarray(y)[keep] - yr)) / travel)


def read_dump_frames(path) -> tuple[np.ndarray, list[dict[str, np.ndarray]]]:
    """A LIGGGHTS text ``dump custom``, frame by frame (atoms may come and go): (times as
    step numbers, one {column: array over that frame's atoms} per frame)."""
    steps, frames = [], []
    lines = Path(path).read_text().splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("ITEM: TIMESTEP"):
            steps.append(int(lines[i + 1]))
            n = int(lines[i + 3])
            j = i + 4
            while not lines[j].startswith("ITEM: ATOMS"):
                j += 1
            columns = lines[j].split()[2:]
            rows = (np.loadtxt(lines[j + 1:j + 1 + n], ndmin=2) if n else np.empty((0, len(columns))))
            frames.append({c: rows[:, k] for k, c in enumerate(columns)})
            i = j + 1 + n
        else:
            i += 1
    return np.array(steps), frames


def read_dump(path) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """A LIGGGHTS text ``dump custom`` (sorted by id, the same atoms in every frame):
    (times as step numbers, {column: array of shape (frames, atoms)})."""
    steps, frames = read_dump_frames(path)
    columns = list(frames[0]) if frames else []
    return steps, {c: np.array([f[c] for f in frames]) for c in columns}
