"""Rendering trims: the JSON record of the contract and the terminal table; rows of many trims; the
manoeuvre point of ``neutral-point``."""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

import numpy as np

from aerotool.core.constants import DEG_PER_RAD, KT_PER_FT_S
from aerotool.output import units

if TYPE_CHECKING:
    from aerotool.core.pull_up_rows import PullUpRows
    from aerotool.core.trim import TrimPoint, TrimResult, TrimRows
    from aerotool.core.trim_spec import TrimSpec
    from aerotool.output import column_text as ct

DEGREE_DIGITS = 12
"""Significant digits of an angle in degrees that came from the user's degrees through radians
(as :func:`aerotool.output.records.degrees_as_written`)."""


def knots(V_ft_s: Any) -> Any:
    """ft/s to kt, to 12 significant digits: a speed given in knots (60 kt) comes back as given,
    not as 59.999999999999986 from the round trip through ft/s."""
    v = np.asarray(V_ft_s, dtype=float) * KT_PER_FT_S
    shown = _as_written(v.ravel(), 12).reshape(v.shape)
    return float(shown) if shown.ndim == 0 else shown


def point_record(p: TrimPoint) -> dict[str, Any]:
    """One equilibrium with unit-carrying keys."""
    return {
        "V_ft_s": p.V_ft_s,
        "V_kt": knots(p.V_ft_s),
        "alpha_deg": p.alpha_rad * DEG_PER_RAD,
        "gamma_deg": p.gamma_rad * DEG_PER_RAD,
        "theta_deg": p.theta_rad * DEG_PER_RAD,
        "elevator_deg": p.elevator_rad * DEG_PER_RAD,
        "throttle": p.throttle,
        "thrust_lb": p.thrust_lb,
        "CL": p.CL,
        "CD": p.CD,
        "L_over_D": p.L_over_D,
        "residual": {"along_lb": p.residual[0], "normal_lb": p.residual[1], "moment_lb_ft": p.residual[2]},
    }


def trim_record(r: TrimResult) -> dict[str, Any]:
    """``trim --json``: the contract keys (README, "Output contract")."""
    return {
        "aircraft": r.aircraft,
        "kind": r.kind,
        "fixed": sorted(r.spec.fixed),
        **point_record(r.solution),
        "throttle_unit": r.throttle_unit,
        "x_cm": r.x_cm,
        "static_margin": r.static_margin,
        "moment": "exact" if r.spec.exact_moment else "approx",
        "h_ft": r.h_ft,
        "density_slug_ft3": r.rho_slug_ft3,
        "warnings": list(r.warnings),
        "other_solutions": [point_record(p) for p in r.other_solutions],
        **({} if r.spec.load_factor == 1.0 else _pull_up_record(r)),
    }


def _pull_up_record(r: TrimResult) -> dict[str, Any]:
    """``trim --load-factor``: n, the pitch rate q = (n - 1) g / V and the elevator per g at that speed."""
    return {
        "load_factor": r.spec.load_factor,
        "q_deg_s": r.solution.q_rad_s * DEG_PER_RAD,
        "elevator_per_g_deg": None if r.elevator_per_g_rad is None else r.elevator_per_g_rad * DEG_PER_RAD,
    }


def trim_table(r: TrimResult) -> None:
    """The trim as a table: one column per solution, the preferred one first (in the units of the display)."""
    from aerotool.output.tables import fmt, print_tables, table

    points = [r.solution, *r.other_solutions]
    solved = {"alpha", *r.spec.unknowns}
    speed, force, moment = units.unit("speed"), units.unit("force"), units.unit("moment")

    def mark(name: str, label: str) -> str:
        return f"{label}  (solved)" if name in solved else f"{label}  (given)"

    def shown(x: float, quantity: units.Quantity) -> float:
        return float(units.value(x, quantity))

    rows = [
        [mark("V", f"airspeed V [{speed}]")] + [fmt(shown(p.V_ft_s, "speed"), 5) for p in points],
        ["airspeed V [kt]"] + [fmt(p.V_ft_s * KT_PER_FT_S, 4) for p in points],
        [mark("alpha", "angle of attack alpha [deg]")] + [fmt(p.alpha_rad * DEG_PER_RAD) for p in points],
        [mark("gamma", "flight-path angle gamma [deg]")] + [fmt(p.gamma_rad * DEG_PER_RAD) for p in points],
        ["pitch angle theta [deg]"] + [fmt(p.theta_rad * DEG_PER_RAD) for p in points],
        [mark("elevator", "elevator [deg]")] + [fmt(p.elevator_rad * DEG_PER_RAD) for p in points],
        [mark("throttle", f"throttle [{units.throttle_unit(r.throttle_unit)}]")]
        + [fmt(units.throttle(p.throttle, r.throttle_unit), 5) for p in points],
        [f"thrust T [{force}]"] + [fmt(shown(p.thrust_lb, "force"), 5) for p in points],
        ["CL"] + [fmt(p.CL) for p in points],
        ["CD"] + [fmt(p.CD) for p in points],
        ["L/D"] + [fmt(p.L_over_D) for p in points],
        [f"residual along/normal [{force}]"]
        + [f"{shown(p.residual[0], 'force'):.1e} / {shown(p.residual[1], 'force'):.1e}" for p in points],
        [f"residual pitch [{moment}]"] + [f"{shown(p.residual[2], 'moment'):.1e}" for p in points],
    ]
    if r.spec.load_factor != 1.0:
        per_g = "—" if r.elevator_per_g_rad is None else fmt(r.elevator_per_g_rad * DEG_PER_RAD)
        rows[6:6] = [["load factor n [g]  (given)"] + [fmt(r.spec.load_factor)] * len(points),
                     ["pitch rate q = (n-1) g/V [deg/s]"] + [fmt(p.q_rad_s * DEG_PER_RAD) for p in points],
                     ["elevator per g [deg/g]  (at this V)"] + [per_g] + ["—"] * (len(points) - 1)]
    headers = ["quantity", "trim"] + [f"other solution {i}" for i in range(1, len(points))]
    caption = (f"x_cm = {fmt(r.x_cm)} cbar, static margin = {fmt(r.static_margin)} cbar; "
               f"{'exact' if r.spec.exact_moment else 'approximate'} moment transfer; "
               f"air density {shown(r.rho_slug_ft3, 'density'):.5g} {units.unit('density')}")
    print_tables(table(f"{r.aircraft}: {r.kind} trim", headers, rows, caption=caption))


# --- many trims: rows -------------------------------------------------------------------------------------------

ROW_COLUMNS = ("solved", "kind", "V_ft_s", "V_kt", "alpha_deg", "gamma_deg", "theta_deg", "elevator_deg", "throttle",
               "thrust_lb", "CL", "CD", "L_over_D", "residual_along_lb", "residual_normal_lb", "residual_moment_lb_ft",
               "x_cm", "static_margin", "h_ft", "density_slug_ft3", "n_solutions", "warnings", "reason")
"""The CSV columns of a row of trims after the swept ``--set`` keys (README, "Output contract")."""
PULL_UP_COLUMNS = ("load_factor", "q_deg_s", "elevator_per_g_deg")
"""What a row of pull-up trims adds at its end (JSON, JSON Lines and CSV), as ``trim --load-factor --json`` does."""

_RESIDUAL_KEYS = ("along_lb", "normal_lb", "moment_lb_ft")
_POINT_KEYS = ("V_ft_s", "V_kt", "alpha_deg", "gamma_deg", "theta_deg", "elevator_deg", "throttle", "thrust_lb", "CL",
               "CD", "L_over_D")


def row_layout(extra: Iterable[str] = (), pull_up: bool = False) -> ct.Layout:
    """The keys of a row record in order: the swept ``--set`` keys (`extra`), then those of ``trim --json``."""
    residual = tuple((k, f"residual_{k}") for k in _RESIDUAL_KEYS)
    return [*extra, "solved", "reason", "kind", *_POINT_KEYS, ("residual", residual), "x_cm", "static_margin", "h_ft",
            "density_slug_ft3", "n_solutions", "warnings", "other_solutions", *(PULL_UP_COLUMNS if pull_up else ())]


def csv_columns(extra: Iterable[str] = (), pull_up: bool = False) -> list[str]:
    """The CSV header of rows (internal names; the units of the display rename them when written)."""
    return [*extra, *ROW_COLUMNS, *(PULL_UP_COLUMNS if pull_up else ())]


def _as_written(values: np.ndarray, digits: int = DEGREE_DIGITS) -> np.ndarray:
    """Each value rounded to `digits` significant digits through its text (a given 6 deg is 6.0 again)."""
    a = np.asarray(values, dtype=float)
    if a.size > 1 and (a.view(np.int64) == a.view(np.int64)[0]).all():  # given once for every row
        return np.full(a.size, float(f"{a[0]:.{digits}g}"))
    return np.array(list(map(float, map(f"{{:.{digits}g}}".format, a.tolist()))))


def _degrees(values: np.ndarray, given: bool) -> np.ndarray:
    """Radians to degrees; an angle the user gave comes back as written (6.0, not 6.000000000000001)."""
    deg = np.asarray(values, dtype=float) * DEG_PER_RAD
    return _as_written(deg) if given else deg


def row_columns(rows: TrimRows, extra: dict[str, float] | None = None,
                pull_up: PullUpRows | None = None) -> dict[str, ct.Column]:
    """The rows of `rows` as columns (:mod:`aerotool.output.column_text`), by the names of
    :func:`row_layout` and :func:`csv_columns`: what every output of a range writes.

    `extra` holds the swept ``--set`` values of these rows; `pull_up` their pitch rates and
    elevator per g. A row without a trim has ``solved`` false, its ``reason``, the given
    quantities and NaN (null) for the solved ones.
    """
    from aerotool.output import column_text as ct

    n = len(rows)
    fixed = rows.spec.fixed
    cols = {k: ct.constant(v, n) for k, v in (extra or {}).items()}
    cols |= {"solved": ct.Column("bool", np.asarray(rows.solved, dtype=bool)), "reason": ct.Column("text", rows.reason),
             "kind": ct.Column("text", rows.kind)}
    numbers = {
        "V_ft_s": rows.V_ft_s, "V_kt": knots(rows.V_ft_s), "alpha_deg": rows.alpha_rad * DEG_PER_RAD,
        "gamma_deg": _degrees(rows.gamma_rad, "gamma" in fixed), "theta_deg": rows.theta_rad * DEG_PER_RAD,
        "elevator_deg": _degrees(rows.elevator_rad, "elevator" in fixed), "throttle": rows.throttle,
        "thrust_lb": rows.thrust_lb, "CL": rows.CL, "CD": rows.CD, "L_over_D": rows.L_over_D,
        **{f"residual_{k}": rows.residual[:, j] for j, k in enumerate(_RESIDUAL_KEYS)},
        "x_cm": rows.x_cm, "static_margin": rows.static_margin,
    }
    cols |= {k: ct.number(np.asarray(v, dtype=float)) for k, v in numbers.items()}
    cols |= {"h_ft": ct.constant(float(rows.h_ft), n), "density_slug_ft3": ct.constant(float(rows.rho_slug_ft3), n),
             "n_solutions": ct.number(np.asarray(rows.n_solutions, dtype=int)),
             "warnings": ct.Column("texts", rows.warnings),
             "other_solutions": ct.Column("json", [[point_record(p) for p in ps] if ps else [] for ps in
                                                   rows.other_solutions])}
    if pull_up is not None:
        cols |= {"load_factor": ct.constant(pull_up.load_factor, n),
                 "q_deg_s": ct.number(pull_up.q_rad_s * DEG_PER_RAD),
                 "elevator_per_g_deg": ct.number(pull_up.elevator_per_g_rad * DEG_PER_RAD)}
    return cols


def row_records(rows: TrimRows, extra: dict[str, float] | None = None,
                pull_up: PullUpRows | None = None) -> list[dict[str, Any]]:
    """One record per trim of `rows`: the swept ``--set`` values (`extra`), then the per-point keys of ``trim --json``
    (and the pull-up's, with `pull_up`).

    A row without a trim has ``solved`` false, its ``reason``, the given quantities and
    None for the solved ones.
    """
    from aerotool.output.column_text import records

    layout = row_layout(extra or {}, pull_up is not None)
    return records(row_columns(rows, extra, pull_up), layout, range(len(rows)))


def csv_record(record: dict[str, Any]) -> dict[str, Any]:
    """A row record with the residual spread into ``residual_along_lb`` ... (the CSV's columns)."""
    flat = {k: v for k, v in record.items() if k not in ("residual", "other_solutions")}
    for k, v in record["residual"].items():
        flat[f"residual_{k}"] = v
    return flat


def rows_head(aircraft: str, spec: TrimSpec, throttle_unit: str, swept: list[str],
              set_keys: list[str]) -> dict[str, Any]:
    """The keys of ``trim --json`` with ranges before ``rows``: what was fixed and what was swept
    (``swept`` names the rows' keys; the units of the display rename them with the rows: ``V_m_s``)."""
    return {
        "aircraft": aircraft,
        "fixed": sorted(spec.fixed),
        "throttle_unit": throttle_unit,
        "moment": "exact" if spec.exact_moment else "approx",
        "swept": swept,
        "set": set_keys,
    }


_TABLE_QUANTITIES = {  # row key -> header (unit on a second line)
    "V_ft_s": "V\n[{speed}]", "V_kt": "V\n[kt]", "alpha_deg": "alpha\n[deg]", "gamma_deg": "gamma\n[deg]",
    "elevator_deg": "elevator\n[deg]", "throttle": "throttle\n[{throttle}]", "L_over_D": "L/D\n[-]",
    "x_cm": "x_cm\n[cbar]", "h_ft": "h\n[{length}]", "elevator_per_g_deg": "elevator/g\n[deg/g]",
}


def shown_values(key: str, values: Any, throttle_unit: str | None) -> Any:
    """Values of a row key in the units of the display (:func:`aerotool.output.units.key_values`)."""
    return units.throttle(values, throttle_unit) if key == "throttle" else units.key_values(key, values)


def shown_label(key: str, label: str, throttle_unit: str | None) -> str:
    """An axis label ``name [unit]`` of a row key in the units of the display (``airspeed V [m/s]``)."""
    if key == "throttle" and throttle_unit != "hp":
        return label
    return units.key_label(key, label)


def rows_table(title: str, records: list[dict[str, Any]], swept: list[tuple[str, str]], solved: list[str],
               throttle_unit: str, total: int, caption: str = "") -> None:
    """The readable subset of a range of trims: the swept values, alpha, the solved quantities, L/D
    (and the elevator per g of pull-ups), in the units of the display.

    `swept` is (row key, header) per swept quantity; `solved` the row keys solved for;
    `records` the rows shown (of `total`). Rows without a trim say so; '!' marks a row with warnings.
    """
    from aerotool.output.tables import column_format, print_tables, table

    names = {"speed": units.unit("speed"), "length": units.unit("length"),
             "throttle": units.throttle_unit(throttle_unit)}
    pull_up = [k for k in ("elevator_per_g_deg",) if any(r.get(k) is not None for r in records)]
    keys = [k for k, _ in swept] + [k for k in ("alpha_deg", *solved, "L_over_D", *pull_up) if k not in dict(swept)]
    headers = [h for _, h in swept] + [_TABLE_QUANTITIES[k].format(**names) for k in keys[len(swept):]] + ["note"]
    columns = [[np.nan if r.get(k) is None else shown_values(k, float(r[k]), throttle_unit) for r in records]
               for k in keys]
    writers = [column_format(c) for c in columns]
    out = []
    for i, r in enumerate(records):
        cells = [w(c[i]) for c, w in zip(columns, writers)]
        if not r["solved"]:
            cells = cells[: len(swept)] + [""] * (len(keys) - len(swept)) + ["no trim"]
        else:
            cells.append("!" if r["warnings"] else "")
        out.append(cells)
    notes = [f"{len(records)} of {total} rows shown (--csv/--json/--jsonl for all)"] if len(records) < total else []
    if any(r["solved"] and r["warnings"] for r in records):
        notes.append("'!': the row has warnings (in --json)")
    if not all(r["solved"] for r in records):
        notes.append("'no trim': the reason is in --json")
    print_tables(table(title, headers, out, caption="; ".join(notes + ([caption] if caption else [])) or None,
                       compact=True))
