"""matplotlib helpers; the Agg backend is selected on import (no display needed)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import dambreak  # noqa: E402

# reference name -> marker style
_REF_STYLE = {
    "martin_moyce": dict(marker="o", color="k", mfc="none", ms=6),
    "martin_moyce_fig3_a2.25in": dict(marker="s", color="tab:blue", mfc="none", ms=5),
    "martin_moyce_fig3_a1.125in": dict(marker="D", color="tab:cyan", mfc="none", ms=5),
    "koshizuka_oka": dict(marker="^", color="tab:red", mfc="none", ms=6),
    "koshizuka_oka_pysph": dict(marker="v", color="tab:orange", mfc="none", ms=6),
}


def plot_dambreak_front(T, Z, errors: dict | None = None, ax=None, label="SPH-ALE",
                        T_max: float = dambreak.T_MAX, references=dambreak.REFERENCES):
    """Z(T) of a simulation (solid), the simulation delayed by ``errors["shift"]``
    (dashed, i.e. Z_sim(T - shift)) and the reference points as markers. Returns ax."""
    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 5.5))
    T = np.asarray(T, float)
    Z = np.asarray(Z, float)
    t_hi = float(np.nanmax(T)) if T.size else 3.5
    for name in references:
        Tr, Zr = dambreak.reference_front(name)
        m = Tr <= t_hi + 0.5
        ax.plot(Tr[m], Zr[m], ls="none", label=dambreak.LABELS[name], **_REF_STYLE[name])
    ax.plot(T, Z, "-", color="tab:green", lw=2, label=label)
    if errors is not None and np.isfinite(errors.get("shift", np.nan)):
        s = errors["shift"]
        Ts, Zs = T + s, Z
        if s > 0 and T.size and T[0] <= 0.0:  # the column is at rest before release
            Ts, Zs = np.r_[0.0, Ts], np.r_[Z[0], Zs]
        ax.plot(Ts, Zs, "--", color="tab:green", lw=1.5,
                label=f"{label} delayed by {s:+.3f} in T (fitted)")
    z_hi = float(np.nanmax(Z)) if Z.size else 5.0
    ax.set_ylim(0.8, z_hi + 0.25 * (z_hi - 0.8) + 0.1)
    ax.axvline(T_max, color="0.6", lw=0.8, ls=":")
    ax.text(T_max, ax.get_ylim()[0], f" T = {T_max} ", color="0.4", va="bottom", ha="right",
            fontsize=8)
    ax.set_xlabel(r"$T = t\,\sqrt{2g/a}$")
    ax.set_ylabel(r"$Z = x_{front}/a$")
    ax.set_xlim(0, t_hi)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    return ax


def errors_line(errors: dict, reference_label: str) -> str:
    """One line: raw and shifted front errors against one reference."""
    return (f"{reference_label} ({errors['n_points']} pts): "
            f"raw max rel {100 * errors['raw_max_rel']:.1f} %, mean |dZ| "
            f"{errors['raw_mean_abs']:.3f};  shift {errors['shift']:+.3f}: max rel "
            f"{100 * errors['shifted_max_rel']:.1f} %, mean |dZ| "
            f"{errors['shifted_mean_abs']:.3f}")
