"""Rendering cg sweeps: columns (CSV/JSON), the terminal table, the figure sheet."""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from aerotool.core.linear import StabilitySweep
from aerotool.core.sweep import CmSweep
from aerotool.output.files import write_atomic
from aerotool.output.tables import fmt, print_tables, table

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


def sweep_table(s: CmSweep, stab: StabilitySweep | None = None, most_rows: int = 21) -> None:
    """A readable subset of rows with units in the headers (and the dynamic stability)."""
    n = s.x_cm.size
    idx = np.arange(n) if n <= most_rows else np.unique(np.linspace(0, n - 1, most_rows).round().astype(int))
    headers = ["x_cm [cbar]", "static margin [cbar]", "alpha_e [deg]", "CL", "CD", "L/D"]
    if s.kind == "full":
        headers += ["V [ft/s]", "gamma [deg]", "elevator [deg]", "throttle"]
    if stab is not None:
        headers += ["max Re(eig) [1/s]", "dynamics"]
    rows = []
    for i in idx:
        row = [fmt(s.x_cm[i]), fmt(s.static_margin[i]) + ("" if s.static_margin[i] > 0 else " !")]
        if s.n_solutions[i] == 0:
            row += ["no trim"] + [""] * (len(headers) - 3)
        else:
            row += [fmt(s.alpha_rad[i] * DEG), fmt(s.CL[i]), fmt(s.CD[i]), fmt(s.L_over_D[i])]
            if s.kind == "full":
                row += [fmt(s.V_ft_s[i], 5), fmt(s.gamma_rad[i] * DEG), fmt(s.elevator_rad[i] * DEG),
                        fmt(s.throttle[i], 4)]
        if stab is not None and s.n_solutions[i] > 0:
            row += [f"{stab.max_real_rad_s[i]:+.4f}", "stable" if stab.stable[i] else "unstable"]
        rows.append(row)
    what = ("static trim CM(alpha_e) = 0, thrust moment 0, elevator "
            f"{fmt(float(s.elevator_rad[0]) * DEG)} deg" if s.kind == "static" else f"{s.spec.describe()} trim"
            if s.spec else "")
    caption = (f"x_np = {s.x_np:.4f} cbar; '!' = cg at or behind the neutral point (statically unstable); "
               f"{idx.size} of {n} rows shown, --csv/--json for all")
    if stab is not None and stab.boundary_x_cm == stab.boundary_x_cm:
        caption += (f"; dynamic stability boundary x_cm = {stab.boundary_x_cm:.4f} cbar "
                    "(linear model about each trim, chapter 5)")
    print_tables(table(f"{s.aircraft}: cg sweep, {what}", headers, rows, caption=caption))


def save_sweep_figure(s: CmSweep, path: Path) -> None:
    """Render the sweep sheet (:func:`render_sweep_figure`) and write it atomically."""
    write_atomic(path, render_sweep_figure(s))


def render_sweep_figure(s: CmSweep) -> bytes:
    """alpha_e, CL, CD and CL/CD against x_cm as PNG bytes; neutral point marked, no-trim gaps empty."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    panels = [("alpha_rad", "trim angle of attack alpha_e [deg]", DEG), ("CL", "CL at trim", 1.0),
              ("CD", "CD at trim", 1.0), ("L_over_D", "CL/CD at trim", 1.0)]
    if s.kind == "full":
        panels += [("V_ft_s", "airspeed V [ft/s]", 1.0), ("elevator_rad", "elevator [deg]", DEG)]
    cols = 2
    rows = (len(panels) + 1) // cols
    fig = Figure(figsize=(12, 3.6 * rows + 0.8), dpi=110, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    x = s.x_cm
    has = s.n_solutions > 0
    for ax, (name, label, factor) in zip(axes, panels):
        y = np.where(has, getattr(s, name) * factor, np.nan)
        ax.plot(x, y, color="C0", lw=1.8)
        ax.axvline(s.x_np, color="C3", ls="--", lw=1.2, label=f"neutral point x_np = {s.x_np:.4f}")
        lo = min(x.min(), s.x_np)
        ax.axvspan(lo, s.x_np, color="C3", alpha=0.07, label="cg behind np (unstable)")
        ax.set_xlim(x.min(), x.max())
        ax.set_xlabel("x_cm [fraction of cbar, + forward of R]")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.4)
    for ax in axes[len(panels):]:
        ax.set_visible(False)
    axes[0].legend(loc="best", fontsize=9)
    what = "static trim, CM(alpha_e) = 0" if s.kind == "static" else f"{s.spec.describe() if s.spec else ''} trim"
    gaps = "" if has.all() else f"  (gaps: no trim, {(~has).sum()} of {has.size} points)"
    fig.suptitle(f"{s.aircraft}: cg sweep, {what}{gaps}", fontsize=13)
    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    return buf.getvalue()
