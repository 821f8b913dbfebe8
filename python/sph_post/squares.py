"""Falling squares (paper 5.4): the Archimedes equilibria we check against
(data/reference/floating_square_equilibrium.csv) and the measurements from a run.

A square of side a and relative density s floats corner-down (45 deg) for 9/32 < s < 23/32
with its lowest corner a sqrt(s) (s <= 1/2) below the water line; a sinking square rests on
the bed with the contact force (rho_s - rho_w) g a^2 per metre."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .bodies import read_body_csv, running_mean
from .outputs import read_pvd, read_summary, read_vtk

RHO_W, G, SIDE = 1000.0, 9.81, 0.1


def tilt_deg(angle_deg):
    """Angle of a face from the horizontal, folded into [-45, 45] (the square's symmetry)."""
    a = np.asarray(angle_deg, float)
    return (a + 45.0) % 90.0 - 45.0


def corner_down_draft(s: float, a: float = SIDE) -> float:
    return a * math.sqrt(s) if s <= 0.5 else a * (math.sqrt(2.0) - math.sqrt(1.0 - s))


def _level_of_frame(frame, dx, x_lo, x_hi) -> float:
    X = read_vtk(frame)["points"]
    strip = (X[:, 0] > x_lo) & (X[:, 0] < x_hi)
    return float(X[strip, 1].max() + 0.5 * dx)


def water_level(out_dir, x_lo=0.02, x_hi=0.12) -> float:
    """Free-surface height from the last particle frame: the highest particle in a strip
    away from the body, plus dx/2 (particles sit half a spacing below the surface)."""
    s = read_summary(out_dir)
    frames = sorted(Path(out_dir).glob("fluid_*.vtu"))
    return _level_of_frame(frames[-1], s["dx"], x_lo, x_hi)


def mean_water_level(out_dir, t_from: float, x_lo=0.02, x_hi=0.12) -> float:
    """The level of water_level averaged over the frames from t_from on: one frame's
    reading moves by about dx/10 as the surface particles jostle (1.4 % of the light
    square's draft at dx 0.01 m)."""
    s = read_summary(out_dir)
    levels = [_level_of_frame(f, s["dx"], x_lo, x_hi) for t, f in read_pvd(Path(out_dir) / "fluid.pvd") if t >= t_from]
    return float(np.mean(levels))


def smoothed_contact_force(b, width=0.1):
    t = np.asarray(b["t"], float)
    return t, running_mean(t, b["contact_fy"], width)


def equilibrium(out_dir) -> dict:
    """Final state of a falling-square run against its Archimedes equilibrium."""
    s = read_summary(out_dir)
    body = s["metrics"]["bodies"]["square"]
    rho_s = body["mass_kg"] / body["volume_m3"]
    r = {"density": rho_s, "dx": s["dx"], "wall_s": s["wall_s"], "t_end": s["simulated_time_s"],
         "y": body["position_m"][1], "tilt_deg": float(tilt_deg(body["angle_deg"])),
         "speed": float(np.linalg.norm(body["velocity_m_s"]))}
    if rho_s < RHO_W:
        level = water_level(out_dir)
        # lowest point of the square below the water line
        half = 0.5 * SIDE
        th = math.radians(body["angle_deg"])
        corners = [(math.cos(th) * x - math.sin(th) * y, math.sin(th) * x + math.cos(th) * y)
                   for x, y in ((-half, -half), (half, -half), (half, half), (-half, half))]
        lowest = body["position_m"][1] + min(c[1] for c in corners)
        r.update(water_level=level, draft=level - lowest,
                 expected_draft_corner_down=corner_down_draft(rho_s / RHO_W))
    if rho_s > RHO_W:
        r["contact_force_mean_last_fifth_N_per_m"] = body.get("contact_force_mean_last_fifth_N", [0, 0])[1]
        r["expected_contact_force_N_per_m"] = (rho_s - RHO_W) * G * SIDE * SIDE
    return r
