"""``simulate --png``: time histories and trajectory (exercises 18, 19), pivot alpha(t) (exercise 15).

matplotlib is imported inside the functions only; the object-oriented ``Figure`` API
with the Agg canvas is used (no pyplot, no display). Files are written atomically.
"""

from __future__ import annotations

import io
import math
from pathlib import Path
from typing import Any

import numpy as np

from aerotool.core.simulate import PivotRun, Trajectory
from aerotool.output.files import write_atomic
from aerotool.output.records import x_label
from aerotool.output.simulate_view import condition_text, input_texts

DEG = 180.0 / math.pi

SHEET_NAME = "time_histories.png"
TRAJECTORY_NAME = "trajectory.png"


def _figure(size: tuple[float, float]) -> Any:
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=100, layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig: Any, path: Path) -> None:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": "aerotool"})
    write_atomic(path, buf.getvalue())


def _style(ax: Any, title: str, xlabel: str, ylabel: str) -> None:
    ax.set_title(title, fontsize=11)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.35)
    ax.ticklabel_format(axis="y", useOffset=False)


def _flat_limits(ax: Any, values: Any) -> None:
    """Give a nearly constant curve a readable range instead of a magnified rounding error."""
    v = np.asarray(values, dtype=float)
    lo, hi = float(np.min(v)), float(np.max(v))
    span = hi - lo
    floor = 1e-6 * max(1.0, abs(lo), abs(hi))
    if span < floor:
        mid = 0.5 * (lo + hi)
        pad = max(0.01 * abs(mid), 0.01)
        ax.set_ylim(mid - pad, mid + pad)


def _titles(tr: Trajectory) -> str:
    text = f"{tr.aircraft}: flight from {condition_text(tr)}"
    inputs = input_texts(tr)
    if inputs:
        text += "\ninputs: " + "; ".join(inputs)
    stop = tr.stopped
    if stop is not None:
        text += f"\n{stop.message}"
    return text


def save_flight_figures(tr: Trajectory, directory: Path) -> list[Path]:
    """Write the time-history sheet and the trajectory plot into `directory`.

    The sheet has V, alpha, gamma, theta, q and h against time (and elevator and throttle
    when they move): what exercises 18 and 19 ask to plot. The trajectory is h against
    the range p. A stopping event (ground contact, leaving the model) is marked.

    Returns
    -------
    list of Path
        The files written.
    """
    t = tr.t_s
    panels: list[tuple[str, Any, str]] = [
        ("airspeed V", tr.V_ft_s, "V [ft/s]"),
        ("angle of attack alpha", tr.alpha_rad * DEG, "alpha [deg]"),
        ("flight-path angle gamma", tr.gamma_rad * DEG, "gamma [deg]"),
        ("pitch angle theta", tr.theta_rad * DEG, "theta [deg]"),
        ("pitch rate q", tr.q_rad_s * DEG, "q [deg/s]"),
        ("height h", tr.h_ft, "h [ft]"),
    ]
    if np.ptp(tr.elevator_rad) > 0:
        panels.append(("elevator (+ trailing edge down)", tr.elevator_rad * DEG, "elevator [deg]"))
    if np.ptp(tr.throttle) > 0:
        unit = "hp" if tr.throttle_unit == "hp" else "0..1"
        panels.append(("throttle", tr.throttle, f"throttle [{unit}]"))
    rows = (len(panels) + 1) // 2
    fig = _figure((14, 3.3 * rows + 1.2))
    axes = fig.subplots(rows, 2, sharex=True, squeeze=False)
    stop = tr.stopped
    for ax, (title, values, ylabel) in zip(axes.ravel(), panels, strict=False):
        ax.plot(t, values, color="C0", lw=1.4)
        _style(ax, title, "time t [s]", ylabel)
        _flat_limits(ax, values)
        if stop is not None:
            ax.axvline(stop.t_s, color="C3", ls="--", lw=1.0, label=f"{stop.kind} at {stop.t_s:.4g} s")
            ax.legend(fontsize=9, loc="best")
    for ax in axes.ravel()[len(panels):]:
        ax.set_visible(False)
    for ax in axes.ravel():
        ax.xaxis.set_tick_params(labelbottom=True)
    fig.suptitle(_titles(tr), fontsize=12)
    directory.mkdir(parents=True, exist_ok=True)
    sheet = directory / SHEET_NAME
    _save(fig, sheet)

    fig = _figure((11, 5.5))
    ax = fig.subplots()
    ax.plot(tr.p_ft, tr.h_ft, color="C0", lw=1.6, label="flight path")
    ax.plot(tr.p_ft[0], tr.h_ft[0], "o", color="C2", label=f"start (t = 0, h = {tr.h_ft[0]:.0f} ft)")
    end_label = (f"{stop.kind} at t = {stop.t_s:.4g} s" if stop is not None else f"end (t = {t[-1]:.4g} s)")
    ax.plot(tr.p_ft[-1], tr.h_ft[-1], "s" if stop is None else "X", color="C3", ms=8,
            label=f"{end_label}, h = {tr.h_ft[-1]:.0f} ft")
    _style(ax, "trajectory: height h vs range p (4.15)", "range p [ft]", "height h [ft]")
    _flat_limits(ax, tr.h_ft)
    ax.ticklabel_format(axis="x", style="plain", useOffset=False)
    ax.legend(fontsize=9, loc="best")
    fig.suptitle(_titles(tr), fontsize=12)
    path = directory / TRAJECTORY_NAME
    _save(fig, path)
    return [sheet, path]


_VERDICT_LEGEND = {
    "oscillates": "oscillates",
    "returns": "returns (overdamped)",
    "diverges": "diverges",
    "neutral": "neutral (no restoring moment)",
}


def save_pivot_figure(r: PivotRun, path: Path) -> Path:
    """alpha(t) for every pivot position on one axis (exercise 15), written to `path`.

    Each case is labelled with its position and verdict; alpha_e is drawn dotted in the
    case's colour; a case stopped at |alpha| = 90 deg ends with a cross. When divergent
    and oscillating cases are mixed, a second panel zooms on the oscillating ones, whose
    few degrees would otherwise be lost on the 90-degree scale.
    """
    stable = [i for i, v in enumerate(r.verdict) if v in ("oscillates", "returns")]
    zoom = bool(stable) and len(stable) < r.x_cm.size
    fig = _figure((12, 10.5 if zoom else 6.5))
    axes = fig.subplots(2 if zoom else 1, 1, squeeze=False)[:, 0]
    ax = axes[0]
    for i, x in enumerate(r.x_cm):
        ax.plot(r.t_s, r.alpha_rad[i] * DEG, color=f"C{i % 10}", lw=1.6, label=_pivot_label(r, i, float(x)))
        if i in stable:
            ax.axhline(r.alpha_e_rad[i] * DEG, color=f"C{i % 10}", ls=":", lw=1.0)
    for e in r.events:
        i = int(np.argmin(np.abs(r.x_cm - (e.x_cm if e.x_cm is not None else np.nan))))
        ax.plot(e.t_s, e.state[0] * DEG, "X", color=f"C{i % 10}", ms=9)
    if r.events:
        ax.plot([], [], "X", color="0.3", ms=9, label="stopped: |alpha| reached 90 deg")
    ax.axhline(0.0, color="0.4", lw=0.8)
    _style(ax, "angle of attack alpha(t) about each pivot O (dotted: equilibrium alpha_e)", "time t [s]",
           "alpha [deg]")
    _pivot_limits(ax, r.alpha_rad)
    ax.set_xlim(0.0, r.duration_s)
    ax.legend(fontsize=9, loc="best")
    if zoom:
        ax = axes[1]
        for i in stable:
            ax.plot(r.t_s, r.alpha_rad[i] * DEG, color=f"C{i % 10}", lw=1.6,
                    label=_pivot_label(r, i, float(r.x_cm[i])))
            ax.axhline(r.alpha_e_rad[i] * DEG, color=f"C{i % 10}", ls=":", lw=1.0)
            if math.isfinite(r.measured_period_s[i]):
                ax.plot([], [], " ", label=f"   period {r.measured_period_s[i]:.3g} s, "
                                           f"damping ratio {r.measured_zeta[i]:.3g}")
        ax.axhline(0.0, color="0.4", lw=0.8)
        _style(ax, "zoom: the pivots ahead of the aerodynamic centre, oscillating about alpha_e", "time t [s]",
               "alpha [deg]")
        _pivot_limits(ax, r.alpha_rad[stable])
        ax.set_xlim(0.0, r.duration_s)
        ax.legend(fontsize=9, loc="best")
    fig.suptitle(f"{r.aircraft} pivoted about O (3.36): V = {r.V_ft_s:.4g} ft/s, CM_alphadot = {r.CM_alphadot:.4g} "
                 f"/rad, J = {r.J_slug_ft2:.3g} slug*ft^2, alpha0 = {r.alpha0_rad * DEG:.3g} deg\n"
                 f"x = pivot position, fraction of cbar, + forward of R; aerodynamic centre x_ac = {r.x_ac:.4f} cbar",
                 fontsize=12)
    _save(fig, path)
    return path


def _pivot_label(r: PivotRun, i: int, x: float) -> str:
    label = f"x = {x_label(x)} cbar: {_VERDICT_LEGEND[r.verdict[i]]}"
    if math.isfinite(r.alpha_e_rad[i]):
        label += f", alpha_e = {r.alpha_e_rad[i] * DEG:.3g} deg"
    return label


def _pivot_limits(ax: Any, alpha_rad: Any) -> None:
    finite = np.asarray(alpha_rad)[np.isfinite(alpha_rad)] * DEG
    if finite.size:
        lo, hi = float(finite.min()), float(finite.max())
        pad = 0.06 * (hi - lo) if hi > lo else 1.0
        ax.set_ylim(max(lo - pad, -100.0), min(hi + pad, 100.0))
