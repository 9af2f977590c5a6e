"""Rendering cg sweeps: columns (CSV/JSON), the terminal table, the figure sheet."""

from __future__ import annotations

import io
import math
from typing import Any

import numpy as np

from aerotool.core.linear import StabilitySweep
from aerotool.core.sweep import CmSweep
from aerotool.core.trim_spec import TrimSpec
from aerotool.output.tables import fmt, print_tables, subset, table

DEG = 180.0 / math.pi


def sweep_columns(s: CmSweep) -> tuple[list[str], list[np.ndarray]]:
    """Header and columns: x_cm, alpha_deg, CL, CD, L_over_D, static_margin, stable, trim
    (+ V_ft_s, gamma_deg, elevator_deg, throttle, n_solutions for a full sweep)."""
    has = s.n_solutions > 0
    header = ["x_cm", "alpha_deg", "CL", "CD", "L_over_D", "static_margin", "statically_stable", "trim"]
    cols: list[np.ndarray] = [s.x_cm, s.alpha_rad * DEG, s.CL, s.CD, s.L_over_D, s.static_margin,
                              s.static_margin > 0, has]
    if s.kind == "static":
        header.append("elevator_deg")
        cols.append(s.elevator_rad * DEG)
    else:
        header += ["V_ft_s", "gamma_deg", "elevator_deg", "throttle", "n_solutions"]
        cols += [s.V_ft_s, s.gamma_rad * DEG, s.elevator_rad * DEG, s.throttle, s.n_solutions]
    return header, cols


def sweep_record(s: CmSweep) -> dict[str, Any]:
    """``sweep-cm --json``: aircraft, kind, x_np, rows (one object per x_cm)."""
    header, cols = sweep_columns(s)
    rows = [dict(zip(header, r)) for r in zip(*(c.tolist() for c in cols))]
    return {
        "aircraft": s.aircraft,
        "kind": s.kind,
        "x_np": s.x_np,
        "moment": "exact" if s.exact_moment else "approx",
        "fixed": sorted(s.spec.fixed) if s.spec else ["elevator"],
        "no_trim_reason": s.no_trim_reason if not (s.n_solutions > 0).all() else None,
        "rows": rows,
    }


def fixed_words(spec: TrimSpec) -> str:
    """The fixed trim quantities in words: 'gamma 0 deg, throttle 0.3'."""
    units = {"V": ("V", 1.0, " ft/s"), "gamma": ("gamma", DEG, " deg"), "elevator": ("elevator", DEG, " deg"),
             "throttle": ("throttle", 1.0, "")}
    parts = []
    for name, value in spec.fixed.items():
        label, factor, unit = units[name]
        parts.append(f"{label} {fmt(value * factor)}{unit}")
    return ", ".join(parts)


def sweep_table(s: CmSweep, stab: StabilitySweep | None = None, most_rows: int = 21) -> None:
    """A readable subset of rows with units in the headers (and the dynamic stability).

    A full sweep shows the solved quantities; the fixed ones are in the title (every
    column is in the CSV/JSON).
    """
    n = s.x_cm.size
    idx = subset(s.x_cm, most_rows)
    headers = ["x_cm [cbar]", "margin [cbar]", "alpha [deg]", "CL", "CD", "L/D"]
    columns = {"V": ("V [ft/s]", lambda i: fmt(float(s.V_ft_s[i]), 5)),
               "gamma": ("gamma [deg]", lambda i: fmt(float(s.gamma_rad[i]) * DEG)),
               "elevator": ("elevator [deg]", lambda i: fmt(float(s.elevator_rad[i]) * DEG)),
               "throttle": ("throttle", lambda i: fmt(float(s.throttle[i]), 4))}
    solved = [columns[name] for name in s.spec.unknowns] if s.spec is not None else []
    headers += [h for h, _ in solved]
    if stab is not None:
        headers += ["max Re [1/s]", "dynamics"]
    rows = []
    for i in idx:
        row = [fmt(s.x_cm[i]), fmt(s.static_margin[i]) + ("" if s.static_margin[i] > 0 else "!")]
        if s.n_solutions[i] == 0:
            row += ["no trim"] + [""] * (len(headers) - 3)
        else:
            row += [fmt(s.alpha_rad[i] * DEG), fmt(s.CL[i]), fmt(s.CD[i]), fmt(s.L_over_D[i])]
            row += [cell(i) for _, cell in solved]
            if stab is not None:
                row += [f"{stab.max_real_rad_s[i]:+.4f}", "stable" if stab.stable[i] else "unstable"]
        rows.append(row)
    what = ("static trim CM(alpha_e) = 0, thrust moment 0, elevator "
            f"{fmt(float(s.elevator_rad[0]) * DEG)} deg" if s.spec is None else
            f"{s.spec.describe()} trim ({fixed_words(s.spec)})")
    caption = (f"x_np = {s.x_np:.4f} cbar; '!' = cg at or behind the neutral point (statically unstable); "
               f"{idx.size} of {n} rows shown, --csv/--json for all")
    if stab is not None and stab.boundary_x_cm == stab.boundary_x_cm:
        caption += (f"; dynamic stability boundary x_cm = {stab.boundary_x_cm:.4f} cbar "
                    "(linear model about each trim, chapter 5)")
    print_tables(table(f"{s.aircraft}: cg sweep, {what}", headers, rows, caption=caption, compact=True))


def render_sweep_figure(s: CmSweep) -> bytes:
    """alpha_e, CL, CD and CL/CD against x_cm as PNG bytes; neutral point marked, no-trim gaps empty."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.ticker import MaxNLocator

    panels = [("alpha_rad", "trim angle of attack alpha_e [deg]", DEG), ("CL", "CL at trim [-]", 1.0),
              ("CD", "CD at trim [-]", 1.0), ("L_over_D", "CL/CD at trim [-]", 1.0)]
    solved = {
        "V": ("V_ft_s", "airspeed V [ft/s]", 1.0),
        "gamma": ("gamma_rad", "flight-path angle gamma [deg]", DEG),
        "elevator": ("elevator_rad", "trim elevator [deg]", DEG),
        "throttle": ("throttle", "throttle (hp or 0..1)", 1.0),
    }
    if s.spec is not None:
        panels += [solved[name] for name in s.spec.unknowns]
    cols = 2
    rows = (len(panels) + 1) // cols
    fig = Figure(figsize=(12, 3.6 * rows + 0.8), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    x = s.x_cm
    has = s.n_solutions > 0
    for ax, (name, label, factor) in zip(axes, panels):
        y = np.where(has, getattr(s, name) * factor, np.nan)
        ax.plot(x, y, color="C0", lw=1.8, marker="o" if x.size <= 40 else None, ms=4)
        if name == "alpha_rad":
            for limit in s.alpha_limits_rad:
                ax.axhline(limit * DEG, color="0.4", ls=":", lw=1.0)
            ax.text(0.01, 0.02, f"dotted: the file's alpha limits {s.alpha_limits_rad[0] * DEG:g}.."
                    f"{s.alpha_limits_rad[1] * DEG:g} deg", transform=ax.transAxes, fontsize=8, color="0.3")
        ax.axvline(s.x_np, color="C3", ls="--", lw=1.2, label=f"neutral point x_np = {s.x_np:.4f}")
        lo = min(x.min(), s.x_np)
        ax.axvspan(lo, s.x_np, color="C3", alpha=0.07, label="cg behind np (unstable)")
        ax.set_xlim(x.min(), x.max())
        ax.xaxis.set_major_locator(MaxNLocator(7))
        ax.set_xlabel("x_cm [fraction of cbar, + forward of R]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.4)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    axes[0].legend(loc="best", fontsize=9)
    what = ("static trim, CM(alpha_e) = 0" if s.spec is None else
            f"{s.spec.describe()} trim ({fixed_words(s.spec)})")
    gaps = "" if has.all() else f"  (gaps: no trim, {(~has).sum()} of {has.size} points)"
    fig.suptitle(f"{s.aircraft}: cg sweep, {what}{gaps}", fontsize=13)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
