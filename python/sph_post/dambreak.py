"""2D dam break (water column a wide, 2a high, n^2 = 2): surge front against experiments.

Non-dimensional variables (Martin & Moyce 1952): T = t sqrt(2 g / a), Z = x_front / a.

Shift convention
----------------
Inviscid SPH runs ahead of the experiments by a nearly constant delay (about 0.2 in T:
no gate opening, no bed friction; DESIGN.md section 6). ``front_errors`` therefore also
fits one time shift. **``shift`` is the delay added to the simulation**: the shifted
simulation is Z_sim(T - shift), i.e. the simulation evaluated at T_ref - shift is compared
with Z_ref(T_ref). A positive shift means the simulation leads the experiment (reaches a
given Z earlier); the peers' figure is shift ~ +0.2.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .reference import load_csv

T_MAX = 2.5
SHIFT_RANGE = (-1.0, 1.0)

MARTIN_MOYCE_TABLE = "dambreak_martin_moyce1952_tables_ocellaris.csv"
MARTIN_MOYCE_FIG3 = "dambreak_martin_moyce1952_fig3_pysph.csv"
KOSHIZUKA_OKA = "dambreak_koshizuka_oka1996.csv"

# reference names accepted by reference_front() and front_errors()
REFERENCES = ("martin_moyce", "martin_moyce_fig3_a2.25in", "martin_moyce_fig3_a1.125in",
              "koshizuka_oka", "koshizuka_oka_pysph")

LABELS = {
    "martin_moyce": "Martin & Moyce 1952, table (a = 2.25 in)",
    "martin_moyce_fig3_a2.25in": "Martin & Moyce 1952, Fig. 3, a = 2.25 in",
    "martin_moyce_fig3_a1.125in": "Martin & Moyce 1952, Fig. 3, a = 1.125 in",
    "koshizuka_oka": "Koshizuka & Oka 1996 (DualSPHysics digitisation, 1 m x 2 m)",
    "koshizuka_oka_pysph": "Koshizuka & Oka 1996 (PySPH digitisation)",
}


def reference_front(reference: str = "martin_moyce") -> tuple[np.ndarray, np.ndarray]:
    """Reference surge-front points (T, Z), sorted by T, all T (no cut).

    martin_moyce                 Martin & Moyce table, ``surge_front`` rows (n^2 = 2)
    martin_moyce_fig3_a2.25in    Fig. 3 digitisation, a = 2.25 in column
    martin_moyce_fig3_a1.125in   Fig. 3 digitisation, a = 1.125 in column (lags at large T)
    koshizuka_oka                Koshizuka & Oka, DualSPHysics digitisation scaled to the
                                 1 m x 2 m column (n^2 = 2), source ``DualSPHysics_L1m``
    koshizuka_oka_pysph          Koshizuka & Oka, PySPH digitisation (lies lower near T 2.3)
    """
    if reference == "martin_moyce":
        d = load_csv(MARTIN_MOYCE_TABLE)
        m = d["quantity"] == "surge_front"
        T, Z = d["x_nondim_time"][m], d["y_nondim"][m]
    elif reference.startswith("martin_moyce_fig3_"):
        series = {"martin_moyce_fig3_a2.25in": "a=2.25in_n2=2",
                  "martin_moyce_fig3_a1.125in": "a=1.125in_n2=2"}.get(reference)
        if series is None:
            raise ValueError(f"unknown reference {reference!r}; known: {REFERENCES}")
        d = load_csv(MARTIN_MOYCE_FIG3)
        m = d["series"] == series
        T, Z = d["T_t_sqrt_2g_over_a"][m], d["Z_x_over_a"][m]
    elif reference in ("koshizuka_oka", "koshizuka_oka_pysph"):
        d = load_csv(KOSHIZUKA_OKA)
        src = "DualSPHysics_L1m" if reference == "koshizuka_oka" else "PySPH_nondim"
        m = d["source"] == src
        T, Z = d["T_t_sqrt_2g_over_L"][m], d["Z_x_over_L"][m]
    else:
        raise ValueError(f"unknown reference {reference!r}; known: {REFERENCES}")
    order = np.argsort(T, kind="stable")
    return np.asarray(T, float)[order], np.asarray(Z, float)[order]


def nondimensional_front(t, front_x, a: float = 1.0, g: float = 9.81, x0: float = 0.0):
    """(T, Z) = (t sqrt(2 g / a), (front_x - x0) / a); x0 is the column's back wall."""
    t = np.asarray(t, float)
    front_x = np.asarray(front_x, float)
    return t * math.sqrt(2.0 * g / a), (front_x - x0) / a


def _prepare_sim(T, Z) -> tuple[np.ndarray, np.ndarray]:
    T = np.asarray(T, float).ravel()
    Z = np.asarray(Z, float).ravel()
    if T.shape != Z.shape:
        raise ValueError(f"T and Z differ in length: {T.size} vs {Z.size}")
    ok = np.isfinite(T) & np.isfinite(Z)
    T, Z = T[ok], Z[ok]
    if T.size < 2:
        raise ValueError("the simulated front needs at least two finite points")
    order = np.argsort(T, kind="stable")
    T, Z = T[order], Z[order]
    T, idx = np.unique(T, return_index=True)  # first sample at each time
    return T, Z[idx]


def _errors_at(Ts, Zs, Tr, Zr, shift):
    # Simulation delayed by `shift`: compare Z_sim(T_ref - shift) with Z_ref(T_ref).
    # Before the first sample the front is held at its first value (column at rest).
    z = np.interp(Tr - shift, Ts, Zs, left=Zs[0], right=np.nan)
    d = z - Zr
    return float(np.mean(np.abs(d))), float(np.max(np.abs(d) / np.abs(Zr)))


def front_errors(T, Z, reference: str = "martin_moyce", T_max: float = T_MAX) -> dict:
    """Errors of a simulated surge front Z(T) (Z = x/a, T = t sqrt(2g/a)) against reference
    points with T_ref <= T_max (2.5), the simulation linearly interpolated at the T_ref.

    Returns a dict:
      raw_max_rel       max |Z_sim(T_ref) - Z_ref| / Z_ref
      raw_mean_abs      mean |Z_sim(T_ref) - Z_ref|
      shift             delay added to the simulation that minimises the mean |dZ|:
                        Z_sim(T_ref - shift) is compared with Z_ref(T_ref); positive =
                        the simulation leads the experiment (peers: ~ +0.2)
      shifted_mean_abs  mean |Z_sim(T_ref - shift) - Z_ref|
      shifted_max_rel   max |Z_sim(T_ref - shift) - Z_ref| / Z_ref
      n_points          number of reference points used

    Reference points beyond the simulated time are not used; the shift is searched in
    [-1, 1] but never so far that a used point would fall beyond the simulated time. For
    T_ref - shift before the first simulated sample the first value is used.
    """
    Ts, Zs = _prepare_sim(T, Z)
    Tr, Zr = reference_front(reference)
    m = (Tr <= T_max + 1e-12) & (Tr >= Ts[0]) & (Tr <= Ts[-1])
    Tr, Zr = Tr[m], Zr[m]
    if Tr.size == 0:
        raise ValueError(f"no {reference} point with T <= {T_max} inside the simulated "
                         f"range T = [{Ts[0]:.3g}, {Ts[-1]:.3g}]")
    raw_mean, raw_max = _errors_at(Ts, Zs, Tr, Zr, 0.0)

    lo = max(SHIFT_RANGE[0], float(Tr.max() - Ts[-1]))
    hi = SHIFT_RANGE[1]
    best = (raw_mean, 0.0) if lo <= 0.0 <= hi else (math.inf, lo)
    # mean |dZ| is piecewise smooth in the shift: a fine scan, then two refinements.
    step = 1e-3
    grid = np.arange(lo, hi + 0.5 * step, step)
    for _ in range(3):
        for s in grid:
            e = _errors_at(Ts, Zs, Tr, Zr, float(s))[0]
            if e < best[0] - 1e-15:
                best = (e, float(s))
        c = best[1]
        grid = np.linspace(max(lo, c - step), min(hi, c + step), 41)
        step = grid[1] - grid[0] if grid.size > 1 else step
    shift = best[1]
    sh_mean, sh_max = _errors_at(Ts, Zs, Tr, Zr, shift)
    return {
        "raw_max_rel": raw_max,
        "raw_mean_abs": raw_mean,
        "shift": shift,
        "shifted_mean_abs": sh_mean,
        "shifted_max_rel": sh_max,
        "n_points": int(Tr.size),
    }


def scene_column(scene_path: str | Path) -> dict:
    """Column geometry from a dam-break scene (TOML): the first ``[[fluid_block]]`` gives
    x0 (back wall), a (width), H (height); g from ``fluid.gravity``. Missing keys fall back
    to a = 1, H = 2, x0 = 0, g = 9.81."""
    import tomllib

    with open(scene_path, "rb") as f:
        scene = tomllib.load(f)
    out = {"a": 1.0, "H": 2.0, "x0": 0.0, "g": 9.81, "dx": None}
    blocks = scene.get("fluid_block") or []
    if blocks:
        lo, hi = blocks[0]["min"], blocks[0]["max"]
        out["x0"] = float(lo[0])
        out["a"] = float(hi[0]) - float(lo[0])
        out["H"] = float(hi[1]) - float(lo[1])
    grav = scene.get("fluid", {}).get("gravity")
    if grav:
        out["g"] = float(math.sqrt(sum(float(c) ** 2 for c in grav)))
    dx = scene.get("numerics", {}).get("dx")
    if dx is not None:
        out["dx"] = float(dx)
    return out
