"""Rendering linear models: tables, the JSON records, the CSV and MAT files as bytes.

The records here are the machine-readable contract of ``linearize`` and of
``sweep-cm --stability`` (README, "Output contract"): key names carry their unit
(``wn_rad_s``, ``period_s``). Files are rendered to bytes here and written by the
command (``aerotool.output.files.write_all``) once every output is ready.
"""

from __future__ import annotations

import io
import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from aerotool.core.handling import ModeRows
from aerotool.core.linear import LinearModel, rescaled
from aerotool.core.modes import Mode
from aerotool.core.stability_sweep import StabilitySweep
from aerotool.output import units
from aerotool.output.files import csv_bytes
from aerotool.output.tables import print_tables, sig, table
from aerotool.output.trim_view import trim_record
from aerotool.output.trim_words import point_words
from aerotool.output.units import key_factor
from aerotool.output.values import finite_or_none

CSV_NAMES = ("A.csv", "B.csv", "eigenvalues.csv")
"""The files ``linearize --csv DIR`` writes into DIR."""
_UNIT_KEY = {"ft/s": "ft_s", "rad": "rad", "deg": "deg", "rad/s": "rad_s", "deg/s": "deg_s", "ft": "ft",
             "hp": "hp", "fraction": "", "ft/s^2": "ft_s2", "m/s": "m_s", "m": "m", "kW": "kW", "m/s^2": "m_s2"}
_DOT_UNIT = {"ft/s": "ft/s^2", "rad": "rad/s", "deg": "deg/s", "rad/s": "rad/s^2", "deg/s": "deg/s^2",
             "ft": "ft/s", "m/s": "m/s^2", "m": "m/s"}


_SI_QUANTITY: dict[str, units.Quantity] = {"ft/s": "speed", "ft": "length", "ft/s^2": "acceleration", "hp": "power"}
"""The model's dimensional units (states, inputs) and their display quantity."""


def _unit_shown(unit: str) -> tuple[str, float]:
    """A unit of the model in the units shown, and the factor on its values (``ft/s``: ``m/s``, 0.3048 in SI)."""
    quantity = _SI_QUANTITY.get(unit)
    if quantity is None or not units.is_si():
        return unit, 1.0
    return units.UNITS[quantity].si, units.UNITS[quantity].si_per_imperial


def display_model(m: LinearModel) -> LinearModel:
    """The model in the units results are shown in (``--units``).

    In SI units the dimensional states and inputs are converted by the similarity
    A_si = T A T^-1, B_si = T B S^-1, T = diag(0.3048 for V in ft/s and h in ft, 1 for the
    angles and rates), S = diag(1 for the elevator, 0.7457 kW per hp for a power-model
    throttle, 0.3048 for the gusts in ft/s and their rates in ft/s^2): V in m/s, h in m,
    throttle in kW. The eigenvalues do not change. Imperial units (or a model already
    converted) come back as they are.
    """
    state = [_unit_shown(u) for u in m.state_units]
    inputs = [_unit_shown(u) for u in m.input_units]
    if all(f == 1.0 for _, f in (*state, *inputs)):
        return m
    return rescaled(m, [f for _, f in state], [f for _, f in inputs], [u for u, _ in state], [u for u, _ in inputs])


def key(name: str, unit: str) -> str:
    """Contract key of a quantity: ``V_ft_s``, ``alpha_deg``, ``q_rad_s``, ``throttle`` (0..1)."""
    suffix = _UNIT_KEY.get(unit, unit.replace("/", "_"))
    return f"{name}_{suffix}" if suffix else name


def state_keys(m: LinearModel) -> list[str]:
    """Column keys of the states (``V_ft_s``, ``alpha_rad``, ...)."""
    return [key(s, u) for s, u in zip(m.states, m.state_units)]


def input_keys(m: LinearModel) -> list[str]:
    """Column keys of the inputs (``elevator_rad``, ``throttle_hp`` or ``throttle``)."""
    return [key(s, u) for s, u in zip(m.inputs, m.input_units)]


def mode_record(mode: Mode) -> dict[str, Any]:
    """One mode: name, eigenvalue [re, im] (rad/s), wn_rad_s, zeta, period_s, times, stability."""
    return {
        "name": mode.name,
        "kind": mode.kind,
        "eigenvalue": [mode.eigenvalue.real, mode.eigenvalue.imag],
        "wn_rad_s": mode.wn_rad_s,
        "zeta": finite_or_none(mode.zeta),
        "period_s": finite_or_none(mode.period_s),
        "time_constant_s": finite_or_none(mode.time_constant_s),
        "t_half_s": finite_or_none(mode.t_half_s),
        "t_double_s": finite_or_none(mode.t_double_s),
        "stability": mode.stability,
    }


def linear_record(m: LinearModel) -> dict[str, Any]:
    """``linearize --json``: states, inputs, A, B, eigenvalues ([re, im]), modes, trim, units.

    A, B and the unit lists are in the units shown (:func:`display_model`)."""
    m = display_model(m)
    return {
        "aircraft": m.aircraft,
        "states": list(m.states),
        "state_units": list(m.state_units),
        "inputs": list(m.inputs),
        "input_units": list(m.input_units),
        "angles": m.angles,
        "A": m.A.tolist(),
        "B": m.B.tolist(),
        "eigenvalues": [[float(w.real), float(w.imag)] for w in m.eigenvalues],
        "modes": [mode_record(mode) for mode in m.modes],
        "max_real_rad_s": m.max_real_rad_s,
        "stability": m.stability,
        "method": m.method,
        "trim": trim_record(m.trim),
    }


def _eig_text(w: complex) -> str:
    if w.imag == 0:
        return sig(w.real)
    return f"{sig(w.real)} ± {sig(abs(w.imag))}j"


def _left(t: Any) -> Any:
    t.columns[0].justify = "left"
    return t


def amplitude_time(mo: Mode) -> tuple[str, float] | None:
    """("half", t_half_s) or ("double", t_double_s) of a mode; None for a neutral one."""
    if math.isfinite(mo.t_half_s):
        return "half", mo.t_half_s
    if math.isfinite(mo.t_double_s):
        return "double", mo.t_double_s
    return None


def mode_rows(modes: Sequence[Mode]) -> list[list[str]]:
    """Rows of the modes table."""
    rows = []
    for mo in modes:
        amp = amplitude_time(mo)
        time = "neutral" if amp is None else f"{amp[0]} {sig(amp[1])}"
        rows.append([mo.name, _eig_text(mo.eigenvalue), sig(mo.wn_rad_s), sig(mo.zeta, 3), sig(mo.period_s), time])
    return rows


def linear_tables(m: LinearModel) -> None:
    """A and B with state and input names and units, then the modes.

    Compact tables (no vertical rules, units of the narrow columns on a second header
    line) so that five states fit 80 terminal columns; narrower, the tables split by columns.
    """
    m = display_model(m)
    cols = [f"{s} [{u}]" for s, u in zip(m.states, m.state_units)]
    rows_a = [[f"{s}' [{_DOT_UNIT[u]}]"] + [sig(float(v)) for v in m.A[i]]
              for i, (s, u) in enumerate(zip(m.states, m.state_units))]
    unit_in = ["hp" if u == "hp" else ("0..1" if u == "fraction" else u) for u in m.input_units]
    a = _left(table(f"{m.aircraft}: linear model x' = A x + B u about the {m.trim.kind} trim", ["A", *cols], rows_a,
                    caption=f"trim: {units.words(point_words(m.trim))}\n"
                            "A[i, j] = d(x_i')/d(x_j); states left out are held at trim", compact=True))
    b = _left(table("B: d(x_i')/d(u_k)", ["B", *(f"{n} [{u}]" for n, u in zip(m.inputs, unit_in))],
                    [[f"{s}' [{_DOT_UNIT[u]}]"] + [sig(float(v)) for v in m.B[i]]
                     for i, (s, u) in enumerate(zip(m.states, m.state_units))], compact=True))
    verdict = {"stable": "stable: every mode decays",
               "neutral": "neutrally stable: no mode grows, one neither decays nor grows",
               "unstable": "unstable: a mode grows"}[m.stability]
    modes = table("eigenvalues and modes", ["mode", "eigenvalue [rad/s]", "wn\n[rad/s]", "zeta", "period\n[s]",
                                            "time [s]"], mode_rows(m.modes),
                  caption=f"{verdict} (largest real part {sig(m.max_real_rad_s)} rad/s)\n"
                          "time: to half (half) or double (double) amplitude; period: damped period\n"
                          "A, B: complex step, exact to rounding; eigenvalues do not depend on units",
                  compact=True)
    modes.columns[0].max_width = 18  # "pitch subsidence (fast)" wraps after its name
    print_tables(a, b, modes)


def linear_csv_files(m: LinearModel) -> dict[str, bytes]:
    """``--csv DIR``: A.csv, B.csv and eigenvalues.csv, rendered (name -> bytes).

    A.csv and B.csv: a ``state`` column with the row's state key, then one column per state
    (input) key, so A.csv row ``alpha_rad`` column ``V_ft_s`` is d(alpha')/dV. eigenvalues.csv:
    one row per eigenvalue with its mode's numbers. In the units shown (:func:`display_model`):
    in SI the keys say so (``V_m_s``, ``throttle_kW``).
    """
    m = display_model(m)
    sk, ik = state_keys(m), input_keys(m)
    header = ["re_rad_s", "im_rad_s", "mode", "wn_rad_s", "zeta", "period_s", "time_constant_s", "t_half_s",
              "t_double_s"]
    rows = []
    for mo in m.modes:
        conj = [mo.eigenvalue, mo.eigenvalue.conjugate()] if mo.kind == "oscillatory" else [mo.eigenvalue]
        for w in conj:
            rows.append([w.real, w.imag, mo.name, mo.wn_rad_s, mo.zeta, mo.period_s, mo.time_constant_s,
                         mo.t_half_s, mo.t_double_s])
    return {
        "A.csv": csv_bytes(["state", *sk], [sk, *(m.A[:, j].tolist() for j in range(m.A.shape[1]))]),
        "B.csv": csv_bytes(["state", *ik], [sk, *(m.B[:, k].tolist() for k in range(m.B.shape[1]))]),
        "eigenvalues.csv": csv_bytes(header, list(zip(*rows))),
    }


def mat_bytes(m: LinearModel) -> bytes:
    """``--mat FILE``: A, B, C = I, D = 0, names and units, for MATLAB/Octave (scipy.io), as bytes.

    Variables: A, B, C, D (doubles), state_names, state_units, input_names, input_units
    (cell arrays of strings), eigenvalues (complex column), aircraft, angles (strings),
    and the trim: V_ft_s, alpha_rad, theta_rad, gamma_rad, elevator_rad, throttle, h_ft.
    In SI units (:func:`display_model`) A, B, the units and the trim are SI: V_m_s, h_m,
    throttle in kW for a power model.
    """
    from scipy.io import savemat

    m = display_model(m)
    n, k = m.B.shape
    p = m.trim.solution

    def cell(items: Sequence[str]) -> np.ndarray:
        out = np.empty((len(items),), dtype=object)
        out[:] = list(items)
        return out

    data = {
        "A": m.A, "B": m.B, "C": np.eye(n), "D": np.zeros((n, k)),
        "state_names": cell(m.states), "state_units": cell(m.state_units),
        "input_names": cell(m.inputs), "input_units": cell(m.input_units),
        "eigenvalues": m.eigenvalues.reshape(-1, 1), "aircraft": m.aircraft, "angles": m.angles,
        **units.record({"V_ft_s": p.V_ft_s, "alpha_rad": p.alpha_rad, "theta_rad": p.theta_rad,
                        "gamma_rad": p.gamma_rad, "elevator_rad": p.elevator_rad, "throttle": p.throttle,
                        "h_ft": m.trim.h_ft}, m.trim.throttle_unit),
    }
    buf = io.BytesIO()
    savemat(buf, data, oned_as="column")
    return buf.getvalue()


# ----------------------------------------------------------------------------------------
# stability sweep (for sweep-cm --stability)


def stability_record(s: StabilitySweep) -> dict[str, Any]:
    """A JSON-ready summary of a stability sweep: x_np, the boundaries and one row per x_cm."""
    return {
        "aircraft": s.aircraft,
        "x_np": s.x_np,
        "boundary_x_cm": finite_or_none(s.boundary_x_cm),
        "boundaries": [{"x_cm": b.x_cm, "bracket": list(b.bracket), "stable_side": b.stable_side,
                        "crossing": b.crossing, "frequency_rad_s": b.frequency_rad_s, "converged": b.converged}
                       for b in s.boundaries],
        "rows": [
            {"x_cm": float(x), "static_margin": float(sm), "max_real_rad_s": finite_or_none(float(r)),
             "stable": bool(st), "trimmed": bool(ok),
             "eigenvalues": [[float(w.real), float(w.imag)] for w in e] if ok else None}
            for x, sm, r, st, ok, e in zip(s.x_cm, s.static_margin, s.max_real_rad_s, s.stable, s.trimmed,
                                          s.eigenvalues)
        ],
    }


# ----------------------------------------------------------------------------------------
# many linear models: rows (linearize with lists or ranges)

MODE_SLOTS = 4
"""Modes per row in the CSV (the 4-state model has at most four)."""
_MODE_FIELDS = ("name", "re_rad_s", "im_rad_s", "wn_rad_s", "zeta")
ROW_COLUMNS = ("solved", "stability", "max_real_rad_s", "short_period_wn_rad_s", "short_period_zeta",
               "phugoid_wn_rad_s", "phugoid_zeta",
               *(f"mode{k}_{f}" for k in range(1, MODE_SLOTS + 1) for f in _MODE_FIELDS),
               "kind", "V_ft_s", "alpha_deg", "gamma_deg", "elevator_deg", "throttle", "x_cm", "static_margin", "h_ft",
               "warnings", "reason")
"""The CSV columns of a row of ``linearize`` with ranges, after the swept ``--set`` keys (README, "Output contract")."""
_TRIM_COLUMNS = ("kind", "V_ft_s", "alpha_deg", "gamma_deg", "elevator_deg", "throttle", "x_cm", "static_margin",
                 "h_ft")


def row_records(rows: ModeRows, values: list[dict[str, float]], aircraft: str) -> list[dict[str, Any]]:
    """One record per trim of `rows`: the values that made it, ``solved``, ``reason``, then the keys of
    ``linearize --json`` a row carries (states, eigenvalues, modes, max_real_rad_s, stability, trim); A and B
    are left to the single-point command. A row without a trim has null in them."""
    from aerotool.core.handling import row_trim
    from aerotool.core.linear import DEFAULT_STATES

    t = rows.trims
    out = []
    for i, v in enumerate(values):
        record: dict[str, Any] = {**v, "solved": bool(t.solved[i]), "reason": t.reason[i], "aircraft": aircraft,
                                  "states": list(DEFAULT_STATES)}
        if t.solved[i]:
            record.update(eigenvalues=[[float(w.real), float(w.imag)] for w in rows.eigenvalues[i]],
                          modes=[mode_record(m) for m in rows.modes[i]],
                          max_real_rad_s=float(rows.max_real_rad_s[i]), stability=rows.stability[i],
                          trim=trim_record(row_trim(t, i)))
        else:
            record.update(eigenvalues=None, modes=[], max_real_rad_s=None, stability=None, trim=None)
        out.append(record)
    return out


def csv_record(record: dict[str, Any]) -> dict[str, Any]:
    """A row record flattened to :data:`ROW_COLUMNS`: the short period's and phugoid's wn and zeta (empty if the
    row has none), each mode by position, the trim (or, without one, the values that made the row)."""
    flat = {k: v for k, v in record.items() if not isinstance(v, (dict, list))}
    for k, mode in enumerate(record["modes"], start=1):
        flat.update({f"mode{k}_name": mode["name"], f"mode{k}_re_rad_s": mode["eigenvalue"][0],
                     f"mode{k}_im_rad_s": mode["eigenvalue"][1], f"mode{k}_wn_rad_s": mode["wn_rad_s"],
                     f"mode{k}_zeta": mode["zeta"]})
        if mode["name"] in ("short period", "phugoid"):
            name = mode["name"].replace(" ", "_")
            flat[f"{name}_wn_rad_s"], flat[f"{name}_zeta"] = mode["wn_rad_s"], mode["zeta"]
    trim = record["trim"]
    if trim is not None:
        flat.update({k: trim[k] for k in _TRIM_COLUMNS})
        flat["warnings"] = trim["warnings"]
    return flat


def rows_head(aircraft: str, fixed: list[str], throttle_unit: str, moment: str, swept: list[str],
              set_keys: list[str]) -> dict[str, Any]:
    """The keys of ``linearize --json`` with ranges before ``rows``: the model, what was fixed and swept."""
    from aerotool.core.linear import DEFAULT_STATES

    return {"aircraft": aircraft, "states": list(DEFAULT_STATES), "fixed": fixed, "throttle_unit": throttle_unit,
            "moment": moment, "method": "complex step (exact to rounding)", "swept": swept, "set": set_keys}


_SHORT_NAMES = {"pitch subsidence": "pitch sub.", "pitch divergence": "pitch div.", "speed subsidence": "speed sub.",
                "speed divergence": "speed div."}


def _other_modes(modes: list[dict[str, Any]]) -> str:
    """The modes that are neither the short period nor the phugoid, short: ``pitch div. +0.43``."""
    parts = []
    for m in modes:
        if m["name"] in ("short period", "phugoid"):
            continue
        name = m["name"].replace(" (fast)", "").replace(" (slow)", "")
        for long, short in _SHORT_NAMES.items():
            name = name.replace(long, short)
        parts.append(f"{name} {m['eigenvalue'][0]:+.3g}")
    return ", ".join(parts)


def rows_table(title: str, records: list[dict[str, Any]], swept: list[tuple[str, str]], total: int) -> None:
    """The readable subset of a range of linear models: the swept values, the short period's and phugoid's wn and
    zeta, the largest real part, and the other (real) modes."""
    from aerotool.output.tables import column_format

    def named(r: dict[str, Any], name: str, field: str) -> float:
        found = [m[field] for m in r["modes"] if m["name"] == name]
        return math.nan if not found or found[0] is None else float(found[0])

    solved = [r for r in records if r["solved"]]
    quantities = [("short period", "wn_rad_s"), ("short period", "zeta"), ("phugoid", "wn_rad_s"), ("phugoid", "zeta")]
    shown = [(k, h, key_factor(k)) for k, h in swept]
    writers = [column_format([float(r[k]) * f for r in records]) for k, _, f in shown]
    formats = [column_format([named(r, n, f) for r in solved], 3) for n, f in quantities]
    re_format = column_format([r["max_real_rad_s"] for r in solved], 3)
    out = []
    for r in records:
        cells = [w(float(r[k]) * f) for (k, _, f), w in zip(shown, writers)]
        if not r["solved"]:
            out.append([*cells, "", "", "", "", "", "no trim"])
            continue
        cells += [w(named(r, n, f)) for (n, f), w in zip(quantities, formats)]
        out.append([*cells, re_format(r["max_real_rad_s"]), _other_modes(r["modes"])])
    notes = [f"{len(records)} of {total} rows shown (--csv/--json/--jsonl for all)"] if len(records) < total else []
    notes.append("SP: short period, PH: phugoid; '—': the row has no such pair (its real roots are in 'note')")
    if not all(r["solved"] for r in records):
        notes.append("'no trim': the reason is in --json")
    headers = [h for _, h, _ in shown] + ["SP wn\n[rad/s]", "SP\nzeta", "PH wn\n[rad/s]", "PH\nzeta",
                                          "max Re\n[1/s]", "note"]
    t = table(units.words(title), headers, out, caption="\n".join(notes), compact=True)
    _wrap_last(t, headers, out)
    print_tables(t)


NOTE_MIN_WIDTH = 16
"""The note column wraps to the terminal's width left by the numbers, but not narrower than this."""


def _wrap_last(t: Any, headers: list[str], rows: list[list[str]]) -> None:
    """Let the last (note) column wrap within the terminal's width instead of pushing it into a second table."""
    from aerotool.output.console import stdout_console

    console = stdout_console()
    numbers = table("", headers[:-1], [r[:-1] for r in rows], compact=True)
    used = int(console.measure(numbers, options=console.options.update_width(100_000)).maximum)
    t.columns[-1].max_width = max(console.width - used - 2, NOTE_MIN_WIDTH)  # its 1-column padding
