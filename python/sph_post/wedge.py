"""Wedge water entry (paper 5.3; Zhao, Faltinsen & Aarsnes 1996/97): the reference data
and the errors we report.

Forces are per metre of span (the 2-D runs give N/m; the measured section force is divided
by its 0.2 m length in the reference file). The keel touches the water at t = 0."""
from __future__ import annotations

import functools
import math

import numpy as np

from .bodies import l2_error
from .reference import load_csv

RHO, V0, BETA_DEG = 1000.0, 6.15, 30.0


SECTION_M = 0.2  # length of the rig's force-measuring section


@functools.cache
def _force_table():
    """The reference file of the section forces, read once per process."""
    return load_csv("wedge_zhao1997_force_byeye.csv")


def zhao_force():
    r = _force_table()  # copies: callers may modify what they get
    return np.array(r["t_s"], float), np.array(r["F_measured_per_m_N_per_m"], float)


def zhao_bem_force():
    """Zhao et al.'s own fully nonlinear 2-D computation with flow separation (the paper's
    BEM curve, read by eye as the measurement), per metre: not an experiment, but the 2-D
    flow our runs solve; the 3-D end effects of the 1 m rig keep the measured section force
    below it (peak 5150 N against 6650 N on the 0.2 m section)."""
    r = _force_table()
    return np.array(r["t_s"], float), np.array(r["F_nonlinear2D_section_N"], float) / SECTION_M


def zhao_velocity():
    r = load_csv("wedge_zhao1997_velocity_byeye.csv")
    return np.asarray(r["t_s"], float), np.asarray(r["V_m_per_s"], float)


def von_karman_force(t, V=V0, beta_deg=BETA_DEG, rho=RHO):
    """F = pi rho V^3 t / tan^2(beta) per metre (von Karman 1929), constant V."""
    return math.pi * rho * V**3 * np.asarray(t) / math.tan(math.radians(beta_deg)) ** 2


def wagner_force(t, V=V0, beta_deg=BETA_DEG, rho=RHO):
    """F = (pi^3/4) rho V^3 t / tan^2(beta) per metre (Wagner 1932), constant V."""
    return (math.pi / 2) ** 2 * von_karman_force(t, V, beta_deg, rho)


def errors(t, force_per_m, velocity_down):
    """L2 errors (paper eq. 13) of the vertical force per metre and the downward velocity
    against Zhao's points, of the force against Zhao's 2-D computation, and the peak force
    and its time."""
    tf, ff = zhao_force()
    tb, fb = zhao_bem_force()
    tv, vv = zhao_velocity()
    t = np.asarray(t, float)
    f = np.asarray(force_per_m, float)
    sel = t <= tf.max() + 1e-9
    k = int(np.argmax(np.where(sel, f, -np.inf)))
    return {
        "L2_force": l2_error(t, f, tf, ff),
        "L2_velocity": l2_error(t, np.asarray(velocity_down, float), tv, vv),
        "L2_force_2d_computation": l2_error(t, f, tb, fb),
        "peak_force_N_per_m": float(f[k]),
        "peak_time_s": float(t[k]),
        "reference_peak_force_N_per_m": float(ff.max()),
        "reference_peak_time_s": float(tf[np.argmax(ff)]),
    }
