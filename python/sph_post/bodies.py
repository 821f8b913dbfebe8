"""Rigid-body output and the analytic references of the body validation cases.

DIR/body_<name>.csv  t, x, y, z, qw, qx, qy, qz, angle_deg, vx, vy, vz, wx, wy, wz,
                     fluid_fx/fy/fz, fluid_tx/ty/tz, contact_jx/jy/jz (cumulative impulse),
                     contact_fx/fy/fz (mean contact force since the previous row)
DIR/contacts.csv     t_impact, body, other, approach_speed, normal_impulse (bouncing impacts)
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from .outputs import read_csv


def read_body_csv(out_dir: str | Path, name: str) -> dict[str, np.ndarray]:
    return read_csv(Path(out_dir) / f"body_{name}.csv")


def read_contacts_csv(out_dir: str | Path) -> list[dict]:
    """Rows of contacts.csv with numbers converted (body and other stay strings)."""
    with open(Path(out_dir) / "contacts.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in ("t_impact", "approach_speed", "normal_impulse"):
            r[k] = float(r[k])
    return rows


def bounce_reference(h0: float, e: float, g: float, count: int):
    """Analytic bouncing ball dropped from rest with its bottom h0 above a plane:
    impact times t_n = t_0 (1 + 2 e (1 - e^n) / (1 - e)), t_0 = sqrt(2 h0 / g), n = 0..count-1,
    and rebound heights h_n = e^(2n) h0, n = 1..count."""
    t0 = math.sqrt(2.0 * h0 / g)
    times = np.array([t0 * (1.0 + 2.0 * e * (1.0 - e**n) / (1.0 - e)) for n in range(count)])
    heights = np.array([h0 * e ** (2 * n) for n in range(1, count + 1)])
    return times, heights


def rebound_heights(t: np.ndarray, bottom: np.ndarray, impact_times) -> np.ndarray:
    """Highest bottom position between consecutive impacts (the n-th rebound apex)."""
    out = []
    for a, b in zip(impact_times[:-1], impact_times[1:]):
        m = (t > a) & (t < b)
        if m.any():
            out.append(bottom[m].max())
    return np.array(out)


def running_mean(t, f, width):
    """Centred running mean of f(t) over a window of the given width (the acoustic ringing
    of the weakly compressible fluid is averaged out before comparing forces)."""
    t, f = np.asarray(t, float), np.asarray(f, float)
    return np.array([f[np.abs(t - x) <= 0.5 * width].mean() for x in t])


def l2_error(t_sim, f_sim, t_ref, f_ref) -> float:
    """Relative L2 error (paper eq. 13) of a simulated series against reference points:
    sqrt(sum (f_sim(t_k) - f_ref_k)^2 / sum f_ref_k^2), f_sim interpolated linearly at t_k."""
    f = np.interp(t_ref, t_sim, f_sim)
    return float(np.sqrt(np.sum((f - f_ref) ** 2) / np.sum(np.asarray(f_ref) ** 2)))
