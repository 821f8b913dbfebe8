"""A floating block at the upstream edge of a stationary cover (examples/ice_block_at_cover).

Criteria (data/reference/ice_block_stability_criteria.csv, formulas as quoted in the
river-ice literature; the file's caveat: from memory, not the primary texts), with the
densimetric Froude number F_D = V / sqrt(g t (1 - s)), V the upstream mean velocity, t the
block's thickness, H the upstream depth and s = rho_block / rho_water:
  Pariset & Hausser (1961), vertical submergence: F_D = sqrt(2) (1 - t/H)
  Ashton (1974), under-turning:                   F_D = 2 (1 - t/H) / sqrt(5 - 3 (1 - t/H)^2)
A block below both stays at the edge; above them it is drawn under the cover.

``classify`` reads a run's block trajectory (body CSV) and says what happened:
  "entrained"    its centre passed beneath the cover's edge by half its length;
  "under-turned" it turned by more than 45 deg but stayed in front of the edge;
  "stays"        neither.
"""
from __future__ import annotations

import math
import numpy as np

from .reference import load_csv


def froude_pariset_hausser(t_over_h: float) -> float:
    return math.sqrt(2.0) * (1.0 - t_over_h)


def froude_ashton(t_over_h: float) -> float:
    r = 1.0 - t_over_h
    return 2.0 * r / math.sqrt(5.0 - 3.0 * r * r)


def densimetric_froude(v: float, t: float, s: float, g: float = 9.81) -> float:
    return v / math.sqrt(g * t * (1.0 - s))


def velocity_for_froude(fd: float, t: float, s: float, g: float = 9.81) -> float:
    return fd * math.sqrt(g * t * (1.0 - s))


def reference_table() -> dict[str, np.ndarray]:
    """The criteria as tabulated in data/reference (t_over_H, FD_Pariset_Hausser_1961,
    FD_Ashton_1974, ...)."""
    return load_csv("ice_block_stability_criteria.csv")


def classify(body: dict[str, np.ndarray], x_edge: float, length: float) -> dict:
    """Outcome of one run from the block's trajectory (read_body_csv): the outcome, the
    largest turn (deg), the time its centre passed x_edge + length / 2 (NaN if never) and
    its final position."""
    t, x = np.asarray(body["t"]), np.asarray(body["x"])
    angle = np.asarray(body["angle_deg"])
    passed = np.nonzero(x > x_edge + 0.5 * length)[0]
    max_turn = float(np.max(np.abs(angle)))
    if passed.size:
        outcome = "entrained"
    elif max_turn > 45.0:
        outcome = "under-turned"
    else:
        outcome = "stays"
    return {"outcome": outcome, "max_turn_deg": max_turn,
            "t_entrained_s": float(t[passed[0]]) if passed.size else float("nan"),
            "x_final_m": float(x[-1]), "y_final_m": float(np.asarray(body["y"])[-1]),
            "t_end_s": float(t[-1])}
