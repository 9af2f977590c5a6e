"""Rich tables for the terminal (rich is imported only here, only when drawing)."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from aerotool.core.constants import DEG_PER_RAD
from aerotool.output.console import stdout_console
from aerotool.output.records import degrees_as_written

if TYPE_CHECKING:
    from aerotool.core.results import CoefficientTable, NeutralPoint
    from aerotool.core.stall import StallPoint


def _special(value: float | None) -> str | None:
    """The text of a value that is not an ordinary number ('—' for None/NaN/inf, '0'), else None."""
    if value is None or not math.isfinite(value):
        return "—"
    return "0" if value == 0 else None


def fmt(value: float, digits: int = 4) -> str:
    """A number for a table: fixed significant digits, '—' for NaN."""
    special = _special(value)
    if special is not None:
        return special
    if abs(value) >= 1e7 or abs(value) < 1e-3:
        return f"{value:.{digits - 1}e}"
    if abs(value) >= 10**digits:
        return f"{value:.0f}"
    return f"{value:.{digits}g}" if abs(value) >= 1 else f"{value:.{digits}f}"


def sig(value: float, digits: int = 4) -> str:
    """A number with `digits` significant digits at any size (eigenvalues, small rates)."""
    special = _special(value)
    if special is not None:
        return special
    if abs(value) >= 1e5 or abs(value) < 1e-3:
        return f"{value:.{digits - 1}e}"
    return f"{value:.{digits}g}"


ColumnFormat = Callable[[float], str]
"""Writes one number of a column (see :func:`column_format`)."""

SCIENTIFIC_DECADES = 4.0
"""A column whose largest magnitude is more than this many decades above its typical one is
written in scientific notation (a few huge values among ordinary ones)."""
MAX_SIGNIFICANT = 8
"""Fixed decimals never give the largest value of a column more significant digits than this."""


def column_format(values: Iterable[float | None], digits: int = 4, max_decimals: int = 8) -> ColumnFormat:
    """One number format for a whole column, chosen from the column's range.

    The decimals are those :func:`fmt` gives the column's typical (median non-zero)
    magnitude -- `digits` decimals below 1 (``0.0304``, ``0.2500``), `digits` significant
    digits above (``12.58``, ``182.9``) -- for every value of the column, so the decimal
    points line up and a value near a zero crossing reads ``-0.0009`` rather than
    ``-8.800e-04``; the largest value gets at most :data:`MAX_SIGNIFICANT` significant
    digits, a column of integers no decimals. Scientific notation (`digits` significant
    digits) for the whole column only when the typical magnitude is below 1e-3, the largest
    is 1e7 or more, or the largest is more than :data:`SCIENTIFIC_DECADES` decades above the
    typical one. Magnitudes below 1e-12 of the largest count as zero (rounding noise). '—'
    for None/NaN/inf in any format.

    >>> f = column_format([1.05, 0.88, 0.000834])
    >>> [f(v) for v in (1.05, 0.88, 0.000834, -0.0)]
    ['1.0500', '0.8800', '0.0008', '0.0000']
    """
    decimals = _decimals([float(v) for v in values if v is not None and math.isfinite(v)], digits)
    return _scientific(digits) if decimals is None or decimals > max_decimals else _fixed(decimals)


def _decimals(finite: list[float], digits: int) -> int | None:
    """The fixed decimals of :func:`column_format`, or None for scientific notation."""
    largest = max((abs(v) for v in finite), default=0.0)
    if largest == 0.0 or (all(v == round(v) for v in finite) and largest < 1e7):
        return 0
    typical = _median([abs(v) for v in finite if abs(v) >= largest * 1e-12])
    top = math.floor(math.log10(largest))
    if typical < 1e-3 or top >= 7 or math.log10(largest / typical) > SCIENTIFIC_DECADES:
        return None
    decimals = digits if typical < 1 else max(digits - 1 - math.floor(math.log10(typical)), 0)
    return min(decimals, max(MAX_SIGNIFICANT - 1 - top, 0))


def _median(values: list[float]) -> float:
    """The median, as :func:`numpy.median` gives it (the mean of the middle two of an even count). Not
    numpy's own, which imports numpy.ma (12 ms), nor :mod:`statistics` (10 ms): a table is drawn at start-up."""
    s = sorted(values)
    mid = len(s) // 2
    return s[mid] if len(s) % 2 else (s[mid - 1] + s[mid]) / 2


def _fixed(decimals: int) -> ColumnFormat:
    def write(value: float) -> str:
        if value is None or not math.isfinite(value):
            return "—"
        text = f"{value:.{decimals}f}"
        return text[1:] if text.startswith("-") and float(text) == 0 else text  # no '-0.000'

    return write


def _scientific(digits: int) -> ColumnFormat:
    return lambda v: "—" if v is None or not math.isfinite(v) else f"{v:.{digits - 1}e}"


def span_format(low: float, high: float, digits: int = 4) -> ColumnFormat:
    """A format that tells `low` from `high` apart: the decimals of :func:`column_format`, or
    more when the difference needs them (two significant digits of it): ``182.923 to 182.952``."""
    decimals = _decimals([v for v in (low, high) if math.isfinite(v)], digits)
    diff = abs(high - low)
    if decimals is None or diff == 0 or not math.isfinite(diff):
        return column_format([low, high], digits)
    decimals = max(decimals, 1 - math.floor(math.log10(diff)))
    return _fixed(decimals) if decimals <= 12 else _scientific(digits)


def table(title: str, headers: Sequence[str], rows: Sequence[Sequence[str]], caption: str | None = None,
          compact: bool = False, keys: int = 1) -> Any:
    """A rich Table with right-aligned numeric columns; text is literal (no rich markup).

    `compact` drops the vertical rules (for wide tables that must fit 100 columns).
    `keys` is how many leading columns name a row: a table too wide for the terminal
    repeats them in each part (:func:`print_tables`).
    """
    from rich import box
    from rich.table import Table
    from rich.text import Text

    t = Table(title=Text(title), caption=Text(caption) if caption else None, title_justify="left",
              caption_justify="left", box=box.SIMPLE_HEAD if compact else box.HEAVY_HEAD,
              padding=(0, 1) if not compact else (0, 0, 0, 1))
    for h in headers:
        t.add_column(Text(h), justify="left" if h in ("quantity", "verdict", "name", "aircraft", "description", "unit",
                                                 "coefficient", "mode", "note") else "right", overflow="fold")
    for row in rows:
        t.add_row(*(Text(c) for c in row))
    t.aerotool_cells = (title, list(headers), [list(r) for r in rows], caption, compact,  # type: ignore[attr-defined]
                        max(1, min(keys, len(headers) - 1)))
    return t


def print_tables(*tables: Any) -> None:
    """Print tables on stdout; a table wider than the terminal is split by columns.

    Numbers are never cut: the columns that do not fit go into a further table that
    repeats the key columns (the first, or the table's `keys`), with a title saying it continues.
    """
    console = stdout_console()
    for t in tables:
        for part in _fit_width(t, console):
            console.print(part)


def _fit_width(t: Any, console: Any) -> list[Any]:
    cells = getattr(t, "aerotool_cells", None)
    if cells is None:
        return [t]
    _fixed_widths(t, cells)
    if _natural_width(t, console) <= console.width:
        return [_one_row(t, cells)]
    for column in t.columns:  # too wide: split as rich measures
        column.width = None
    title, headers, _rows, caption, _compact, keys = cells
    lead = list(range(keys))
    groups: list[list[int]] = []
    current: list[int] = list(lead)
    for j in range(keys, len(headers)):
        trial = [*current, j]
        if len(current) > keys and _natural_width(_subtable(t, cells, trial, ""), console) > console.width:
            groups.append(current)
            current = [*lead, j]
        else:
            current = trial
    groups.append(current)
    parts = []
    for k, cols in enumerate(groups):
        heading = title if k == 0 else f"{title} (continued, {k + 1} of {len(groups)})"
        parts.append(_subtable(t, cells, cols, heading, caption if k == len(groups) - 1 else None))
    return parts


def _fixed_widths(t: Any, cells: Any) -> None:
    """Give each column of a table of plain cells the width rich would measure for it (its longest line)
    as a fixed width: rich then draws the same table without measuring every cell twice, once to see
    whether it fits, once to draw it (a 40-row table costs half as much)."""
    from rich.cells import cell_len

    _, headers, rows, *_ = cells
    if not all(line.isprintable() for h in headers for line in h.split("\n")) or not all(
            c.isprintable() for r in rows for c in r):
        return  # a tab, a line break in a cell, a control character: rich's measure decides
    for j, column in enumerate(t.columns):
        if column.min_width is not None or column.max_width is not None:
            continue  # (a column that wraps within bounds keeps rich's measure)
        column.width = max(cell_len(line) for text in (headers[j], *(r[j] for r in rows)) for line in text.split("\n"))


def _one_row(t: Any, cells: Any) -> Any:
    """The same table drawn from one row of multi-line cells (each column's cells joined by newlines) where
    every column has its fixed width and every cell is one line: the same lines, drawn in half the time
    (rich lays out each cell on its own)."""
    from dataclasses import fields

    title, headers, rows, caption, compact, keys = cells
    if (len(rows) < 2 or any(c.width is None for c in t.columns) or any(not any(r) for r in rows)
            or t.show_lines or t.row_styles):  # (cells are printable: _fixed_widths saw to it)
        return t
    one = table(title, headers, [["\n".join(column) for column in zip(*rows)]], caption, compact, keys)
    settings = [f.name for f in fields(t.columns[0]) if f.name not in ("header", "_index", "_cells")]
    for new, old in zip(one.columns, t.columns):
        for name in settings:  # justify, width, and whatever else a caller set
            setattr(new, name, getattr(old, name))
    return one


def _natural_width(t: Any, console: Any) -> int:
    """The width a table takes when nothing limits it (rich caps a measurement at the console)."""
    return int(console.measure(t, options=console.options.update_width(100_000)).maximum)


def _subtable(t: Any, cells: Any, cols: list[int], title: str, caption: str | None = None) -> Any:
    _, headers, rows, _, compact, keys = cells
    sub = table(title, [headers[j] for j in cols], [[r[j] for j in cols] for r in rows], caption, compact, keys)
    for new, j in zip(sub.columns, cols):
        new.justify = t.columns[j].justify
    return sub


def neutral_point_table(r: NeutralPoint) -> None:
    """Neutral point, CM_np and a static-margin row per x_cm with a plain verdict."""
    head = table(
        f"{r.aircraft}: neutral point",
        ["quantity", "value"],
        [
            ["x_np  [cbar, + fwd of R]", fmt(r.x_np, 5)],
            [f"CM_np  (elevator {fmt(r.elevator_rad * DEG_PER_RAD)} deg)", fmt(r.CM_np)],
        ],
    )
    words = {
        "stable": "stable: cg ahead of np, restoring moment",
        "neutral": "neutral: cg at np, no pitch stiffness",
        "unstable": "unstable: cg behind np, destabilizing moment",
    }
    margins = table(
        "static margin = x_cm - x_np",
        ["x_cm [cbar]", "static margin [cbar]", "CM_alpha at cm [1/rad]", "verdict"],
        [
            [fmt(x), fmt(m), fmt(c), words[v]]
            for x, m, c, v in zip(r.x_cm, r.static_margin, r.CM_alpha_cm, r.verdict)
        ],
    )
    if r.x_np_alpha is None:
        print_tables(head, margins)
        return
    alphas, x_nps = r.x_np_alpha
    local = table("the neutral point varies with alpha (tabulated aerodynamics)", ["alpha [deg]", "x_np [cbar]"],
                  [[fmt(a * DEG_PER_RAD), fmt(x)] for a, x in zip(alphas, x_nps)],
                  caption="x_np = dCM_R/dalpha / dCL/dalpha (3.25 at each alpha; infinite at CL_max); the "
                          "x_np and margins above are the table's tangent at alpha = 0")
    print_tables(head, margins, local)


def subset(values: np.ndarray, most: int) -> np.ndarray:
    """Indices of at most `most` evenly spaced rows, including the value nearest 0.

    So a table of alpha from -5 to 20 deg shows -5, -3, ..., 0, 2, ... rather than rows
    picked by rounding, and the row at alpha = 0 (or x = 0) is always there.
    """
    n = values.size
    if n <= most:
        return np.arange(n)
    k = -(-n // most)  # ceil
    anchor = int(np.nanargmin(np.abs(values))) if np.isfinite(values).any() else 0
    idx = np.arange(anchor % k, n, k)
    return idx[:most] if idx.size > most else idx


SCREEN_ROWS = 40
"""A table with at most this many rows (a screenful) shows every row."""
COEFFICIENT_SUBSET_ROWS = 15
"""Longer alpha grids show at most this many evenly spaced rows (three tables share them)."""


def shown_rows(values: np.ndarray, subset_rows: int, screen_rows: int = SCREEN_ROWS) -> np.ndarray:
    """Every row up to a screenful, else at most `subset_rows` evenly spaced (see :func:`subset`)."""
    return np.arange(values.size) if values.size <= screen_rows else subset(values, subset_rows)


def _formatted(columns: Sequence[np.ndarray], idx: np.ndarray) -> list[list[str]]:
    """The rows `idx` of `columns`, each column in its one format (:func:`column_format` of the shown values)."""
    writers = [column_format(np.asarray(c, dtype=float)[idx]) for c in columns]
    return [[w(float(np.asarray(c, dtype=float)[i])) for w, c in zip(writers, columns)] for i in idx]


def _stall_caption(stall: StallPoint | None) -> str:
    if stall is None:
        return ""
    lo, hi = (fmt(degrees_as_written(a)) for a in stall.alpha_range_rad)
    return (f"\nCL_max = {stall.CL_max:.4f} at alpha = {stall.alpha_CL_max_rad * DEG_PER_RAD:.2f} deg; tabulated "
            f"from {lo} to {hi} deg (— outside)")


def coefficient_tables(t: CoefficientTable, most_rows: int = COEFFICIENT_SUBSET_ROWS) -> None:
    """The curves, then CM about each point, exact and approximate: every alpha up to a screenful
    (:data:`SCREEN_ROWS`), else `most_rows` evenly spaced ones (the caption says so); one number
    format per column, chosen from its shown values. With `stall` (a tabulated aircraft) the
    caption gives CL_max, where it occurs, and the table's range."""
    stall = t.stall
    idx = shown_rows(t.alpha_rad, most_rows)
    n = t.alpha_rad.size
    hidden = f"{idx.size} of {n} alphas shown; --csv or --json for all; " if idx.size < n else ""
    alpha_deg = degrees_as_written(t.alpha_rad)
    curves = table(
        f"{t.aircraft}: static coefficients (elevator {fmt(degrees_as_written(t.elevator_rad))} deg)",
        ["alpha [deg]", "CL [-]", "CD [-]", "L/D [-]", "CX [-]", "CZ [-]", "CM_R [-]", "x_cp [cbar]",
         "CMalpha_cp [1/rad]"],
        _formatted([alpha_deg, t.CL, t.CD, t.L_over_D, t.CX, t.CZ, t.CM_R, t.x_cp, t.CMalpha_cp], idx),
        caption=hidden + "x_cp: centre of pressure, + fwd of R; CMalpha_cp: CM_alpha about it" + _stall_caption(stall),
        compact=True,
    )
    points = [f"x={x:.6g}" + (f",z={z:.6g}" if z != 0 else "") for x, z in zip(t.x, t.z)]
    moments = [
        table(
            f"{how} about x",
            ["alpha [deg]", *points],
            _formatted([alpha_deg, *cm], idx),
            caption="x: fraction of cbar, + fwd of R",
            compact=True,
        )
        for how, cm in (("CM exact (3.17)", t.CM_exact), ("CM approx = CM_R - CL x (3.20)", t.CM_approx))
    ]
    print_tables(curves, *moments)
