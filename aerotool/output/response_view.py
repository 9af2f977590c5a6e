"""Rendering ``response``: the JSON record, the CSV series and the terminal tables.

Key names carry their unit (``frequency_rad_s``, ``magnitude_db``, ``phase_deg``, ``t_s``);
the output's own unit is in ``units`` and in the CSV column name (``q_deg_s``, ``nz_g``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.response import (
    NonlinearComparison,
    ResponseResult,
    StepInfo,
    TimeResponse,
    TransferFunction,
    scaled,
)
from aerotool.output import units
from aerotool.output.files import Plan, csv_bytes, write_all
from aerotool.output.render import show
from aerotool.output.tables import column_format, fmt, print_tables, sig, table
from aerotool.output.trim_view import trim_record
from aerotool.output.values import finite_or_none

_KEY_UNIT = {"ft/s": "ft_s", "deg": "deg", "deg/s": "deg_s", "ft": "ft", "g": "g", "m/s": "m_s", "m": "m"}
BODE_TABLE_ROWS = 9
"""Frequencies shown in the Bode table (the CSV/JSON have all)."""
_QUANTITY: dict[str, units.Quantity] = {"ft/s": "speed", "ft": "length", "hp": "power"}
"""The dimensional units of an output or input (V, h, a gust; a power-model throttle) and their display quantity."""


def _unit_shown(unit: str) -> tuple[str, float]:
    quantity = _QUANTITY.get(unit)
    if quantity is None or not units.is_si():
        return unit, 1.0
    return units.UNITS[quantity].si, units.UNITS[quantity].si_per_imperial


def display_result(r: ResponseResult) -> ResponseResult:
    """The result in the units results are shown in (``--units``).

    In SI units V and gusts are in m/s, h in m, a power-model throttle in kW: G(s) scales by
    (output factor) / (input factor) (numerator, gain, DC gain; the Bode magnitude by
    20 log10 of it), the time response's amplitude by the input factor and its values by the
    output factor (:func:`aerotool.core.response.scaled`); poles, zeros and times do not
    change. Imperial units (or a result already converted) come back as they are.
    """
    out_unit, out_factor = _unit_shown(r.tf.output_unit)
    in_unit, in_factor = _unit_shown(r.tf.input_unit)
    if out_factor == 1.0 and in_factor == 1.0:
        return r
    return scaled(r, out_factor, in_factor, out_unit, in_unit)


def series_key(tf: TransferFunction) -> str:
    """The output's column name: ``q_deg_s``, ``V_ft_s``, ``nz_g`` (``V_m_s`` for a result in SI units)."""
    return f"{tf.output_name}_{_KEY_UNIT[tf.output_unit]}"


def _pairs(roots: Sequence[complex] | np.ndarray) -> list[list[float]]:
    return [[float(z.real), float(z.imag)] for z in roots]


def step_info_record(info: StepInfo) -> dict[str, Any]:
    """steady_state, rise_time_s, peak, peak_time_s, overshoot_pct, settling_time_s (null: none), remarks."""
    return {
        "steady_state": finite_or_none(info.steady_state),
        "rise_time_s": finite_or_none(info.rise_time_s),
        "peak": finite_or_none(info.peak),
        "peak_time_s": finite_or_none(info.peak_time_s),
        "overshoot_pct": finite_or_none(info.overshoot_pct),
        "settling_time_s": finite_or_none(info.settling_time_s),
        "remarks": list(info.remarks),
    }


def _comparison_record(c: NonlinearComparison) -> dict[str, Any]:
    return {"input": c.input, "t_s": c.t_s, "y_linear": c.y_linear, "y_nonlinear": c.y_nonlinear,
            "max_difference": c.max_difference, "t_max_difference_s": c.t_max_difference_s,
            "relative_difference": finite_or_none(c.relative_difference), "stopped": c.stopped}


def response_record(r: ResponseResult) -> dict[str, Any]:
    """``response --json``: input, output, units, num, den, poles, zeros, dc_gain (+ Bode, + time series).

    In the units shown (:func:`display_result`)."""
    r = display_result(r)
    record = tf_record(r)
    if r.bode is not None:
        record |= {"frequency_rad_s": r.bode.frequency_rad_s, "magnitude_db": r.bode.magnitude_db,
                   "phase_deg": r.bode.phase_deg}
    if r.time is not None:
        record |= {"kind": r.time.kind, "amplitude": r.time.amplitude, "t_s": r.time.t_s, "y": r.time.y,
                   "step_info": step_info_record(r.time.info)}
    if r.comparison is not None:
        record["nonlinear"] = _comparison_record(r.comparison)
    record |= {"warnings": list(r.warnings), "trim": trim_record(r.trim)}
    return record


def tf_record(r: ResponseResult) -> dict[str, Any]:
    """The transfer function's keys of ``response --json`` (`r` in the units shown)."""
    tf = r.tf
    return {
        "aircraft": r.aircraft,
        "input": tf.input_name,
        "output": tf.output_name,
        "units": {"input": tf.input_unit, "output": tf.output_unit, "gain": tf.gain_unit, "s": "rad/s",
                  "y": f"{tf.output_unit}, change from trim"},
        "num": tf.num,
        "den": tf.den,
        "poles": _pairs(tf.poles),
        "zeros": _pairs(tf.zeros),
        "gain": tf.gain,
        "dc_gain": finite_or_none(tf.dc_gain),
        "states": list(tf.states),
        "modes": [{"name": m.name, "wn_rad_s": m.wn_rad_s, "zeta": finite_or_none(m.zeta)} for m in r.model.modes],
    }


def response_csv(r: ResponseResult) -> bytes:
    """The series: frequency_rad_s, magnitude_db, phase_deg and/or t_s, <output>, <output>_nonlinear.

    With both a Bode plot and a time response, the shorter columns end in empty fields. In the
    units shown (:func:`display_result`: ``V_m_s`` in SI units).
    """
    r = display_result(r)
    header: list[str] = []
    columns: list[np.ndarray] = []
    if r.bode is not None:
        header += ["frequency_rad_s", "magnitude_db", "phase_deg"]
        columns += [r.bode.frequency_rad_s, r.bode.magnitude_db, r.bode.phase_deg]
    if r.time is not None:
        key = series_key(r.tf)
        header += ["t_s", key]
        columns += [r.time.t_s, r.time.y]
        c = r.comparison
        if c is not None:
            if r.time.kind == "impulse":
                header.append(f"{key}_linear_pulse")
                columns.append(c.y_linear)
            header.append(f"{key}_nonlinear")
            columns.append(c.y_nonlinear)
    if not columns:
        header, columns = ["frequency_rad_s", "magnitude_db", "phase_deg"], [np.zeros(0)] * 3
    n = max(col.size for col in columns)
    padded = [np.concatenate([np.asarray(col, dtype=float), np.full(n - col.size, np.nan)]) for col in columns]
    return csv_bytes(header, padded)


def _roots_text(roots: Sequence[complex]) -> str:
    out, skip = [], False
    for i, z in enumerate(roots):
        if skip:
            skip = False
            continue
        if z.imag > 0 and i + 1 < len(roots) and abs(roots[i + 1] - z.conjugate()) <= 1e-9 * abs(z):
            out.append(f"{sig(z.real)} ± {sig(z.imag)}j")
            skip = True
        else:
            out.append(sig(z.real) if z.imag == 0 else f"{sig(z.real)}{z.imag:+.4g}j")
    return ", ".join(out) or "none"


def _poly_text(coefficients: Sequence[float] | np.ndarray) -> str:
    return "[" + ", ".join(sig(float(c)) for c in coefficients) + "]"


def _trim_caption(r: ResponseResult) -> str:
    p, tu = r.trim.solution, r.trim.throttle_unit
    unit = units.throttle_unit(tu) if tu == "hp" else "(0..1)"
    return (f"about the {r.trim.kind} trim: V = {fmt(units.value(p.V_ft_s, 'speed'), 5)} {units.unit('speed')}, "
            f"alpha = {fmt(p.alpha_rad * DEG_PER_RAD)} deg, elevator = {fmt(p.elevator_rad * DEG_PER_RAD)} deg, "
            f"throttle = {fmt(units.throttle(p.throttle, tu), 5)} {unit}")


def _tf_table(r: ResponseResult) -> Any:
    tf = r.tf
    dc = "∞ (a pole at 0: the output integrates)" if math.isinf(tf.dc_gain) else sig(tf.dc_gain)
    rows = [["numerator (s^n ... s^0)", _poly_text(tf.num)], ["denominator", _poly_text(tf.den)],
            ["gain k", sig(tf.gain)], ["poles [rad/s]", _roots_text(list(tf.poles))],
            ["zeros [rad/s]", _roots_text(list(tf.zeros))], [f"DC gain [{tf.gain_unit}]", dc]]
    return table(f"{r.aircraft}: {tf.output_name}/{tf.input_name} [{tf.gain_unit}]", ["quantity", "value"], rows,
                 caption=f"{_trim_caption(r)}\nG(s) = k prod(s - z)/prod(s - p); states "
                         f"{', '.join(tf.states)}; outputs are changes from trim")


def _bode_rows(r: ResponseResult) -> list[list[str]]:
    assert r.bode is not None
    w = r.bode.frequency_rad_s
    marks = sorted({float(m.wn_rad_s) for m in r.model.modes if m.wn_rad_s > 0})
    picks = set(np.linspace(0, w.size - 1, min(BODE_TABLE_ROWS, w.size)).round().astype(int).tolist())
    picks |= {int(np.argmin(np.abs(np.log(w / m)))) for m in marks if w.min() <= m <= w.max()}
    shown = sorted(picks, key=lambda i: w[i])
    columns = (w, r.bode.magnitude_db, r.bode.phase_deg)
    formats = [_log_format(w[shown])] + [column_format([float(c[i]) for i in shown]) for c in columns[1:]]
    return [[f(float(c[i])) for f, c in zip(formats, columns)] for i in shown]


def _log_format(values: np.ndarray) -> Any:
    """Frequencies on a log grid: enough decimals for the smallest (0.0100 ... 100.0), not one format for all."""
    def write(v: float) -> str:
        return sig(v, 4) if not 1e-3 <= abs(v) < 1e5 else f"{v:.{max(0, 3 - math.floor(math.log10(abs(v))))}f}"

    return write


def _with_unit(value: float, unit: str) -> str:
    """A value and its unit, or '—' alone where there is none."""
    return f"{sig(value)} {unit}" if math.isfinite(value) else "—"


def _info_rows(t: TimeResponse, unit: str) -> list[list[str]]:
    i = t.info
    peak = f"{_with_unit(i.peak, unit)} at {sig(i.peak_time_s)} s"
    return [["steady state", _with_unit(i.steady_state, unit)], ["rise time 10-90 %", _with_unit(i.rise_time_s, "s")],
            ["peak", peak], ["overshoot", _with_unit(i.overshoot_pct, "%")],
            ["settling time (2 %)", _with_unit(i.settling_time_s, "s")]]


def response_tables(r: ResponseResult) -> None:
    """The transfer function, a readable subset of the Bode points, the step information, the comparison.

    In the units shown (:func:`display_result`)."""
    r = display_result(r)
    tf = r.tf
    out = [_tf_table(r)]
    if r.bode is not None:
        out.append(table("frequency response", ["frequency [rad/s]", "magnitude [dB]", "phase [deg]"],
                         _bode_rows(r), caption=f"{len(_bode_rows(r))} of {r.bode.frequency_rad_s.size} frequencies "
                                                "(and the modes' natural frequencies); --csv or --json for all"))
    if r.time is not None:
        amp = f"{sig(r.time.amplitude)} {tf.input_unit}" + (" s" if r.time.kind == "impulse" else "")
        out.append(table(f"linear {r.time.kind} response of {tf.output_name} to {amp} of {tf.input_name}",
                         ["quantity", "value"], _info_rows(r.time, tf.output_unit),
                         caption="\n".join(r.time.info.remarks) or None))
    c = r.comparison
    if c is not None:
        rows = [["largest |nonlinear - linear|", f"{sig(c.max_difference)} {tf.output_unit} at "
                                                  f"{sig(c.t_max_difference_s)} s"],
                ["relative to the largest linear |y|", f"{sig(100 * c.relative_difference)} %"],
                ["flown", units.words(c.input)]]
        if c.stopped:
            rows.append(["nonlinear run stopped", c.stopped])
        out.append(table("linear against nonlinear (same input, same trim)", ["quantity", "value"], rows))
    print_tables(*out)


def render_response(r: ResponseResult, outputs: Plan, json: bool) -> None:
    """Render the CSV and PNG in memory, write them, then warnings and the JSON or the tables."""
    contents: dict[str, bytes] = {}
    if outputs.target("--csv") is not None:
        contents["--csv"] = response_csv(r)
    target = outputs.target("--png")
    if target is not None:
        from aerotool.output.figures import figure_format
        from aerotool.output.response_figure import response_figure_bytes

        contents["--png"] = response_figure_bytes(r, figure_format(target.path))
    write_all(outputs, contents)
    tables = response_tables if not outputs.uses_stdout else (lambda _r: None)
    show(r, json, response_record, tables, warnings=(*r.trim.warnings, *r.warnings))
