"""``coeffs --png``: one sheet with the coefficient plots of exercises 14 and 16 (a)-(k).

matplotlib is imported inside :func:`render_coefficient_sheet` only, so commands that do
not plot never pay for it. The object-oriented ``Figure`` API with the Agg canvas is used:
no pyplot, no global backend state, no display needed. The axes are styled by
:func:`aerotool.output.figures.style_axes`, as every figure of the tool.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.results import CoefficientTable
from aerotool.core.stall import StallPoint
from aerotool.output.figures import figure_bytes, style_axes
from aerotool.output.records import x_label

if TYPE_CHECKING:
    from aerotool.output.coeffs_rows import SweptTables

MARKERS_UP_TO = 30
"""Curves with at most this many alphas are drawn with point markers."""
FIGURE_DPI = 110
"""Resolution of the PNG (dots per inch; the sheet is 16 x 13 in)."""
ALPHA_LABEL = "alpha [deg]"
PLAIN_TICKS_UP_TO = 1e6
"""Axes whose largest |limit| is beyond this (or below its inverse) get scientific tick labels."""


def _gap_at_sign_change(
    x: NDArray[np.float64], y: NDArray[np.float64], CL: NDArray[np.float64]
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """`x`, `y` with a NaN point inserted between every two points where CL changes sign.

    x_cp and CMalpha_cp are singular where CL crosses 0. The core already drops values
    beyond the clip, but with a coarse alpha step both neighbours of the singularity can
    lie inside it; a plotted line would then join +large to -large in a vertical spike.
    A NaN between them breaks the line without losing either point.
    """
    flips = np.nonzero(np.signbit(CL[1:]) != np.signbit(CL[:-1]))[0] + 1
    return np.insert(np.asarray(x, dtype=float), flips, np.nan), np.insert(np.asarray(y, dtype=float), flips, np.nan)


def _plot_broken(ax: Any, x: NDArray[np.float64], y: NDArray[np.float64], color: str, marker: str | None) -> None:
    """Plot a curve with gaps, marking the finite points that have no finite neighbour.

    A line needs two points, so a lone value between the singularity and the clip would
    otherwise not be drawn at all.
    """
    ax.plot(x, y, color=color, marker=marker)
    finite = np.isfinite(y)
    before = np.concatenate([[False], finite[:-1]])
    after = np.concatenate([finite[1:], [False]])
    lone = finite & ~before & ~after
    if lone.any():
        ax.plot(x[lone], y[lone], "o", color=color, ms=4)


def _zero_lift_alpha_deg(alpha_deg: NDArray[np.float64], CL: NDArray[np.float64]) -> float | None:
    """Alpha (deg) where the plotted CL crosses zero (linear interpolation), if it does (NaN gaps skipped)."""
    both = np.isfinite(CL[1:]) & np.isfinite(CL[:-1])
    flips = np.nonzero((np.signbit(CL[1:]) != np.signbit(CL[:-1])) & both)[0]
    if flips.size == 0:
        return None
    i = int(flips[0])
    a0, a1, c0, c1 = alpha_deg[i], alpha_deg[i + 1], CL[i], CL[i + 1]
    return float(a0 - c0 * (a1 - a0) / (c1 - c0)) if c1 != c0 else float(a0)


def _point_label(x: float, z: float) -> str:
    """Legend text of a moment point, e.g. ``x = 0.25 cbar`` (``, z = ...`` if z != 0)."""
    return f"x = {x_label(x)} cbar" + (f", z = {x_label(z)} cbar" if z != 0 else "")


def _zero_line(ax: Any, *curves: NDArray[np.float64]) -> None:
    """A thin line at 0 where the curves cross it (not forcing 0 into a range that lacks it)."""
    values = np.concatenate([np.ravel(c) for c in curves])
    values = values[np.isfinite(values)]
    if values.size and values.min() < 0 < values.max():
        ax.axhline(0.0, color="0.4", lw=0.8)


def build_coefficient_sheet(table: CoefficientTable, alpha_limits_rad: tuple[float, float] | None = None) -> Any:
    """The coefficient sheet as a matplotlib Figure (see :func:`render_coefficient_sheet`)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    stall = table.stall
    a = table.alpha_rad * DEG_PER_RAD
    marker = "." if a.size <= MARKERS_UP_TO else None  # a coarse grid shows its points
    fig = Figure(figsize=(16, 13), dpi=FIGURE_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 3)
    _force_panels(axes, table, a, marker)
    _moment_panels(axes, table, a, marker)
    _cp_panels(axes, table, a, marker)
    limits = ""
    if alpha_limits_rad is not None:
        _mark_alpha_limits(axes, table, alpha_limits_rad)
        lo, hi = (v * DEG_PER_RAD for v in alpha_limits_rad)
        beyond = "" if stall is not None else " (beyond stall)"
        limits = f"; shaded: outside the file's alpha limits {lo:g} .. {hi:g} deg{beyond}"
    if stall is not None:
        limits += _mark_stall(axes, table, stall)
    for ax in axes.flat:
        _readable_ticks(ax)
    about = "data about the reference point R; x = point on the zero-alpha line, + forward of R, fraction of cbar"
    fig.suptitle(f"{table.aircraft}: static aerodynamic coefficients, elevator "
                 f"{table.elevator_rad * DEG_PER_RAD:.4g} deg\n" + about + ("\n" + limits[2:] if stall else limits),
                 fontsize=13)
    return fig


def render_coefficient_sheet(table: CoefficientTable, image_format: str = "png",
                             alpha_limits_rad: tuple[float, float] | None = None) -> bytes:
    """The coefficient sheet of `table`, rendered in memory.

    Panels (3 x 3): CL vs alpha (3.13/3.31); drag polar CD vs CL (3.14); CL/CD vs alpha,
    its largest value marked where it is (:func:`best_lift_to_drag`, not the nearest grid
    point); CX and CZ vs alpha (3.12); exact CM (3.17/3.18) and approximate CM (3.20) vs
    alpha for every requested point, on a shared CM axis; their difference; x_cp vs alpha
    (3.22), with the values beyond the table's clip (|x_cp| > clip cbar, around CL = 0)
    left out; and CMalpha_cp vs alpha. With `alpha_limits_rad` (the aircraft file's
    limits) every panel shades what lies outside them (on the polar: the CL there). For a
    tabulated aircraft (``table.stall``, :func:`aerotool.core.stall.stall_point`) CL_max is marked
    on the CL and polar panels and the ends of the table on every alpha panel (hatched
    beyond: no data there).

    Parameters
    ----------
    table : CoefficientTable
        The curves to plot (from :func:`aerotool.core.curves.coefficient_table`).
    image_format : {"png", "svg", "pdf"}
        See :func:`aerotool.output.figures.figure_format`.
    alpha_limits_rad : (float, float), optional
        The aircraft's alpha limits (``Aircraft.limits.alpha_rad``).

    Returns
    -------
    bytes
        The image; the caller writes it once every output of the run is rendered.
    """
    return figure_bytes(build_coefficient_sheet(table, alpha_limits_rad), image_format)


def _linear_fit(x: NDArray[np.float64], y: NDArray[np.float64], degree: int) -> NDArray[np.float64] | None:
    """Polynomial coefficients (highest first) when `y` IS that polynomial of `x` to rounding, else None."""
    ok = np.isfinite(x) & np.isfinite(y)
    if np.unique(x[ok]).size <= degree:
        return None
    c = np.polyfit(x[ok], y[ok], degree)
    scale = max(float(np.abs(y[ok]).max()), 1e-300)
    return c if float(np.abs(np.polyval(c, x[ok]) - y[ok]).max()) <= 1e-9 * scale else None


def best_lift_to_drag(table: CoefficientTable) -> tuple[float, float, bool] | None:
    """``(alpha_deg, CL/CD, exact)`` at the largest lift-to-drag ratio within the table's alphas.

    For the notes' model -- CL linear in alpha (3.13) and the parabolic polar CD = CDM +
    k (CL - CLDM)^2 (3.14), i.e. CD = c0 + c1 CL + c2 CL^2 -- d(CL/CD)/dCL = 0 gives
    c0 - c2 CL^2 = 0, so CL* = sqrt(c0/c2) = sqrt(CDM/k + CLDM^2) (exact; the
    coefficients are recovered from the table, which they reproduce to rounding). When
    the curves are not of that form, or CL* lies outside the table, the grid maximum is
    refined by the parabola through it and its neighbours (``exact`` False). None when
    no L/D is finite.
    """
    a, ld = table.alpha_rad, table.L_over_D
    if not np.isfinite(ld).any():
        return None
    lift, polar = _linear_fit(a, table.CL, 1), _linear_fit(table.CL, table.CD, 2)
    if lift is not None and polar is not None and polar[0] > 0 and polar[2] > 0 and lift[0] != 0:
        c2, c1, c0 = polar
        cl = math.sqrt(c0 / c2)
        alpha = (cl - lift[1]) / lift[0]
        if np.nanmin(a) <= alpha <= np.nanmax(a):
            return alpha * DEG_PER_RAD, cl / (c0 + c1 * cl + c2 * cl * cl), True
    i = int(np.nanargmax(ld))
    if 0 < i < a.size - 1 and np.isfinite(ld[i - 1 : i + 2]).all():
        x, y = a[i - 1 : i + 2], ld[i - 1 : i + 2]
        c = np.polyfit(x, y, 2)
        if c[0] < 0:
            top = -c[1] / (2 * c[0])
            return top * DEG_PER_RAD, float(np.polyval(c, top)), False
    return float(a[i] * DEG_PER_RAD), float(ld[i]), False


def _mark_alpha_limits(axes: Any, table: CoefficientTable, limits_rad: tuple[float, float]) -> None:
    """Shade alpha outside the file's limits on every alpha panel, and the CL there on the polar."""
    _shade_alpha_limits(axes, limits_rad)
    lift = _linear_fit(table.alpha_rad, table.CL, 1)
    if lift is not None:
        ax = axes[0, 1]
        left, right = ax.get_xlim()
        cl_lo, cl_hi = sorted(float(np.polyval(lift, v)) for v in limits_rad)
        for edge in (cl_lo, cl_hi):
            ax.axvline(edge, color="0.35", ls=":", lw=1.1)
        ax.axvspan(min(left, cl_lo) - 1e3, cl_lo, color="0.5", alpha=0.12, lw=0)
        ax.axvspan(cl_hi, max(right, cl_hi) + 1e3, color="0.5", alpha=0.12, lw=0)
        ax.set_xlim(left, right)


def _mark_stall(axes: Any, table: CoefficientTable, stall: StallPoint) -> str:
    """CL_max on the CL panel and the polar, the table's ends on every alpha panel; the title's words for them."""
    words = _hatch_table_ends(axes, stall)
    peak = stall.alpha_CL_max_rad * DEG_PER_RAD
    ax = axes[0, 0]
    ax.plot(peak, stall.CL_max, "v", color="C3", ms=8, zorder=5)
    ax.annotate(f"CL_max = {stall.CL_max:.4g}\nat alpha = {peak:.3g} deg", (peak, stall.CL_max),
                textcoords="offset points", xytext=(-10, -4), ha="right", va="top", fontsize=9, color="C3")
    ax = axes[0, 1]
    ax.axvline(stall.CL_max, color="C3", ls="--", lw=1.0)
    ax.annotate(f"CL_max = {stall.CL_max:.4g}", (stall.CL_max, float(np.nanmax(table.CD))), textcoords="offset points",
                xytext=(-4, -12), ha="right", fontsize=9, color="C3")
    return "; " + words


def _hatch_table_ends(axes: Any, stall: StallPoint) -> str:
    """The aerodynamic table's ends on every alpha panel, hatched beyond; the title's words for them."""
    lo, hi = (v * DEG_PER_RAD for v in stall.alpha_range_rad)
    for ax in axes.flat:
        if ax is axes[0, 1]:
            continue
        left, right = ax.get_xlim()
        for edge in (lo, hi):
            ax.axvline(edge, color="C3", ls="-.", lw=1.0)
        ax.axvspan(min(left, lo) - 1e3, lo, facecolor="none", edgecolor="C3", hatch="//", alpha=0.3, lw=0)
        ax.axvspan(hi, max(right, hi) + 1e3, facecolor="none", edgecolor="C3", hatch="//", alpha=0.3, lw=0)
        ax.set_xlim(left, right)
    return f"hatched: outside the aerodynamic table {lo:g} .. {hi:g} deg (no data)"


def _readable_ticks(ax: Any) -> None:
    """Scientific tick labels on an axis whose numbers are huge or tiny (plain ones would be 300 digits long)."""
    for name, limits in (("x", ax.get_xlim()), ("y", ax.get_ylim())):
        top = max(abs(limits[0]), abs(limits[1]))
        if top > PLAIN_TICKS_UP_TO or 0 < top < 1.0 / PLAIN_TICKS_UP_TO:
            ax.ticklabel_format(axis=name, style="sci", scilimits=(-3, 4), useOffset=False)


def _force_panels(axes: Any, table: CoefficientTable, a: NDArray[np.float64], marker: str | None) -> None:
    """CL vs alpha, the drag polar, CL/CD (its largest value marked) and CX, CZ (first row, first of the second)."""
    ax = axes[0, 0]
    ax.plot(a, table.CL, color="C0", marker=marker)
    _zero_line(ax, table.CL)
    style_axes(ax, "lift coefficient CL vs alpha (3.13, 3.31)", ALPHA_LABEL, "CL [-]")

    ax = axes[0, 1]
    ax.plot(table.CL, table.CD, color="C1", marker=marker)
    style_axes(ax, "drag polar CD vs CL (3.14)", "CL [-]", "CD [-]")

    ax = axes[0, 2]
    ax.plot(a, table.L_over_D, color="C2", marker=marker)
    _zero_line(ax, table.L_over_D)
    best = best_lift_to_drag(table)
    if best is not None:
        alpha_best, ld_best, exact = best
        right_half = alpha_best > 0.5 * (a.min() + a.max())
        ax.plot(alpha_best, ld_best, "o", color="C2", mfc="white", mew=1.8, ms=7, zorder=5)
        ax.annotate(f"largest: {ld_best:.4g} at alpha = {alpha_best:.3g} deg" + ("" if exact else " (refined)"),
                    (alpha_best, ld_best), textcoords="offset points",
                    xytext=(-6 if right_half else 6, -16), ha="right" if right_half else "left", fontsize=9)
    style_axes(ax, "lift-to-drag ratio CL/CD vs alpha", ALPHA_LABEL, "CL/CD [-]")

    ax = axes[1, 0]
    ax.plot(a, table.CX, color="C3", marker=marker, label="CX (+ forward)")
    ax.plot(a, table.CZ, color="C4", marker=marker, label="CZ (+ down)")
    _zero_line(ax, table.CX, table.CZ)
    ax.legend(fontsize=9)
    style_axes(ax, "body-axis force coefficients CX, CZ (3.12)", ALPHA_LABEL, "CX, CZ [-]")


def _moment_panels(axes: Any, table: CoefficientTable, a: NDArray[np.float64], marker: str | None) -> None:
    """Exact and approximate CM about every point on one CM scale, and their difference."""
    colors = [f"C{i % 10}" for i in range(table.x.size)]
    points = [_point_label(float(x), float(z)) for x, z in zip(table.x, table.z, strict=True)]
    ax_exact, ax_approx, ax_diff = axes[1, 1], axes[1, 2], axes[2, 2]
    for i, (label, color) in enumerate(zip(points, colors, strict=True)):
        ax_exact.plot(a, table.CM_exact[i], color=color, marker=marker, label=label)
        ax_approx.plot(a, table.CM_approx[i], color=color, marker=marker, label=label)
        ax_diff.plot(a, table.CM_exact[i] - table.CM_approx[i], color=color, marker=marker, label=label)
    for ax, curves in ((ax_exact, table.CM_exact), (ax_approx, table.CM_approx),
                       (ax_diff, table.CM_exact - table.CM_approx)):
        _zero_line(ax, curves)
        ax.legend(fontsize=9)
    # One CM scale for exact and approximate, so the two panels compare by eye.
    cm_all = np.concatenate([table.CM_exact.ravel(), table.CM_approx.ravel()])
    cm_all = cm_all[np.isfinite(cm_all)]
    if cm_all.size:
        low, high = float(cm_all.min()), float(cm_all.max())
        pad = 0.05 * (high - low) if high > low else 0.05 * max(abs(high), 1.0)
        for ax in (ax_exact, ax_approx):
            ax.set_ylim(low - pad, high + pad)
    style_axes(ax_exact, "exact CM about x: CM_R + CZ x - CX z (3.17)", ALPHA_LABEL, "CM [-]")
    style_axes(ax_approx, "approximate CM about x: CM_R - CL x (3.20)", ALPHA_LABEL, "CM [-]")
    style_axes(ax_diff, "exact - approximate CM", ALPHA_LABEL, "delta CM [-]")


def _cp_panels(axes: Any, table: CoefficientTable, a: NDArray[np.float64], marker: str | None) -> None:
    """x_cp and CMalpha_cp vs alpha, broken at CL = 0 and marked there."""
    a0 = _zero_lift_alpha_deg(a, table.CL)
    clip_note = f"not shown where |x_cp| > {table.x_cp_clip:g} cbar (CL near 0)"
    ax = axes[2, 0]
    _plot_broken(ax, *_gap_at_sign_change(a, table.x_cp, table.CL), color="C5", marker=marker)
    _zero_line(ax, table.x_cp)
    style_axes(ax, f"centre of pressure x_cp = CM_R/CL (3.22)\n{clip_note}", ALPHA_LABEL, "x_cp [cbar, + fwd of R]")

    ax = axes[2, 1]
    _plot_broken(ax, *_gap_at_sign_change(a, table.CMalpha_cp, table.CL), color="C6", marker=marker)
    _zero_line(ax, table.CMalpha_cp)
    style_axes(ax, f"CMalpha about the cp (3.24 at x_cp)\n{clip_note}", ALPHA_LABEL, "CMalpha_cp [1/rad]")

    if a0 is not None:
        for ax in (axes[2, 0], axes[2, 1]):
            ax.axvline(a0, color="0.5", lw=0.8, ls="--", label=f"CL = 0 at alpha = {a0:.3g} deg")
            ax.legend(fontsize=9)


# --- several aircraft variants (coeffs --set KEY=LIST|RANGE) ------------------------------------------------------

MAX_VARIANT_LINES = 12
"""Most variants a variant sheet draws; more are thinned evenly (the first and the last always drawn)."""
POINT_STYLES = ("-", "--", ":", "-.")
"""Line styles of the moment points on the variant sheet (cycled)."""


def drawn_variants(n: int, most: int = MAX_VARIANT_LINES) -> list[int]:
    """The variants drawn: all up to `most`, else `most` evenly spaced ones (first and last among them)."""
    if n <= most:
        return list(range(n))
    return sorted(set(np.linspace(0, n - 1, most).round().astype(int).tolist()))


def _variant_colors(count: int, one_key: bool) -> list[Any]:
    """A sequential colour per variant for one swept key (the order reads as the trend), else distinct ones."""
    from matplotlib import colormaps

    if one_key:
        cmap = colormaps["viridis"]
        return [cmap(0.9 * i / max(count - 1, 1)) for i in range(count)]
    cmap = colormaps["tab10" if count <= 10 else "tab20"]
    return [cmap(i % cmap.N) for i in range(count)]


def build_variant_sheet(swept: SweptTables, alpha_limits_rad: tuple[float, float] | None = None) -> Any:
    """The variant sheet as a matplotlib Figure (see :func:`render_variant_sheet`)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    shown = drawn_variants(len(swept.tables))
    colors = _variant_colors(len(shown), len(swept.keys) == 1)
    first = swept.tables[0]
    fig = Figure(figsize=(16, 13), dpi=FIGURE_DPI, layout="constrained")
    FigureCanvasAgg(fig)
    axes = fig.subplots(3, 3)
    for color, v in zip(colors, shown):
        _variant_curves(axes, swept.tables[v], color, swept.label(v))
    _variant_legends(axes, first, _variant_points(swept))
    notes = []
    if alpha_limits_rad is not None:
        notes.append(_shade_alpha_limits(axes, alpha_limits_rad))
    if first.stall is not None:
        notes.append(_hatch_table_ends(axes, first.stall) + "; v: each variant's CL_max")
    for ax in axes.flat:
        _readable_ticks(ax)
    count = f"{len(swept.tables)} aircraft variants" + (
        f" ({len(shown)} drawn, evenly spaced; --csv/--json for all)" if len(shown) < len(swept.tables) else "")
    about = "data about the reference point R; x = point on the zero-alpha line, + forward of R, fraction of cbar"
    fig.suptitle(f"{swept.aircraft}: static aerodynamic coefficients of {count}, elevator "
                 f"{first.elevator_rad * DEG_PER_RAD:.4g} deg\n{about}" + "".join(f"\n{n}" for n in notes),
                 fontsize=13)
    return fig


def render_variant_sheet(swept: SweptTables, image_format: str = "png",
                         alpha_limits_rad: tuple[float, float] | None = None) -> bytes:
    """The coefficient sheet of several aircraft variants (``coeffs --set KEY=LIST|RANGE``), rendered in memory.

    The panels of :func:`render_coefficient_sheet`, with every variant's curves overlaid
    in one colour each, named in the legend of the CL panel by its swept values
    (``mass.weight = 2000 lb``); at most :data:`MAX_VARIANT_LINES` variants are drawn
    (evenly spaced, the title says so). The moment points are told apart by line style
    (legend on the exact-CM panel), CX and CZ by solid and dashed lines. A tabulated
    aircraft gets each variant's CL_max marked and the table's ends hatched; the file's
    alpha limits are shaded.

    Parameters
    ----------
    swept : SweptTables
        The variants' tables and the values that made them.
    image_format : {"png", "svg", "pdf"}
    alpha_limits_rad : (float, float), optional
        The aircraft's alpha limits (the same for every variant: limits are not swept).

    Returns
    -------
    bytes
    """
    return figure_bytes(build_variant_sheet(swept, alpha_limits_rad), image_format)


def _variant_curves(axes: Any, t: CoefficientTable, color: Any, label: str) -> None:
    """One variant's curves on every panel, in its colour (the moment points by line style)."""
    a = t.alpha_rad * DEG_PER_RAD
    marker = "." if a.size <= MARKERS_UP_TO else None
    axes[0, 0].plot(a, t.CL, color=color, marker=marker, label=label)
    axes[0, 1].plot(t.CL, t.CD, color=color, marker=marker)
    axes[0, 2].plot(a, t.L_over_D, color=color, marker=marker)
    axes[1, 0].plot(a, t.CX, color=color, marker=marker, ls="-")
    axes[1, 0].plot(a, t.CZ, color=color, marker=marker, ls="--")
    for i in range(t.x.size):
        style = POINT_STYLES[i % len(POINT_STYLES)]
        axes[1, 1].plot(a, t.CM_exact[i], color=color, ls=style)
        axes[1, 2].plot(a, t.CM_approx[i], color=color, ls=style)
        axes[2, 2].plot(a, t.CM_exact[i] - t.CM_approx[i], color=color, ls=style)
    _plot_broken(axes[2, 0], *_gap_at_sign_change(a, t.x_cp, t.CL), color=color, marker=marker)
    _plot_broken(axes[2, 1], *_gap_at_sign_change(a, t.CMalpha_cp, t.CL), color=color, marker=marker)
    if t.stall is not None:
        axes[0, 0].plot(t.stall.alpha_CL_max_rad * DEG_PER_RAD, t.stall.CL_max, "v", color=color, ms=8, zorder=5)


def _variant_legends(axes: Any, first: CoefficientTable, point_names: list[str]) -> None:
    """Titles, labels and zero lines; legends of the variants, of CX/CZ and of the moment points."""
    from matplotlib.lines import Line2D

    axes[0, 0].legend(fontsize=8)
    axes[1, 0].legend([Line2D([], [], color="0.2", ls="-"), Line2D([], [], color="0.2", ls="--")],
                      ["CX (+ forward)", "CZ (+ down)"], fontsize=9)
    handles = [Line2D([], [], color="0.2", ls=POINT_STYLES[i % len(POINT_STYLES)]) for i in range(first.x.size)]
    for ax in (axes[1, 1], axes[1, 2]):
        ax.legend(handles, point_names, fontsize=9)
    titles = [
        ((0, 0), "lift coefficient CL vs alpha (3.13, 3.31)", ALPHA_LABEL, "CL [-]"),
        ((0, 1), "drag polar CD vs CL (3.14)", "CL [-]", "CD [-]"),
        ((0, 2), "lift-to-drag ratio CL/CD vs alpha", ALPHA_LABEL, "CL/CD [-]"),
        ((1, 0), "body-axis force coefficients CX, CZ (3.12)", ALPHA_LABEL, "CX, CZ [-]"),
        ((1, 1), "exact CM about x: CM_R + CZ x - CX z (3.17)", ALPHA_LABEL, "CM [-]"),
        ((1, 2), "approximate CM about x: CM_R - CL x (3.20)", ALPHA_LABEL, "CM [-]"),
        ((2, 0), f"centre of pressure x_cp = CM_R/CL (3.22)\nnot shown where |x_cp| > {first.x_cp_clip:g} cbar",
         ALPHA_LABEL, "x_cp [cbar, + fwd of R]"),
        ((2, 1), f"CMalpha about the cp (3.24 at x_cp)\nnot shown where |x_cp| > {first.x_cp_clip:g} cbar",
         ALPHA_LABEL, "CMalpha_cp [1/rad]"),
        ((2, 2), "exact - approximate CM", ALPHA_LABEL, "delta CM [-]"),
    ]
    for (i, j), title, xlabel, ylabel in titles:
        ax = axes[i, j]
        if (i, j) != (0, 1):
            _zero_line(ax, *(line.get_ydata() for line in ax.get_lines()))
        style_axes(ax, title, xlabel, ylabel)


def _shade_alpha_limits(axes: Any, limits_rad: tuple[float, float]) -> str:
    """Shade alpha outside the file's limits on every alpha panel; the title's words for it."""
    lo, hi = (v * DEG_PER_RAD for v in limits_rad)
    for ax in axes.flat:
        if ax is axes[0, 1]:
            continue
        left, right = ax.get_xlim()
        for edge in (lo, hi):
            ax.axvline(edge, color="0.35", ls=":", lw=1.1)
        ax.axvspan(min(left, lo) - 1e3, lo, color="0.5", alpha=0.12, lw=0)
        ax.axvspan(hi, max(right, hi) + 1e3, color="0.5", alpha=0.12, lw=0)
        ax.set_xlim(left, right)
    return f"shaded: outside the file's alpha limits {lo:g} .. {hi:g} deg"


def _variant_points(swept: SweptTables) -> list[str]:
    """The moment points' legend: ``x = 0.25 cbar`` each, or the mass centre when each variant has its own."""
    first = swept.tables[0]
    if all(np.array_equal(t.x, first.x) and np.array_equal(t.z, first.z) for t in swept.tables):
        return [_point_label(float(x), float(z)) for x, z in zip(first.x, first.z, strict=True)]
    return ["each variant's mass centre (x_cm, z_cm)"]
