"""Published reference data kept in ``data/reference/`` (see its README.md for provenance)."""
from __future__ import annotations

import csv
import io
from pathlib import Path

import numpy as np

from . import REFERENCE_DIR


def _column(values: list[str]) -> np.ndarray:
    """Float array if every non-empty field is a number (empty fields -> NaN), else str."""
    out = []
    for v in values:
        v = v.strip()
        if v == "":
            out.append(np.nan)
            continue
        try:
            out.append(float(v))
        except ValueError:
            return np.array([s.strip() for s in values], dtype=str)
    return np.array(out, dtype=float)


def read_commented_csv(path: str | Path) -> dict[str, np.ndarray]:
    """Read a CSV whose leading lines may start with ``#``; the first other line holds the
    column names. Returns one numpy array per column (float where numeric, else str)."""
    path = Path(path)
    lines = [ln for ln in path.read_text(encoding="utf-8").splitlines()
             if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise ValueError(f"{path}: no column-name line")
    rows = list(csv.reader(io.StringIO("\n".join(lines))))
    names = [n.strip() for n in rows[0]]
    body = rows[1:]
    for k, r in enumerate(body):
        if len(r) != len(names):
            raise ValueError(f"{path}: data row {k + 1} has {len(r)} fields, "
                             f"header has {len(names)}")
    return {n: _column([r[i] for r in body]) for i, n in enumerate(names)}


def reference_path(name: str) -> Path:
    """Path of ``data/reference/<name>``."""
    p = REFERENCE_DIR / name
    if not p.is_file():
        raise FileNotFoundError(f"reference file not found: {p}")
    return p


def load_csv(name: str) -> dict[str, np.ndarray]:
    """Read ``data/reference/<name>``: ``#`` lines skipped, the first other line is the
    column names. Numeric columns come back as float arrays (empty fields -> NaN), the
    others (``source``, ``series``, ``quantity`` ...) as str arrays."""
    return read_commented_csv(reference_path(name))
