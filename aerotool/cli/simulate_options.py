"""The options of ``aerotool simulate``: their definitions, their groups, and turning their text into core inputs.

:class:`SimulateOptions` holds the raw text of every option, grouped; :func:`flight_run`
parses the free-flight ones into what :func:`aerotool.core.simulate.simulate` takes (the
pivot's are parsed in :mod:`aerotool.cli.pivot`). Every problem is an
:class:`~aerotool.core.errors.InputError` naming the option (exit 2).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Annotated, Any, Literal, Optional, cast

import numpy as np
import typer

from aerotool.cli import common, parsing
from aerotool.cli.options import Moment
from aerotool.cli.trim_options import TrimOptions, throttle_value, trim_spec
from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD, FT_LB_S_PER_HP
from aerotool.core.errors import InputError
from aerotool.core.inputs import SIGNAL_KINDS, ControlInputs, Schedule, Signal, SignalKind
from aerotool.core.simulate import StateStart, TrimStart
from aerotool.core.trim_domain import ELEVATOR_DOMAIN_RAD
from aerotool.core.turbulence import INTENSITIES, Intensity, Turbulence
from aerotool.core.wind import Gust, GustAxis, Wind
from aerotool.model import units as u
from aerotool.model.quoting import excerpt
from aerotool.output.files import FIGURE_SUFFIXES, Plan, Target, plan, show_path

DEFAULT_HEIGHT_FT = 5000.0
"""Starting height when neither --height, --altitude nor --initial h=... gives one."""
DEFAULT_DURATION_S = {"flight": 100.0, "pivot": 20.0}
DEFAULT_DT_S = {"flight": 0.1, "pivot": 0.02}
FLIGHT_FIGURES = ("time_histories.png", "trajectory.png", "gusts.png")
"""What ``--png DIR`` may write in DIR for a free flight (gusts.png only with wind; see
aerotool.output.simulate_figures)."""

_SIGNAL_SYNTAX = "step:AMP@T, pulse:AMP@T,WIDTH or doublet:AMP@T,WIDTH (e.g. step:1deg@2s, pulse:-2deg@1s,0.5s)"

InitialOpt = Annotated[
    Optional[str],
    typer.Option("--initial", metavar="KEY=VALUE,...",
                 help="Start from this state instead of a trim: V (ft/s), alpha, theta or gamma (deg), q (deg/s), "
                      "p, h (ft); units allowed, e.g. V=150,alpha=2,h=5000. Missing keys are 0 "
                      "(theta = alpha + gamma); each key once. --throttle and --elevator then set the controls "
                      "(default 0)."),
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
    Optional[str],
    typer.Option("--schedule", metavar="FILE",
                 help="CSV control schedule ('-' reads standard input): a header with t (s) and elevator_deg "
                      "and/or throttle, then rows; linear interpolation, end values held, a repeated t is a jump, "
                      "# starts a comment. Its values replace the trim's; the --elevator-input and --throttle-input "
                      "signals add on top."),
]
DurationOpt = Annotated[
    Optional[str],
    typer.Option("--duration", metavar="T", help="Length of the run, s unless a unit is given (default 100 s; "
                                                "--pivot 20 s; at most 1e6 s)."),
]
DtOpt = Annotated[
    Optional[str],
    typer.Option("--dt", metavar="T", help="Output sampling interval, s (default 0.1 s; --pivot 0.02 s; at most "
                                          "5000000 samples). The integrator's own steps are adaptive."),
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
CsvOpt = Annotated[
    Optional[str],
    typer.Option("--csv", metavar="FILE",
                 help="Write the time series as CSV ('-' for stdout, then no table; an existing file is replaced). "
                      "With lists or ranges: FILE gets one summary row per flight, DIR/ one time series per "
                      "flight."),
]
PngOpt = Annotated[
    Optional[str],
    typer.Option("--png", metavar="DIR|FILE",
                 help="Free flight: a directory (created if missing) for time_histories.png and trajectory.png "
                      "(and gusts.png with --wind, --gust or --turbulence). "
                      "--pivot: a .png, .svg or .pdf file, or a directory for pivot.png. With lists or ranges: a "
                      "directory for flights.png, all flights overlaid. Existing files are replaced."),
]

WindOpt = Annotated[
    Optional[str],
    typer.Option("--wind", metavar="HEAD[,UP]",
                 help="Steady wind: HEADWIND positive (blowing against the direction of flight; negative = tailwind), "
                      "ft/s unless a unit is given (20kt, 10m/s); optionally a vertical wind UP (+ = updraft). The "
                      "aircraft flies through the air mass: V and alpha are air-relative, p and h over the ground."),
]
WindShearOpt = Annotated[
    Optional[str],
    typer.Option("--wind-shear", metavar="SPEED/HEIGHT",
                 help="Linear shear: the headwind grows by SPEED per HEIGHT climbed, e.g. 5kt/1000ft (negative: it "
                      "falls), from its --wind value at the starting height."),
]
GustOpt = Annotated[
    Optional[list[str]],
    typer.Option("--gust", metavar="1-cos:AMP@T,LENGTH",
                 help="Vertical discrete gust (MIL-F-8785C 1-cosine, + = updraft): it starts at T (s), peaks at AMP "
                      "(ft/s unless a unit is given) half-way and ends after LENGTH, a distance flown (ft unless a "
                      "unit is given: 300ft, 100m; flown at the starting airspeed) or a time (2s). Repeatable."),
]
GustUOpt = Annotated[
    Optional[list[str]],
    typer.Option("--gust-u", metavar="1-cos:AMP@T,LENGTH",
                 help="Horizontal discrete gust, same syntax; + = headwind. Repeatable."),
]
TurbulenceOpt = Annotated[
    Optional[str],
    typer.Option("--turbulence", metavar="LEVEL|SIGMA",
                 help="Continuous Dryden turbulence (MIL-F-8785C) in u and w: none, light, moderate, severe, or the "
                      "vertical intensity sigma_w (ft/s unless a unit is given); scale lengths and intensities from "
                      "the starting height (docs/wind.md)."),
]
SeedOpt = Annotated[
    Optional[int],
    typer.Option("--seed", metavar="N", help="Seed of the turbulence (the same seed flies the same turbulence, bit for "
                                             "bit); without it a fresh seed is drawn and printed on stderr."),
]


@dataclass(frozen=True)
class RunOptions:
    """What both kinds of run take: the aircraft and its overrides, the air, the times."""

    aircraft: str
    x_cm: str | None = None
    sets: list[str] = field(default_factory=list)
    altitude: str | None = None
    density: str | None = None
    duration: str | None = None
    dt: str | None = None


@dataclass(frozen=True)
class FlightOptions:
    """The free-flight start and inputs (none of them applies to --pivot)."""

    initial: str | None = None
    perturb: str | None = None
    height: str | None = None
    elevator_input: list[str] = field(default_factory=list)
    throttle_input: list[str] = field(default_factory=list)
    schedule: str | None = None
    z_cm: str | None = None
    air: AirOptions = field(default_factory=lambda: AirOptions())

    @property
    def disturbed(self) -> bool:
        """Something moves the aircraft off its starting trim."""
        return bool(self.perturb or self.elevator_input or self.throttle_input or self.schedule or self.air.given)


@dataclass(frozen=True)
class AirOptions:
    """The air mass: --wind, --wind-shear, --gust, --gust-u, --turbulence, --seed (text as given)."""

    wind: str | None = None
    wind_shear: str | None = None
    gust: list[str] = field(default_factory=list)
    gust_u: list[str] = field(default_factory=list)
    turbulence: str | None = None
    seed: int | None = None

    @property
    def given(self) -> bool:
        """Anything but still air (``--turbulence none`` is still air)."""
        turbulent = self.turbulence is not None and self.turbulence.strip().lower() != "none"
        return bool(self.wind or self.wind_shear or self.gust or self.gust_u or turbulent)


@dataclass(frozen=True)
class PivotOptions:
    """--pivot and the options only it takes."""

    on: bool = False
    alpha0: str | None = None
    rate0: str | None = None


@dataclass(frozen=True)
class OutputOptions:
    """Where the results go."""

    csv: str | None = None
    png: str | None = None
    json: bool = False


@dataclass(frozen=True)
class SimulateOptions:
    """Every option of ``simulate``, as given (text), in groups."""

    run: RunOptions
    trim: TrimOptions
    flight: FlightOptions
    pivot: PivotOptions
    outputs: OutputOptions

    @property
    def mode(self) -> Literal["flight", "pivot"]:
        return "pivot" if self.pivot.on else "flight"

    def times(self) -> tuple[float, float]:
        """Duration and sampling interval (s), with the defaults of the mode."""
        mode = self.mode
        return (_time("--duration", self.run.duration, DEFAULT_DURATION_S[mode]),
                _time("--dt", self.run.dt, DEFAULT_DT_S[mode]))


@dataclass(frozen=True)
class FlightRun:
    """The parsed arguments of one call of :func:`aerotool.core.simulate.simulate`."""

    ac: Aircraft
    start: TrimStart | StateStart
    inputs: ControlInputs
    duration_s: float
    dt_s: float
    exact_moment: bool
    wind: Wind | None = None


def _time(option: str, text: str | None, default: float) -> float:
    return default if text is None else parsing.quantity(option, text, u.TIME, "s")


def folder_target(option: str, path: str, names: tuple[str, ...]) -> Target:
    """A folder output. A folder that does not exist yet is created empty, so only its creation is checked.

    (``plan`` would otherwise look for `names` in a folder that is not there yet; the clash of
    another output with such a folder is checked by :func:`outputs_plan`.)
    """
    import os

    fresh = path not in ("", "-") and not os.path.lexists(path)
    return Target(option, path, "dir", names=() if fresh else names)


def outputs_plan(targets: list[Target | None], json: bool, names: tuple[str, ...], inputs: tuple[str, ...] = ()
                 ) -> Plan:
    """:func:`~aerotool.output.files.plan`, and no file output inside or at a folder that is still to be created."""
    import os

    checked = plan(targets, json_on_stdout=json, inputs=inputs)
    folders = [t for t in checked.targets if t.kind == "dir" and not t.names]
    for folder in folders:
        taken = {os.path.realpath(folder.path)} | {os.path.realpath(os.path.join(folder.path, n)) for n in names}
        for t in checked.targets:
            if t.kind == "file" and not t.to_stdout and os.path.realpath(t.path) in taken:
                raise InputError(f"{t.option} {show_path(t.path)}: {folder.option} {show_path(folder.path)} writes "
                                 "there too; give each output its own path")
    return checked


def run_inputs(opts: SimulateOptions) -> tuple[str, ...]:
    """The files a run reads (the aircraft, a schedule): no output may replace them."""
    return (opts.run.aircraft, *((opts.flight.schedule,) if opts.flight.schedule else ()))


def flight_plan(outputs: OutputOptions, inputs: tuple[str, ...] = ()) -> Plan:
    """Check --csv and --png (a folder for the two figures) before any work."""
    png = outputs.png
    if png is not None and Path(png).suffix.lower() in FIGURE_SUFFIXES and not Path(png).is_dir():
        raise InputError(f"--png {png}: simulate writes two plots; give a directory (created if missing)")
    return outputs_plan([None if outputs.csv is None else Target("--csv", outputs.csv),
                         None if png is None else folder_target("--png", png, FLIGHT_FIGURES)],
                        outputs.json, FLIGHT_FIGURES, inputs)


def flight_run(opts: SimulateOptions) -> FlightRun:
    """Parse everything a free flight needs (the aircraft loaded with its overrides)."""
    for name, value in (("--alpha0", opts.pivot.alpha0), ("--rate0", opts.pivot.rate0)):
        if value is not None:
            raise InputError(f"{name} is for --pivot; free flight starts from a trim or --initial")
    duration_s, dt_s = opts.times()
    run, flight = opts.run, opts.flight
    ac, h_alt = common.load(run.aircraft, run.sets, run.x_cm, flight.z_cm, run.altitude, run.density)
    start = _start(ac, opts.trim, flight, h_alt if run.altitude is not None else None)
    inputs = _inputs(ac, flight)
    return FlightRun(ac, start, inputs, duration_s, dt_s, opts.trim.moment == Moment.exact, air_mass(flight.air))


def _speed(option: str, text: str) -> float:
    return parsing.quantity(option, text.strip(), u.SPEED, "ft/s")


def _shear(text: str) -> float:
    """``5kt/1000ft`` -> 1/s (the headwind's growth per foot of height)."""
    speed, sep, height = text.strip().rpartition("/")
    if not sep or not speed.strip():
        raise InputError(f"--wind-shear: expected SPEED/HEIGHT such as 5kt/1000ft, got {text!r}")
    dh = parsing.quantity("--wind-shear", height.strip(), u.LENGTH, "ft")
    if not dh > 0:
        raise InputError(f"--wind-shear: the height must be positive, got {text!r}")
    return _speed("--wind-shear", speed) / dh


def _gust(option: str, text: str, axis: GustAxis) -> Gust:
    """``1-cos:AMP@T,LENGTH`` (LENGTH a distance, ft by default, or a time with a time unit)."""
    kind, sep, rest = text.strip().partition(":")
    amp, at, when = rest.partition("@")
    parts = [p.strip() for p in when.split(",")]
    if not sep or kind.strip().lower() != "1-cos" or not at or not amp.strip() or len(parts) != 2 or not all(parts):
        raise InputError(f"{option}: expected 1-cos:AMP@T,LENGTH such as 1-cos:15ft/s@5s,300ft or "
                         f"1-cos:10kt@2s,1.5s, got {text!r}")
    amplitude = _speed(option, amp)
    start = parsing.quantity(option, parts[0], u.TIME, "s")
    try:
        length, duration = u.parse_quantity(parts[1], u.LENGTH, "ft"), None
    except u.UnitError:
        length, duration = None, parsing.quantity(option, parts[1], u.TIME, "s")
    try:
        return Gust(axis, amplitude, start, duration_s=duration, length_ft=length)
    except InputError as exc:
        raise InputError(f"{option}: {getattr(exc, 'detail', exc)} (in {text!r})") from None


def _turbulence(text: str | None, seed: int | None) -> Turbulence | None:
    if text is None or text.strip().lower() == "none":
        if seed is not None and text is None:
            raise InputError("--seed is the seed of --turbulence; give --turbulence too")
        return None
    level = text.strip().lower()
    sigma = None
    if level not in INTENSITIES:
        if not u.NUMBER_RE.match(level):
            raise InputError(f"--turbulence: expected {', '.join(INTENSITIES)}, none or a vertical intensity "
                             f"sigma_w such as 6ft/s, got {excerpt(text.strip())}")
        sigma = _speed("--turbulence", text)
    try:
        if sigma is None:
            return Turbulence(cast(Intensity, level), seed=seed)
        return Turbulence(sigma_w_ft_s=sigma, seed=seed)
    except InputError as exc:
        flag = "--seed" if getattr(exc, "parameter", "") == "seed" else "--turbulence"
        raise InputError(f"{flag}: {getattr(exc, 'detail', exc)}") from None


def air_mass(air: AirOptions) -> Wind | None:
    """The parsed :class:`~aerotool.core.wind.Wind`, or None for still air."""
    turbulence = _turbulence(air.turbulence, air.seed)
    if not air.given:
        return None
    head = up = 0.0
    if air.wind is not None:
        values = air.wind.split(",")
        if len(values) > 2 or not all(v.strip() for v in values):
            raise InputError(f"--wind: expected HEADWIND or HEADWIND,UP such as 20kt or 20kt,-2ft/s, got {air.wind!r}")
        head = _speed("--wind", values[0])
        up = _speed("--wind", values[1]) if len(values) == 2 else 0.0
    gusts = tuple(_gust("--gust", t, "w") for t in air.gust) + tuple(_gust("--gust-u", t, "u") for t in air.gust_u)
    shear = _shear(air.wind_shear) if air.wind_shear is not None else 0.0
    return Wind(headwind_ft_s=head, up_ft_s=up, shear_1_s=shear, gusts=gusts, turbulence=turbulence)


def _start(ac: Aircraft, trim: TrimOptions, flight: FlightOptions, h_altitude: float | None) -> TrimStart | StateStart:
    h_given = parsing.quantity("--height", flight.height, u.LENGTH, "ft") if flight.height is not None else None
    if h_given is not None and h_altitude is not None:
        raise InputError("--height and --altitude: --altitude already is the starting height (ISA); give one")
    h0 = h_given if h_given is not None else (h_altitude if h_altitude is not None else DEFAULT_HEIGHT_FT)
    if flight.initial is None:
        if trim.throttle is None and trim.speed is None and not trim.glide and trim.elevator is None \
                and trim.gamma is None:
            raise InputError("simulate starts from a trim (--throttle, --speed, --glide, --elevator, --gamma as "
                             "'aerotool trim' takes them) or from --initial STATE; got neither")
        return TrimStart(trim_spec(ac, trim), h0, perturbation(flight.perturb))
    for name, given in (("--speed", trim.speed is not None), ("--gamma", trim.gamma is not None),
                        ("--glide", trim.glide)):
        if given:
            raise InputError(f"--initial gives the state; {name} is a trim option (use --throttle and "
                             "--elevator for the controls)")
    s = state_values("--initial", flight.initial)
    if "V" not in s:
        raise InputError("--initial: V (airspeed) is required, e.g. V=150,alpha=2")
    if "h" in s and (h_given is not None or h_altitude is not None):
        raise InputError("--initial h=... and --height/--altitude: give the starting height once")
    alpha = s.get("alpha", 0.0)
    theta = s["theta"] if "theta" in s else alpha + s.get("gamma", 0.0)
    return StateStart(
        (s["V"], alpha, theta, s.get("q", 0.0), s.get("p", 0.0), s.get("h", h0)),
        elevator_rad=0.0 if trim.elevator is None else parsing.angle_rad("--elevator", trim.elevator),
        throttle=0.0 if trim.throttle is None else throttle_value(ac, trim.throttle),
        perturbation=perturbation(flight.perturb),
    )


def _inputs(ac: Aircraft, flight: FlightOptions) -> ControlInputs:
    from aerotool.model.schedule import read_schedule

    return ControlInputs(
        elevator=tuple(parse_signal("--elevator-input", t, "elevator", ac) for t in flight.elevator_input),
        throttle=tuple(parse_signal("--throttle-input", t, "throttle", ac) for t in flight.throttle_input),
        schedule=None if flight.schedule is None else read_schedule(flight.schedule, f"--schedule {flight.schedule}"),
    )


_STATE_KEYS: dict[str, tuple[str, u.Dimension, str]] = {
    "v": ("V", u.SPEED, "ft/s"),
    "alpha": ("alpha", u.ANGLE, "deg"),
    "theta": ("theta", u.ANGLE, "deg"),
    "gamma": ("gamma", u.ANGLE, "deg"),
    "q": ("q", u.ANGULAR_RATE, "deg/s"),
    "p": ("p", u.LENGTH, "ft"),
    "h": ("h", u.LENGTH, "ft"),
}


def _pairs(option: str, text: str) -> list[tuple[str, str]]:
    """``key=value,key=value`` as written, in order, duplicates kept (so they can be refused)."""
    out = []
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise InputError(f"{option}: expected KEY=VALUE[,KEY=VALUE...] such as alpha=2, got {text!r}")
        out.append((key.strip(), value.strip()))
    return out


def state_values(option: str, text: str) -> dict[str, float]:
    """``V=150,alpha=2`` into internal units keyed V, alpha, theta, gamma, q, p, h (each key once)."""
    out: dict[str, float] = {}
    for key, value in _pairs(option, text):
        spec = _STATE_KEYS.get(key.lower())
        if spec is None:
            raise InputError(f"{option}: unknown key {key!r}; expected V, alpha, theta, gamma, q, p, h")
        name, dim, unit = spec
        if name in out:
            raise InputError(f"{option}: {name} given twice; give each key once")
        out[name] = parsing.quantity(f"{option} {key}", value, dim, unit)
    if "theta" in out and "gamma" in out:
        raise InputError(f"{option}: give theta or gamma, not both (theta = alpha + gamma)")
    return out


def perturbation(text: str | None) -> tuple[float, float, float, float, float, float]:
    """--perturb as an increment of (V, alpha, theta, q, p, h); gamma=... changes theta."""
    if text is None:
        return (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    d = state_values("--perturb", text)
    theta = d.get("theta", 0.0) + d.get("gamma", 0.0)
    return (d.get("V", 0.0), d.get("alpha", 0.0), theta, d.get("q", 0.0), d.get("p", 0.0), d.get("h", 0.0))


MAX_THROTTLE_STEP = {"power": 1e5, "thrust": 10.0}
"""Largest |throttle input| (hp for the power model, else the 0..1 setting): far beyond any engine."""


def _throttle_amplitude(ac: Aircraft, option: str, text: str) -> float:
    if ac.propulsion.model == "power":
        return parsing.quantity(option, text, u.POWER, "hp") / FT_LB_S_PER_HP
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
        if not abs(amplitude) < ELEVATOR_DOMAIN_RAD[1]:
            raise InputError(f"{option}: expected an elevator amplitude below {ELEVATOR_DOMAIN_RAD[1] * DEG_PER_RAD:g} "
                             f"deg in size, got {excerpt(amp_text.strip())}")
    else:
        amplitude = _throttle_amplitude(ac, option, amp_text)
        if not abs(amplitude) <= MAX_THROTTLE_STEP[ac.propulsion.model]:
            unit = "hp" if ac.propulsion.model == "power" else "(the 0..1 throttle setting)"
            raise InputError(f"{option}: expected a throttle amplitude within +-"
                             f"{MAX_THROTTLE_STEP[ac.propulsion.model]:g} {unit}, got {excerpt(amp_text.strip())}")
    start = parsing.quantity(option, times[0], u.TIME, "s")
    width = parsing.quantity(option, times[1], u.TIME, "s") if kind != "step" else 0.0
    try:
        return Signal(cast(SignalKind, kind), amplitude, start, width)
    except InputError as exc:
        raise InputError(f"{option}: {exc} (in {text!r})") from None


# --------------------------------------------------------------------------- batched flights (ranges)

BATCH_FIGURE = "flights.png"
"""What ``--png DIR`` writes for a batch of flights: the overlay of every flight."""


@dataclass(frozen=True, eq=False)
class BatchRun:
    """The parsed flights of a run with lists or ranges: one core batch per aircraft variant.

    Attributes
    ----------
    groups : list of (Aircraft, starts, inputs, x_cm, values)
        Per aircraft variant: the flights' starts, inputs, mass centres and, per flight, the
        values that made it (row key -> value, in the key's unit).
    keys : tuple of str
        The swept row keys, in order.
    headers : tuple of str
        Their table headers, with the unit shown (``V\\n[m/s]`` in SI units).
    wind : Wind or None
        The air every flight flies through (turbulence with its seed: the same for all).
    """

    groups: list[tuple[Aircraft, list[TrimStart | StateStart], list[ControlInputs], list[float],
                       list[dict[str, float]]]]
    keys: tuple[str, ...]
    duration_s: float
    dt_s: float
    exact_moment: bool
    headers: tuple[str, ...] = ()
    wind: Wind | None = None


def _split_pairs(text: str) -> list[str]:
    """``alpha=0,1,2,q=1`` -> ``["alpha=0,1,2", "q=1"]``: a comma starts a new pair only before ``KEY=``."""
    import re

    return re.split(r",(?=\s*[A-Za-z_]+\s*=)", text)


_SHOWN = {"V": (1.0, "ft_s"), "alpha": (DEG_PER_RAD, "deg"), "theta": (DEG_PER_RAD, "deg"),
          "gamma": (DEG_PER_RAD, "deg"), "q": (DEG_PER_RAD, "deg_s"), "p": (1.0, "ft"), "h": (1.0, "ft")}
"""Per state key of --perturb: the factor from internal units to the row key's unit, and that unit's key suffix."""


def _swept_perturbation(text: str | None) -> tuple[str | None, list[Any]]:
    """--perturb with its listed or ranged keys taken out as axes (``perturb_alpha_deg``); the rest kept as text."""
    from aerotool.cli import ranges

    if text is None:
        return None, []
    axes, kept = [], []
    for pair in _split_pairs(text):
        key, _, value = pair.partition("=")
        spec = _STATE_KEYS.get(key.strip().lower())
        if spec is None or not ranges.is_multi(value):
            kept.append(pair)
            continue
        name, dim, unit = spec
        factor, suffix = _SHOWN[name]
        axes.append(ranges.option_axis(f"--perturb {name}", f"perturb_{name}_{suffix}", f"perturbation {name} [{unit}]",
                                       value.strip(), dim, unit, factor=factor))
    return (",".join(kept) or None), axes


def _swept_signals(option: str, texts: list[str], control: str, ac: Aircraft) -> tuple[list[str], list[Any]]:
    """Input SPECs with a list or range as amplitude: (SPECs left as they are, [(axis, spec text)])."""
    from aerotool.cli import ranges

    axes, kept = [], []
    for k, text in enumerate(texts):
        kind, sep, rest = text.strip().partition(":")
        amp, at, when = rest.partition("@")
        if not (sep and at and ranges.is_multi(amp)):
            kept.append(text)
            continue
        kind = kind.strip().lower()
        number = "" if len(texts) == 1 else str(k + 1)
        if control == "elevator":
            axis = ranges.option_axis(option, f"elevator_{kind}{number}_deg", f"elevator {kind} [deg]", amp.strip(),
                                      u.ANGLE, "deg", factor=DEG_PER_RAD)
        elif ac.propulsion.model == "power":
            hp = ranges.option_axis(option, f"throttle_{kind}{number}_hp", f"throttle {kind} [hp]", amp.strip(),
                                    u.POWER, "hp", factor=1.0 / FT_LB_S_PER_HP)
            axis = ranges.Axis(hp.option, hp.key, hp.values, hp.label, hp.values)  # hp is the core's unit
        else:
            axis = ranges.option_axis(option, f"throttle_{kind}{number}", f"throttle {kind}", amp.strip(),
                                      u.DIMENSIONLESS, "")
        axes.append((axis, f"{kind}:{{}}@{when}"))
    return kept, axes


def is_batch(opts: SimulateOptions) -> bool:
    """Whether any free-flight option is a list or range (then the flights are batched)."""
    from aerotool.cli import ranges
    from aerotool.model.overrides import swept_override

    t, f = opts.trim, opts.flight
    multi = any(ranges.is_multi(v) for v in (t.throttle, t.speed, t.elevator, t.gamma, opts.run.x_cm))
    multi |= any(swept_override(s) is not None for s in opts.run.sets)
    multi |= bool(_swept_perturbation(f.perturb)[1]) if f.perturb is not None else False
    return multi or any(ranges.is_multi(text.partition(":")[2].partition("@")[0])
                        for text in (*f.elevator_input, *f.throttle_input))


_TRIM_FIELDS = {"V_ft_s": "V_ft_s", "gamma_deg": "gamma_rad", "elevator_deg": "elevator_rad", "throttle": "throttle"}
"""Trim axes' row keys -> the TrimSpec field their (internal) values fill."""


def batch_run(opts: SimulateOptions) -> BatchRun:
    """Parse a free flight with lists or ranges into the flights of every combination (cartesian product)."""
    from aerotool.cli import ranges

    duration_s, dt_s = opts.times()
    run, flight = opts.run, opts.flight
    sets, x_axes = _mass_centre_axes(run.sets, run.x_cm)
    variants = ranges.load_variants(run.aircraft, sets, None if x_axes else run.x_cm, flight.z_cm, run.altitude,
                                    run.density)
    ac0 = variants.aircraft[0]
    trim_axes: list[Any] = []
    if flight.initial is None and flight_trim_given(opts.trim):
        from aerotool.cli.trim_options import trim_grid

        trim_axes = list(trim_grid(ac0, opts.trim).axes)
    perturb_text, p_axes = _swept_perturbation(flight.perturb)
    el_kept, el_axes = _swept_signals("--elevator-input", flight.elevator_input, "elevator", ac0)
    th_kept, th_axes = _swept_signals("--throttle-input", flight.throttle_input, "throttle", ac0)
    axes = trim_axes + x_axes + p_axes + [a for a, _ in el_axes] + [a for a, _ in th_axes]
    ranges.check_size(ranges.grid_size(axes) * len(variants.aircraft), "flights")
    wind = air_mass(flight.air)
    wind = None if wind is None else wind.seeded()
    internal = ranges.grid(axes)
    shown = dict(zip([a.key for a in axes], (m.ravel() for m in np.meshgrid(*(a.values for a in axes),
                                                                                indexing="ij")), strict=True))
    base_trim = _first_values(opts.trim, trim_axes, ac0)
    first_flight = FlightOptions(flight.initial, perturb_text, flight.height, el_kept, th_kept, None, flight.z_cm)
    schedule = _schedule(flight.schedule)
    groups = []
    for ac, made in zip(variants.aircraft, variants.sets, strict=True):
        base = _start(ac, base_trim, first_flight, variants.h_ft if run.altitude is not None else None)
        signals = replace(_inputs(ac, first_flight), schedule=schedule)
        starts, inputs, xs, values = [], [], [], []
        for r in range(ranges.grid_size(axes)):
            row = {k: float(v[r]) for k, v in internal.items()}
            starts.append(_flight_start(base, row))
            inputs.append(_flight_inputs(signals, el_axes, th_axes, row, ac))
            xs.append(row.get("x_cm", ac.x_cm))
            values.append({**made.values, **{k: float(v[r]) for k, v in shown.items()}})
        groups.append((ac, starts, inputs, xs, values))
    every = (*variants.axes, *axes)
    return BatchRun(groups, tuple(a.key for a in every), duration_s, dt_s, opts.trim.moment == Moment.exact,
                    tuple(ranges.header(a) for a in every), wind)


def _schedule(path: str | None) -> Schedule | None:
    """--schedule, read once for every flight (standard input can be read only once)."""
    from aerotool.model.schedule import read_schedule

    return None if path is None else read_schedule(path, f"--schedule {path}")


def flight_trim_given(t: TrimOptions) -> bool:
    return not (t.throttle is None and t.speed is None and not t.glide and t.elevator is None and t.gamma is None)


def _mass_centre_axes(sets: list[str], x_cm: str | None) -> tuple[list[str], list[Any]]:
    """--x-cm or --set mass.x_cm with several values as the batch's x_cm axis (not aircraft variants)."""
    from aerotool.cli import ranges
    from aerotool.model.overrides import swept_override

    plain, axes = [], []
    for assignment in sets:
        swept = swept_override(assignment)
        if swept is not None and swept.key == "mass.x_cm":
            axes.append(ranges.option_axis("--set mass.x_cm", "x_cm", "x_cm [cbar, + fwd of R]", swept.text,
                                           u.DIMENSIONLESS, ""))
        else:
            plain.append(assignment)
    if ranges.is_multi(x_cm):
        assert x_cm is not None
        if axes:
            raise InputError("--x-cm and --set mass.x_cm both give several mass-centre positions; give one")
        axes.append(ranges.option_axis("--x-cm", "x_cm", "x_cm [cbar, + fwd of R]", x_cm, u.DIMENSIONLESS, ""))
    for axis in axes:
        common.check_cm(axis.option, float(np.max(np.abs(axis.internal))))
    return plain, axes


def _first_values(t: TrimOptions, axes: list[Any], ac: Aircraft) -> TrimOptions:
    """The trim options with each ranged one replaced by its first value (as text, in internal units)."""
    first = {a.key: float(a.internal[0]) for a in axes}
    power = ac.propulsion.model == "power"

    def one(key: str, text: str | None, unit: str) -> str | None:
        return text if key not in first else f"{first[key]!r}{unit}"

    return TrimOptions(one("throttle", t.throttle, "hp" if power else ""), one("V_ft_s", t.speed, "ft/s"), t.glide,
                       one("elevator_deg", t.elevator, "rad"), one("gamma_deg", t.gamma, "rad"), t.moment)


_STATE_INDEX = {"V": 0, "alpha": 1, "theta": 2, "gamma": 2, "q": 3, "p": 4, "h": 5}


def _flight_start(base: TrimStart | StateStart, row: dict[str, float]) -> TrimStart | StateStart:
    """The base start with one flight's swept trim values and perturbations."""
    d = list(base.perturbation)
    for key, value in row.items():
        if key.startswith("perturb_"):
            d[_STATE_INDEX[key.split("_")[1]]] += value
    if isinstance(base, TrimStart):
        fields = {_TRIM_FIELDS[k]: v for k, v in row.items() if k in _TRIM_FIELDS}
        return TrimStart(replace(base.spec, **cast(Any, fields)), base.h_ft, cast(Any, tuple(d)))
    return replace(base, perturbation=cast(Any, tuple(d)))


def _flight_inputs(signals: ControlInputs, el_axes: list[Any], th_axes: list[Any], row: dict[str, float],
                   ac: Aircraft) -> ControlInputs:
    """The fixed inputs plus one flight's swept-amplitude ones."""
    def swept(option: str, control: str, pairs: list[Any]) -> tuple[Signal, ...]:
        return tuple(replace(parse_signal(option, template.format("0"), control, ac), amplitude=row[axis.key])
                     for axis, template in pairs)

    return ControlInputs(elevator=signals.elevator + swept("--elevator-input", "elevator", el_axes),
                         throttle=signals.throttle + swept("--throttle-input", "throttle", th_axes),
                         schedule=signals.schedule)
