"""``sweep-cm --stability --png``: the largest real part of the eigenvalues against x_cm.

The static boundary (the neutral point, 3.25) and the dynamic boundary (where the
largest real part crosses 0, from :func:`aerotool.core.stability_sweep.stability_sweep`)
are marked; the unstable region (max Re > 0) is tinted. matplotlib is imported inside the
functions only (through :mod:`aerotool.output.figures`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from aerotool.core.stability_sweep import StabilitySweep
from aerotool.output import units
from aerotool.output.figures import figure_bytes, new_figure, style_axes
from aerotool.output.tables import fmt
from aerotool.output.trim_words import fixed_words

SYMLOG_RATIO = 20.0
"""Use a symlog y axis when the largest |max Re| is this many times the median one."""
COINCIDE_FRACTION = 0.003
"""Two boundaries closer than this fraction of the plotted x_cm span are drawn as coinciding."""


def symlog_ticks(bottom: float, top: float, linthresh: float) -> list[float]:
    """Labelled ticks for a symlog axis: every linthresh/5 inside the linear part, then 1, 2
    and 5 times each decade beyond it, within [bottom, top] (so both the small stable values
    and the large unstable ones can be read off)."""
    ticks = [k * linthresh / 5 for k in range(6)]
    decade = linthresh
    while decade < max(abs(bottom), abs(top)):
        ticks += [2 * decade, 5 * decade, 10 * decade]
        decade *= 10
    both = sorted({*ticks, *(-t for t in ticks)})
    return [t for t in both if bottom <= t <= top]


def _plain(value: float, _pos: int | None = None) -> str:
    """A tick label in plain numbers (0.005, 0.1, 1), never 10^k or an offset."""
    return "0" if value == 0 else f"{value:.6g}"


def _y_axis(ax: Any, r: np.ndarray) -> None:
    """Limits around 0, a symlog scale with plain labelled ticks when a few values would flatten
    the rest, the unstable band."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

    finite = np.isfinite(r)
    label = "largest real part of the eigenvalues  [rad/s]"
    if finite.any():
        top = max(float(np.nanmax(r)), 0.0)
        bottom = min(float(np.nanmin(r)), 0.0)
        size = np.abs(r[finite])
        stable_side = size[r[finite] < 0]
        typical = float(np.median(stable_side if stable_side.size else size))  # what the linear part must show
        if typical > 0 and size.max() > SYMLOG_RATIO * typical:
            # a few large values would flatten the rest against 0: linear near 0, log beyond
            linthresh = 10 ** math.ceil(math.log10(typical))
            ax.set_yscale("symlog", linthresh=linthresh, linscale=2.0)
            ax.set_ylim(_symlog_pad(bottom, linthresh, -1), _symlog_pad(top, linthresh, 1))
            low, high = ax.get_ylim()
            ax.yaxis.set_major_locator(FixedLocator(symlog_ticks(low, high, linthresh)))
            ax.yaxis.set_major_formatter(FuncFormatter(_plain))
            ax.yaxis.set_minor_locator(NullLocator())
            label += f"\n(symlog: linear within ±{_plain(linthresh)}, logarithmic beyond)"
        else:
            pad = 0.08 * (top - bottom if top > bottom else 1.0)
            ax.set_ylim(bottom - pad, top + pad)
        ax.axhspan(0.0, ax.get_ylim()[1], color="C3", alpha=0.08, lw=0, label="max Re > 0: dynamically unstable")
    ax.set_ylabel(label)


def _symlog_pad(value: float, linthresh: float, sign: int) -> float:
    """`value` moved outwards by a little of its symlog display length."""
    if abs(value) <= linthresh:
        return value + sign * 0.15 * linthresh
    return sign * abs(value) * 10 ** 0.12


def _boundaries(ax: Any, sweep: StabilitySweep, span: float) -> None:
    """The static boundary (dashed) and each dynamic one (solid); coinciding ones both visible."""
    main_x = sweep.boundary_x_cm
    together = [b for b in sweep.boundaries if abs(b.x_cm - sweep.x_np) < COINCIDE_FRACTION * span]
    for b in sweep.boundaries:
        main = math.isfinite(main_x) and b.x_cm == main_x
        what = "real root" if b.crossing == "real" else f"oscillatory, {fmt(b.frequency_rad_s, 3)} rad/s"
        ax.axvline(b.x_cm, color="C3", lw=(5.0 if b in together else 2.0 if main else 1.0),
                   alpha=0.55 if b in together else 1.0, zorder=2,
                   label=f"dynamic boundary x_cm = {fmt(b.x_cm, 5)} cbar ({what}; stable {b.stable_side})")
    ax.axvline(sweep.x_np, color="C2", ls="--", lw=1.8, zorder=3,
               label=f"static boundary: neutral point x_np = {fmt(sweep.x_np, 4)} cbar")
    for b in together:
        ax.plot([], [], " ", label=f"the two boundaries coincide ({abs(b.x_cm - sweep.x_np):.1e} cbar apart)")
        ax.annotate("static = dynamic boundary", (b.x_cm, 1.0), xycoords=("data", "axes fraction"),
                    xytext=(6, -6), textcoords="offset points", va="top", fontsize=9, color="0.2")


def _variant_lines(ax: Any, sweeps: Sequence[StabilitySweep], labels: Sequence[str]) -> None:
    """Several variants: each one's curve and dynamic boundaries (solid) in its colour, the neutral points
    dashed (grey when the variants share one, else in each one's colour)."""
    from aerotool.output.sweep_view import variant_colours, variant_handles

    colours = variant_colours(len(sweeps))
    shared = len({s.x_np for s in sweeps}) == 1
    names = []
    for s, colour, label in zip(sweeps, colours, labels):
        order = np.argsort(s.x_cm)
        ax.plot(s.x_cm[order], np.where(s.trimmed[order], s.max_real_rad_s[order], np.nan), color=colour, lw=1.6,
                zorder=4)
        for b in s.boundaries:
            ax.axvline(b.x_cm, color=colour, lw=1.8 if b.x_cm == s.boundary_x_cm else 0.9, zorder=2)
        if not shared:
            ax.axvline(s.x_np, color=colour, ls="--", lw=1.2, zorder=3)
        dynamic = (f"dynamic boundary x_cm = {fmt(s.boundary_x_cm, 5)}" if math.isfinite(s.boundary_x_cm) else
                   "no dynamic boundary in range")
        names.append(f"{label}: {dynamic}" + ("" if shared else f", x_np = {fmt(s.x_np, 4)}"))
    handles, words = variant_handles(names, colours)
    for h, w in zip(handles, words):
        ax.plot([], [], color=h.get_color(), ls=h.get_linestyle(), lw=h.get_linewidth(), label=w)
    ax.plot([], [], color="0.3", lw=1.8, label="each variant's dynamic boundary: solid, in its colour")
    if shared:
        ax.axvline(sweeps[0].x_np, color="C7", ls="--", lw=1.6, zorder=5,
                   label=f"static boundary: neutral point x_np = {fmt(sweeps[0].x_np, 4)} cbar (every variant)")
    else:
        ax.plot([], [], color="0.3", ls="--", lw=1.2, label="each variant's neutral point x_np: dashed, in its colour")


def _x_span(sweeps: Sequence[StabilitySweep]) -> tuple[float, float]:
    marks = [v for s in sweeps for v in (float(s.x_cm.min()), float(s.x_cm.max()), s.x_np,
                                         *(b.x_cm for b in s.boundaries))]
    return min(marks), max(marks)


def build_stability_figure(sweep: StabilitySweep | Sequence[StabilitySweep], throttle_unit: str | None = None,
                           labels: Sequence[str] = ()) -> Any:
    """max Re(eigenvalues) against x_cm with both boundaries, as a matplotlib Figure.

    See :func:`stability_figure`.
    """
    sweeps = [sweep] if isinstance(sweep, StabilitySweep) else list(sweep)
    first = sweeps[0]
    fig, ax = new_figure(1, 1, (11, 7.5))
    each = f"; one curve per variant ({len(sweeps)})" if len(sweeps) > 1 else ""
    style_axes(ax, units.words(
                   f"{first.aircraft}: static and dynamic stability against the mass-centre position\n"
                   f"{first.spec.describe()} trim re-solved at each x_cm ({fixed_words(first.spec, throttle_unit)})\n"
                   f"linear model states ({', '.join(first.states)}){each}"),
               "mass-centre position x_cm  [fraction of cbar, + forward of R]", "")
    ax.axhline(0.0, color="0.3", lw=0.8)
    low, high = _x_span(sweeps)
    span = high - low
    if len(sweeps) == 1:
        order = np.argsort(first.x_cm)
        x = first.x_cm[order]
        r = np.where(first.trimmed[order], first.max_real_rad_s[order], np.nan)
        ax.plot(x, r, color="C0", lw=1.8, marker="." if x.size <= 60 else None, zorder=4,
                label="largest real part of the eigenvalues [rad/s]")
        _y_axis(ax, r)
        _boundaries(ax, first, span)
    else:
        _variant_lines(ax, sweeps, labels or [f"variant {k + 1}" for k in range(len(sweeps))])
        _y_axis(ax, np.concatenate([np.where(s.trimmed, s.max_real_rad_s, np.nan) for s in sweeps]))
    untrimmed = sum(int((~s.trimmed).sum()) for s in sweeps)
    if untrimmed:
        ax.plot([], [], " ", label=f"{untrimmed} positions without a trim (left out)")
    ax.set_xlim(low - 0.03 * span, high + 0.03 * span)
    handles, words = ax.get_legend_handles_labels()
    fig.legend(handles, words, fontsize=9, loc="outside lower center", frameon=False,
               ncols=2 if max(len(w) for w in words) <= 70 else 1)
    ax.title.set_fontsize(11)
    return fig


def stability_figure(sweep: StabilitySweep | Sequence[StabilitySweep], image_format: str = "png",
                     throttle_unit: str | None = None, labels: Sequence[str] = ()) -> bytes:
    """max Re(eigenvalues) against x_cm with both boundaries, rendered (PNG, SVG or PDF bytes).

    Parameters
    ----------
    sweep : StabilitySweep or sequence of StabilitySweep
        From :func:`aerotool.core.stability_sweep.stability_sweep`; one per aircraft
        variant (``--set`` lists and ranges) draws one curve each.
    image_format : {"png", "svg", "pdf"}
    throttle_unit : {"hp", "fraction"}, optional
        Writes the fixed throttle with its unit in the subtitle (in the units shown).
    labels : sequence of str
        The variants' names for the legend.

    Notes
    -----
    x_cm increases to the right (forward of R). Points without a trim are left out (the
    curve is broken there). The static boundary is a dashed vertical line at x_np; each
    dynamic boundary is a solid line at its x_cm, labelled with its value; the most
    forward one with the stable side forward (`sweep.boundary_x_cm`) is emphasized. When
    a dynamic boundary coincides with the static one (no thrust moment: the Cessna), it is
    drawn wide under the dashed static line, and the legend says they coincide. A y axis
    on a symlog scale has plain labelled ticks on both sides of 0. With several variants
    each has its colour, its boundaries solid and its neutral point dashed in it.
    """
    return figure_bytes(build_stability_figure(sweep, throttle_unit, labels), image_format)
