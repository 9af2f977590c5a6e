"""Rendering handling-qualities ratings: the ``handling --json`` record and the tables.

Key names carry their unit (``wn_rad_s``, ``period_s``, ``t_double_s``,
``n_alpha_g_per_rad``); CAP is in 1/(g s^2), zeta dimensionless (README, output contract).
"""

from __future__ import annotations

import math
from typing import Any

from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.handling import (
    CATEGORY_WORDS,
    Bound,
    Criterion,
    HandlingReport,
    HandlingRows,
    ModePair,
    level_text,
)
from aerotool.output import units
from aerotool.output.files import Plan, write_all
from aerotool.output.render import show
from aerotool.output.tables import fmt, print_tables, sig, table
from aerotool.output.trim_view import trim_record
from aerotool.output.units import key_factor
from aerotool.output.values import finite_or_none

LEVEL_WORDS = {
    1: "Level 1: flying qualities clearly adequate for the flight phase",
    2: "Level 2: adequate, with some increase in pilot workload or loss of mission effectiveness",
    3: "Level 3: controllable, but the workload is excessive or the mission effectiveness inadequate",
    4: "worse than Level 3",
}
"""The levels as MIL-F-8785C 1.5 defines them (in short)."""


def _bound_record(level: int, b: Bound) -> dict[str, Any]:
    return {"level": level, "quantity": b.quantity, "min": finite_or_none(b.low), "max": finite_or_none(b.high)}


def criterion_record(c: Criterion) -> dict[str, Any]:
    """One criterion: name, quantity, value, unit, limits per level (min/max, null = none), level, source."""
    record = {
        "name": c.name,
        "quantity": c.quantity,
        "value": finite_or_none(c.value),
        "unit": c.unit,
        "limits": [_bound_record(i, b) for i, b in enumerate(c.limits, start=1)],
        "level": c.level,
        "source": c.source,
        "meaning": c.meaning,
    }
    if c.name == "phugoid":
        record["t_double_s"] = finite_or_none(c.t_double_s)
    return record


def _mode_record(m: ModePair) -> dict[str, Any]:
    return {
        "kind": m.kind,
        "roots": [[z.real, z.imag] for z in m.roots],
        "wn_rad_s": finite_or_none(m.wn_rad_s),
        "zeta": finite_or_none(m.zeta),
        "period_s": finite_or_none(m.period_s),
        "t_half_s": finite_or_none(m.t_half_s),
        "t_double_s": finite_or_none(m.t_double_s),
    }


def handling_record(r: HandlingReport) -> dict[str, Any]:
    """``handling --json``: category, short_period, phugoid, level, criteria, trim (+ eigenvalues, notes)."""
    return {
        "aircraft": r.aircraft,
        "category": r.category,
        "category_meaning": CATEGORY_WORDS[r.category],
        "short_period": {**_mode_record(r.short_period), "n_alpha_g_per_rad": r.n_alpha_g_per_rad,
                         "CAP": finite_or_none(r.CAP), "CAP_unit": "1/(g s^2)", "level_damping": r.level_damping,
                         "level_CAP": r.level_CAP},
        "phugoid": {**_mode_record(r.phugoid), "level": r.level_phugoid},
        "level": r.level,
        "level_meaning": LEVEL_WORDS[r.level],
        "criteria": [criterion_record(c) for c in r.criteria],
        "eigenvalues": [[float(w.real), float(w.imag)] for w in r.eigenvalues],
        "notes": list(r.notes),
        "trim": trim_record(r.trim),
    }


def bound_text(b: Bound) -> str:
    """``0.35..1.3``, ``>= 0.15``, ``T2 >= 55 s``."""
    if b.low == 0 and math.isinf(b.high) and b.quantity == "CAP":
        return "any > 0"
    prefix = "T2 " if b.quantity == "t_double_s" else ""
    unit = " s" if b.quantity == "t_double_s" else ""
    if math.isinf(b.high):
        return f"{prefix}>= {b.low:g}{unit}"
    return f"{b.low:g}..{b.high:g}{unit}"


def _value_text(c: Criterion) -> str:
    """zeta or CAP to 3 digits; a diverging phugoid by its time to double (and zeta if it has one)."""
    if c.name == "phugoid" and math.isfinite(c.t_double_s):
        zeta = "" if not math.isfinite(c.value) else f"{sig(c.value, 3)}, "
        return f"{zeta}T2 {sig(c.t_double_s, 3)} s"
    if not math.isfinite(c.value):
        return "none"
    return sig(c.value, 3)


def _mode_row(m: ModePair) -> list[str]:
    if m.kind == "oscillatory":
        roots = f"{sig(m.roots[0].real)} ± {sig(abs(m.roots[0].imag))}j"
    else:
        roots = ", ".join(sig(z.real) for z in m.roots)
    time = (f"double {sig(m.t_double_s)}" if math.isfinite(m.t_double_s)
            else (f"half {sig(m.t_half_s)}" if math.isfinite(m.t_half_s) else "—"))
    return [m.name, roots, sig(m.wn_rad_s), sig(m.zeta, 3), sig(m.period_s), time]


def _trim_caption(r: HandlingReport) -> str:
    p, tu = r.trim.solution, r.trim.throttle_unit
    unit = units.throttle_unit(tu) if tu == "hp" else "(0..1)"
    return (f"trim: V = {fmt(units.value(p.V_ft_s, 'speed'), 5)} {units.unit('speed')}, alpha = "
            f"{fmt(p.alpha_rad * DEG_PER_RAD)} deg, gamma = {fmt(p.gamma_rad * DEG_PER_RAD)} deg, elevator = "
            f"{fmt(p.elevator_rad * DEG_PER_RAD)} deg, throttle = {fmt(units.throttle(p.throttle, tu), 5)} {unit}, "
            f"x_cm = {fmt(r.trim.x_cm)} cbar")


def handling_tables(r: HandlingReport) -> None:
    """The modes, the criteria with their level limits, what each means for a pilot, the overall level."""
    modes = table(
        f"{r.aircraft}: longitudinal modes about the {r.trim.kind} trim",
        ["mode", "roots [rad/s]", "wn [rad/s]", "zeta", "period [s]", "time [s]"],
        [_mode_row(r.short_period), _mode_row(r.phugoid)],
        caption=f"{_trim_caption(r)}\nn/alpha = qbar S CL_alpha / W = {sig(r.n_alpha_g_per_rad)} g/rad; "
                f"CAP = wn_sp^2 / (n/alpha) = {sig(r.CAP)} 1/(g s^2)\n"
                "time: to half or double amplitude; two real roots: wn = sqrt(l1 l2), zeta = -(l1 + l2)/(2 wn)",
        compact=True,
    )
    crit = table(
        f"MIL-F-8785C levels, Category {r.category}",
        ["criterion", "value", "Level 1", "Level 2", "Level 3", "level"],
        [[c.name, _value_text(c), *(bound_text(b) for b in c.limits), level_text(c.level)] for c in r.criteria],
        caption=f"overall: {LEVEL_WORDS[r.level]} (the worst of the three)\n"
                f"Category {r.category}: {CATEGORY_WORDS[r.category]}\n"
                "CAP in 1/(g s^2); T2: time to double amplitude; sources in docs/handling.md",
        compact=True,
    )
    meaning = table("what it means for the pilot", ["criterion", "note"],
                    [[c.name, c.meaning] for c in r.criteria],
                    caption="sources: " + "; ".join(c.source for c in r.criteria), compact=True)
    meaning.columns[0].justify = "left"  # the criteria read as text beside their notes
    print_tables(modes, crit, meaning)


def requirement_failure(r: HandlingReport, required: int) -> str | None:
    """The one-line reason the overall level is worse than `required`, or None if it is not."""
    if r.level <= required:
        return None
    worst = [c for c in r.criteria if c.level > required]
    what = "; ".join(f"{c.name} {_value_text(c)} is Level {level_text(c.level)}" for c in worst)
    return (f"Category {r.category}: overall Level {level_text(r.level)}, worse than the required Level {required} "
            f"({what})")


def render_handling(r: HandlingReport, outputs: Plan, json: bool, files: dict[str, bytes] | None = None) -> None:
    """Render the PNG (if asked) in memory, write it with the other `files` (option -> bytes), then warnings,
    the JSON or the tables.

    The warnings are the trim's and the notes on real-root modes. With an output on stdout
    (``--png -``) the tables stay off it.
    """
    contents: dict[str, bytes | dict[str, bytes]] = dict(files or {})
    target = outputs.target("--png")
    if target is not None:
        from aerotool.output.figures import figure_format
        from aerotool.output.handling_figure import handling_figure_bytes

        contents["--png"] = handling_figure_bytes(r, figure_format(target.path))
    write_all(outputs, contents)
    tables = handling_tables if not outputs.uses_stdout else (lambda _r: None)
    show(r, json, handling_record, tables, warnings=(*r.trim.warnings, *r.notes))


# --- many ratings: rows ------------------------------------------------------------------------------------------

ROW_COLUMNS = ("solved", "level", "level_damping", "level_CAP", "level_phugoid", "short_period_kind",
               "short_period_wn_rad_s", "short_period_zeta", "n_alpha_g_per_rad", "CAP", "phugoid_kind",
               "phugoid_wn_rad_s", "phugoid_zeta", "phugoid_period_s", "phugoid_t_double_s", "kind", "V_ft_s",
               "alpha_deg", "gamma_deg", "elevator_deg", "throttle", "x_cm", "static_margin", "h_ft", "warnings",
               "notes", "reason")
"""The CSV columns of a row of handling ratings after the swept ``--set`` keys (README, "Output contract")."""

_TRIM_COLUMNS = ("kind", "V_ft_s", "alpha_deg", "gamma_deg", "elevator_deg", "throttle", "x_cm", "static_margin",
                 "h_ft")


def row_record(r: HandlingReport | None, values: dict[str, float], reason: str | None = None, aircraft: str = "",
               category: str = "B") -> dict[str, Any]:
    """One row of ``handling`` with ranges: the values that made it, ``solved``, ``reason``, then the keys of
    ``handling --json`` (null where there is no trim)."""
    record: dict[str, Any] = {**values, "solved": r is not None, "reason": None if r is not None else reason}
    if r is not None:
        record.update(handling_record(r))
        return record
    record.update(aircraft=aircraft, category=category, category_meaning=CATEGORY_WORDS[category],
                  short_period=None, phugoid=None, level=None, level_meaning=None, criteria=[], eigenvalues=None,
                  notes=[], trim=None)
    return record


def row_records(rows: HandlingRows, values: list[dict[str, float]]) -> list[dict[str, Any]]:
    """The records of :func:`row_record` for every row of `rows` (`values`: per row, the swept values)."""
    return [row_record(r, v, reason, rows.aircraft, rows.category)
            for r, v, reason in zip(rows.reports, values, rows.reasons)]


def csv_record(record: dict[str, Any]) -> dict[str, Any]:
    """A row record flattened to the CSV's columns (:data:`ROW_COLUMNS`); the trim's keys from the row's
    trim, or where it has none, from the values that made it."""
    flat = {k: v for k, v in record.items() if not isinstance(v, (dict, list)) or k in ("notes",)}
    sp, ph, trim = record.get("short_period"), record.get("phugoid"), record.get("trim")
    if sp is not None and ph is not None:
        flat.update(level_damping=sp["level_damping"], level_CAP=sp["level_CAP"], level_phugoid=ph["level"],
                    n_alpha_g_per_rad=sp["n_alpha_g_per_rad"], CAP=sp["CAP"])
        for name, mode in (("short_period", sp), ("phugoid", ph)):
            for k in ("kind", "wn_rad_s", "zeta", "period_s", "t_double_s"):
                flat[f"{name}_{k}"] = mode[k]
    if trim is not None:
        flat.update({k: trim[k] for k in _TRIM_COLUMNS})
        flat["warnings"] = trim["warnings"]
    return flat


def rows_head(aircraft: str, category: str, fixed: list[str], throttle_unit: str, moment: str, swept: list[str],
              set_keys: list[str]) -> dict[str, Any]:
    """The keys of ``handling --json`` with ranges before ``rows``: the category, what was fixed and swept."""
    return {"aircraft": aircraft, "category": category, "category_meaning": CATEGORY_WORDS[category],
            "fixed": fixed, "throttle_unit": throttle_unit, "moment": moment, "swept": swept, "set": set_keys}


def _phugoid_cell(record: dict[str, Any], zeta_format: Any) -> str:
    ph = record["phugoid"]
    if ph["t_double_s"] is not None:
        return f"T2 {sig(ph['t_double_s'], 3)} s"
    return zeta_format(_nan(ph["zeta"]))


def _nan(value: float | None) -> float:
    return math.nan if value is None else float(value)


def rows_table(title: str, records: list[dict[str, Any]], swept: list[tuple[str, str]], total: int,
               category: str) -> None:
    """The readable subset of a range of ratings: the swept values, zeta_sp, CAP, the phugoid, the levels.

    `swept` is (row key, header) per swept quantity; `records` the rows shown (of `total`).
    """
    from aerotool.output.tables import column_format

    factors = [key_factor(k) for k, _ in swept]
    writers = [column_format([float(r[k]) * f for r in records]) for (k, _), f in zip(swept, factors)]
    rated = [r for r in records if r["solved"]]
    zeta_f = column_format([r["short_period"]["zeta"] for r in rated], 3)
    cap_f = column_format([r["short_period"]["CAP"] for r in rated], 3)
    phugoid_f = column_format([r["phugoid"]["zeta"] for r in rated if r["phugoid"]["t_double_s"] is None], 3)
    out = []
    for r in records:
        cells = [w(float(r[k]) * f) for (k, _), f, w in zip(swept, factors, writers)]
        if not r["solved"]:
            out.append([*cells, "", "", "", "", "no trim"])
            continue
        sp = r["short_period"]
        levels = f"{sp['level_damping']} {sp['level_CAP']} {r['phugoid']['level']}"
        out.append([*cells, zeta_f(_nan(sp["zeta"])), cap_f(_nan(sp["CAP"])), _phugoid_cell(r, phugoid_f), levels,
                    str(r["level"])])
    notes = [f"{len(records)} of {total} rows shown (--csv/--json/--jsonl for all)"] if len(records) < total else []
    notes.append("levels: short-period damping, CAP, phugoid; overall: the worst (4: worse than Level 3)")
    notes.append("phugoid: zeta, or T2 its time to double amplitude")
    if not all(r["solved"] for r in records):
        notes.append("'no trim': the reason is in --json")
    headers = [h for _, h in swept] + ["zeta_sp", "CAP\n[1/(g s^2)]", "phugoid", "levels", "level"]
    print_tables(table(units.words(title), headers, out, caption="\n".join(notes), compact=True))


def envelope_failure(category: str, required: int, failing: list[str], count: int, total: int,
                     no_trim: int = 0, named: int = 8) -> str | None:
    """The one-line reason an envelope fails ``--require-level``, or None when no row fails.

    `failing` labels the first failing rows (``mass.x_cm=0.1: Level 2 (CAP)``, ``...: no trim``),
    `count` is how many fail of `total` (`no_trim` of them without a trim); at most `named`
    are written, then ``...``.
    """
    if count == 0:
        return None
    listed = "; ".join(failing[:named]) + ("; ..." if count > named else "")
    verb = "is" if count == 1 else "are"
    why = f"{verb} worse than the required Level {required}" + (" or without a trim" if no_trim else "")
    return f"Category {category}: {count} of {total} points {why} ({listed})"


def failing_label(record: dict[str, Any], label: str, required: int) -> str | None:
    """``mass.x_cm=0.1: Level 2 (CAP)`` for a row worse than `required`, ``...: no trim``; None if it passes."""
    if not record["solved"]:
        return f"{label}: no trim"
    if record["level"] <= required:
        return None
    worst = [c["name"] for c in record["criteria"] if c["level"] > required]
    level = "worse than Level 3" if record["level"] == 4 else f"Level {record['level']}"
    return f"{label}: {level} ({', '.join(worst)})"
