"""Uniform open-channel flow through an inflow and an outflow (examples/open_channel).

The inviscid steady state over a frictionless bed is the uniform state itself: depth H,
velocity U, hydrostatic pressure, mass flux rho U H per metre. ``analyse_channel`` reads a
run's VTK frames, ``open_boundaries.csv`` and ``probes.csv`` and returns, per frame and as
means over a time window, the depth and velocity of the middle of the channel, the mass
rates through the open boundaries and the bed pressure, each with its relative error.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from .outputs import read_csv, read_pvd, read_probes_csv, read_summary, read_vtk


def channel_frames(out_dir: str | Path, dx: float, x_depth=(0.9, 1.1), x_velocity=(0.5, 1.5)):
    """(t, depth, mean u_x, particles) per VTK frame: depth = highest particle + dx/2 in the
    strip x_depth, u_x = mean over the particles in x_velocity."""
    rows = []
    for t, path in read_pvd(Path(out_dir) / "fluid.pvd"):
        v = read_vtk(path)
        x, y = v["points"][:, 0], v["points"][:, 1]
        u = v["point_data"]["velocity"][:, 0]
        strip = (x > x_depth[0]) & (x < x_depth[1])
        mid = (x > x_velocity[0]) & (x < x_velocity[1])
        rows.append((t, y[strip].max() + 0.5 * dx, u[mid].mean(), x.size))
    a = np.array(rows)
    return {"t": a[:, 0], "depth": a[:, 1], "velocity": a[:, 2], "particles": a[:, 3]}


def analyse_channel(out_dir: str | Path, H: float, U: float, rho0: float = 1000.0,
                    g: float = 9.81, window=(8.0, 12.0), inlet: str = "inlet",
                    outlet: str = "outlet", probe: str = "bed_mid") -> dict:
    out_dir = Path(out_dir)
    s = read_summary(out_dir)
    dx = float(s["dx"])
    fr = channel_frames(out_dir, dx)
    w = (fr["t"] >= window[0] - 1e-9) & (fr["t"] <= window[1] + 1e-9)
    ob = read_csv(out_dir / "open_boundaries.csv")
    t = np.asarray(ob["t"])
    i0, i1 = np.searchsorted(t, window[0] - 1e-9), np.searchsorted(t, window[1] + 1e-9) - 1
    span = t[i1] - t[i0]
    rate_in = (ob[f"{inlet}_mass"][i1] - ob[f"{inlet}_mass"][i0]) / span
    rate_out = (ob[f"{outlet}_mass"][i1] - ob[f"{outlet}_mass"][i0]) / span
    q = rho0 * U * H
    pr = read_probes_csv(out_dir)
    pw = (np.asarray(pr["t"]) >= window[0]) & (np.asarray(pr["t"]) <= window[1])
    p_bed = float(np.mean(np.asarray(pr[probe])[pw]))
    m = s["metrics"]
    depth, vel = fr["depth"][w], fr["velocity"][w]
    return {
        "frames": fr, "window": window, "dx": dx,
        "depth_mean": float(depth.mean()), "depth_mean_rel": float(depth.mean() / H - 1),
        "depth_max_rel": float(np.max(np.abs(depth / H - 1))),
        "velocity_mean": float(vel.mean()), "velocity_mean_rel": float(vel.mean() / U - 1),
        "velocity_max_rel": float(np.max(np.abs(vel / U - 1))),
        "rate_in": float(rate_in), "rate_in_rel": float(rate_in / q - 1),
        "rate_out": float(rate_out), "rate_out_rel": float(rate_out / q - 1),
        "particles_min_rel": float(fr["particles"][w].min() / fr["particles"][0] - 1),
        "particles_max_rel": float(fr["particles"][w].max() / fr["particles"][0] - 1),
        "bed_pressure": p_bed, "bed_pressure_rel": float(p_bed / (rho0 * g * H) - 1),
        "mass_balance_error": float(m["open_boundary_mass_balance_error"]),
        "mass_relative_change": float(m["mass_relative_change"]),
    }
