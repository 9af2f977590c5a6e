"""``aerotool simulate``: fly the nonlinear longitudinal model (4.16, 4.15), or the pivot (3.36)."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Optional

import numpy as np
import typer

from aerotool.cli import common, options, parsing
from aerotool.cli.trim_options import TrimOptions, throttle_value, trim_spec
from aerotool.core.aircraft import Aircraft
from aerotool.core.errors import InputError
from aerotool.core.inputs import SIGNAL_KINDS, ControlInputs, Schedule, Signal
from aerotool.model import units as u
from aerotool.output.files import check_writable

DEFAULT_HEIGHT_FT = 5000.0
"""Starting height when neither --height, --altitude nor --initial h=... gives one."""
DEFAULT_DURATION_S = {"flight": 100.0, "pivot": 20.0}
DEFAULT_DT_S = {"flight": 0.1, "pivot": 0.02}

_SIGNAL_SYNTAX = "step:AMP@T, pulse:AMP@T,WIDTH or doublet:AMP@T,WIDTH (e.g. step:1deg@2s, pulse:-2deg@1s,0.5s)"

InitialOpt = Annotated[
    Optional[str],
    typer.Option("--initial", metavar="KEY=VALUE,...",
                 help="Start from this state instead of a trim: V (ft/s), alpha, theta or gamma (deg), q (deg/s), "
                      "p, h (ft); units allowed, e.g. V=150,alpha=2,theta=0,q=0,h=5000. Missing keys are 0 "
                      "(theta = alpha + gamma). --throttle and --elevator then set the controls (default 0)."),
]
PerturbOpt = Annotated[
    Optional[str],
    typer.Option("--perturb", metavar="KEY=VALUE,...",
                 help="Add to the starting state, same keys and units as --initial: alpha=2 (theta kept, so gamma "
                      "changes), gamma=1 (theta changes), q=5, V=-10, h=100."),
]
HeightOpt = Annotated[
    Optional[str],
    typer.Option("--height", metavar="H",
                 help=f"Starting height, ft unless a unit is given (default {DEFAULT_HEIGHT_FT:g} ft, or --altitude). "
                      "With constant density it only decides when the ground is reached."),
]
ElevatorInputOpt = Annotated[
    Optional[list[str]],
    typer.Option("--elevator-input", metavar="SPEC",
                 help=f"Elevator increment over time, added to the trim value: {_SIGNAL_SYNTAX}. AMP in deg unless "
                      "a unit is given (+ = trailing edge down = nose down), T and WIDTH in s. Repeatable; inputs "
                      "add up."),
]
ThrottleInputOpt = Annotated[
    Optional[list[str]],
    typer.Option("--throttle-input", metavar="SPEC",
                 help="Throttle increment over time, same syntax; AMP in hp (power model, units allowed: 10kW) "
                      "or 0..1 (thrust model), e.g. step:20@5s or step:0.05@5s. Repeatable."),
]
ScheduleOpt = Annotated[
    Optional[Path],
    typer.Option("--schedule", metavar="FILE",
                 help="CSV control schedule: a header with t (s) and elevator_deg and/or throttle, then rows; "
                      "linear interpolation, end values held, a repeated t is a jump, # starts a comment. Its "
                      "values replace the trim's; --elevator-input/--throttle-input add on top."),
]
DurationOpt = Annotated[
    Optional[str],
    typer.Option("--duration", metavar="T", help="Length of the run, s unless a unit is given (default 100 s; "
                                                "--pivot 20 s)."),
]
DtOpt = Annotated[
    Optional[str],
    typer.Option("--dt", metavar="T", help="Output sampling interval, s (default 0.1 s; --pivot 0.02 s). The "
                                          "integrator's own steps are adaptive."),
]
PivotOpt = Annotated[
    bool,
    typer.Option("--pivot", help="The pivoted weathercock (3.36) instead of free flight: needs --speed; --x-cm "
                                 "takes a list of pivot positions integrated together."),
]
Alpha0Opt = Annotated[
    Optional[str], typer.Option("--alpha0", metavar="ANGLE", help="--pivot: initial alpha, deg (default 5 deg).")
]
Rate0Opt = Annotated[
    Optional[str], typer.Option("--rate0", metavar="RATE", help="--pivot: initial alpha rate, deg/s (default 0).")
]
PngOpt = Annotated[
    Optional[Path],
    typer.Option("--png", metavar="DIR|FILE",
                 help="Free flight: a directory (created if missing) for time_histories.png and trajectory.png. "
                      "--pivot: a .png file, or a directory for pivot.png."),
]

_STATE_KEYS: dict[str, tuple[str, u.Dimension, str]] = {
    "v": ("V", u.SPEED, "ft/s"),
    "alpha": ("alpha", u.ANGLE, "deg"),
    "theta": ("theta", u.ANGLE, "deg"),
    "gamma": ("gamma", u.ANGLE, "deg"),
    "q": ("q", u.ANGULAR_RATE, "deg/s"),
    "p": ("p", u.LENGTH, "ft"),
    "h": ("h", u.LENGTH, "ft"),
}


def _state_values(option: str, text: str) -> dict[str, float]:
    """``V=150,alpha=2`` into internal units keyed V, alpha, theta, gamma, q, p, h."""
    out: dict[str, float] = {}
    for key, value in parsing.assignments(option, text).items():
        spec = _STATE_KEYS.get(key.lower())
        if spec is None:
            raise InputError(f"{option}: unknown key {key!r}; expected V, alpha, theta, gamma, q, p, h")
        name, dim, unit = spec
        if name in out:
            raise InputError(f"{option}: {name} given twice")
        out[name] = parsing.quantity(f"{option} {key}", value, dim, unit)
    if "theta" in out and "gamma" in out:
        raise InputError(f"{option}: give theta or gamma, not both (theta = alpha + gamma)")
    return out


def _perturbation(text: str | None) -> tuple[float, float, float, float, float, float]:
    if text is None:
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    d = _state_values("--perturb", text)
    theta = d.get("theta", 0.0) + d.get("gamma", 0.0)
    return (d.get("V", 0.0), d.get("alpha", 0.0), theta, d.get("q", 0.0), d.get("p", 0.0), d.get("h", 0.0))


def _throttle_amplitude(ac: Aircraft, option: str, text: str) -> float:
    if ac.propulsion.model == "power":
        return parsing.quantity(option, text, u.POWER, "hp") / 550.0
    return parsing.number(option, text)


def parse_signal(option: str, text: str, control: str, ac: Aircraft) -> Signal:
    """One input SPEC: ``KIND:AMP@T`` (step) or ``KIND:AMP@T,WIDTH`` (pulse, doublet)."""
    kind, sep, rest = text.strip().partition(":")
    kind = kind.strip().lower()
    amp_text, at, when = rest.partition("@")
    if not sep or kind not in SIGNAL_KINDS or not at or not amp_text.strip():
        raise InputError(f"{option}: expected {_SIGNAL_SYNTAX}, got {text!r}")
    times = [w.strip() for w in when.split(",")]
    if len(times) != (1 if kind == "step" else 2) or not all(times):
        form = "step:AMP@T" if kind == "step" else f"{kind}:AMP@T,WIDTH"
        raise InputError(f"{option}: a {kind} is {form}, got {text!r}")
    if control == "elevator":
        amplitude = parsing.angle_rad(option, amp_text)
    else:
        amplitude = _throttle_amplitude(ac, option, amp_text)
    start = parsing.quantity(option, times[0], u.TIME, "s")
    width = parsing.quantity(option, times[1], u.TIME, "s") if kind != "step" else 0.0
    try:
        return Signal(kind, amplitude, start, width)
    except InputError as exc:
        raise InputError(f"{option}: {exc} (in {text!r})") from None


_SCHEDULE_COLUMNS = {"t": "t", "t_s": "t", "elevator_deg": "elevator_deg", "throttle": "throttle"}


def read_schedule(path: Path, ac: Aircraft) -> Schedule:
    """Read a CSV schedule (``t, elevator_deg, throttle``); every problem names file:line."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"--schedule {path}: no such file") from None
    except IsADirectoryError:
        raise InputError(f"--schedule {path}: is a directory; expected a CSV file") from None
    except UnicodeDecodeError:
        raise InputError(f"--schedule {path}: not a text (UTF-8) file") from None
    except OSError as exc:
        raise InputError(f"--schedule {path}: cannot be read ({exc.strerror})") from None
    header: list[str] | None = None
    rows: list[list[float]] = []
    last_t = -math.inf
    for lineno, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        fields = [f.strip() for f in line.split(",")]
        if header is None:
            names = [_SCHEDULE_COLUMNS.get(f.lower(), "") for f in fields]
            for f, n in zip(fields, names, strict=True):
                if not n:
                    raise InputError(f"{path}:{lineno}: unknown column {f!r}; expected t, elevator_deg, throttle")
            if len(set(names)) != len(names):
                raise InputError(f"{path}:{lineno}: a column appears twice")
            if "t" not in names or len(names) < 2:
                raise InputError(f"{path}:{lineno}: expected a header with t and elevator_deg and/or throttle, "
                                 f"got {line!r}")
            header = names
            continue
        if len(fields) != len(header):
            raise InputError(f"{path}:{lineno}: expected {len(header)} values ({', '.join(header)}), "
                             f"got {len(fields)}")
        values = []
        for name, f in zip(header, fields, strict=True):
            try:
                v = float(f)
            except ValueError:
                raise InputError(f"{path}:{lineno}: {name}: expected a number, got {f!r}") from None
            if not math.isfinite(v):
                raise InputError(f"{path}:{lineno}: {name}: expected a finite number, got {f!r}")
            values.append(v)
        t = values[header.index("t")]
        if t < 0:
            raise InputError(f"{path}:{lineno}: t: expected a time >= 0 s, got {t:g}")
        if t < last_t:
            raise InputError(f"{path}:{lineno}: t = {t:g} s is earlier than the row before ({last_t:g} s)")
        if len(rows) >= 2 and t == last_t == rows[-2][header.index("t")]:
            raise InputError(f"{path}:{lineno}: t = {t:g} s appears a third time (a jump needs two rows)")
        last_t = t
        rows.append(values)
    if header is None:
        raise InputError(f"{path}: empty schedule; expected a header 't, elevator_deg, throttle' and rows")
    if not rows:
        raise InputError(f"{path}: no data rows after the header")
    data = np.array(rows, dtype=float)
    col = {name: data[:, i] for i, name in enumerate(header)}
    return Schedule(
        t_s=col["t"],
        elevator_rad=np.radians(col["elevator_deg"]) if "elevator_deg" in col else None,
        throttle=col.get("throttle"),
        source=str(path),
    )


def _time(option: str, text: str | None, default: float) -> float:
    return default if text is None else parsing.quantity(option, text, u.TIME, "s")


def _check_png(png: Path | None, pivot: bool) -> Path | None:
    """Validate --png before any work; returns the pivot PNG file (or the flight directory)."""
    if png is None:
        return None
    if pivot:
        target = png if png.suffix.lower() == ".png" else png / "pivot.png"
    else:
        if png.suffix.lower() == ".png" and not png.is_dir():
            raise InputError(f"--png {png}: simulate writes two plots; give a directory (created if missing)")
        target = png / "time_histories.png"
    if png.exists() and not png.is_dir() and target != png:
        raise InputError(f"--png {png}: exists and is not a directory")
    folder = target.parent
    probe = folder
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise InputError(f"--png {png}: {probe} is not a directory")
    import os

    if not os.access(probe, os.W_OK):
        raise InputError(f"--png {png}: folder {probe} is not writable")
    return target if pivot else png


def simulate(
    aircraft: options.AircraftArg,
    throttle: options.ThrottleOpt = None,
    speed: options.SpeedOpt = None,
    glide: options.GlideOpt = False,
    elevator: options.ElevatorOpt = None,
    gamma: options.GammaOpt = None,
    initial: InitialOpt = None,
    perturb: PerturbOpt = None,
    height: HeightOpt = None,
    elevator_input: ElevatorInputOpt = None,
    throttle_input: ThrottleInputOpt = None,
    schedule: ScheduleOpt = None,
    duration: DurationOpt = None,
    dt: DtOpt = None,
    pivot: PivotOpt = False,
    alpha0: Alpha0Opt = None,
    rate0: Rate0Opt = None,
    x_cm: options.XcmListOpt = None,
    z_cm: options.ZcmOpt = None,
    moment: options.MomentOpt = options.Moment.approx,
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    csv: options.CsvOpt = None,
    png: PngOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """Fly the nonlinear model (4.16 with 4.15) in time, or the pivoted weathercock (3.36).

    Free flight starts from a trim (the trim options exactly as 'aerotool trim' takes
    them) or from --initial STATE, optionally --perturb'ed. Controls move with
    --elevator-input / --throttle-input SPEC (repeatable, they add up) and --schedule FILE:

        step:AMP@T          AMP from time T on

        pulse:AMP@T,WIDTH   AMP from T to T+WIDTH, then back

        doublet:AMP@T,WIDTH +AMP for WIDTH, then -AMP for WIDTH, then back

    The run stops at ground contact (h = 0) or when the state leaves the model (V below
    5 ft/s, |alpha| above 60 deg), and says when (exit 0); exit 1 if the integration
    fails. With --altitude the ISA density follows h along the flight.

    --pivot integrates J alpha'' - qbar S cbar^2/2V CM_alphadot alpha' - qbar S cbar CM(alpha) = 0
    at a fixed --speed for every --x-cm pivot position together, and classifies each:
    oscillates about alpha_e (O ahead of the aerodynamic centre), diverges (behind), neutral.

    Examples:

        aerotool simulate cessna182 --throttle 100 --duration 300 --png flight/ --csv flight.csv

        aerotool simulate cessna182 --throttle 100 --elevator-input doublet:1deg@2s,1s

        aerotool simulate cessna182 --glide --elevator 0 --perturb alpha=2 --height 8000

        aerotool simulate cessna182 --initial V=150,alpha=2,theta=0,h=5000 --throttle 0 --elevator 0

        aerotool simulate transport --x-cm -0.25 --throttle 0.3 --throttle-input step:0.05@10s --json

        aerotool simulate transport --pivot --speed 400 --x-cm 0.25,0,-0.2588,-0.5 --png pivot.png

        aerotool simulate transport --pivot --speed 400 --x-cm 0.25 --set aero.CM_alphadot=-22 --json
    """
    if csv is not None:
        check_writable(csv, "--csv")
    png_target = _check_png(png, pivot)
    mode = "pivot" if pivot else "flight"
    duration_s = _time("--duration", duration, DEFAULT_DURATION_S[mode])
    dt_s = _time("--dt", dt, DEFAULT_DT_S[mode])
    progress = None
    if sys.stderr.isatty():
        from aerotool.output.simulate_view import ProgressLine

        progress = ProgressLine()
    if pivot:
        _run_pivot(aircraft, speed, elevator, x_cm, alpha0, rate0, duration_s, dt_s, sets, altitude, density,
                   bad=[name for name, given in (
                       ("--throttle", throttle is not None), ("--glide", glide), ("--gamma", gamma is not None),
                       ("--initial", initial is not None), ("--perturb", perturb is not None),
                       ("--height", height is not None), ("--elevator-input", bool(elevator_input)),
                       ("--throttle-input", bool(throttle_input)), ("--schedule", schedule is not None),
                       ("--z-cm", z_cm is not None), ("--moment exact", moment == options.Moment.exact)) if given],
                   csv=csv, png=png_target, json=json, progress=progress)
        return
    for name, value in (("--alpha0", alpha0), ("--rate0", rate0)):
        if value is not None:
            raise InputError(f"{name} is for --pivot; free flight starts from a trim or --initial")
    if x_cm is not None and ("," in x_cm or ":" in x_cm):
        raise InputError(f"--x-cm: free flight takes one mass-centre position (a list is for --pivot), got {x_cm!r}")
    ac, h_alt = common.load(aircraft, sets, x_cm, z_cm, altitude, density)
    from aerotool.core.simulate import StateStart, TrimStart
    from aerotool.core.simulate import simulate as fly

    exact = moment == options.Moment.exact
    h_given = parsing.quantity("--height", height, u.LENGTH, "ft") if height is not None else None
    if h_given is not None and altitude is not None:
        raise InputError("--height and --altitude: --altitude already is the starting height (ISA); give one")
    h0 = h_given if h_given is not None else (h_alt if altitude is not None else DEFAULT_HEIGHT_FT)
    start: TrimStart | StateStart
    if initial is not None:
        for name, given in (("--speed", speed is not None), ("--gamma", gamma is not None), ("--glide", glide)):
            if given:
                raise InputError(f"--initial gives the state; {name} is a trim option (use --throttle and "
                                 "--elevator for the controls)")
        s = _state_values("--initial", initial)
        if "V" not in s:
            raise InputError("--initial: V (airspeed) is required, e.g. V=150,alpha=2")
        if "h" in s and (h_given is not None or altitude is not None):
            raise InputError("--initial h=... and --height/--altitude: give the starting height once")
        alpha = s.get("alpha", 0.0)
        theta = s["theta"] if "theta" in s else alpha + s.get("gamma", 0.0)
        state = (s["V"], alpha, theta, s.get("q", 0.0), s.get("p", 0.0), s.get("h", h0))
        start = StateStart(
            state,
            elevator_rad=0.0 if elevator is None else parsing.angle_rad("--elevator", elevator),
            throttle=0.0 if throttle is None else throttle_value(ac, throttle),
            perturbation=_perturbation(perturb),
        )
    else:
        if throttle is None and speed is None and not glide and elevator is None and gamma is None:
            raise InputError("simulate starts from a trim (--throttle, --speed, --glide, --elevator, --gamma as "
                             "'aerotool trim' takes them) or from --initial STATE; got neither")
        spec = trim_spec(ac, TrimOptions(throttle, speed, glide, elevator, gamma, moment))
        start = TrimStart(spec, h0, _perturbation(perturb))
    inputs = ControlInputs(
        elevator=tuple(parse_signal("--elevator-input", t, "elevator", ac) for t in elevator_input or ()),
        throttle=tuple(parse_signal("--throttle-input", t, "throttle", ac) for t in throttle_input or ()),
        schedule=None if schedule is None else read_schedule(schedule, ac),
    )
    tr = fly(ac, start, inputs, duration_s, dt_s, exact, progress)
    from aerotool.output.console import info, warn

    for w in (*(tr.trim.warnings if tr.trim is not None else ()), *tr.warnings):
        warn(w)
    undisturbed = not (perturb or elevator_input or throttle_input or schedule)
    if tr.trim is not None and tr.trim.static_margin < 0 and undisturbed:
        warn("the run starts exactly at a statically unstable trim and nothing disturbs it, so it stays there; "
             "add --perturb alpha=0.1 (or an input) to see it diverge")
    stop = tr.stopped
    if stop is not None:
        (warn if stop.left_model else info)(stop.message)
    if csv is not None:
        from aerotool.output.files import write_csv
        from aerotool.output.simulate_view import flight_columns

        write_csv(csv, *flight_columns(tr))
    if png_target is not None:
        from aerotool.output.simulate_figures import save_flight_figures

        save_flight_figures(tr, png_target)
    from aerotool.output.render import show
    from aerotool.output.simulate_view import flight_record, flight_tables

    show(tr, json, flight_record, flight_tables)


def _run_pivot(aircraft: str, speed: str | None, elevator: str | None, x_cm: str | None, alpha0: str | None,
               rate0: str | None, duration_s: float, dt_s: float, sets: list[str] | None, altitude: str | None,
               density: str | None, bad: list[str], csv: Path | None, png: Path | None, json: bool,
               progress: Callable[[float], None] | None) -> None:
    if bad:
        verb = "does" if len(bad) == 1 else "do"
        raise InputError(f"--pivot: {', '.join(bad)} {verb} not apply to the pivoted weathercock (it takes "
                         "--speed, --x-cm, --alpha0, --rate0, --elevator, --set, --altitude/--density)")
    if speed is None:
        raise InputError("--pivot needs --speed: the fixed wind speed, e.g. --speed 400")
    ac, h_ft = common.load(aircraft, sets, None, None, altitude, density)
    xs = np.array([ac.x_cm]) if x_cm is None else parsing.values("--x-cm", x_cm)
    from aerotool.core.simulate import pivot as run_pivot

    run = run_pivot(
        ac, parsing.speed_ft_s("--speed", speed), xs,
        alpha0_rad=math.radians(5.0) if alpha0 is None else parsing.angle_rad("--alpha0", alpha0),
        rate0_rad_s=0.0 if rate0 is None else parsing.quantity("--rate0", rate0, u.ANGULAR_RATE, "deg/s"),
        duration_s=duration_s, dt_s=dt_s,
        elevator_rad=0.0 if elevator is None else parsing.angle_rad("--elevator", elevator),
        h_ft=h_ft, progress=progress,
    )
    from aerotool.output.console import info

    for e in run.events:
        info(e.message)
    if csv is not None:
        from aerotool.output.files import write_csv
        from aerotool.output.simulate_view import pivot_columns

        write_csv(csv, *pivot_columns(run))
    if png is not None:
        from aerotool.output.simulate_figures import save_pivot_figure

        png.parent.mkdir(parents=True, exist_ok=True)
        save_pivot_figure(run, png)
    from aerotool.output.render import show
    from aerotool.output.simulate_view import pivot_record, pivot_tables

    show(run, json, pivot_record, pivot_tables)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("simulate")(simulate)
