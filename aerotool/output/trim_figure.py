"""The trim curves of a range: alpha, elevator, throttle (power required) and L/D against the swept quantity.

One panel per quantity that changes over the range (the constant ones are named in the
title, not drawn), against the first swept quantity; every combination of the other swept
quantities is one line (coloured in order, named in the legend). Points without a trim
leave a gap. The file's limits of alpha, elevator and throttle are dotted, the outside
shaded. Values are drawn in the units of the display (``--units``,
:mod:`aerotool.output.units`). matplotlib is imported only when the figure is drawn.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aerotool.output import units
from aerotool.output.figures import figure_bytes, new_figure, style_axes
from aerotool.output.trim_view import shown_values

MAX_LINES = 12
"""Most lines (combinations of the other swept quantities) a panel draws; more are thinned evenly."""
CONSTANT_FRACTION = 1e-6
"""A quantity whose range is below this fraction of its size is constant: named, not drawn."""


@dataclass(frozen=True)
class TrimCurves:
    """What the figure draws, one entry per row.

    Attributes
    ----------
    title : str
    x_key, x_label : str
        The first swept quantity (row key) and its axis label (in the units of the display).
    groups : ndarray of str
        Per row, the values of the other swept quantities in words ("" with one swept quantity).
    values : dict
        Row key -> ndarray per row (``alpha_deg``, ``elevator_deg``, ``throttle``, ``L_over_D``,
        ``V_ft_s``, ``gamma_deg`` and the x key), NaN where there is no trim; in the key's
        unit (``V_ft_s`` in ft/s): the figure shows them in the units of the display.
    solved : ndarray of bool
    limits : dict
        Row key -> (low, high) of the file's limits in the key's unit.
    throttle_label : str
        The throttle axis label (in the units of the display: ``power required [kW]``).
    given : tuple of str
        Row keys given (not swept) and named in the title: not drawn, not named again.
    throttle_unit : str or None
        The aircraft's throttle unit (``hp`` for engine power), for the throttle's values.
    """

    title: str
    x_key: str
    x_label: str
    groups: NDArray
    values: dict[str, NDArray]
    solved: NDArray
    limits: dict[str, tuple[float, float]]
    throttle_label: str
    given: tuple[str, ...] = ()
    throttle_unit: str | None = None


_LABELS = {"alpha_deg": "trim angle of attack alpha [deg]", "elevator_deg": "trim elevator [deg]",
           "L_over_D": "lift-to-drag ratio L/D [-]", "V_ft_s": "airspeed V [{speed}]",
           "gamma_deg": "flight-path angle gamma [deg]"}
_ORDER = ("alpha_deg", "elevator_deg", "throttle", "L_over_D", "V_ft_s", "gamma_deg")
_SHORT = {"alpha_deg": ("alpha", "deg"), "elevator_deg": ("elevator", "deg"), "throttle": ("throttle", "{throttle}"),
          "L_over_D": ("L/D", ""), "V_ft_s": ("V", "{speed}"), "gamma_deg": ("gamma", "deg")}


def _unit_names(c: TrimCurves) -> dict[str, str]:
    """The unit texts of the labels in the units of the display (a throttle fraction has none)."""
    return {"speed": units.unit("speed"), "throttle": units.unit("power") if c.throttle_unit == "hp" else ""}


def displayed(c: TrimCurves) -> TrimCurves:
    """`c` with its values and limits in the units of the display (what the figure draws)."""
    from dataclasses import replace

    values = {k: np.asarray(shown_values(k, v, c.throttle_unit), dtype=float) for k, v in c.values.items()}
    limits = {k: (float(shown_values(k, lo, c.throttle_unit)), float(shown_values(k, hi, c.throttle_unit)))
              for k, (lo, hi) in c.limits.items()}
    return replace(c, values=values, limits=limits)


def _constant(y: NDArray) -> float | None:
    """The value of a quantity that does not change over the solved rows, else None."""
    finite = y[np.isfinite(y)]
    if finite.size == 0:
        return None
    low, high = float(finite.min()), float(finite.max())
    return low if high - low <= CONSTANT_FRACTION * max(abs(low), abs(high), 1e-12) else None


def _panels(c: TrimCurves) -> tuple[list[str], list[str]]:
    """The quantities drawn (at most four, in :data:`_ORDER`, not the x quantity) and the constant ones in words."""
    drawn, constant = [], []
    names = _unit_names(c)
    for key in _ORDER:
        if key == c.x_key or key not in c.values or key in c.given:
            continue
        value = _constant(c.values[key])
        if value is not None:
            name, unit = _SHORT[key]
            unit = unit.format(**names)
            constant.append(f"{name} = {value:.4g}{' ' + unit if unit else ''}")
        elif np.isfinite(c.values[key]).any():
            drawn.append(key)
    return drawn[:4], constant


def _shown_groups(groups: NDArray) -> list[str]:
    """The distinct groups in row order, thinned evenly to at most :data:`MAX_LINES`."""
    names = list(dict.fromkeys(groups.tolist()))
    if len(names) <= MAX_LINES:
        return names
    pick = np.unique(np.linspace(0, len(names) - 1, MAX_LINES).round().astype(int))
    return [names[i] for i in pick]


def _panel(ax: Any, c: TrimCurves, key: str, shown: Sequence[str]) -> bool:
    """One quantity against the swept one: a line per group, gaps where there is no trim, the file's limits
    (True when a limit is in view)."""
    x = c.values[c.x_key]
    y = c.values[key]
    label = c.throttle_label if key == "throttle" else _LABELS[key].format(**_unit_names(c))
    style_axes(ax, "", c.x_label, label)
    colours = [f"C{i % 10}" for i in range(len(shown))] if len(shown) <= 10 else \
        [_viridis(i / max(len(shown) - 1, 1)) for i in range(len(shown))]
    for name, colour in zip(shown, colours):
        rows = np.flatnonzero(c.groups == name)
        order = rows[np.argsort(x[rows], kind="stable")]
        yy = np.where(c.solved[order], y[order], np.nan)
        ax.plot(x[order], yy, color=colour, lw=1.8, marker="o" if order.size <= 30 else None, ms=3.5,
                label=name or None)
    if key not in c.limits:
        return False
    lo, hi = c.limits[key]
    finite = y[np.isfinite(y)]
    ymin, ymax = float(finite.min()), float(finite.max())
    near = [v for v in (lo, hi) if ymin - 0.25 * (ymax - ymin + 1) <= v <= ymax + 0.25 * (ymax - ymin + 1)]
    for v in near:
        ax.axhline(v, color="0.35", ls=":", lw=1.2)
    bottom, top = ax.get_ylim()
    ax.axhspan(hi, max(hi, top), color="0.5", alpha=0.12, lw=0)
    ax.axhspan(min(lo, bottom), lo, color="0.5", alpha=0.12, lw=0)
    ax.set_ylim(bottom, top)
    return bool(near)


def _viridis(t: float) -> Any:
    from matplotlib import colormaps

    return colormaps["viridis"](0.9 * t)


def build_trim_figure(c: TrimCurves) -> Any:
    """The curves as a matplotlib Figure (see :func:`render_trim_figure`), in the units of the display."""
    c = displayed(c)
    drawn, constant = _panels(c)
    ncols = 1 if len(drawn) <= 1 else 2
    nrows = max(1, -(-len(drawn) // ncols))
    fig, grid = new_figure(nrows, ncols, (12 if ncols == 2 else 8, 3.8 * nrows + 1.6), squeeze=False)
    cells = [grid[r][k] for r in range(nrows) for k in range(ncols)]
    shown = _shown_groups(c.groups)
    limits_shown = [_panel(ax, c, key, shown) for ax, key in zip(cells, drawn)]
    for ax in cells[len(drawn):]:
        ax.set_visible(False)
    missing = int((~c.solved).sum())
    notes = []
    if constant:
        notes.append("constant: " + ", ".join(constant))
    if missing:
        notes.append(f"gaps: no trim at {missing} of {c.solved.size} points")
    if any(limits_shown):
        notes.append("dotted: the file's limits, shaded outside")
    fig.suptitle(c.title + ("\n" + "; ".join(notes) if notes else ""), fontsize=12)
    if any(shown) and drawn:
        total = len(set(c.groups.tolist()))
        head = f"{len(shown)} of {total} shown" if len(shown) < total else None
        fig.legend(*cells[0].get_legend_handles_labels(), loc="outside lower center",
                   ncols=min(len(shown), 4), fontsize=9, frameon=False, title=head)
    return fig


def render_trim_figure(c: TrimCurves, fmt: str = "png") -> bytes:
    """The trim curves as PNG, SVG or PDF bytes."""
    return figure_bytes(build_trim_figure(c), fmt)
