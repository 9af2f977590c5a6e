"""Rendering simulations: CSV columns, the JSON summary and the terminal tables.

The key names are the machine-readable contract (README, "Output contract"): units in the
names (``_deg``, ``_ft_s``, ``_ft``, ``_deg_s``, ``_lb``, ``_s``), coefficients bare.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.errors import InputError, NoSolutionError, SimulationError
from aerotool.core.inputs import Signal
from aerotool.core.trajectory import Event, PivotRun, Trajectory
from aerotool.output import units
from aerotool.output.records import x_label
from aerotool.output.tables import fmt, print_tables, table
from aerotool.output.trim_view import trim_record
from aerotool.output.values import finite_or_none

FLIGHT_COLUMNS = ("t_s", "V_ft_s", "alpha_deg", "theta_deg", "q_deg_s", "gamma_deg", "p_ft", "h_ft",
                  "elevator_deg", "throttle", "thrust_lb", "CL", "CD")
"""``simulate --csv`` header, in this order."""
WIND_COLUMNS = ("V_ground_ft_s", "headwind_ft_s", "updraft_ft_s", "u_gust_ft_s", "w_gust_ft_s", "nz_g")
"""Added after :data:`FLIGHT_COLUMNS` when the air moves (--wind, --wind-shear, --gust, --gust-u, --turbulence)."""

_LABELS: dict[str, tuple[str, str]] = {
    "V_ft_s": ("airspeed V", "speed"),
    "alpha_deg": ("alpha", "deg"),
    "theta_deg": ("pitch theta", "deg"),
    "q_deg_s": ("pitch rate q", "deg/s"),
    "gamma_deg": ("path angle gamma", "deg"),
    "p_ft": ("range p", "length"),
    "h_ft": ("height h", "length"),
    "elevator_deg": ("elevator", "deg"),
    "throttle": ("throttle", "throttle"),
    "thrust_lb": ("thrust T", "force"),
    "CL": ("CL (dynamic)", ""),
    "CD": ("CD", ""),
    "V_ground_ft_s": ("ground speed", "speed"),
    "headwind_ft_s": ("headwind (total)", "speed"),
    "updraft_ft_s": ("updraft (total)", "speed"),
    "u_gust_ft_s": ("gust u, headwind +", "speed"),
    "w_gust_ft_s": ("gust w, up +", "speed"),
    "nz_g": ("load factor nz", "g"),
}
"""Per CSV column: its name in a table and its quantity (:data:`aerotool.output.units.UNITS`) or literal unit."""


def column_label(key: str, throttle_unit: str) -> str:
    """A column's name with its unit as shown: ``airspeed V [m/s]`` in SI units, ``throttle [hp]``."""
    name, unit = _LABELS[key]
    return f"{name} [{_unit_text(unit, throttle_unit)}]" if unit else name


def _unit_text(unit: str, throttle_unit: str) -> str:
    if unit == "throttle":
        return units.throttle_unit(throttle_unit)
    return units.unit(unit) if unit in units.UNITS else unit  # type: ignore[arg-type]


def shown(key: str, values: Any, throttle_unit: str) -> Any:
    """A column's values (internal units, angles already in deg) in the units shown."""
    unit = _LABELS[key][1]
    if unit == "throttle":
        return units.throttle(values, throttle_unit)
    return units.value(values, unit) if unit in units.UNITS else values  # type: ignore[arg-type]


def flight_columns(tr: Trajectory) -> tuple[list[str], list[NDArray]]:
    """Header and columns of ``simulate --csv``: one row per sample (and the stopping event)."""
    deg = DEG_PER_RAD
    cols = [tr.t_s, tr.V_ft_s, tr.alpha_rad * deg, tr.theta_rad * deg, tr.q_rad_s * deg, tr.gamma_rad * deg,
            tr.p_ft, tr.h_ft, tr.elevator_rad * deg, tr.throttle, tr.thrust_lb, tr.CL, tr.CD]
    if tr.wind is None:
        return list(FLIGHT_COLUMNS), cols
    extra = [tr.V_ground_ft_s, tr.headwind_ft_s, tr.up_ft_s, tr.u_gust_ft_s, tr.w_gust_ft_s, tr.nz]
    return [*FLIGHT_COLUMNS, *WIND_COLUMNS], cols + [np.asarray(c, dtype=float) for c in extra]


def wind_record(tr: Trajectory) -> dict[str, Any] | None:
    """The air mass of the run (None in still air): steady wind, shear, gusts, turbulence model and seed."""
    field = tr.wind
    if field is None:
        return None
    w = field.wind
    gusts = [{"axis": g.axis, "shape": "1-cos", "amplitude_ft_s": g.amplitude_ft_s, "start_s": g.start_s,
              "duration_s": g.duration_s, "length_ft": g.length_ft} for g in field.gusts]
    out: dict[str, Any] = {"headwind_ft_s": w.headwind_ft_s, "updraft_ft_s": w.up_ft_s,
                           "shear_ft_s_per_ft": w.shear_1_s, "shear_reference_h_ft": field.h_ref_ft,
                           "gusts": gusts, "turbulence": None}
    series = field.turbulence
    if series is not None:
        par = series.parameters
        out["turbulence"] = {
            "model": "Dryden (MIL-F-8785C), u and w", "level": series.turbulence.intensity,
            "sigma_u_ft_s": par.sigma_u_ft_s, "sigma_w_ft_s": par.sigma_w_ft_s, "L_u_ft": par.L_u_ft,
            "L_w_ft": par.L_w_ft, "h_ft": par.h_ft, "regime": par.regime, "V_ft_s": series.V_ft_s,
            "step_s": series.step_s, "seed": series.seed,
        }
    return out


def load_factor_record(tr: Trajectory) -> dict[str, float] | None:
    """Mean, standard deviation, min and max of nz (g) over the run (None in still air)."""
    if tr.wind is None or tr.nz is None:
        return None
    nz = np.asarray(tr.nz, dtype=float)
    return {"mean_g": float(np.mean(nz)), "std_g": float(np.std(nz)), "min_g": float(np.min(nz)),
            "max_g": float(np.max(nz))}


def _row(tr: Trajectory, i: int) -> dict[str, float]:
    header, cols = flight_columns(tr)
    return {k: float(c[i]) for k, c in zip(header, cols, strict=True)}


def _state_record(state: tuple[float, ...]) -> dict[str, float]:
    V, alpha, theta, q, p, h = state
    return {"V_ft_s": V, "alpha_deg": alpha * DEG_PER_RAD, "theta_deg": theta * DEG_PER_RAD, "q_deg_s": q * DEG_PER_RAD,
            "gamma_deg": (theta - alpha) * DEG_PER_RAD, "p_ft": p, "h_ft": h}


def throttle_text(value: float, unit: str) -> str:
    """A throttle value with its unit: ``100 hp`` or ``0.3`` (``74.6 kW`` in SI units)."""
    return units.words(f"{value:.4g} hp") if unit == "hp" else f"{value:.4g}"


def signal_text(control: str, s: Signal, throttle_unit: str) -> str:
    """Plain words for one input, e.g. ``elevator doublet ±1 deg at 2 s, 1 s each half`` (throttle in kW in SI)."""
    amp = f"{s.amplitude * DEG_PER_RAD:+.4g} deg" if control == "elevator" else (
        f"{units.throttle(s.amplitude, throttle_unit):+.4g} {units.throttle_unit(throttle_unit)}"
        if throttle_unit == "hp" else f"{s.amplitude:+.4g}")
    if s.kind == "step":
        text = f"{control} step {amp} at {s.start_s:g} s"
    elif s.kind == "pulse":
        text = f"{control} pulse {amp} at {s.start_s:g} s for {s.width_s:g} s"
    else:
        text = f"{control} doublet {amp} then opposite, at {s.start_s:g} s, {s.width_s:g} s each half"
    return units.words(text)


def input_texts(tr: Trajectory) -> list[str]:
    """Every control input of the run in plain words."""
    out = [signal_text("elevator", s, tr.throttle_unit) for s in tr.inputs.elevator]
    out += [signal_text("throttle", s, tr.throttle_unit) for s in tr.inputs.throttle]
    sched = tr.inputs.schedule
    if sched is not None:
        gives = [n for n, c in (("elevator", sched.elevator_rad), ("throttle", sched.throttle)) if c is not None]
        out.append(f"schedule {sched.source} ({' and '.join(gives)}, {sched.t_s.size} rows, "
                   "linear interpolation, end values held)")
    return out


def condition_text(tr: Trajectory) -> str:
    """Where the run starts, in words: ``level flight trim at throttle 100 hp`` or the state (in the units shown)."""
    if tr.trim is not None:
        fixed = tr.trim.spec.fixed
        parts = []
        for name in ("V", "gamma", "elevator", "throttle"):
            if name in fixed:
                v = fixed[name]
                parts.append({"V": f"V {speed_text(v)}", "gamma": f"gamma {v * DEG_PER_RAD:.4g} deg",
                              "elevator": f"elevator {v * DEG_PER_RAD:.4g} deg",
                              "throttle": f"throttle {throttle_text(v, tr.throttle_unit)}"}[name])
        text = f"{tr.trim.kind} trim ({', '.join(parts)})"
        if np.any(tr.perturbation != 0):
            text += " + perturbation"
        return text
    y, deg = tr.initial_state, DEG_PER_RAD
    h = f"{units.value(float(y[5]), 'length'):.5g} {units.unit('length')}"
    return (f"V = {speed_text(float(y[0]))}, alpha = {y[1] * deg:.4g} deg, theta = {y[2] * deg:.4g} deg, h = {h} "
            f"(elevator {tr.elevator0_rad * deg:.4g} deg, throttle {throttle_text(tr.throttle0, tr.throttle_unit)})")


def speed_text(V_ft_s: float) -> str:
    """A speed with its unit, in the units shown: ``150 ft/s`` or ``45.72 m/s``."""
    return f"{units.value(V_ft_s, 'speed'):.4g} {units.unit('speed')}"


def _perturbation(tr: Trajectory) -> dict[str, float]:
    d = tr.perturbation
    if d is None:
        return {}
    keys = ("V_ft_s", "alpha_deg", "theta_deg", "q_deg_s", "p_ft", "h_ft")
    scale = (1.0, DEG_PER_RAD, DEG_PER_RAD, DEG_PER_RAD, 1.0, 1.0)
    return {k: float(v * s) for k, v, s in zip(keys, d, scale, strict=True) if v != 0}


def event_record(e: Event) -> dict[str, Any]:
    """One event with its state under unit-carrying keys."""
    out: dict[str, Any] = {"kind": e.kind, "t_s": e.t_s, "left_model": e.left_model, "message": e.message}
    if e.x_cm is not None:
        out["x_cm"] = e.x_cm
        out["state"] = {"alpha_deg": e.state[0] * DEG_PER_RAD, "rate_deg_s": e.state[1] * DEG_PER_RAD}
    else:
        out["state"] = _state_record(e.state)
    return out


def _inputs_record(tr: Trajectory) -> list[dict[str, Any]]:
    out: list[dict[str, Any]] = []
    for control, signals in (("elevator", tr.inputs.elevator), ("throttle", tr.inputs.throttle)):
        for s in signals:
            rec: dict[str, Any] = {"control": control, "kind": s.kind}
            if control == "elevator":
                rec["amplitude_deg"] = s.amplitude * DEG_PER_RAD
            else:  # in the throttle's unit, named by the record's throttle_unit (kW in SI units)
                rec["amplitude"] = units.throttle(s.amplitude, tr.throttle_unit)
            rec["start_s"] = s.start_s
            if s.kind != "step":
                rec["width_s"] = s.width_s
            out.append(rec)
    return out


def flight_record(tr: Trajectory) -> dict[str, Any]:
    """``simulate --json``: one summary object (the time series is in ``--csv``)."""
    header, cols = flight_columns(tr)
    stats = {k: c for k, c in zip(header, cols, strict=True) if k != "t_s"}
    sched = tr.inputs.schedule
    stop = tr.stopped
    record: dict[str, Any] = {
        "aircraft": tr.aircraft,
        "start": tr.start,
        "condition": condition_text(tr),
        "trim": None if tr.trim is None else trim_record(tr.trim),
        "perturbation": _perturbation(tr),
        "x_cm": tr.x_cm,
        "z_cm": tr.z_cm,
        "static_margin": tr.static_margin,
        "moment": "exact" if tr.exact_moment else "approx",
        "atmosphere": tr.atmosphere,
        "throttle_unit": tr.throttle_unit,
        "inputs": _inputs_record(tr),
        "schedule": None if sched is None else {"source": sched.source, "rows": int(sched.t_s.size)},
        "duration_s": tr.duration_s,
        "dt_s": tr.dt_s,
        "t_end_s": float(tr.t_s[-1]),
        "completed": stop is None,
        "stopped_by": None if stop is None else stop.kind,
        "left_model": bool(stop is not None and stop.left_model),
        "events": [event_record(e) for e in tr.events],
        "initial": _row(tr, 0),
        "final": _row(tr, -1),
        "min": {k: float(np.min(c)) for k, c in stats.items()},
        "max": {k: float(np.max(c)) for k, c in stats.items()},
        "samples": int(tr.t_s.size),
        "integrator": {"method": tr.method, "rtol": tr.rtol, "evaluations": tr.n_evaluations},
        "warnings": list(tr.warnings),
    }
    if tr.wind is not None:  # still air keeps exactly the keys above
        record["wind"] = wind_record(tr)
        record["load_factor"] = load_factor_record(tr)
    return record


def flight_tables(tr: Trajectory) -> None:
    """Initial and final state, min and max of every quantity, inputs and events (in the units shown)."""
    header, cols = flight_columns(tr)
    digits = {"V_ft_s": 5, "p_ft": 5, "h_ft": 5, "thrust_lb": 5}
    rows = []
    for k, c in zip(header, cols, strict=True):
        if k == "t_s":
            continue
        d = digits.get(k, 4)
        v = np.asarray(shown(k, c, tr.throttle_unit), dtype=float)
        rows.append([column_label(k, tr.throttle_unit), fmt(float(v[0]), d), fmt(float(v[-1]), d),
                     fmt(float(np.min(v)), d), fmt(float(np.max(v)), d)])
    stop = tr.stopped
    end = "completed" if stop is None else f"stopped: {stop.kind}"
    moment = "exact" if tr.exact_moment else "approximate"
    caption = (f"t = 0 .. {fmt(float(tr.t_s[-1]), 6)} s ({end}), {tr.t_s.size} samples every {tr.dt_s:g} s; "
               f"x_cm = {fmt(tr.x_cm)} cbar, static margin {fmt(tr.static_margin)} cbar; {moment} moment; "
               f"{'ISA (density follows h)' if tr.atmosphere == 'isa' else 'constant density'}; "
               f"{tr.method} rtol {tr.rtol:g}, {tr.n_evaluations} evaluations"
               + (f"; air: {air_text(tr)}" if tr.wind is not None else ""))
    out = [table(f"{tr.aircraft}: simulation from {condition_text(tr)}",
                 ["quantity", "initial", "final", "min", "max"], rows, caption=caption)]
    texts = input_texts(tr)
    if texts:
        out.append(_left(table("control inputs", ["input"], [[t] for t in texts]), 0))
    rows = [[e.kind, fmt(e.t_s, 6), units.words(e.message)] for e in tr.events] or [
        ["none", "—", f"no ground contact in 0 .. {tr.duration_s:g} s; the state stayed in the model"]]
    out.append(_left(table("events", ["event", "t [s]", "what happened"], rows), 0, 2))
    print_tables(*out)


def _left(t: Any, *columns: int) -> Any:
    """Left-justify text columns of a table."""
    for i in columns:
        t.columns[i].justify = "left"
    return t


# --------------------------------------------------------------------------- pivot

def pivot_columns(r: PivotRun) -> tuple[list[str], list[NDArray]]:
    """Header and columns of ``simulate --pivot --csv``: t_s, then alpha_deg@x=X per pivot."""
    header = ["t_s"] + [f"alpha_deg@x={x_label(float(x))}" for x in r.x_cm]
    return header, [r.t_s] + [r.alpha_rad[i] * DEG_PER_RAD for i in range(r.x_cm.size)]


def verdict_text(r: PivotRun, i: int) -> str:
    """The verdict of case `i` in words; an anti-damped oscillation (zeta < 0) says that it grows."""
    if r.verdict[i] == "oscillates" and r.zeta[i] < 0:
        return "oscillates, growing"
    return r.verdict[i]


def pivot_record(r: PivotRun) -> dict[str, Any]:
    """``simulate --pivot --json``: the conditions and one entry per pivot position."""
    cases = []
    for i, x in enumerate(r.x_cm):
        alive = np.isfinite(r.alpha_rad[i])
        last = int(np.nonzero(alive)[0][-1]) if alive.any() else 0
        cases.append({
            "x_cm": float(x),
            "verdict": r.verdict[i],
            "alpha_e_deg": finite_or_none(r.alpha_e_rad[i] * DEG_PER_RAD),
            "CM_alpha_O_per_rad": float(r.CM_alpha_O[i]),
            "static_margin": float(x - r.x_ac),
            "predicted": {"wn_rad_s": finite_or_none(r.wn_rad_s[i]), "zeta": finite_or_none(r.zeta[i]),
                          "period_s": finite_or_none(r.period_s[i]),
                          "growth_1_s": finite_or_none(r.growth_1_s[i])},
            "measured": {"period_s": finite_or_none(r.measured_period_s[i]),
                         "zeta": finite_or_none(r.measured_zeta[i])},
            "stopped_t_s": finite_or_none(r.stop_t_s[i]),
            "last_t_s": float(r.t_s[last]),
            "last_alpha_deg": finite_or_none(r.alpha_rad[i, last] * DEG_PER_RAD),
        })
    return {
        "aircraft": r.aircraft,
        "mode": "pivot",
        "V_ft_s": r.V_ft_s,
        "density_slug_ft3": r.rho_slug_ft3,
        "elevator_deg": r.elevator_rad * DEG_PER_RAD,
        "alpha0_deg": r.alpha0_rad * DEG_PER_RAD,
        "rate0_deg_s": r.rate0_rad_s * DEG_PER_RAD,
        "CM_alphadot_per_rad": r.CM_alphadot,
        "J_slug_ft2": r.J_slug_ft2,
        "x_ac": r.x_ac,
        "duration_s": r.duration_s,
        "dt_s": r.dt_s,
        "cases": cases,
        "events": [event_record(e) for e in r.events],
        "integrator": {"evaluations": r.n_evaluations},
    }


def pivot_tables(r: PivotRun) -> None:
    """Per pivot: alpha_e, stiffness, verdict; then period and damping, simulated and linear."""
    rows = []
    for i, x in enumerate(r.x_cm):
        stopped = r.stop_t_s[i]
        rows.append([
            fmt(float(x)),
            fmt(float(r.alpha_e_rad[i] * DEG_PER_RAD)) if math.isfinite(r.alpha_e_rad[i]) else "none",
            fmt(float(r.CM_alpha_O[i])),
            fmt(float(x - r.x_ac)),
            verdict_text(r, i),
            fmt(float(stopped), 4) if math.isfinite(stopped) else "—",
        ])
    title = (f"{r.aircraft} pivoted about O (3.36): V = {speed_text(r.V_ft_s)}, CM_alphadot = "
             f"{r.CM_alphadot:.4g} /rad, alpha0 = {r.alpha0_rad * DEG_PER_RAD:.4g} deg")
    caption = (f"x = pivot O, + forward of R; aerodynamic centre x_ac = {r.x_ac:.4f} cbar. O ahead of it "
               "oscillates about alpha_e (CM(alpha_e) = 0), behind it diverges, at it is neutral (no restoring "
               f"moment: alpha drifts). The verdict is the stiffness sign of (3.36); the run shows it: the "
               "simulated period and damping below, the time |alpha| reached 90 deg. "
               + units.words(f"J = {r.J_slug_ft2:.4g} slug*ft^2, density {r.rho_slug_ft3:.5g} slug/ft^3, ")
               + f"t = 0 .. {r.duration_s:g} s.")
    out = [_left(table(title, ["x\n[cbar]", "alpha_e\n[deg]", "CMa_O\n[1/rad]", "x - x_ac\n[cbar]", "verdict",
                                "|alpha| = 90\ndeg at [s]"], rows, caption=caption), 4)]
    osc = [i for i, v in enumerate(r.verdict) if v == "oscillates"]
    if osc:
        out.append(table(
            "the oscillations: simulated (from the extrema of alpha) and linear prediction",
            ["x\n[cbar]", "period [s]\nsimulated", "period [s]\nlinear", "zeta\nsimulated", "zeta\nlinear",
             "wn [rad/s]\nlinear"],
            [[fmt(float(r.x_cm[i])), fmt(float(r.measured_period_s[i]), 5), fmt(float(r.period_s[i]), 5),
              fmt(float(r.measured_zeta[i])), fmt(float(r.zeta[i])), fmt(float(r.wn_rad_s[i]))] for i in osc]))
    print_tables(*out)


# --------------------------------------------------------------------------- batched flights

SUMMARY_KEYS = ("V_ft_s", "alpha_deg", "theta_deg", "q_deg_s", "gamma_deg", "p_ft", "h_ft")
"""The states of a batch's summary rows (final, min and max of each)."""

Flown = tuple[dict[str, float], "Trajectory | Exception"]
"""One flight of a batch: the values that made it and its trajectory (or why it has none: its error)."""


def flight_failure(tr: Trajectory | Exception) -> str | None:
    """Why a flight of a batch has no result (its error, or the event where it left the model); None if it has one.

    Ground contact is an event, not a failure: that flight has its result.
    """
    if isinstance(tr, Exception):
        return str(tr)
    stop = tr.stopped
    return stop.message if stop is not None and stop.left_model else None


def batch_row(values: dict[str, float], tr: Trajectory | Exception) -> dict[str, Any]:
    """One flight's summary: the values that made it, how it ended, final/min/max of the states, events.

    A flight without a result has ``solved: false`` and the ``reason``; one that left the
    model keeps what it flew until then.
    """
    row: dict[str, Any] = dict(values)
    reason = flight_failure(tr)
    if isinstance(tr, Exception):
        return {**row, "solved": False, "reason": reason, "completed": False, "stopped_by": None,
                "left_model": False, "t_end_s": None, "events": [], "trim": None, "final": None, "min": None,
                "max": None, "evaluations": 0, "warnings": []}
    header, cols = flight_columns(tr)
    stats = {k: c for k, c in zip(header, cols, strict=True) if k in SUMMARY_KEYS}
    stop = tr.stopped
    row.update({
        "solved": reason is None, "reason": reason, "completed": stop is None,
        "stopped_by": None if stop is None else stop.kind, "left_model": bool(stop is not None and stop.left_model),
        "t_end_s": float(tr.t_s[-1]), "events": [event_record(e) for e in tr.events],
        "trim": None if tr.trim is None else trim_record(tr.trim),
        "final": {k: float(c[-1]) for k, c in stats.items()},
        "min": {k: float(np.min(c)) for k, c in stats.items()},
        "max": {k: float(np.max(c)) for k, c in stats.items()},
        "evaluations": tr.n_evaluations, "warnings": list(tr.warnings),
    })
    if tr.wind is not None:  # still air keeps exactly the keys above
        row["wind"] = wind_record(tr)
        row["load_factor"] = load_factor_record(tr)
    return row


def batch_record(aircraft: str, keys: tuple[str, ...], flights: list[Flown], duration_s: float, dt_s: float,
                 throttle_unit: str | None = None) -> dict[str, Any]:
    """``simulate --json`` with lists or ranges: ``{..., "rows": [one summary per flight]}``."""
    rows = [batch_row(v, tr) for v, tr in flights]
    swept = [key_value(k, 0.0)[0] for k in keys]  # the rows' key names, SI ones in SI units
    head: dict[str, Any] = {"aircraft": aircraft, "mode": "batch", "swept": swept, "flights": len(flights),
                            "n_solved": sum(1 for r in rows if r["solved"])}
    if throttle_unit is not None:
        head["throttle_unit"] = throttle_unit
    return {**head, "duration_s": duration_s, "dt_s": dt_s, "rows": rows}


def batch_columns(keys: tuple[str, ...], flights: list[Flown]) -> tuple[list[str], list[NDArray]]:
    """``--csv FILE`` of a batch: one row per flight, the swept values then final_/min_/max_ of each state."""
    rows = [batch_row(v, tr) for v, tr in flights]
    header = [*keys, "solved", "completed", "stopped_by", "t_end_s"]
    header += [f"{w}_{k}" for w in ("final", "min", "max") for k in SUMMARY_KEYS]
    header.append("reason")

    def cell(row: dict[str, Any], name: str) -> Any:
        if name in row:
            value = row[name]
            return "" if value is None else value  # booleans as True/False, as in every other CSV
        what, _, key = name.partition("_")
        return "" if row[what] is None else row[what][key]

    return header, [np.array([cell(r, h) for r in rows], dtype=object) for h in header]


def key_value(key: str, value: float) -> tuple[str, float]:
    """A swept row key and its value in the units shown (``V_ft_s``, 150 -> ``V_m_s``, 45.72 in SI units)."""
    if not units.is_si():
        return key, value
    return units.column(key)[0], float(units.key_values(key, value))


def flight_file_name(values: dict[str, float]) -> str:
    """A flight's CSV name in ``--csv DIR/``, from the values that made it: ``x_cm=-0.1,V_ft_s=150.csv``.

    In SI units the keys and values are SI: ``V_m_s=45.72``.
    """
    return ",".join("{}={:.6g}".format(*key_value(k, v)) for k, v in values.items()) + ".csv"


def flight_label(values: dict[str, float]) -> str:
    """The values that made a flight, for messages and legends: ``x_cm=-0.1 V_ft_s=150`` (SI keys in SI units)."""
    return " ".join("{}={:.6g}".format(*key_value(k, v)) for k, v in values.items())


_END = {NoSolutionError: "no trim", SimulationError: "failed", InputError: "bad start"}


def end_text(tr: Trajectory | Exception) -> str:
    """How a flight of a batch ended, in a few words: ``completed``, ``ground``, ``left model (alpha)``, ``no trim``."""
    if isinstance(tr, Exception):
        return next((text for kind, text in _END.items() if isinstance(tr, kind)), "failed")
    if tr.stopped is None:
        return "completed"
    return f"left model ({tr.stopped.kind})" if tr.stopped.left_model else tr.stopped.kind


def batch_tables(aircraft: str, keys: tuple[str, ...], flights: list[Flown], headers: tuple[str, ...] = ()) -> None:
    """One line per flight (up to 40, evenly spaced): the swept values, how it ended, final V, alpha and h,
    the alpha extremes; in the units shown."""
    rows = []
    picked = _table_subset(len(flights))
    for values, tr in (flights[i] for i in picked):
        cells = [fmt(key_value(k, values[k])[1]) for k in keys]
        if isinstance(tr, Exception):
            rows.append([*cells, end_text(tr), "—", "—", "—", "—", "—"])
            continue
        a = tr.alpha_rad * DEG_PER_RAD
        V, h = units.value(float(tr.V_ft_s[-1]), "speed"), units.value(float(tr.h_ft[-1]), "length")
        rows.append([*cells, end_text(tr), fmt(float(tr.t_s[-1]), 5), fmt(V, 5), fmt(float(a[-1])), fmt(h, 5),
                     f"{fmt(float(np.min(a)))} .. {fmt(float(np.max(a)))}"])
    names = list(headers) if len(headers) == len(keys) else [key_value(k, 0.0)[0] for k in keys]
    header = [*names, "end", "t_end [s]", f"V final\n[{units.unit('speed')}]", "alpha final\n[deg]",
              f"h final\n[{units.unit('length')}]", "alpha [deg]"]
    stopped = sum(1 for _, tr in flights if not isinstance(tr, Exception) and tr.stopped is not None)
    failed = sum(1 for _, tr in flights if flight_failure(tr) is not None)
    shown_rows = "" if len(picked) == len(flights) else f"; {len(picked)} of them shown, evenly spaced"
    print_tables(table(f"{aircraft}: {len(flights)} flights ({stopped} stopped early, {failed} without a result)",
                       header, rows,
                       caption="every combination of the lists and ranges, flown as one batch" + shown_rows
                               + "; --json and --csv have every state's final, min and max, the events, the reasons"))


def _table_subset(total: int, most: int = 40) -> list[int]:
    """All rows up to `most`, else evenly spaced ones, first and last among them (as the ranged commands show)."""
    if total <= most:
        return list(range(total))
    return sorted(set(np.linspace(0, total - 1, most).round().astype(int).tolist()))


def air_text(tr: Trajectory) -> str:
    """The moving air in words ('' in still air), in the units shown."""
    field = tr.wind
    if field is None:
        return ""
    w, parts = field.wind, []
    if w.headwind_ft_s or w.up_ft_s:
        parts.append(f"steady headwind {w.headwind_ft_s:.4g} ft/s, updraft {w.up_ft_s:.4g} ft/s")
    if w.shear_1_s:  # per second either way: X ft/s per 1000 ft is X m/s per 1000 m
        parts.append(f"shear {w.shear_1_s * 1000:.4g} {units.unit('speed')} per 1000 {units.unit('length')}")
    for g in field.gusts:
        axis = "vertical (up +)" if g.axis == "w" else "horizontal (headwind +)"
        parts.append(f"1-cos {axis} gust {_speed(g.amplitude_ft_s)} at {g.start_s:g} s for {g.duration_s:.3g} s")
    series = field.turbulence
    if series is not None:
        par = series.parameters
        level = series.turbulence.intensity or "given sigma"
        length = units.unit("length")
        parts.append(f"Dryden turbulence ({level}, MIL-F-8785C): sigma_u {_speed(par.sigma_u_ft_s)}, sigma_w "
                     f"{_speed(par.sigma_w_ft_s)}, L_u {units.value(par.L_u_ft, 'length'):.4g} {length}, L_w "
                     f"{units.value(par.L_w_ft, 'length'):.4g} {length}, seed {series.seed}")
    return units.words("; ".join(parts))


def _speed(V_ft_s: float) -> str:
    """A speed in the units shown, to three digits (formatted once, not rounded then converted)."""
    return f"{units.value(V_ft_s, 'speed'):.3g} {units.unit('speed')}"
