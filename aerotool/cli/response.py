"""``aerotool response``: transfer function, Bode plot and step/impulse response about a trim."""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import Enum
from typing import TYPE_CHECKING, Annotated, Optional

import typer

from aerotool.cli import common, options, parsing, ranges
from aerotool.cli.trim_options import TrimOptions, trim_spec
from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD, FT_LB_S_PER_HP
from aerotool.core.errors import InputError
from aerotool.model import units as u
from aerotool.model.quoting import excerpt

if TYPE_CHECKING:
    from aerotool.core.response import Question


class InputChoice(str, Enum):
    """The control moved."""

    elevator = "elevator"
    throttle = "throttle"
    u_gust = "u_gust"
    w_gust = "w_gust"


class OutputChoice(str, Enum):
    """The quantity watched (a change from trim)."""

    V = "V"
    alpha = "alpha"
    theta = "theta"
    q = "q"
    gamma = "gamma"
    h = "h"
    nz = "nz"


InputOpt = Annotated[InputChoice, typer.Option("--input", help="The control: elevator (deg) or throttle (the "
                                                               "file's unit: hp or 0..1); or a gust, ft/s: u_gust "
                                                               "(headwind +) or w_gust (updraft +), e.g. nz per ft/s "
                                                               "of vertical gust.")]
OutputOpt = Annotated[OutputChoice, typer.Option("--output", help="V [ft/s], alpha, theta, gamma [deg], q [deg/s], "
                                                                  "h [ft] or nz (normal load factor) [g].")]
BodeOpt = Annotated[bool, typer.Option("--bode", help="Magnitude (dB) and phase (deg), 0.01..100 rad/s.")]
FrequenciesOpt = Annotated[Optional[str], typer.Option("--frequencies", metavar="LIST",
                                                       help="Bode frequencies, rad/s: a list 0.1,1,10 or "
                                                            "START:STOP:STEP (implies --bode).")]
StepOpt = Annotated[Optional[str], typer.Option("--step", metavar="AMP",
                                                help="Step of the input at t = 0: deg (elevator, units allowed: "
                                                     "-1deg, 0.02rad) or hp / 0..1 (throttle).")]
ImpulseOpt = Annotated[Optional[str], typer.Option("--impulse", metavar="AMP",
                                                   help="Impulse of the input at t = 0, its area: deg*s (elevator) or "
                                                        "hp*s / (0..1)*s (throttle).")]
DurationOpt = Annotated[Optional[str], typer.Option("--duration", metavar="T",
                                                    help="Length of the time response, s unless a unit is given "
                                                         "(default 100 s).")]
DtOpt = Annotated[Optional[str], typer.Option("--dt", metavar="T",
                                              help="Sampling interval of the time response (default 0.02 s).")]
CompareOpt = Annotated[bool, typer.Option("--compare-nonlinear",
                                          help="Also fly the same input through the nonlinear model (simulate) "
                                               "from the same trim and report the largest difference.")]
MAX_CURVES = 10
"""Rows whose curves a range's figure draws at most (evenly spaced)."""
STREAM_ROWS = 500
"""Conditions trimmed, answered and written per chunk of a range (each row's Bode and time response are held
until its chunk is written)."""

CsvOpt = Annotated[Optional[str], typer.Option("--csv", metavar="FILE",
                                                help="The series (Bode and/or time response) as CSV ('-' for stdout; "
                                                     "an existing file is replaced); with lists or ranges, one row "
                                                     "per point.")]
PngOpt = Annotated[Optional[str], typer.Option("--png", metavar="FILE",
                                                help="Bode panels and/or the time response (both curves when "
                                                     "compared); with lists or ranges, the curves of up to "
                                                     f"{MAX_CURVES} rows overlaid; .png, .svg or .pdf; an existing "
                                                     "file is replaced.")]


AMPLITUDE_LIMITS = {"elevator": (60.0, "deg"), "gust": (1000.0, "ft/s"), "hp": (1e5, "hp"), "fraction": (10.0, "")}
"""Largest |amplitude| of an input: the trim's elevator domain, the speed domain for gusts, a
throttle far beyond any engine; a linear response to more means nothing."""


def _amplitude(ac: Aircraft, option: str, text: str | None, input_name: str) -> float | None:
    """An elevator amplitude in deg (units allowed) or a throttle amplitude in the file's unit."""
    if text is None:
        return None
    if input_name == "elevator":
        value, kind = parsing.angle_rad(option, text) * DEG_PER_RAD, "elevator"
    elif input_name in ("u_gust", "w_gust"):
        value, kind = parsing.quantity(option, text, u.SPEED, "ft/s"), "gust"
    elif ac.propulsion.model == "power":
        value, kind = parsing.quantity(option, text, u.POWER, "hp") / FT_LB_S_PER_HP, "hp"
    else:
        value, kind = parsing.number(option, text), "fraction"
    limit, unit = AMPLITUDE_LIMITS[kind]
    if not abs(value) <= limit:
        raise InputError(f"{option}: expected an amplitude within +-{limit:g}{' ' + unit if unit else ''}, "
                         f"got {excerpt(text)}")
    return value


def _time(option: str, text: str | None, default: float) -> float:
    return default if text is None else parsing.quantity(option, text, u.TIME, "s")


@dataclass(frozen=True)
class Ask:
    """The raw text of what ``response`` is asked: the transfer function, Bode, a step or impulse, times."""

    input_name: str
    output_name: str
    bode: bool
    frequencies: str | None
    step: str | None
    impulse: str | None
    duration: str | None
    dt: str | None
    files: bool = False
    """A --csv or --png of a single point: a Bode plot is drawn when no step or impulse is asked."""

    def question(self, ac: Aircraft) -> Question:
        """The core's question, values parsed and checked (exit 2 on bad ones)."""
        from aerotool.core.response import DEFAULT_DT_S, DEFAULT_DURATION_S, Question

        step = _amplitude(ac, "--step", self.step, self.input_name)
        impulse = _amplitude(ac, "--impulse", self.impulse, self.input_name)
        if step is not None and impulse is not None:
            raise InputError("--step and --impulse: give one or the other, not both")
        motion = ("step", step) if step is not None else (("impulse", impulse) if impulse is not None else None)
        q = Question(self.input_name, self.output_name,
                     None if self.frequencies is None else parsing.values("--frequencies", self.frequencies),
                     self.bode or (motion is None and self.files), motion,
                     _time("--duration", self.duration, DEFAULT_DURATION_S), _time("--dt", self.dt, DEFAULT_DT_S))
        q.check()
        return q


def response(
    aircraft: options.AircraftArg,
    throttle: options.ThrottleOpt = None,
    speed: options.SpeedOpt = None,
    glide: options.GlideOpt = False,
    elevator: options.ElevatorOpt = None,
    gamma: options.GammaOpt = None,
    x_cm: options.XcmOpt = None,
    moment: options.MomentOpt = options.Moment.approx,
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    input_name: InputOpt = InputChoice.elevator,
    output_name: OutputOpt = OutputChoice.q,
    bode: BodeOpt = False,
    frequencies: FrequenciesOpt = None,
    step: StepOpt = None,
    impulse: ImpulseOpt = None,
    duration: DurationOpt = None,
    dt: DtOpt = None,
    compare_nonlinear: CompareOpt = False,
    json: options.JsonOpt = False,
    csv: CsvOpt = None,
    jsonl: ranges.JsonlOpt = None,
    png: PngOpt = None,
) -> None:
    """How the aircraft answers a control: transfer function, Bode plot, step or impulse response.

    The trim options are those of 'aerotool trim'. From the linear model about the trim:
    G(s) = output/input (numerator and denominator in s, poles, zeros, DC gain) in deg,
    deg/s, ft/s, ft, g per deg of elevator or per throttle unit (--units si: m/s, m, per
    kW or per m/s of gust); --bode adds magnitude (dB) and continuous phase (deg);
    --step/--impulse the linear time response with rise time, peak, overshoot, settling
    time; --compare-nonlinear flies the same input through the nonlinear equations.
    Outputs are changes from trim. Elevator + is trailing edge down.

    --speed, --throttle, --gamma, --elevator, --altitude, --x-cm and --set
    KEY=VALUE take a list (a,b,c) or a range (START:STOP:STEP): the transfer
    function (and step information, Bode) at every combination, as rows (--json
    rows, --csv FILE, --jsonl; --png the curves of up to 10 rows overlaid).

    Examples:

        aerotool response cessna182 --throttle 100 --input elevator --output q --bode --png bode.png

        aerotool response cessna182 --throttle 100 --output theta --step -1 --compare-nonlinear --png step.png

        aerotool response transport --throttle 0.3 --input throttle --output V --step 0.05 --duration 300

        aerotool response cessna182 --throttle 100 --output nz --frequencies 0.1,1,10 --json

        aerotool response cessna182 --throttle 100 --input w_gust --output nz --step 10ft/s

        aerotool response cessna182 --throttle 100 --output q --step 1 --set mass.x_cm=-0.1:0.2:0.1 --png steps.png
    """
    ask = Ask(input_name.value, output_name.value, bode, frequencies, step, impulse, duration, dt,
              files=bool(csv or png))
    if compare_nonlinear and input_name.value in ("u_gust", "w_gust"):
        raise InputError(f"--compare-nonlinear flies control inputs, not --input {input_name.value}: fly a 1-cos "
                         "gust with 'aerotool simulate --gust' instead")
    o = TrimOptions(throttle, speed, glide, elevator, gamma, moment)
    if ranges.is_ranged(sets, throttle, speed, elevator, gamma, x_cm, altitude):
        if compare_nonlinear:
            raise InputError("--compare-nonlinear: flies one condition; with lists or ranges compare one row at a "
                             "time (give single values)")
        _response_rows(aircraft, o, ranges.Where(x_cm, altitude, density, sets),
                       ranges.RowOutputs(json, csv, jsonl, png), ask)
        return
    if jsonl is not None:
        raise InputError("--jsonl: one row per point of a list or range (such as --x-cm -0.3:0.2:0.01); "
                         "for one response use --json or --csv")
    _single(aircraft, o, ranges.Where(x_cm, altitude, density, sets), ranges.RowOutputs(json, csv, None, png), ask,
            compare_nonlinear)


def _single(ref: str, o: TrimOptions, where: ranges.Where, out: ranges.RowOutputs, ask: Ask,
            compare_nonlinear: bool) -> None:
    """One trim: the transfer function, Bode, time response and comparison; files, then the JSON or the tables."""
    from aerotool.output.files import FIGURE_SUFFIXES, Target, plan

    outputs = plan([Target("--csv", str(out.csv)) if out.csv is not None else None,
                    Target("--png", str(out.png), suffixes=FIGURE_SUFFIXES) if out.png is not None else None],
                   json_on_stdout=out.json, inputs=(ref,))
    ac, h_ft = common.load(ref, where.sets, where.x_cm, None, where.altitude, where.density)
    spec = trim_spec(ac, o)
    q = ask.question(ac)
    from aerotool.core.response import response as answer

    result = answer(
        ac, spec, h_ft, q.input_name, q.output_name, bode_frequencies_rad_s=q.bode_frequencies_rad_s,
        with_bode=q.with_bode, step_amplitude=q.motion[1] if q.motion and q.motion[0] == "step" else None,
        impulse_amplitude=q.motion[1] if q.motion and q.motion[0] == "impulse" else None,
        duration_s=q.duration_s, dt_s=q.dt_s, with_nonlinear=compare_nonlinear,
    )
    from aerotool.output.response_view import render_response

    render_response(result, outputs, out.json)


def _response_rows(ref: str, o: TrimOptions, where: ranges.Where, out: ranges.RowOutputs, ask: Ask) -> None:
    """Responses over the product of every list and range: trims in batches, one answer per row, rows streamed."""
    from aerotool.cli import trim_options
    from aerotool.cli.response_rows import Kept, finish
    from aerotool.core.response import response_many
    from aerotool.output import response_rows as view
    from aerotool.output.progress import progress_bar
    from aerotool.output.rows import row_writers

    outputs = out.plan(ref)
    cond = trim_options.trim_conditions(ref, o, where.sets, where.x_cm, None, where.altitude, where.density)
    q = replace(ask, files=out.png is not None).question(cond.variants.aircraft[0])  # a figure needs a curve
    table = not out.json and not outputs.uses_stdout
    kept = Kept(set(ranges.table_subset(cond.total)) if table else set(), out.json,
                set(ranges.table_subset(cond.total, MAX_CURVES)) if out.png is not None else set(),
                [a.key for a in cond.axes], [(a.key, ranges.header(a)) for a in cond.axes])
    columns = [*(a.key for a in cond.variants.axes), *view.ROW_COLUMNS]
    done = 0
    with progress_bar("answering", "points") as report, row_writers(outputs, columns, view.csv_record) as w:
        for chunk in cond.chunks(STREAM_ROWS):
            tick = None if report is None else (lambda d, t, base=done: report(base + d, cond.total))
            rows = response_many(chunk.aircraft, cond.grid.spec, chunk.varying, chunk.x_cm, chunk.h_ft, q,
                                 progress=tick)
            records = view.row_records(rows, chunk.values, q.input_name, q.output_name)
            w.write(records)
            kept.add(records, rows.results)
            done += chunk.size
        # drawn before the streamed rows are put in place: a failing plot changes no file
        png = kept.render(cond, q, outputs) if out.png is not None and kept.curves else None
    finish(cond, q, kept, outputs, out, png)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("response")(response)
