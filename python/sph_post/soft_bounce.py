"""Soft-sphere (LIGGGHTS) against hard-sphere bouncing sphere: readers, apex heights and the
restitution a linear spring-dashpot really gives when gravity acts during the contact.

OUT/bounce.csv       t, z, vz of the sphere centre (``fix print`` in
                     examples/bouncing_sphere_soft/in.bounce)
OUT/log.liggghts     LIGGGHTS log; its ``bounce:`` line carries m, k_n, Y, tc, dt, steps and
                     the ``Loop time of ... for N steps`` line the time-stepping wall time

numpy only; ``run_liggghts`` runs LIGGGHTS through sph_post.liggghts.
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from . import liggghts
from .outputs import read_csv

IN_BOUNCE = Path(__file__).resolve().parents[2] / "examples" / "bouncing_sphere_soft" / "in.bounce"


# --------------------------------------------------------------------------- running


def run_liggghts(exe, out_dir, variables: dict, input_file=IN_BOUNCE, timeout=None):
    """Run the bounce input (sph_post.liggghts.run_liggghts) and require OUT/bounce.csv.
    Returns the process wall time in seconds; raises RuntimeError with the log tail when
    LIGGGHTS fails."""
    return liggghts.run_liggghts(exe, input_file, out_dir, variables, expect=("bounce.csv",),
                                 timeout=timeout)[2]


# --------------------------------------------------------------------------- reading


def read_bounce_csv(out_dir) -> dict[str, np.ndarray]:
    """t, z, vz of the LIGGGHTS sphere (bounce.csv written by in.bounce)."""
    return read_csv(Path(out_dir) / "bounce.csv")


_FLOAT = r"([-+0-9.eE]+)"


def read_liggghts_log(path) -> dict:
    """Numbers from a LIGGGHTS log of in.bounce: loop_s and steps from the last
    ``Loop time of X on P procs for N steps`` line, and mass_kg, kn_N_m, Y_Pa, tc_s, dt_s
    from the ``bounce:`` line the input prints (absent keys when a line is missing)."""
    text = Path(path).read_text(errors="replace")
    out: dict = {}
    loops = re.findall(r"Loop time of " + _FLOAT + r" on (\d+) procs for (\d+) steps", text)
    if loops:
        out["loop_s"] = float(loops[-1][0])
        out["procs"] = int(loops[-1][1])
        out["steps"] = int(loops[-1][2])
    m = re.search(r"^bounce: m = " + _FLOAT + r" kg, k_n = " + _FLOAT + r" N/m, Y = " + _FLOAT
                  + r" Pa, tc = " + _FLOAT + r" s, dt = " + _FLOAT + r" s", text, re.M)
    if m:
        for key, val in zip(("mass_kg", "kn_N_m", "Y_Pa", "tc_s", "dt_s"), m.groups()):
            out[key] = float(val)
    return out


# --------------------------------------------------------------------------- analysis


def apex_heights(t, bottom, vz, g: float, min_height: float = 0.0) -> np.ndarray:
    """Rebound apex heights of the sphere's bottom, one per flight, in time order.

    An apex is where vz changes sign from + to - between two output rows with the sphere
    off the plane (bottom > min_height in both). Both rows are in ballistic flight, so each
    gives the apex exactly as bottom + vz^2 / (2 g); the mean of the two is returned (they
    differ only by round-off, independent of the output interval). The release at rest
    (vz = 0 at t = 0) is not an apex."""
    t, b, v = (np.asarray(a, float) for a in (t, bottom, vz))
    i = np.nonzero((v[:-1] > 0.0) & (v[1:] <= 0.0) & (b[:-1] > min_height)
                   & (b[1:] > min_height))[0]
    h0 = b[i] + v[i] ** 2 / (2.0 * g)
    h1 = b[i + 1] + v[i + 1] ** 2 / (2.0 * g)
    return 0.5 * (h0 + h1)


def analytic_heights(h0: float, e: float, count: int) -> np.ndarray:
    """h_n = e^(2n) h0, n = 1..count (instantaneous impacts)."""
    return h0 * e ** (2.0 * np.arange(1, count + 1))


def contact_stiffness(mass: float, e: float, tc: float) -> tuple[float, float]:
    """k_n and gamma_n of LIGGGHTS' linear spring-dashpot against a wall (m_eff = m) whose
    contact lasts tc without gravity: k_n = (pi^2 + ln^2 e) m / tc^2,
    gamma_n = sqrt(4 m k_n ln^2 e / (ln^2 e + pi^2)) (normal_model_hooke.h)."""
    l2 = math.log(e) ** 2
    kn = (math.pi ** 2 + l2) * mass / tc ** 2
    return kn, math.sqrt(4.0 * mass * kn * l2 / (l2 + math.pi ** 2))


def spring_dashpot_restitution(e: float, tc: float, g: float, v: float) -> tuple[float, float]:
    """Restitution and contact duration of the linear spring-dashpot built for (e, tc) when
    gravity g acts during the contact, for impact speed v > 0. The overlap d obeys
        d'' + 2 beta d' + w0^2 d = g,   d(0) = 0, d'(0) = v,
    beta = -ln(e)/tc, wd = pi/tc, w0^2 = wd^2 + beta^2 (mass-independent), so
        d(t) = s + exp(-beta t) (A cos wd t + B sin wd t),  s = g/w0^2, A = -s,
        B = (v - beta s)/wd.
    The contact ends when d returns to 0; returns (-d'(t_end)/v, t_end). With g = 0 this is
    (e, tc) exactly; gravity keeps the sphere pressed longer and lowers the restitution by a
    relative amount of order g tc / v."""
    beta = -math.log(e) / tc
    wd = math.pi / tc
    w0sq = wd * wd + beta * beta
    s = g / w0sq
    A, B = -s, (v - beta * s) / wd

    def d(t):
        return s + math.exp(-beta * t) * (A * math.cos(wd * t) + B * math.sin(wd * t))

    def dv(t):
        ex = math.exp(-beta * t)
        c, sn = math.cos(wd * t), math.sin(wd * t)
        return ex * ((-beta * A + wd * B) * c + (-beta * B - wd * A) * sn)

    # d > 0 on (0, t_end); d(t) - s oscillates with half period tc, so the root lies in
    # (tc/2, 3 tc/2) when s is small against the overlap amplitude (always so here)
    lo, hi = 0.5 * tc, 1.5 * tc
    if not (d(lo) > 0.0 > d(hi)):
        raise ValueError("sphere does not leave the plane within 1.5 tc (impact too slow)")
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if d(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    t_end = 0.5 * (lo + hi)
    return -dv(t_end) / v, t_end


def spring_dashpot_heights(h0: float, e: float, tc: float, g: float, count: int) -> np.ndarray:
    """Rebound heights of the continuous linear spring-dashpot with gravity during contact
    (no time-step error): v_0 = sqrt(2 g h0), v_n = e_eff(v_{n-1}) v_{n-1}, h_n = v_n^2/(2g)."""
    v = math.sqrt(2.0 * g * h0)
    out = []
    for _ in range(count):
        v *= spring_dashpot_restitution(e, tc, g, v)[0]
        out.append(v * v / (2.0 * g))
    return np.array(out)
