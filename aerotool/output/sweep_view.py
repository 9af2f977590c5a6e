"""Rendering cg sweeps: rows (CSV, JSON Lines, JSON), the terminal table, the figure sheet (bytes).

A sweep may come in chunks (a long one is computed and written a chunk at a time) and in
several aircraft variants (``--set KEY=LIST|RANGE``): :func:`row_records` turns one chunk of
one variant into rows, the table shows the rows picked by :func:`table_positions`, and the
figure draws one curve per variant. Numbers with a dimension are shown in the units of
``--units`` (:mod:`aerotool.output.units`); the rows keep the imperial names, which the
writers convert.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from aerotool.core.aircraft import Limits
from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.stability_sweep import StabilitySweep
from aerotool.core.sweep import CmSweep, SweepKind
from aerotool.output import units
from aerotool.output.figures import figure_bytes, new_figure, style_axes
from aerotool.output.records import degrees_as_written
from aerotool.output.tables import ColumnFormat, column_format, fmt, print_tables, span_format, subset, table
from aerotool.output.trim_words import fixed_words

SWEEP_COLUMNS = ("x_cm", "alpha_deg", "CL", "CD", "L_over_D", "static_margin", "statically_stable", "trim")
"""The columns of every sweep row, after the swept ``--set`` keys."""
STATIC_COLUMNS = ("elevator_deg",)
"""What a static sweep's row adds (the fixed elevator)."""
FULL_COLUMNS = ("V_ft_s", "gamma_deg", "elevator_deg", "throttle", "n_solutions")
"""What a full sweep's row adds (the trim)."""
STABILITY_COLUMNS = ("max_real_rad_s", "dynamically_stable")
"""What ``--stability`` adds to a row."""


def row_columns(kind: SweepKind, set_keys: Sequence[str] = (), stability: bool = False) -> list[str]:
    """Every column of a sweep's rows (CSV header, JSON and JSON Lines keys), in order."""
    return [*set_keys, *SWEEP_COLUMNS, *(STATIC_COLUMNS if kind == "static" else FULL_COLUMNS),
            *(STABILITY_COLUMNS if stability else ())]


def sweep_columns(s: CmSweep) -> tuple[list[str], list[np.ndarray]]:
    """Header and columns: x_cm, alpha_deg, CL, CD, L_over_D, static_margin, stable, trim
    (+ V_ft_s, gamma_deg, elevator_deg, throttle, n_solutions for a full sweep)."""
    has = s.n_solutions > 0
    header = list(SWEEP_COLUMNS)
    cols: list[np.ndarray] = [s.x_cm, s.alpha_rad * DEG_PER_RAD, s.CL, s.CD, s.L_over_D, s.static_margin,
                              s.static_margin > 0, has]
    fixed = s.spec.fixed if s.spec is not None else {"elevator": float(s.elevator_rad[0]) if s.x_cm.size else 0.0}

    def degrees(name: str, rad: np.ndarray) -> np.ndarray:  # a fixed angle as the user wrote it
        return np.where(np.isnan(rad), np.nan, degrees_as_written(rad)) if name in fixed else rad * DEG_PER_RAD

    if s.kind == "static":
        header += STATIC_COLUMNS
        cols.append(degrees("elevator", s.elevator_rad))
    else:
        header += FULL_COLUMNS
        cols += [s.V_ft_s, degrees("gamma", s.gamma_rad), degrees("elevator", s.elevator_rad), s.throttle,
                 s.n_solutions]
    return header, cols


def stability_columns(stab: StabilitySweep) -> tuple[list[str], list[np.ndarray]]:
    """The two columns ``sweep-cm --stability`` adds: max_real_rad_s, dynamically_stable."""
    return list(STABILITY_COLUMNS), [stab.max_real_rad_s, stab.stable]


def row_records(s: CmSweep, values: dict[str, float] | None = None,
                stab: StabilitySweep | None = None) -> list[dict[str, Any]]:
    """One row per position of `s` (a chunk of one variant's sweep): the ``--set`` `values` that made
    the variant, then :func:`row_columns` (the stability columns from `stab`, the same positions)."""
    header, cols = sweep_columns(s)
    if stab is not None:
        extra_header, extra = stability_columns(stab)
        header, cols = [*header, *extra_header], [*cols, *extra]
    keys = [*(values or {}), *header]
    given = tuple((values or {}).values())
    return [dict(zip(keys, given + r)) for r in zip(*(c.tolist() for c in cols))]


def no_trim_reason(s: CmSweep) -> str:
    """Why rows of the sweep have no trim, with where to look for more."""
    return s.no_trim_reason if s.kind == "static" else f"{s.no_trim_reason} (run `trim` at that x_cm for the reason)"


def sweep_head(s: CmSweep, gaps: bool) -> dict[str, Any]:
    """The keys of ``sweep-cm --json`` before ``rows``: aircraft, kind, x_np, moment, fixed, no_trim_reason
    (None unless `gaps`: some row has no trim)."""
    return {
        "aircraft": s.aircraft,
        "kind": s.kind,
        "x_np": s.x_np,
        "moment": "exact" if s.exact_moment else "approx",
        "fixed": sorted(s.spec.fixed) if s.spec else ["elevator"],
        "no_trim_reason": no_trim_reason(s) if gaps else None,
    }


def sweep_record(s: CmSweep) -> dict[str, Any]:
    """``sweep-cm --json`` of one sweep held in memory: :func:`sweep_head`, then ``rows`` (one object per x_cm)."""
    return {**sweep_head(s, not (s.n_solutions > 0).all()), "rows": row_records(s)}


# --- the --set values a variant was made with, in the units shown -----------------------------------------------

def set_unit(key: str, label: str) -> tuple[str, float]:
    """The unit a swept ``--set`` key is shown in, and the factor on its values, as the rows convert them:
    ``mass.weight [lb]`` is ``("lb", 1.0)``, or ``("N", 4.448...)`` in SI units; ``("", 1.0)`` without a unit."""
    _name, bracket, rest = label.rpartition(" [")
    unit = rest.rstrip("]") if bracket else ""
    return (units.key_unit(key, unit) if unit else ""), units.columns([key])[1][0]


def set_header(key: str, label: str) -> str:
    """A table header for a ``--set`` key: the key (a long one broken after its section), its unit
    (as shown) on the last line: ``mass.weight\\n[lb]``, ``propulsion.\\nthrust_moment_arm\\n[ft]``."""
    unit, _ = set_unit(key, label)
    section, dot, name = key.partition(".")
    words = f"{section}.\n{name}" if dot and len(key) > 16 else key
    return f"{words}\n[{unit}]" if unit and unit != "-" else words


def variant_label(values: dict[str, float], labels: dict[str, str] | None = None) -> str:
    """The ``--set`` values of a variant in words, in the units shown: ``mass.weight=2200 lb``."""
    words = []
    for key, v in values.items():
        unit, factor = set_unit(key, (labels or {}).get(key, key))
        words.append(f"{key}={v * factor:.6g}" + (f" {unit}" if unit not in ("", "-", "cbar") else ""))
    return " ".join(words)


# --- the table --------------------------------------------------------------------------------------------------

TABLE_ROWS = 40
"""Rows a sweep table shows in full (a screenful); longer sweeps show an evenly spaced subset."""


@dataclass(frozen=True)
class TablePart:
    """One aircraft variant of a sweep table: the rows it shows, its ``--set`` values and its boundary.

    Attributes
    ----------
    rows : CmSweep
        The variant's sweep at the rows shown (maybe none); its `x_np` is the variant's.
    max_real_rad_s : ndarray or None
        At those rows, with ``--stability``.
    values : dict
        The ``--set`` values that made the variant (empty without).
    boundary_x_cm : float or None
        The variant's dynamic stability boundary (NaN: none in range); None without ``--stability``.
    """

    rows: CmSweep
    max_real_rad_s: np.ndarray | None = None
    values: dict[str, float] = field(default_factory=dict)
    boundary_x_cm: float | None = None


def table_positions(x_cm: np.ndarray, n_variants: int = 1, most: int = TABLE_ROWS) -> tuple[list[int], np.ndarray]:
    """Which variants and which positions (indices into `x_cm`) the table shows: every row up to `most`,
    else evenly spaced positions (the one nearest 0 among them), the same for each variant shown, and
    with many variants an evenly spaced subset of them."""
    if n_variants <= 1:
        return [0], subset(x_cm, most)
    per = max(2, most // n_variants)
    count = max(1, most // per)
    shown = range(n_variants) if n_variants <= count else np.linspace(0, n_variants - 1, count).round().astype(int)
    return sorted({int(k) for k in shown}), subset(x_cm, per)


def _throttle_header(throttle_unit: str | None) -> str:
    if throttle_unit in ("hp", "fraction"):
        return f"throttle\n[{units.throttle_unit(throttle_unit)}]"
    return "throttle"


def _signed(write: ColumnFormat) -> ColumnFormat:
    """A column format with an explicit '+' on positive numbers (max Re: the sign is the verdict)."""
    return lambda v: (lambda t: t if t.startswith("-") or t == "—" else "+" + t)(write(v))


@dataclass(frozen=True)
class _Column:
    header: str
    values: np.ndarray
    write: ColumnFormat
    marks: np.ndarray | None = None
    always: bool = False  # shown on rows without a trim too


def _table_columns(parts: Sequence[TablePart], set_labels: dict[str, str], throttle_unit: str | None,
                   ) -> list[_Column]:
    """The table's columns over the rows of every part, each format from its shown values."""
    def cat(name: str) -> np.ndarray:
        return np.concatenate([getattr(p.rows, name) for p in parts])

    trimmed = cat("n_solutions") > 0
    columns = []
    for key in parts[0].values:
        _, factor = set_unit(key, set_labels.get(key, key))
        v = np.concatenate([np.full(p.rows.x_cm.size, p.values[key] * factor) for p in parts])
        columns.append(_Column(set_header(key, set_labels.get(key, key)), v, column_format(v), always=True))
    margin = cat("static_margin")
    columns += [_Column("x_cm\n[cbar]", cat("x_cm"), column_format(cat("x_cm"), 4), always=True),
                _Column("margin\n[cbar]", margin, column_format(margin, 4), margin <= 0, always=True)]
    data: list[tuple[str, np.ndarray, int]] = [
        ("alpha\n[deg]", cat("alpha_rad") * DEG_PER_RAD, 4), ("CL\n[-]", cat("CL"), 4), ("CD\n[-]", cat("CD"), 4),
        ("L/D\n[-]", cat("L_over_D"), 4)]
    spec = parts[0].rows.spec
    solved = {"V": (f"V\n[{units.unit('speed')}]", units.value(cat("V_ft_s"), "speed"), 5),
              "gamma": ("gamma\n[deg]", cat("gamma_rad") * DEG_PER_RAD, 4),
              "elevator": ("elevator\n[deg]", cat("elevator_rad") * DEG_PER_RAD, 4),
              "throttle": (_throttle_header(throttle_unit), units.throttle(cat("throttle"), throttle_unit), 4)}
    data += [solved[name] for name in spec.unknowns] if spec is not None else []
    columns += [_Column(h, v, column_format(v[trimmed], digits)) for h, v, digits in data]
    if parts[0].max_real_rad_s is not None:
        r = np.concatenate([p.max_real_rad_s for p in parts if p.max_real_rad_s is not None])
        stable = np.isfinite(r) & (np.nan_to_num(r, nan=1.0) < 0)
        columns.append(_Column("max Re\n[1/s]", r, _signed(column_format(r[trimmed])), ~stable))
    return columns


def _table_caption(parts: Sequence[TablePart], shown: int, total: int) -> str:
    """x_np (or its range over the variants), what the marks mean, the rows shown, the dynamic boundary."""
    x_np = sorted({p.rows.x_np for p in parts})
    over = " over the variants" if len(x_np) > 1 else ""
    where = f"{x_np[0]:.4f}" if len(x_np) == 1 else f"{x_np[0]:.4f} .. {x_np[-1]:.4f}"
    caption = f"x_np = {where} cbar{over}; '!' = cg at or behind the neutral point (statically unstable)"
    stability = parts[0].boundary_x_cm is not None
    if stability:
        caption += "; max Re: largest real part of the eigenvalues, '!' = dynamically unstable"
    if shown < total:
        caption += f"; {shown} of {total} rows shown, --csv/--json for all"
    found = sorted({p.boundary_x_cm for p in parts if p.boundary_x_cm is not None and np.isfinite(p.boundary_x_cm)})
    if found:
        where = f"{found[0]:.4f}" if len(found) == 1 else f"{found[0]:.4f} .. {found[-1]:.4f}"
        missing = sum(1 for p in parts if p.boundary_x_cm is not None and not np.isfinite(p.boundary_x_cm))
        caption += (f"; dynamic stability boundary x_cm = {where} cbar{over if len(found) > 1 else ''}"
                    + (f" (none in range for {missing} of {len(parts)} variants)" if missing else "")
                    + " (linear model about each trim, chapter 5)")
    return caption


def sweep_table(parts: Sequence[TablePart], total: int | None = None, set_labels: dict[str, str] | None = None,
                throttle_unit: str | None = None) -> None:
    """The rows of `parts` (one per aircraft variant, in order), one number format per column.

    A full sweep shows the solved quantities; the fixed ones are in the title (every
    column is in the CSV/JSON). Units go on a second header line, in the units shown, and
    the dynamic verdict is a mark on max Re, as the static one is on the margin, so that a
    level-flight sweep with --stability fits 80 columns (a narrower terminal splits the
    table by columns). The ``--set`` values of each variant lead its rows (`set_labels`:
    key -> label with the unit of its values, ``mass.weight [lb]``). Each column's format
    comes from the range of its shown values (:func:`aerotool.output.tables.column_format`).
    `throttle_unit` ("hp" or "fraction") puts the throttle's unit in its header and the
    title. `total` is the number of rows of the whole run (the caption says how many are shown).
    """
    columns = _table_columns(parts, set_labels or {}, throttle_unit)
    trimmed = np.concatenate([p.rows.n_solutions for p in parts]) > 0
    n_always = sum(1 for c in columns if c.always)
    rows = []
    for i in range(trimmed.size):
        row = []
        for k, c in enumerate(columns):
            if k >= n_always and not trimmed[i]:
                row += ["no trim"] + [""] * (len(columns) - n_always - 1)
                break
            row.append(c.write(float(c.values[i])) + ("!" if c.marks is not None and c.marks[i] else ""))
        rows.append(row)
    first = parts[0].rows
    what = ("static trim CM(alpha_e) = 0, thrust moment 0, elevator "
            f"{fmt(float(first.elevator_rad[0]) * DEG_PER_RAD) if first.x_cm.size else '—'} deg"
            if first.spec is None else f"{first.spec.describe()} trim ({fixed_words(first.spec, throttle_unit)})")
    caption = _table_caption(parts, trimmed.size, trimmed.size if total is None else total)
    print_tables(table(units.words(f"{first.aircraft}: cg sweep, {what}"), [c.header for c in columns], rows,
                       caption=caption, compact=True))


@dataclass(frozen=True)
class _Quantity:
    """A sheet panel: axis label (with unit), name and unit for the note, factor from internal units,
    the change that counts as none (absolute, and relative to the largest magnitude) and the
    smallest y span a panel shows (so that rounding-size changes do not fill it)."""

    label: str
    short: str
    unit: str
    factor: float
    negligible: float
    min_span: float
    digits: int = 4


NEGLIGIBLE_FRACTION = 2e-3
"""A quantity that changes by less than this fraction of its size over the sweep is not drawn."""
MIN_SPAN_FRACTION = 0.05
"""A drawn panel spans at least this fraction of the quantity's size."""

_QUANTITIES = {
    "alpha_rad": _Quantity("trim angle of attack alpha_e [deg]", "alpha_e", "deg", DEG_PER_RAD, 0.01, 1.0),
    "CL": _Quantity("lift coefficient CL at trim [-]", "CL", "", 1.0, 1e-3, 0.05),
    "CD": _Quantity("drag coefficient CD at trim [-]", "CD", "", 1.0, 1e-4, 0.005),
    "L_over_D": _Quantity("lift-to-drag ratio CL/CD at trim [-]", "CL/CD", "", 1.0, 0.01, 1.0),
    "V": _Quantity("airspeed V [ft/s]", "V", "ft/s", 1.0, 0.1, 10.0, 5),
    "gamma": _Quantity("flight-path angle gamma [deg]", "gamma", "deg", DEG_PER_RAD, 0.01, 1.0),
    "elevator": _Quantity("trim elevator [deg]", "elevator", "deg", DEG_PER_RAD, 0.01, 1.0),
    "throttle": _Quantity("throttle", "throttle", "", 1.0, 0.0, 0.0),
}
_FIELDS = {"V": "V_ft_s", "gamma": "gamma_rad", "elevator": "elevator_rad", "throttle": "throttle"}


def _quantity(name: str, throttle_unit: str | None) -> _Quantity:
    """A panel's quantity in the units shown (V in ft/s or m/s, engine power in hp or kW)."""
    q = _QUANTITIES[name]
    if name == "V":
        f, unit = float(units.value(1.0, "speed")), units.unit("speed")
        return replace(q, label=f"airspeed V [{unit}]", unit=unit, factor=f, negligible=q.negligible * f,
                       min_span=q.min_span * f)
    if name != "throttle":
        return q
    if throttle_unit == "hp":
        unit = units.throttle_unit("hp")
        return _Quantity(f"throttle [{unit}]", q.short, unit, float(units.throttle(1.0, "hp")), 0.0, 0.0)
    if throttle_unit == "fraction":
        return _Quantity("throttle [fraction 0..1]", q.short, "", 1.0, 0.0, 0.0)
    return _Quantity(f"throttle [{units.unit('power')}, or 0..1 for a thrust model]", q.short, "", 1.0, 0.0, 0.0)


def _values(s: CmSweep, name: str, factor: float) -> np.ndarray:
    """The quantity at each x_cm in display units, NaN where there is no trim."""
    return np.where(s.n_solutions > 0, getattr(s, _FIELDS.get(name, name)) * factor, np.nan)


def _change(y: np.ndarray, q: _Quantity) -> str | None:
    """None when `y` changes visibly over the sweep, else the words for the note."""
    finite = y[np.isfinite(y)]
    if finite.size == 0:
        return f"{q.short}: no trim at any x_cm"
    low, high = float(finite.min()), float(finite.max())
    size = float(np.abs(finite).max())
    if high - low > max(q.negligible, NEGLIGIBLE_FRACTION * size):
        return None
    unit = f" {q.unit}" if q.unit else ""
    if high - low <= 1e-9 * max(size, 1e-300):
        return f"constant: {q.short} = {span_format(low, low, q.digits)(low)}{unit}"
    write = span_format(low, high, q.digits)
    return (f"nearly constant: {q.short} = {write(low)} to {write(high)}{unit} "
            f"(changes by {100 * (high - low) / size:.2g} %)")


def _runs(mask: np.ndarray) -> list[tuple[int, int]]:
    """(first, last) index of each run of True in `mask`."""
    edges = np.flatnonzero(np.diff(np.concatenate(([0], mask.astype(int), [0]))))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]


def _crossing(x: np.ndarray, alpha: np.ndarray, limits: tuple[float, float], inside: int, outside: int) -> float:
    """x_cm where alpha_e reaches the limit between an in-limits trim and a beyond-limits one."""
    a_in, a_out = float(alpha[inside]), float(alpha[outside])
    limit = limits[1] if a_out > limits[1] else limits[0]
    t = (limit - a_in) / (a_out - a_in) if a_out != a_in else 1.0
    return float(x[inside] + t * (x[outside] - x[inside]))


def beyond_bands(s: CmSweep) -> list[tuple[float, float]]:
    """x_cm intervals (increasing) whose trims lie beyond the file's alpha limits.

    An edge next to a trim within the limits is where alpha_e reaches the limit (linear
    interpolation); next to a point without a trim it is half-way to that point.
    """
    order = np.argsort(s.x_cm, kind="stable")
    x, alpha = s.x_cm[order], s.alpha_rad[order]
    beyond = s.beyond_alpha_limits[order]
    within = (s.n_solutions[order] > 0) & ~beyond
    bands = []
    for first, last in _runs(beyond):
        if first > 0:
            left = (_crossing(x, alpha, s.alpha_limits_rad, first - 1, first) if within[first - 1]
                    else 0.5 * (x[first - 1] + x[first]))
        else:
            left = x[first]
        if last + 1 < x.size:
            right = (_crossing(x, alpha, s.alpha_limits_rad, last + 1, last) if within[last + 1]
                     else 0.5 * (x[last] + x[last + 1]))
        else:
            right = x[last]
        bands.append((float(left), float(right)))
    return bands


def _y_limits(shown: np.ndarray, q: _Quantity, extra: Sequence[float]) -> tuple[float, float]:
    """y limits around the values within the alpha limits (and `extra`), at least the panel's
    minimum span (:data:`MIN_SPAN_FRACTION` of the size, or the quantity's own), padded."""
    values = np.concatenate((shown[np.isfinite(shown)], np.asarray(extra, dtype=float)))
    low, high = float(values.min()), float(values.max())
    least = max(q.min_span, MIN_SPAN_FRACTION * float(np.abs(values).max()))
    if high - low < least:
        centre = 0.5 * (low + high)
        low, high = centre - 0.5 * least, centre + 0.5 * least
    pad = 0.06 * (high - low)
    return low - pad, high + pad


def _off_scale(ax: Any, y: np.ndarray, limits: tuple[float, float], q: _Quantity) -> None:
    """Say in the panel's title how far the beyond-stall values run off the panel."""
    unit = f" {q.unit}" if q.unit else ""
    finite = y[np.isfinite(y)]
    words = [f"{side} {fmt(float(far))}{unit}" for side, far, out in (
        ("up to", finite.max(initial=-np.inf), (finite > limits[1]).any()),
        ("down to", finite.min(initial=np.inf), (finite < limits[0]).any())) if out]
    if words:
        ax.set_title("off scale (beyond stall): " + ", ".join(words), fontsize=9, color="0.3")


def _gaps(ax: Any, s: CmSweep) -> None:
    """'no trim' written in each run of points without a trim."""
    from matplotlib.transforms import blended_transform_factory

    x = s.x_cm
    where = blended_transform_factory(ax.transData, ax.transAxes)
    for first, last in _runs(s.n_solutions == 0):
        left = 0.5 * (x[first - 1] + x[first]) if first > 0 else x[first]
        right = 0.5 * (x[last] + x[last + 1]) if last + 1 < x.size else x[last]
        ax.text(0.5 * (left + right), 0.5, "no trim", transform=where, rotation=90, ha="center", va="center",
                fontsize=8, color="0.35")


def variant_colours(n: int) -> list[Any]:
    """One colour per variant: the default cycle for a few, a sequential map for many."""
    if n <= 10:
        return [f"C{k}" for k in range(n)]
    from matplotlib import colormaps

    return [colormaps["viridis"](v) for v in np.linspace(0.0, 0.92, n)]


def _one_curve(ax: Any, s: CmSweep, y: np.ndarray) -> None:
    """One sweep: solid within the alpha limits, dashed grey beyond them (joined to the solid line)."""
    x = s.x_cm
    beyond = s.beyond_alpha_limits
    k = np.arange(x.size)
    near = beyond | (np.roll(beyond, 1) & (k > 0)) | (np.roll(beyond, -1) & (k < x.size - 1))  # joins the dashes
    marker = "o" if x.size <= 40 else None
    ax.plot(x, np.where(beyond, np.nan, y), color="C0", lw=1.8, marker=marker, ms=4)
    ax.plot(x, np.where(near, y, np.nan), color="0.45", lw=1.4, ls="--", marker=marker, ms=3)


def _variant_curves(ax: Any, sweeps: Sequence[CmSweep], ys: Sequence[np.ndarray], colours: Sequence[Any]) -> None:
    """One curve per variant in its colour (dashed and faded beyond the alpha limits), its neutral point dashed."""
    for s, y, colour in zip(sweeps, ys, colours):
        beyond = s.beyond_alpha_limits
        k = np.arange(s.x_cm.size)
        near = beyond | (np.roll(beyond, 1) & (k > 0)) | (np.roll(beyond, -1) & (k < s.x_cm.size - 1))
        marker = "o" if s.x_cm.size <= 25 else None
        ax.plot(s.x_cm, np.where(beyond, np.nan, y), color=colour, lw=1.6, marker=marker, ms=3)
        ax.plot(s.x_cm, np.where(near, y, np.nan), color=colour, lw=1.2, ls="--", alpha=0.45)
        ax.axvline(s.x_np, color=colour, ls="--", lw=1.0, alpha=0.8)


def _panel(ax: Any, sweeps: Sequence[CmSweep], name: str, q: _Quantity, bands: list[tuple[float, float]],
           value_limits: tuple[float, float] | None = None, colours: Sequence[Any] = ()) -> None:
    """One quantity against x_cm: within the alpha limits solid, beyond them dashed on a hatched band;
    no-trim gaps empty; the neutral point and the unstable side marked; the file's limits of the
    quantity itself (`value_limits`, in the panel's unit) dotted, with the outside shaded. Several
    variants: one curve each in its colour, each neutral point dashed in it."""
    from matplotlib.ticker import MaxNLocator

    ys = [_values(s, name, q.factor) for s in sweeps]
    style_axes(ax, "", "x_cm [fraction of cbar, + forward of R]", q.label)
    if len(sweeps) == 1:
        _one_curve(ax, sweeps[0], ys[0])
    else:
        _variant_curves(ax, sweeps, ys, colours)
    y = np.concatenate(ys)
    beyond = np.concatenate([s.beyond_alpha_limits for s in sweeps])
    x = np.concatenate([s.x_cm for s in sweeps])
    shown = y[~beyond] if (~beyond & np.isfinite(y)).any() else y
    extra: list[float] = []
    if name == "alpha_rad":
        value_limits = (sweeps[0].alpha_limits_rad[0] * DEG_PER_RAD, sweeps[0].alpha_limits_rad[1] * DEG_PER_RAD)
    if value_limits is not None:
        lo, hi = value_limits
        extra = [v for v, out in ((lo, (y < lo).any()), (hi, (y > hi).any())) if out]
    limits = _y_limits(shown, q, extra)
    if value_limits is not None:
        for v in value_limits:
            ax.axhline(v, color="0.35", ls=":", lw=1.2)
        ax.axhspan(hi, max(hi, limits[1]) + 1e3, color="0.5", alpha=0.12, lw=0)
        ax.axhspan(min(lo, limits[0]) - 1e3, lo, color="0.5", alpha=0.12, lw=0)
    for left, right in bands:
        ax.axvspan(left, right, facecolor="none", edgecolor="0.6", hatch="///", lw=0)
    ax.set_ylim(*limits)
    _off_scale(ax, y, limits, q)
    if len(sweeps) == 1:
        s = sweeps[0]
        _gaps(ax, s)
        ax.axvline(s.x_np, color="C3", ls="--", lw=1.2)
        ax.axvspan(min(x.min(), s.x_np), s.x_np, color="C3", alpha=0.07)
    ax.set_xlim(x.min(), x.max()) if x.max() > x.min() else None
    ax.xaxis.set_major_locator(MaxNLocator(7))


def _legend(fig: Any, s: CmSweep, bands: list[tuple[float, float]], alpha_drawn: bool) -> None:
    """One legend for the sheet, below the panels."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    lo, hi = (v * DEG_PER_RAD for v in s.alpha_limits_rad)
    handles = [Line2D([], [], color="C3", ls="--", lw=1.2), Patch(color="C3", alpha=0.15)]
    labels = [f"neutral point x_np = {s.x_np:.4f} cbar", "cg behind the neutral point (statically unstable)"]
    if alpha_drawn:
        handles.append(Patch(color="0.5", alpha=0.25))
        labels.append(f"outside the file's alpha limits {lo:g} .. {hi:g} deg (dotted)"
                      + ("" if bands else ": every trim is within them"))
    if bands:
        where = ", ".join(f"{left:.3f} .. {right:.3f}" for left, right in bands)
        handles += [Patch(facecolor="none", edgecolor="0.6", hatch="///"), Line2D([], [], color="0.45", ls="--")]
        labels += [f"x_cm with trim alpha_e beyond the limits ({where} cbar)", "trims beyond the limits (stall): "
                   "the linear lift model does not hold"]
    fig.legend(handles, labels, loc="outside lower center", ncols=2, fontsize=9, frameon=False)


LEGEND_VARIANTS = 12
"""Variants named one by one in a figure's legend; more are summed up by the first and the last."""


def variant_handles(labels: Sequence[str], colours: Sequence[Any], lw: float = 1.6) -> tuple[list[Any], list[str]]:
    """Legend entries naming each variant by its colour (the first and last few when there are many)."""
    from matplotlib.lines import Line2D

    picked = list(range(len(labels)))
    if len(labels) > LEGEND_VARIANTS:
        half = LEGEND_VARIANTS // 2
        picked = [*range(half), *range(len(labels) - half, len(labels))]
    handles, words = [], []
    for k in picked:
        if len(labels) > LEGEND_VARIANTS and k == len(labels) - LEGEND_VARIANTS // 2:
            handles.append(Line2D([], [], ls="none"))
            words.append(f"... ({len(labels) - LEGEND_VARIANTS} more variants, colours in order)")
        handles.append(Line2D([], [], color=colours[k], lw=lw))
        words.append(labels[k])
    return handles, words


def _variant_legend(fig: Any, sweeps: Sequence[CmSweep], labels: Sequence[str], colours: Sequence[Any],
                    alpha_drawn: bool) -> None:
    """The legend of a sheet with several variants: each variant's colour, then what the marks mean."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles, words = variant_handles(labels, colours)
    handles.append(Line2D([], [], color="0.3", ls="--", lw=1.0))
    words.append("neutral point x_np of each variant (dashed, in its colour)")
    if alpha_drawn:
        lo, hi = (v * DEG_PER_RAD for v in sweeps[0].alpha_limits_rad)
        handles.append(Patch(color="0.5", alpha=0.25))
        words.append(f"outside the file's alpha limits {lo:g} .. {hi:g} deg (dotted)")
    if any(s.beyond_alpha_limits.any() for s in sweeps):
        handles.append(Line2D([], [], color="0.45", ls="--", alpha=0.6))
        words.append("faded dashes: trims beyond the alpha limits (stall), the linear lift model does not hold")
    fig.legend(handles, words, loc="outside lower center", ncols=2, fontsize=9, frameon=False)


def _note(ax: Any, lines: list[str]) -> None:
    ax.axis("off")
    ax.text(0.01, 0.95, "Not drawn, they do not change over the sweep:\n" + "\n".join(f"  {t}" for t in lines),
            transform=ax.transAxes, va="top", ha="left", fontsize=10,
            bbox={"boxstyle": "round,pad=0.5", "fc": "0.97", "ec": "0.7"})


def _sorted(s: CmSweep) -> CmSweep:
    return s.take(np.argsort(s.x_cm, kind="stable"))


def _layout(drawn: list[str], flat: list[str]) -> tuple[Any, Any, list[Any], bool]:
    """The sheet's figure and grid: two columns of panels, and a row for the note if no panel cell is free."""
    ncols = 1 if len(drawn) <= 1 else 2
    rows = -(-len(drawn) // ncols)
    note_row = bool(flat) and not (len(drawn) % 2 == 1 and len(drawn) > 1)
    heights = [3.6] * rows + ([0.45 + 0.2 * len(flat)] if note_row else [])
    fig, grid = new_figure(len(heights), ncols, (12 if ncols == 2 else 10, sum(heights) + 1.4), squeeze=False,
                           gridspec_kw={"height_ratios": heights})
    return fig, grid, [grid[r][c] for r in range(rows) for c in range(ncols)], note_row


def build_sweep_figure(s: CmSweep | Sequence[CmSweep], throttle_unit: str | None = None, limits: Limits | None = None,
                       labels: Sequence[str] = ()) -> Any:
    """The sweep sheet as a matplotlib Figure (see :func:`render_sweep_figure`).

    `s` is one sweep, or one per aircraft variant (``--set`` lists and ranges) with the
    `labels` naming them in the legend: one curve per variant.
    """
    sweeps = [_sorted(v) for v in ([s] if isinstance(s, CmSweep) else s)]
    first = sweeps[0]
    names = ["alpha_rad", "CL", "CD", "L_over_D", *(first.spec.unknowns if first.spec is not None else ())]
    quantities = {n: _quantity(n, throttle_unit) for n in names}
    notes = {n: _change(np.concatenate([_values(v, n, q.factor) for v in sweeps]), q) for n, q in quantities.items()}
    drawn = [n for n in names if notes[n] is None]
    flat = [t for t in notes.values() if t is not None]
    if flat and "alpha_rad" not in drawn and not any(v.beyond_alpha_limits.any() for v in sweeps):
        lo, hi = (v * DEG_PER_RAD for v in first.alpha_limits_rad)
        flat.append(f"(every trim is within the file's alpha limits {lo:g} .. {hi:g} deg)")
    fig, grid, cells, note_row = _layout(drawn, flat)
    bands = beyond_bands(first) if len(sweeps) == 1 else []
    colours = variant_colours(len(sweeps))
    for ax, name in zip(cells, drawn):
        _panel(ax, sweeps, name, quantities[name], bands, _file_limits(name, limits, quantities[name].factor),
               colours)
    spare = cells[len(drawn):]
    if note_row:
        for ax in grid[-1]:
            ax.remove()
        spare.append(fig.add_subplot(grid[-1][0].get_gridspec()[-1, :]))
    for ax in spare[:-1] if flat else spare:
        ax.set_visible(False)
    if flat:
        _note(spare[-1], flat)
    if drawn and len(sweeps) == 1:
        _legend(fig, first, bands, "alpha_rad" in drawn)
    elif drawn:
        _variant_legend(fig, sweeps, labels or [f"variant {k + 1}" for k in range(len(sweeps))], colours,
                        "alpha_rad" in drawn)
    has = np.concatenate([v.n_solutions for v in sweeps]) > 0
    what = ("static trim, CM(alpha_e) = 0" if first.spec is None else
            f"{first.spec.describe()} trim ({fixed_words(first.spec, throttle_unit)})")
    gaps = "" if has.all() else f"  (gaps: no trim, {(~has).sum()} of {has.size} points)"
    each = f", one curve per variant ({len(sweeps)})" if len(sweeps) > 1 else ""
    fig.suptitle(units.words(f"{first.aircraft}: cg sweep, {what}{each}{gaps}"), fontsize=13)
    return fig


def _file_limits(name: str, limits: Limits | None, factor: float = 1.0) -> tuple[float, float] | None:
    """The aircraft file's limits of a solved quantity, in the panel's unit (elevator deg, throttle;
    `factor` takes the file's throttle unit to the panel's)."""
    if limits is None:
        return None
    if name == "elevator":
        return limits.elevator_rad[0] * DEG_PER_RAD, limits.elevator_rad[1] * DEG_PER_RAD
    if name == "throttle" and limits.throttle is not None:
        return limits.throttle[0] * factor, limits.throttle[1] * factor
    return None


def render_sweep_figure(s: CmSweep | Sequence[CmSweep], image_format: str = "png", throttle_unit: str | None = None,
                        limits: Limits | None = None, labels: Sequence[str] = ()) -> bytes:
    """alpha_e, CL, CD and CL/CD (and the solved trim quantities) against x_cm, rendered.

    PNG, SVG or PDF bytes. Quantities that do not change over the sweep are named with
    their value in a note instead of drawn flat; the others are drawn on at least a
    minimum span, with the neutral point, rows without a trim (gaps) and the trims beyond
    the file's alpha limits marked on every panel (those run dashed, off scale if far).
    `throttle_unit` ("hp" or "fraction") labels the throttle. Several sweeps (one per
    aircraft variant, named by `labels`) are drawn as one curve each, in the units shown.
    """
    return figure_bytes(build_sweep_figure(s, throttle_unit, limits, labels), image_format)
