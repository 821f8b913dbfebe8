"""Ice floes at a row of bridge piers (examples/ice_floes_at_piers): what a run's output says.

A run directory holds params.json (run.py), loads.csv (in.piers: the piers' contact force on
the floes, whose opposite is the ice load on the piers; floes passed), floes.dump (the floes' positions and velocities), mesh_piers.csv
(the fix: the fluid's load on each pier triangle, 10 per pier in order) and the fluid frames.

Outcome of a run (classify): the floes either all clear the row of piers ("passed": every
centre past the piers' downstream faces by d/2), or some have not cleared it at the end and
have stopped, their mean speed below a tenth of the inflow speed ("jammed": in front of the
piers or wedged in a gap; they carry the drag of the flow to the piers, the ice load). A run
that ends with floes still moving towards or through the row is "arriving".
"""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from .liggghts import read_dump_frames, read_print_csv
from .outputs import read_csv, read_pvd, read_vtk

TRIANGLES_PER_PIER = 10  # run.py's piers: boxes open at the foot
RHO0, G = 1000.0, 9.81  # water.toml's rho0 and in.piers' gravity
DEM_STEP = 1e-4  # s, in.piers' dt


def pier_fluid_loads(out: Path, piers: int) -> tuple[np.ndarray, np.ndarray]:
    """(frame times, fluid force on each pier, shape (frames, piers, 3), N): each frame's mean
    since the previous frame (fx_mean..fz_mean of mesh_piers.csv), summed over the pier's
    triangles."""
    m = read_csv(out / "mesh_piers.csv")
    tri = m["triangle"].astype(int)
    pier = (tri - tri.min()) // TRIANGLES_PER_PIER
    times = np.unique(m["t"])
    f = np.zeros((len(times), piers, 3))
    k = np.searchsorted(times, m["t"])
    for c, name in enumerate(("fx_mean", "fy_mean", "fz_mean")):
        np.add.at(f[:, :, c], (k, pier), m[name])
    return times, f


def piezometric_levels(out: Path, x_ranges, y_range, dx: float) -> tuple[np.ndarray, np.ndarray]:
    """(frame times, piezometric level in each x range, shape (frames, len(x_ranges)), m): the
    bed row of particles (centres below dx), z + p / (rho0 g), averaged over the range. Under
    a floating floe this is the level the floe displaces, so floes do not hide the water."""
    times, levels = [], []
    for t, path in read_pvd(out / "fluid.pvd"):
        v = read_vtk(path)
        p, pr = v["points"], v["point_data"]["pressure"]
        row = []
        for x0, x1 in x_ranges:
            sel = ((p[:, 0] >= x0) & (p[:, 0] < x1) & (p[:, 1] >= y_range[0]) & (p[:, 1] < y_range[1])
                   & (p[:, 2] < dx))
            row.append(float(np.mean(p[sel, 2] + pr[sel] / (RHO0 * G))) if np.any(sel) else np.nan)
        times.append(t)
        levels.append(row)
    return np.array(times), np.array(levels)


def analyse(out: str | Path, window: float = 2.0, levels: bool = True) -> dict:
    """Everything plot.py and the tests read from a run; means over the last `window` s."""
    out = Path(out)
    prm = json.loads((out / "params.json").read_text())
    U, H, b, xp = prm["speed"], prm["depth"], prm["pier_width"], prm["pier_x"]
    loads = read_print_csv(out / "loads.csv")
    steps, frames = read_dump_frames(out / "floes.dump")
    t_dump = steps * DEM_STEP
    d = prm["floe_diameter"]
    clear = xp + b + 0.5 * d  # a floe whose centre is past this has cleared the row of piers
    upstream = np.array([np.sum(f["x"] < clear) for f in frames])
    # a floe is "at the piers" once its front is within d/2 of their faces and it has not
    # cleared them (in front of a pier, or wedged in a gap)
    held = np.array([np.sum((f["x"] > xp - d) & (f["x"] < clear)) for f in frames])
    speed_up = np.array([np.mean(f["vx"][f["x"] < clear]) if np.any(f["x"] < clear) else np.nan
                         for f in frames])
    t_f, f_fluid = pier_fluid_loads(out, prm["piers"])
    t_end = float(loads["t"][-1])
    w_load = loads["t"] >= t_end - window
    w_fluid = t_f >= t_end - window
    r = {
        "params": prm,
        "t_end": t_end,
        "floes": int(prm["floes"]),
        "passed": int(round(loads["passed"][-1])),
        "t_dump": t_dump, "upstream": upstream, "held": held, "speed_upstream": speed_up,
        "loads": loads, "t_fluid": t_f, "pier_fluid": f_fluid,
        # loads.csv has the piers' contact force on the floes; the ice load on the piers is its
        # opposite (positive downstream)
        "ice_load_x": -loads["contact_fx"],
        "ice_fx_mean": float(np.mean(-loads["contact_fx"][w_load])),
        "ice_fx_max": float(np.max(-loads["contact_fx"])),
        "fluid_fx_mean": float(np.mean(f_fluid[w_fluid, :, 0].sum(axis=1))),
        "fluid_fx_per_pier_mean": np.mean(f_fluid[w_fluid, :, 0], axis=0),
        "final_upstream": int(upstream[-1]),
        "final_speed_upstream": float(speed_up[-1]) if np.isfinite(speed_up[-1]) else None,
    }
    # the drag of an open-channel flow on one square pier, 0.5 rho Cd b H U^2 with Cd = 2
    r["pier_drag_estimate"] = 0.5 * 1000.0 * 2.0 * b * H * U * U
    r["outcome"] = classify(r)
    if levels:
        W = prm["width"]
        x_up = (xp - 0.6, xp - 0.2)
        x_down = (xp + b + 0.2, xp + b + 0.6)
        t_l, lv = piezometric_levels(out, [x_up, x_down], (0.0, W), prm["dx"])
        r["t_levels"], r["levels"] = t_l, lv
        wl = t_l >= t_end - window
        r["level_up_mean"] = float(np.nanmean(lv[wl, 0]))
        r["level_down_mean"] = float(np.nanmean(lv[wl, 1]))
    return r


def classify(r: dict) -> str:
    U = r["params"]["speed"]
    if r["final_upstream"] == 0:
        return "passed"
    v = r["final_speed_upstream"]
    if v is not None and abs(v) < 0.1 * U and r["held"][-1] > 0:
        return "jammed"
    return "arriving"


def headline(r: dict) -> dict:
    """The run's numbers as plain JSON (run.py prints it, plot.py writes it beside the plot)."""
    keys = ("t_end", "floes", "passed", "final_upstream", "final_speed_upstream", "outcome",
            "ice_fx_mean", "ice_fx_max", "fluid_fx_mean", "pier_drag_estimate",
            "level_up_mean", "level_down_mean")
    h = {k: r[k] for k in keys if k in r}
    h["fluid_fx_per_pier_mean"] = [float(v) for v in r["fluid_fx_per_pier_mean"]]
    h["floe_gap_ratio"] = r["params"]["floe_gap_ratio"]
    return h
