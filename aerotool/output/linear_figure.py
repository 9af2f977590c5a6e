"""``linearize --png``: the eigenvalues in the complex plane, each mode labelled.

The short period and the phugoid lie at very different scales (rad/s against a tenth of
that or less), so the figure has two panels when they do: every eigenvalue on the left,
and on the right a zoom on the slow modes near the origin (its region boxed on the left).
With lists or ranges, :func:`root_locus_figure` draws every row's eigenvalues, coloured by
the swept quantity. matplotlib is imported inside the functions only (through
:mod:`aerotool.output.figures`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.linear import LinearModel
from aerotool.core.modes import Mode
from aerotool.output import units
from aerotool.output.figures import figure_bytes, new_figure, style_axes
from aerotool.output.linear_view import amplitude_time
from aerotool.output.tables import fmt
from aerotool.output.units import axis_shown

ZOOM_RATIO = 5.0
"""A zoom panel is drawn when the fastest mode is this many times faster than the slowest."""
_COLORS = ("C0", "C1", "C2", "C3", "C4", "C5", "C6")


def _label(m: Mode) -> str:
    if m.kind == "oscillatory":
        t = f"period {fmt(m.period_s, 3)} s"
    elif m.stability == "neutral":
        t = "neutral"
    else:
        t = f"1/|λ| = {fmt(m.time_constant_s, 3)} s"
    when = amplitude_time(m)
    amp = "" if when is None else f"t_{when[0]} {fmt(when[1], 3)} s"
    z = f", ζ = {fmt(m.zeta, 3)}" if m.kind == "oscillatory" else ""
    lines = [m.name, f"ωn = {fmt(m.wn_rad_s, 3)} rad/s{z}", t + (f", {amp}" if amp else "")]
    return "\n".join(lines)


def _limits(modes: Sequence[Mode], pad: float = 0.25) -> tuple[tuple[float, float], tuple[float, float]]:
    re = [m.eigenvalue.real for m in modes] + [0.0]
    im = [abs(m.eigenvalue.imag) for m in modes] + [0.0]
    span = max(max(re) - min(re), 2 * max(im), 1e-6)
    x0, x1 = min(re) - pad * span, max(re) + pad * span
    y = max(max(im) + pad * span, 0.3 * span)
    return (x0, x1), (-y, y)


def _draw(ax: Any, modes: Sequence[Mode], colors: dict[str, str], labelled: set[str],
          limits: tuple[tuple[float, float], tuple[float, float]], title: str) -> None:
    """Mark and label `modes` on `ax` within `limits` (labels kept inside the axes)."""
    (x0, x1), (y0, y1) = limits
    style_axes(ax, title, "real part  Re(λ)  [rad/s]", "imaginary part  Im(λ)  [rad/s]")
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.axvline(0.0, color="0.3", lw=0.8)
    if x1 > 0:
        ax.axvspan(0.0, x1, color="C3", alpha=0.06, lw=0)
        ax.text(x1, y0, "Re > 0: unstable ", ha="right", va="bottom", fontsize=8, color="C3")
    mid = 0.5 * (x0 + x1)
    for k, m in enumerate(modes):
        c = colors[m.name]
        w = m.eigenvalue
        pts = [(w.real, w.imag), (w.real, -w.imag)] if m.kind == "oscillatory" else [(w.real, 0.0)]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], "x", color=c, ms=10, mew=2.2)
        if m.name in labelled:
            up = m.kind == "oscillatory" or k % 2 == 0
            right = w.real <= mid
            ax.annotate(_label(m), (w.real, w.imag if m.kind == "oscillatory" else 0.0), textcoords="offset points",
                        xytext=(8 if right else -8, 10 if up else -12), va="bottom" if up else "top",
                        ha="left" if right else "right", fontsize=9, color=c,
                        bbox={"boxstyle": "round,pad=0.25", "fc": "white", "ec": c, "alpha": 0.85})


def _title(model: LinearModel) -> str:
    p = model.trim.solution
    tu = model.trim.throttle_unit
    unit = f" {units.throttle_unit(tu)}" if tu == "hp" else ""
    verdict = {"stable": "stable", "neutral": "neutrally stable", "unstable": "UNSTABLE"}[model.stability]
    return (f"{model.aircraft}: eigenvalues of the linear model, states ({', '.join(model.states)}) — {verdict}\n"
            f"{model.trim.kind} trim: V = {fmt(units.value(p.V_ft_s, 'speed'), 4)} {units.unit('speed')}, "
            f"alpha = {fmt(p.alpha_rad * DEG_PER_RAD, 3)} deg, gamma = {fmt(p.gamma_rad * DEG_PER_RAD, 3)} deg, "
            f"elevator = {fmt(p.elevator_rad * DEG_PER_RAD, 3)} deg, "
            f"throttle = {fmt(units.throttle(p.throttle, tu), 4)}{unit}, x_cm = {fmt(model.trim.x_cm, 4)} cbar")


ZOOM_BOX_MIN = (0.07, 0.12)
"""The zoom box on the full panel spans at least these fractions of its width and height, so
that it shows around the markers it encloses instead of hiding under them."""


def _zoom_box(ax: Any, zoom_ax: Any, zx: tuple[float, float], zy: tuple[float, float]) -> None:
    """The zoomed region boxed on the full panel, above the markers, with lines to the zoom panel."""
    from matplotlib.patches import ConnectionPatch, Rectangle

    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    cx, cy = 0.5 * (zx[0] + zx[1]), 0.5 * (zy[0] + zy[1])
    w = max(zx[1] - zx[0], ZOOM_BOX_MIN[0] * (x1 - x0))
    h = max(zy[1] - zy[0], ZOOM_BOX_MIN[1] * (y1 - y0))
    ax.add_patch(Rectangle((cx - w / 2, cy - h / 2), w, h, fill=True, fc="0.5", alpha=0.12, ec="none", zorder=1))
    ax.add_patch(Rectangle((cx - w / 2, cy - h / 2), w, h, fill=False, ec="0.15", ls="--", lw=1.4, zorder=6))
    ax.annotate("zoom (right)", (cx - w / 2, cy + h / 2), textcoords="offset points", xytext=(0, 4), ha="right",
                va="bottom", fontsize=9, color="0.2", zorder=7,
                bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "none", "alpha": 0.85})
    for corner_y, axes_y in ((cy + h / 2, 1.0), (cy - h / 2, 0.0)):
        ax.figure.add_artist(ConnectionPatch((cx + w / 2, corner_y), (0.0, axes_y), coordsA="data",
                                             coordsB="axes fraction", axesA=ax, axesB=zoom_ax, color="0.5",
                                             lw=0.8, ls=":", zorder=6))


def build_eigenvalue_figure(model: LinearModel) -> Any:
    """The eigenvalue plot as a matplotlib Figure (see :func:`eigenvalue_figure`)."""
    modes = list(model.modes)
    colors = {m.name: _COLORS[i % len(_COLORS)] for i, m in enumerate(modes)}
    wn = [m.wn_rad_s for m in modes if m.wn_rad_s > 0]
    fast = max(wn) if wn else 1.0
    slow_modes = [m for m in modes if m.wn_rad_s * ZOOM_RATIO < fast]
    two = bool(slow_modes)
    fig, axes = new_figure(1, 2 if two else 1, (14 if two else 8, 6.5), squeeze=False)
    ax = axes[0][0]
    fast_names = {m.name for m in modes if m not in slow_modes}
    _draw(ax, modes, colors, fast_names if two else {m.name for m in modes}, _limits(modes),
          "all eigenvalues" + (" (slow modes: see the zoom)" if two else ""))
    if two:
        zx, zy = _limits(slow_modes, pad=0.35)
        _draw(axes[0][1], slow_modes, colors, {m.name for m in slow_modes}, (zx, zy),
              "zoom near the origin: the slow modes")
        _zoom_box(ax, axes[0][1], zx, zy)
    fig.suptitle(_title(model), fontsize=12)
    return fig


def eigenvalue_figure(model: LinearModel, image_format: str = "png") -> bytes:
    """The eigenvalues of `model` in the complex plane, rendered (PNG, SVG or PDF bytes).

    Each mode is marked (x) and labelled with its name, natural frequency, damping ratio,
    period (oscillatory) or time constant (real), and time to half or double amplitude.
    The unstable half-plane Re > 0 is tinted. Title: aircraft, states and trim condition.
    With modes at very different scales a second panel zooms on the slow ones; their
    region is boxed on the full panel (drawn over the markers, at least
    :data:`ZOOM_BOX_MIN` of the panel, joined to the zoom by dotted lines).
    """
    return figure_bytes(build_eigenvalue_figure(model), image_format)


# --- ranges: the root locus ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class RootLocus:
    """The eigenvalues of many linear models, for :func:`root_locus_figure`.

    Attributes
    ----------
    title : str
    color_label : str
        The swept quantity the points are coloured by, with its unit in brackets (``airspeed V [ft/s]``).
    color_values : ndarray, shape (n,)
        Its value at each row, in that unit (the figure shows both in the units of the display).
    eigenvalues : ndarray of complex, shape (n, 4)
        Per row (NaN rows: no trim).
    others : str
        The other swept quantities (empty if none), said in the title.
    color_key : str
        The row key of the colour quantity (``V_ft_s``, ``mass.weight``): its unit in the units shown.
    """

    title: str
    color_label: str
    color_values: NDArray
    eigenvalues: NDArray
    others: str = ""
    color_key: str = ""


def _locus_limits(w: NDArray, pad: float = 0.12) -> tuple[tuple[float, float], tuple[float, float]]:
    """Axes limits around the eigenvalues `w` (and the origin), symmetric in Im."""
    re = np.concatenate([w.real, [0.0]])
    im = np.abs(np.concatenate([w.imag, [0.0]]))
    span = max(float(re.max() - re.min()), 2.0 * float(im.max()), 1e-6)
    y = max(float(im.max()) + pad * span, 0.2 * span)
    return (float(re.min()) - pad * span, float(re.max()) + pad * span), (-y, y)


def _locus_panel(ax: Any, w: NDArray, c: NDArray, norm: Any, limits: tuple[tuple[float, float], tuple[float, float]],
                 title: str) -> Any:
    (x0, x1), (y0, y1) = limits
    style_axes(ax, title, "real part  Re(λ)  [rad/s]", "imaginary part  Im(λ)  [rad/s]")
    ax.axhline(0.0, color="0.3", lw=0.8)
    ax.axvline(0.0, color="0.3", lw=0.8)
    if x1 > 0:
        ax.axvspan(0.0, x1, color="C3", alpha=0.06, lw=0)
        ax.text(x1, y0, "Re > 0: unstable ", ha="right", va="bottom", fontsize=8, color="C3")
    inside = (w.real >= x0) & (w.real <= x1) & (w.imag >= y0) & (w.imag <= y1)
    points = ax.scatter(w.real[inside], w.imag[inside], c=c[inside], cmap="viridis", norm=norm, s=16, marker="o",
                        lw=0, zorder=3)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    return points


def root_locus_figure(locus: RootLocus, image_format: str = "png") -> bytes:
    """The eigenvalues of every row in the complex plane, coloured by the swept quantity (a colour bar).

    With modes at very different scales (the short period and the phugoid), a second
    panel zooms on the slow roots near the origin. The unstable half-plane is tinted.
    """
    from matplotlib.colors import Normalize

    color_label, color_values = axis_shown(locus.color_key, locus.color_label, locus.color_values)
    ok = np.isfinite(locus.eigenvalues).all(axis=1)
    w = locus.eigenvalues[ok].ravel()
    c = np.repeat(color_values[ok], locus.eigenvalues.shape[1])
    lo, hi = float(np.min(c)), float(np.max(c))
    norm = Normalize(lo, hi if hi > lo else lo + 1.0)
    fast = float(np.median(np.abs(locus.eigenvalues[ok]).max(axis=1)))
    slow = w[np.abs(w) * ZOOM_RATIO < fast]
    two = slow.size > 0
    fig, axes = new_figure(1, 2 if two else 1, (14 if two else 8, 6.5), squeeze=False)
    points = _locus_panel(axes[0][0], w, c, norm, _locus_limits(w), "all eigenvalues"
                          + (" (slow roots: see the zoom)" if two else ""))
    if two:
        zx, zy = _locus_limits(slow, pad=0.2)
        _locus_panel(axes[0][1], w, c, norm, (zx, zy), "zoom near the origin: the slow roots")
        _zoom_box(axes[0][0], axes[0][1], zx, zy)
    bar = fig.colorbar(points, ax=axes[0].tolist(), shrink=0.9, pad=0.01)
    bar.set_label(color_label)
    fig.suptitle(units.words(locus.title) + (f"\n(also swept: {locus.others})" if locus.others else ""), fontsize=12)
    return figure_bytes(fig, image_format)
