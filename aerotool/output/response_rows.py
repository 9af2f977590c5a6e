"""``response`` with lists or ranges: one row per trim condition, as JSON records, CSV rows and a table.

A row carries the values that made it, ``solved`` and ``reason``, then the keys of
``response --json`` (README, "Output contract"): ``input, output, units, num, den, poles,
zeros, gain, dc_gain, states, modes``, with a Bode plot ``frequency_rad_s, magnitude_db,
phase_deg``, with a step or impulse ``kind, amplitude, step_info`` (not the time series
``t_s, y``: the figure draws them), then ``warnings, trim``. A row without a result has
null in them. Numbers are in the units shown (:func:`aerotool.output.response_view.display_result`);
``units`` says which.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from aerotool.core.response import ResponseResult, ResponseRows
from aerotool.output import units
from aerotool.output.response_view import display_result, step_info_record, tf_record
from aerotool.output.tables import column_format, print_tables, sig, table
from aerotool.output.trim_view import trim_record
from aerotool.output.units import key_factor

POLE_SLOTS = 5
"""Poles (and zeros) per CSV row: the model has at most five states (V, alpha, theta, q, h)."""
_INFO = ("steady_state", "rise_time_s", "peak", "peak_time_s", "overshoot_pct", "settling_time_s")
_TRIM_COLUMNS = ("V_ft_s", "alpha_deg", "gamma_deg", "elevator_deg", "throttle", "x_cm", "static_margin", "h_ft")
ROW_COLUMNS = ("solved", "input", "output", "input_unit", "output_unit", "gain_unit", "gain", "dc_gain",
               *(f"{root}{k}_{part}_rad_s" for root in ("pole", "zero") for k in range(1, POLE_SLOTS + 1)
                 for part in ("re", "im")),
               "kind", "amplitude", *_INFO, "trim_kind", *_TRIM_COLUMNS, "warnings", "reason")
"""The CSV columns of a row of ``response`` with ranges, after the swept ``--set`` keys. Poles and zeros by
position (empty where there are fewer); ``kind`` is the step or impulse, ``trim_kind`` the trim's kind."""


def row_record(result: ResponseResult | None, values: dict[str, float], reason: str | None, aircraft: str,
               input_name: str, output_name: str) -> dict[str, Any]:
    """One row: the values that made it, ``solved``, ``reason``, then the keys of ``response --json`` but the
    time series (null where there is no result)."""
    record: dict[str, Any] = {**values, "solved": result is not None, "reason": None if result is not None else reason}
    if result is None:
        record.update(aircraft=aircraft, input=input_name, output=output_name, units=None, num=None, den=None,
                      poles=None, zeros=None, gain=None, dc_gain=None, states=None, modes=[], warnings=[], trim=None)
        return record
    r = display_result(result)
    record.update(tf_record(r))
    if r.bode is not None:
        record.update(frequency_rad_s=r.bode.frequency_rad_s, magnitude_db=r.bode.magnitude_db,
                      phase_deg=r.bode.phase_deg)
    if r.time is not None:
        record.update(kind=r.time.kind, amplitude=r.time.amplitude, step_info=step_info_record(r.time.info))
    record.update(warnings=[*r.trim.warnings, *r.warnings], trim=trim_record(r.trim))
    return record


def row_records(rows: ResponseRows, values: list[dict[str, float]], input_name: str,
                output_name: str) -> list[dict[str, Any]]:
    """The records of :func:`row_record` for every row of `rows` (`values`: per row, the swept values)."""
    return [row_record(r, v, reason, rows.trims.aircraft, input_name, output_name)
            for r, v, reason in zip(rows.results, values, rows.reasons)]


def _roots(flat: dict[str, Any], root: str, pairs: Sequence[Sequence[float]] | None) -> None:
    for k, (re, im) in enumerate((pairs or [])[:POLE_SLOTS], start=1):
        flat[f"{root}{k}_re_rad_s"], flat[f"{root}{k}_im_rad_s"] = re, im


def csv_record(record: dict[str, Any]) -> dict[str, Any]:
    """A row record flattened to :data:`ROW_COLUMNS`: the units, the poles and zeros by position, the step
    information, the trim (or, without one, the values that made the row)."""
    flat = {k: v for k, v in record.items() if not isinstance(v, (dict, list))}
    u = record.get("units")
    if u is not None:
        flat.update(input_unit=u["input"], output_unit=u["output"], gain_unit=u["gain"])
    _roots(flat, "pole", record.get("poles"))
    _roots(flat, "zero", record.get("zeros"))
    info = record.get("step_info")
    if info is not None:
        flat.update({k: info[k] for k in _INFO})
    trim = record["trim"]
    if trim is not None:
        flat.update({k: trim[k] for k in _TRIM_COLUMNS}, trim_kind=trim["kind"])
    flat["warnings"] = record["warnings"]
    return flat


def rows_head(aircraft: str, input_name: str, output_name: str, fixed: list[str], throttle_unit: str, moment: str,
              swept: list[str], set_keys: list[str]) -> dict[str, Any]:
    """The keys of ``response --json`` with ranges before ``rows``: the transfer function asked, what was fixed
    and swept."""
    return {"aircraft": aircraft, "input": input_name, "output": output_name, "fixed": fixed,
            "throttle_unit": throttle_unit, "moment": moment, "swept": swept, "set": set_keys}


def curve_label(record: dict[str, Any], swept: list[tuple[str, str]]) -> str:
    """The values that made a row, for a legend, in the units shown: ``V 45.72 m/s, mass.weight 8896 N``."""
    parts = []
    for key, header in swept:
        name, _, unit = header.partition("\n[")
        unit = unit.rstrip("]")
        parts.append(f"{name} {float(record[key]) * key_factor(key):.6g}{' ' + unit if unit else ''}")
    return ", ".join(parts)


def _nan(value: float | None) -> float:
    return math.nan if value is None else float(value)


def _significant_format(values: list[float]) -> Any:
    """One format for a column, with about four significant digits at its typical magnitude (also below 1:
    ``-0.008154``, where :func:`column_format` alone gives ``-0.0082``)."""
    finite = sorted(abs(v) for v in values if math.isfinite(v) and v != 0)
    typical = finite[len(finite) // 2] if finite else 1.0
    digits = 3 - math.floor(math.log10(typical)) if 1e-3 <= typical < 1 else 4  # below 1e-3: 4 in scientific
    return column_format(values, max(4, digits))


def _roots_words(pairs: list[list[float]] | None) -> str:
    """Zeros (or poles) in a few characters: ``-3.32±2.11j, -24.4``."""
    out = []
    for re, im in pairs or []:
        if im < 0:
            continue
        out.append(f"{sig(re, 3)}±{sig(im, 3)}j" if im > 0 else sig(re, 3))
    return ", ".join(out) or "none"


def rows_table(title: str, records: list[dict[str, Any]], swept: list[tuple[str, str]], total: int) -> None:
    """The readable subset of a range of responses: the swept values, the gain and DC gain, and the step
    information (rise, peak, overshoot, settling) or, without a time response, the zeros.

    `swept` is (row key, header) per swept quantity; `records` the rows shown (of `total`).
    """
    answered = [r for r in records if r["solved"]]
    gain_unit = answered[0]["units"]["gain"] if answered else ""
    timed = any("step_info" in r for r in answered)
    factors = [key_factor(k) for k, _ in swept]
    writers = [column_format([float(r[k]) * f for r in records]) for (k, _), f in zip(swept, factors)]
    numbers: list[tuple[str, Any]] = [("gain", lambda r: r["gain"]), ("dc_gain", lambda r: r["dc_gain"])]
    out_unit = answered[0]["units"]["output"] if answered else ""
    if timed:
        numbers += [(k, lambda r, k=k: r["step_info"][k]) for k in ("steady_state", "peak", "rise_time_s",
                                                                   "overshoot_pct", "settling_time_s")]
    formats = [_significant_format([_nan(get(r)) for r in answered]) for _, get in numbers]
    out = []
    for r in records:
        cells = [w(float(r[k]) * f) for (k, _), f, w in zip(swept, factors, writers)]
        if not r["solved"]:
            out.append([*cells, "no result", *([""] * (len(numbers) - (1 if timed else 0)))])
            continue
        cells += [f(_nan(get(r))) for (_, get), f in zip(numbers, formats)]
        out.append(cells if timed else [*cells, _roots_words(r["zeros"])])
    headers = [h for _, h in swept] + ["gain k", f"DC gain\n[{gain_unit}]"]
    if timed:
        headers += [f"steady\n[{out_unit}]", f"peak\n[{out_unit}]", "rise\n[s]", "overshoot\n[%]", "settling\n[s]"]
    else:
        headers.append("zeros [rad/s]")
    notes = [f"{len(records)} of {total} rows shown (--csv/--json/--jsonl for all)"] if len(records) < total else []
    notes.append("G(s) = k prod(s - z)/prod(s - p); '—': none (no steady state, not reached or not settled)")
    if not all(r["solved"] for r in records):
        notes.append("a row without numbers has no trim or no response: the reason is in --json")
    print_tables(table(units.words(title), headers, out, caption="\n".join(notes), compact=True))
