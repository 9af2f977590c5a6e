"""``response --png``: Bode magnitude and phase with the modes marked, and the time response.

The Bode panels share a log frequency axis with a dotted line at each mode's natural
frequency; the time panel shows the linear response, the nonlinear one over it when
compared, the steady state and the peak. With lists or ranges, :func:`overlay_figure_bytes`
draws the curves of several rows over each other, one colour per row. matplotlib is imported
inside the functions only (through :mod:`aerotool.output.figures`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from aerotool.core.response import ResponseResult
from aerotool.output.figures import figure_bytes, new_figure, style_axes


def _mark_modes(ax: Any, r: ResponseResult, label: bool) -> None:
    assert r.bode is not None
    lo, hi = float(np.min(r.bode.frequency_rad_s)), float(np.max(r.bode.frequency_rad_s))
    for k, m in enumerate(r.model.modes):
        if m.wn_rad_s > 0 and lo <= m.wn_rad_s <= hi:
            ax.axvline(m.wn_rad_s, color=f"C{k + 2}", ls=":", lw=1.2,
                       label=f"{m.name}: wn = {m.wn_rad_s:.3g} rad/s" if label else None)


def _bode(ax_mag: Any, ax_phase: Any, r: ResponseResult) -> None:
    assert r.bode is not None
    b, tf = r.bode, r.tf
    order = np.argsort(b.frequency_rad_s)
    w = b.frequency_rad_s[order]
    ax_mag.semilogx(w, b.magnitude_db[order], color="C0", lw=1.6, label=f"|{tf.output_name}/{tf.input_name}|")
    ax_phase.semilogx(w, b.phase_deg[order], color="C1", lw=1.6, label="phase")
    _mark_modes(ax_mag, r, label=True)
    _mark_modes(ax_phase, r, label=False)
    style_axes(ax_mag, f"{r.aircraft}: Bode plot of {tf.output_name}/{tf.input_name}",
               "frequency [rad/s]", f"magnitude [dB re 1 {tf.gain_unit}]")
    style_axes(ax_phase, "phase (continuous)", "frequency [rad/s]", "phase [deg]")
    ax_mag.legend(fontsize=8, loc="best")
    span = float(np.nanmax(b.phase_deg) - np.nanmin(b.phase_deg))
    if span > 0:
        step = 45.0 if span <= 360 else 90.0
        lo, hi = math.floor(np.nanmin(b.phase_deg) / step) * step, math.ceil(np.nanmax(b.phase_deg) / step) * step
        ax_phase.set_yticks(np.arange(lo, hi + step / 2, step))


def _time(ax: Any, r: ResponseResult) -> None:
    t, tf = r.time, r.tf
    assert t is not None
    unit = tf.input_unit + (" s" if t.kind == "impulse" else "")
    ax.plot(t.t_s, t.y, color="C0", lw=1.6, label=f"linear {t.kind} ({t.amplitude:g} {unit})")
    c = r.comparison
    if c is not None:
        if t.kind == "impulse":
            ax.plot(c.t_s, c.y_linear, color="C0", lw=1.0, ls=":", label="linear, the pulse flown")
        ax.plot(c.t_s, c.y_nonlinear, color="C3", lw=1.3, ls="--",
                label=f"nonlinear (largest difference {c.max_difference:.3g} {tf.output_unit})")
    info = t.info
    if math.isfinite(info.steady_state):
        ax.axhline(info.steady_state, color="0.4", lw=0.9, ls="--", label=f"steady state {info.steady_state:.4g}")
    ax.plot([info.peak_time_s], [info.peak], marker="o", color="k", ls="none",
            label=f"peak {info.peak:.4g} at {info.peak_time_s:.3g} s")
    if math.isfinite(info.settling_time_s):
        ax.axvline(info.settling_time_s, color="C2", lw=0.9, ls="-.",
                   label=f"2 % settling {info.settling_time_s:.3g} s")
    article = "an" if tf.input_name[0] in "aeiou" else "a"
    style_axes(ax, f"{r.aircraft}: {tf.output_name} after {article} {tf.input_name} {t.kind} (change from trim)",
               "time [s]",
               f"{tf.output_name} [{tf.output_unit}]")
    ax.legend(fontsize=8, loc="best")


def response_figure_bytes(r: ResponseResult, fmt: str = "png") -> bytes:
    """Bode panels (if computed) over the time response (if computed), rendered to bytes, in the units shown."""
    from aerotool.output.response_view import display_result

    r = display_result(r)
    rows = (2 if r.bode is not None else 0) + (1 if r.time is not None else 0)
    fig, axes = new_figure(rows, 1, size_in=(8.0, 3.0 * rows + 0.6), squeeze=False)
    k = 0
    if r.bode is not None:
        _bode(axes[0][0], axes[1][0], r)
        k = 2
    if r.time is not None:
        _time(axes[k][0], r)
    return figure_bytes(fig, fmt)


# --- ranges: the curves of many rows overlaid ----------------------------------------------------------------------


@dataclass(frozen=True)
class Overlay:
    """The responses of some rows of a range, for :func:`overlay_figure_bytes`.

    Attributes
    ----------
    title : str
    curves : tuple of (label, ResponseResult)
        Each drawn row's legend label (its swept values) and result, in the order drawn.
    note : str
        What was drawn (``10 of 41 rows, evenly spaced``), said under the title.
    """

    title: str
    curves: tuple[tuple[str, ResponseResult], ...]
    note: str = ""


def _colors(n: int) -> list[Any]:
    from aerotool.output.figures import pyplot

    cmap = pyplot().get_cmap("viridis")
    return [cmap(0.9 * k / max(n - 1, 1)) for k in range(n)]


def _bode_overlay(ax_mag: Any, ax_phase: Any, o: Overlay, colors: list[Any]) -> None:
    tf = o.curves[0][1].tf
    for (label, r), color in zip(o.curves, colors):
        assert r.bode is not None
        order = np.argsort(r.bode.frequency_rad_s)
        w = r.bode.frequency_rad_s[order]
        ax_mag.semilogx(w, r.bode.magnitude_db[order], color=color, lw=1.4, label=label)
        ax_phase.semilogx(w, r.bode.phase_deg[order], color=color, lw=1.4)
    style_axes(ax_mag, f"Bode plot of {tf.output_name}/{tf.input_name}", "frequency [rad/s]",
               f"magnitude [dB re 1 {tf.gain_unit}]")
    style_axes(ax_phase, "phase (continuous)", "frequency [rad/s]", "phase [deg]")
    ax_mag.legend(fontsize=8, loc="best")


def _time_overlay(ax: Any, o: Overlay, colors: list[Any], legend: bool) -> None:
    first = o.curves[0][1]
    t, tf = first.time, first.tf
    assert t is not None
    for (label, r), color in zip(o.curves, colors):
        assert r.time is not None
        ax.plot(r.time.t_s, r.time.y, color=color, lw=1.4, label=label)
    unit = tf.input_unit + (" s" if t.kind == "impulse" else "")
    article = "an" if tf.input_name[0] in "aeiou" else "a"
    style_axes(ax, f"{tf.output_name} after {article} {tf.input_name} {t.kind} of {t.amplitude:.4g} {unit} "
                   "(change from trim, linear)", "time [s]", f"{tf.output_name} [{tf.output_unit}]")
    if legend:
        ax.legend(fontsize=8, loc="best")


def overlay_figure_bytes(o: Overlay, fmt: str = "png") -> bytes:
    """The Bode panels (if computed) over the time response (if computed) of every curve of `o`, one colour per
    row (its swept values in the legend), rendered to bytes. The results must be in the units shown."""
    first = o.curves[0][1]
    rows = (2 if first.bode is not None else 0) + (1 if first.time is not None else 0)
    fig, axes = new_figure(rows, 1, size_in=(8.5, 3.0 * rows + 0.9), squeeze=False)
    colors = _colors(len(o.curves))
    k = 0
    if first.bode is not None:
        _bode_overlay(axes[0][0], axes[1][0], o, colors)
        k = 2
    if first.time is not None:
        _time_overlay(axes[k][0], o, colors, legend=first.bode is None)
    fig.suptitle(o.title + (f"\n{o.note}" if o.note else ""), fontsize=11)
    return figure_bytes(fig, fmt)
