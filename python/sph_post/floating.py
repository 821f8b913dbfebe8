"""Floating and sinking spheres in still water (examples/liggghts_floating_spheres):
Archimedes' draft of a floating sphere, the free-surface level from the fluid output, and
settling measures of a trajectory. numpy only.

Definitions
-----------
draft      depth of the sphere's lowest point below the free surface far from the sphere,
           d = level - (z_centre - r). At rest a floating sphere of density ratio
           s = rho_s / rho_w < 1 displaces its own mass: the spherical cap below the surface,
           V_cap(d) = pi d^2 (3 r - d) / 3, equals s 4/3 pi r^3 (``archimedes_draft``).
level      the free surface far from the sphere. A sphere dropped into a tank of still
           depth H0 and area A raises it to H0 + V_sub / A, V_sub the submerged volume
           (``expected_level``); the measured level (``surface_level``) is taken from the
           fluid particles themselves.
submerged  weight of a fully submerged sphere in water, (rho_s - rho_w) g V: what the bottom
weight     must carry when the sphere rests on it (``submerged_weight``).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np


def sphere_volume(r: float) -> float:
    return 4.0 / 3.0 * np.pi * r ** 3


def cap_volume(r: float, d):
    """Volume of the spherical cap of height d (0 <= d <= 2r) of a sphere of radius r."""
    d = np.asarray(d, float)
    return np.pi * d * d * (3.0 * r - d) / 3.0


def archimedes_draft(r: float, density_ratio: float) -> float:
    """The draft d in [0, 2r] of a floating sphere: cap_volume(r, d) = s sphere_volume(r).
    Raises ValueError for s outside (0, 1) (the sphere does not float)."""
    s = float(density_ratio)
    if not 0.0 < s < 1.0:
        raise ValueError(f"density ratio {s} does not float (needs 0 < s < 1)")
    target = s * sphere_volume(r)
    lo, hi = 0.0, 2.0 * r  # cap_volume is increasing on [0, 2r]
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if cap_volume(r, mid) < target:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def submerged_volume(r: float, density_ratio: float) -> float:
    """Volume below the surface at rest: s V for a floating sphere, V for one that sinks."""
    return sphere_volume(r) * min(float(density_ratio), 1.0)


def expected_level(still_depth: float, tank_area: float, r: float, density_ratio: float,
                   bottom: float = 0.0, removed_volume: float = 0.0) -> float:
    """The free surface after the sphere came to rest: the still level raised by the
    submerged volume over the tank area (the fluid volume conserved), less the fluid
    removed at the start (a sphere created inside the water takes the particles within
    dx / 2 of it out of the fluid)."""
    return bottom + still_depth + (submerged_volume(r, density_ratio) - removed_volume) / tank_area


def submerged_weight(r: float, rho_s: float, rho_w: float = 1000.0, g: float = 9.81) -> float:
    """(rho_s - rho_w) g V: the load of a sphere resting on the bottom under water."""
    return (rho_s - rho_w) * g * sphere_volume(r)


def equilibrium_centre(level: float, r: float, density_ratio: float, bottom: float = 0.0) -> float:
    """Centre height at rest: level - draft + r when floating, bottom + r when it sinks."""
    if density_ratio < 1.0:
        return level - archimedes_draft(r, density_ratio) + r
    return bottom + r


def surface_level(points, centre_xy, exclude_radius: float, dx: float, volumes=None,
                  bounds=None) -> dict:
    """Free-surface level far from a body, from the fluid particles: the particles are
    binned into square columns of side dx in (x, y); in each column whose centre lies
    farther than ``exclude_radius`` from ``centre_xy`` (horizontally) the surface is the
    highest particle plus half its size (volume^(1/3) / 2 from ``volumes``, else dx / 2),
    as on the initial lattice, where the top particles sit dx / 2 below the block's top.
    bounds = (xmin, xmax, ymin, ymax) limits the columns (default: the particles' extent).

    Returns {"level": mean over the columns, "std": spread between columns, "columns": n}."""
    p = np.asarray(points, float)
    if p.ndim != 2 or p.shape[1] < 3 or len(p) == 0:
        raise ValueError("points must be an (N, 3) array with N > 0")
    half = 0.5 * (np.cbrt(np.asarray(volumes, float)) if volumes is not None else np.full(len(p), dx))
    if bounds is None:
        bounds = (p[:, 0].min() - 0.5 * dx, p[:, 0].max() + 0.5 * dx,
                  p[:, 1].min() - 0.5 * dx, p[:, 1].max() + 0.5 * dx)
    xmin, xmax, ymin, ymax = bounds
    nx = max(1, int(round((xmax - xmin) / dx)))
    ny = max(1, int(round((ymax - ymin) / dx)))
    ix = np.clip(((p[:, 0] - xmin) / (xmax - xmin) * nx).astype(int), 0, nx - 1)
    iy = np.clip(((p[:, 1] - ymin) / (ymax - ymin) * ny).astype(int), 0, ny - 1)
    col = ix * ny + iy
    top = np.full(nx * ny, -np.inf)
    np.maximum.at(top, col, p[:, 2] + half)
    cx = xmin + (np.arange(nx) + 0.5) * (xmax - xmin) / nx
    cy = ymin + (np.arange(ny) + 0.5) * (ymax - ymin) / ny
    gx, gy = np.meshgrid(cx, cy, indexing="ij")
    far = (np.hypot(gx - centre_xy[0], gy - centre_xy[1]) > exclude_radius).ravel()
    keep = far & np.isfinite(top)
    if not keep.any():
        raise ValueError("no fluid column outside the exclusion radius")
    return {"level": float(top[keep].mean()), "std": float(top[keep].std()), "columns": int(keep.sum())}


def pressure_level(points, pressure, centre_xy, exclude_radius: float, level: float,
                   surface_rows: float, rho_w: float = 1000.0, g: float = 9.81) -> dict:
    """Where the fluid's own pressure field puts the free surface: a straight line
    p = -k (z - z0) fitted to the particles farther than ``exclude_radius`` from the body's
    axis and more than ``surface_rows`` below ``level``, the particles' surface from
    ``surface_level`` (the surface rows carry the
    kernel truncation's excess pressure; docs/bodies.md), extrapolated to p = 0.

    Returns {"level": z0, "gradient": k / (rho_w g), "particles": n}. On the sphere case at
    d = 4 dx it lies 0.18-0.42 dx above ``level``, and the floating spheres' drafts against
    it are -1.5 / -2.6 % off Archimedes (500 / 920 kg/m^3)."""
    p = np.asarray(points, float)
    q = np.asarray(pressure, float)
    far = np.hypot(p[:, 0] - centre_xy[0], p[:, 1] - centre_xy[1]) > exclude_radius
    keep = far & (p[:, 2] < level - surface_rows)
    if keep.sum() < 3:
        raise ValueError("fewer than 3 fluid particles below the surface rows outside the exclusion radius")
    slope, intercept = np.polyfit(p[keep, 2], q[keep], 1)
    if not slope < 0.0:
        raise ValueError(f"pressure does not grow with depth (slope {slope:g} Pa/m)")
    return {"level": float(-intercept / slope), "gradient": float(-slope / (rho_w * g)), "particles": int(keep.sum())}


def window(t, t_from: float):
    """Mask of the samples with t >= t_from."""
    return np.asarray(t, float) >= t_from


def settling(t, z, t_from: float) -> dict:
    """Settling measures of a centre height z(t) over t >= t_from: mean, the half range
    (max - min) / 2 as the amplitude left, standard deviation and the mean |dz/dt|."""
    t = np.asarray(t, float)
    z = np.asarray(z, float)
    m = window(t, t_from)
    if m.sum() < 2:
        raise ValueError(f"fewer than two samples after t = {t_from}")
    zm = z[m]
    speed = np.abs(np.diff(zm) / np.diff(t[m]))
    return {"mean": float(zm.mean()), "amplitude": float(0.5 * (zm.max() - zm.min())),
            "std": float(zm.std()), "mean_speed": float(speed.mean()), "samples": int(m.sum())}


def draft_error(level: float, z_centre: float, r: float, density_ratio: float) -> dict:
    """Measured draft level - (z_centre - r) against Archimedes: {draft, archimedes,
    relative_error} (relative_error = measured / archimedes - 1; positive: floats deep)."""
    d = level - (z_centre - r)
    d0 = archimedes_draft(r, density_ratio)
    return {"draft": float(d), "archimedes": float(d0), "relative_error": float(d / d0 - 1.0)}


# ----------------------------------------------------------------------------- one run

def _read_sphere_csv(out_dir) -> dict:
    data = np.genfromtxt(str(out_dir) + "/sphere.csv", delimiter=",", names=True)
    return {name: np.atleast_1d(data[name]) for name in data.dtype.names}


def body_elements(owner, points, centre, r: float, dx: float) -> np.ndarray:
    """Mask of the surface elements of the sphere centred at ``centre``: those of the owner
    whose elements all lie on the sphere (|x_b - c| = r within dx / 4). A plate the sphere
    rests on touches it at one point, so its owner does not qualify."""
    owner = np.asarray(owner)
    dist = np.linalg.norm(np.asarray(points, float) - np.asarray(centre, float), axis=1)
    mask = np.zeros(len(owner), bool)
    for o in np.unique(owner):
        m = owner == o
        if np.all(np.abs(dist[m] - r) < 0.25 * dx):
            mask |= m
    return mask


def pressure_bands(points, force, area, centre, level: float, rho_w: float = 1000.0,
                   g: float = 9.81, bands: int = 10) -> list[dict]:
    """Load pressure on a sphere's surface elements against hydrostatic, by polar band.

    points, force, area: the sphere's elements (walls_*.vtp: points, force, area); the
    load pressure of an element is p = -force . n / area (n the outward normal, from the
    centre), the hydrostatic one p_h = rho_w g (level - z). Bands are equal intervals of
    n_z in [-1, 1] (bottom first). Each band: elements, mean p / p_h, its vertical force
    fz = sum force_z and the hydrostatic fz_h = -sum area p_h n_z, and excess = fz - fz_h:
    which part of the sphere carries a buoyancy error."""
    x = np.asarray(points, float)
    F = np.asarray(force, float)
    a = np.asarray(area, float)
    n = x - np.asarray(centre, float)
    n /= np.linalg.norm(n, axis=1)[:, None]
    p = -(F * n).sum(axis=1) / a
    ph = rho_w * g * (level - x[:, 2])
    edges = np.linspace(-1.0, 1.0, bands + 1)
    k = np.clip(np.digitize(n[:, 2], edges) - 1, 0, bands - 1)
    out = []
    for b in range(bands):
        m = k == b
        fz, fz_h = float(F[m, 2].sum()), float(-(a[m] * ph[m] * n[m, 2]).sum())
        out.append({"nz_from": float(edges[b]), "nz_to": float(edges[b + 1]), "elements": int(m.sum()),
                    "p_over_hydrostatic": float(p[m].sum() / ph[m].sum()) if m.any() else float("nan"),
                    "fz": fz, "fz_hydrostatic": fz_h, "excess": fz - fz_h})
    return out


def analyse_run(out_dir, rho_s: float, r: float, still_depth: float, tank: float, dx: float,
                t_from: float, rho_w: float = 1000.0, g: float = 9.81,
                exclude_radius: float | None = None) -> dict:
    """Measures of one run of examples/liggghts_floating_spheres/in.floating in out_dir
    (sphere.csv, fluid.pvd, walls.pvd; tank [0, tank]^2, bottom z = 0) over t >= t_from:

    z           settling() of the centre height
    level       free surface far from the sphere (surface_level, columns farther than
                exclude_radius, default r + 1.5 dx, from the centre), mean over the fluid
                frames of the window; level_std the spread of the frame means;
                level_expected = expected_level(), less the particles removed inside the
                sphere at the start (summary.json, dx^3 each); level_pressure the
                pressure_level() of each frame (outside r + 2 dx, below the top 2 dx), mean
    draft       draft_error() against the measured level, and draft_vs_expected_level,
                draft_vs_pressure_level
    fluid_fz    vertical fluid force on the sphere: mean (and std) over the window's frames
                of the sum of its surface-element forces (walls_*.vtp)
    pressure_bands  pressure_bands() against the measured level, mean over those frames
    contact_fz  vertical contact force of the bottom on the sphere (LIGGGHTS store_force):
                mean, std over the window's rows of sphere.csv
    weight      m g; submerged_weight (rho_s - rho_w) g V
    speed_max   largest |v| of the centre in the window; xy_drift, distance of the centre
                from the tank's axis at the end
    """
    from .outputs import read_pvd, read_vtk

    import json

    s = rho_s / rho_w
    summary = json.loads((Path(out_dir) / "summary.json").read_text())
    removed = int(summary["metrics"].get("fluid_particles_removed_inside_bodies", 0))
    sph = _read_sphere_csv(out_dir)
    t = sph["t"]
    m = window(t, t_from)
    R = exclude_radius if exclude_radius is not None else r + 1.5 * dx
    levels, plevels, forces, bands_per_frame = [], [], [], []
    for tf, f in read_pvd(str(out_dir) + "/fluid.pvd"):
        if tf < t_from - 1e-9:
            continue
        cx, cy = np.interp(tf, t, sph["x"]), np.interp(tf, t, sph["y"])
        v = read_vtk(f)
        levels.append(surface_level(v["points"], (cx, cy), R, dx, volumes=v["point_data"]["volume"],
                                    bounds=(0.0, tank, 0.0, tank))["level"])
        plevels.append(pressure_level(v["points"], v["point_data"]["pressure"], (cx, cy), r + 2.0 * dx,
                                      levels[-1], 2.0 * dx, rho_w, g)["level"])
    if not levels:
        raise ValueError(f"{out_dir}: no fluid frame after t = {t_from}")
    level = float(np.mean(levels))
    for tf, f in read_pvd(str(out_dir) + "/walls.pvd"):
        if tf < t_from - 1e-9:
            continue
        c = [np.interp(tf, t, sph[k]) for k in ("x", "y", "z")]
        w = read_vtk(f)
        pd = w["point_data"]
        mask = body_elements(pd["owner"], w["points"], c, r, dx)
        forces.append(float(pd["force"][mask, 2].sum()))
        if "area" in pd:  # load pressure by polar band against hydrostatic below the level
            bands_per_frame.append(pressure_bands(w["points"][mask], pd["force"][mask], pd["area"][mask], c, level))
    if not forces:
        raise ValueError(f"{out_dir}: no walls frame after t = {t_from}")
    zs = settling(t, sph["z"], t_from)
    # mean over the window's frames of each band (where on the sphere a buoyancy error sits)
    bands = [{key: (rows[0][key] if key in ("nz_from", "nz_to") else float(np.mean([q[key] for q in rows])))
              for key in rows[0]}
             for rows in zip(*bands_per_frame)]
    out = {
        "rho_s": rho_s, "density_ratio": s, "dx": dx, "t_from": t_from, "t_end": float(t[-1]),
        "z": zs,
        "level": level, "level_std": float(np.std(levels)), "frames": len(levels),
        "level_pressure": float(np.mean(plevels)),
        "level_expected": expected_level(still_depth, tank * tank, r, s, removed_volume=removed * dx ** 3),
        "particles_removed": removed,
        "fluid_fz": float(np.mean(forces)), "fluid_fz_std": float(np.std(forces)),
        "pressure_bands": bands,
        "contact_fz": float(sph["contact_fz"][m].mean()), "contact_fz_std": float(sph["contact_fz"][m].std()),
        "contact_fz_min": float(sph["contact_fz"][m].min()),
        "weight": rho_s * g * sphere_volume(r), "buoyancy_full": rho_w * g * sphere_volume(r),
        "submerged_weight": submerged_weight(r, rho_s, rho_w, g),
        "speed_max": float(np.sqrt(sph["vx"][m] ** 2 + sph["vy"][m] ** 2 + sph["vz"][m] ** 2).max()),
        "xy_drift": float(np.hypot(sph["x"][-1] - 0.5 * tank, sph["y"][-1] - 0.5 * tank)),
        "bottom_gap": float((sph["z"][m] - r).max()),
        "bottom_overlap": float(-(sph["z"][m] - r).min()),
    }
    if s < 1.0:
        out["draft"] = draft_error(level, zs["mean"], r, s)
        out["draft_vs_expected_level"] = draft_error(out["level_expected"], zs["mean"], r, s)
        out["draft_vs_pressure_level"] = draft_error(out["level_pressure"], zs["mean"], r, s)
        out["z_equilibrium"] = equilibrium_centre(level, r, s)
    else:
        out["z_equilibrium"] = r
        out["contact_vs_submerged_weight"] = out["contact_fz"] / out["submerged_weight"] - 1.0
    return out
