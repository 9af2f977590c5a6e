"""``aerotool linearize``: the linear model about a trim, its eigenvalues and modes (chapter 5)."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import Annotated, Any, Optional

import typer

from aerotool.cli import common, options, ranges, trim_options
from aerotool.cli.trim_options import TrimOptions, trim_spec
from aerotool.core.linear import LinearModel, check_states
from aerotool.core.linear import linearize as linear_model
from aerotool.output.files import Plan


class Angles(str, Enum):
    """Angle unit of A and B."""

    rad = "rad"
    deg = "deg"


StatesOpt = Annotated[
    str,
    typer.Option("--states", metavar="LIST",
                 help="States of the model, any of V,alpha,theta,q,h in the order wanted (p is never one: "
                      "nothing depends on it)."),
]
AnglesOpt = Annotated[
    Angles, typer.Option("--angles", help="Angles (alpha, theta, q, elevator) in A and B: rad or deg.")
]
CsvDirOpt = Annotated[
    Optional[str],
    typer.Option("--csv", metavar="DIR", help="Write A.csv, B.csv, eigenvalues.csv into DIR (created if missing; "
                                              "existing files replaced); with lists or ranges, a CSV FILE ('-' for "
                                              "stdout) with one row per point."),
]
MatOpt = Annotated[
    Optional[str], typer.Option("--mat", metavar="FILE", help="Write A, B, C, D and the names as a MATLAB .mat file "
                                                                "('-' for stdout; an existing file is replaced).")
]
PngOpt = Annotated[
    Optional[str],
    typer.Option("--png", metavar="FILE", help="Plot the eigenvalues in the complex plane (.png, .svg or .pdf); with "
                                               "lists or ranges, their root locus over the swept quantity "
                                               "(an existing file is replaced)."),
]
STREAM_ROWS = 10_000
"""Conditions trimmed, linearized and written per chunk of a range (memory stays flat in the number of points)."""

GustInputsOpt = Annotated[
    bool,
    typer.Option("--gust-inputs", help="Add the B columns u_gust (headwind +) and w_gust (updraft +), per ft/s, and "
                                       "their rates u_gust_rate, w_gust_rate, per ft/s^2 (through the alpha-dot "
                                       "terms); V and alpha are then ground-relative (air-relative in still air)."),
]


def output_plan(csv: str | None, mat: str | None, png: str | None, json: bool, aircraft: str = "") -> Plan:
    """Every output of the run, checked before any work (folders, clashes, stdout)."""
    from aerotool.output.files import FIGURE_SUFFIXES, Target, plan
    from aerotool.output.linear_view import CSV_NAMES

    return plan([None if csv is None else Target("--csv", str(csv), "dir", names=CSV_NAMES),
                 None if mat is None else Target("--mat", str(mat)),
                 None if png is None else Target("--png", str(png), suffixes=FIGURE_SUFFIXES)],
                json_on_stdout=json, inputs=(aircraft,))


def write_outputs(model: LinearModel, outputs: Plan) -> None:
    """Render every file of the run to memory, then write them all (a failed plot writes nothing)."""
    from aerotool.output.files import write_all
    from aerotool.output.linear_view import linear_csv_files, mat_bytes

    contents: dict[str, bytes | dict[str, bytes]] = {}
    if outputs.target("--csv") is not None:
        contents["--csv"] = linear_csv_files(model)
    if outputs.target("--mat") is not None:
        contents["--mat"] = mat_bytes(model)
    png = outputs.target("--png")
    if png is not None:
        from aerotool.output.figures import figure_format
        from aerotool.output.linear_figure import eigenvalue_figure

        contents["--png"] = eigenvalue_figure(model, figure_format(png.path))
    write_all(outputs, contents)


def linearize(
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
    states: StatesOpt = "V,alpha,theta,q",
    angles: AnglesOpt = Angles.rad,
    json: options.JsonOpt = False,
    csv: CsvDirOpt = None,
    jsonl: ranges.JsonlOpt = None,
    mat: MatOpt = None,
    png: PngOpt = None,
    gust_inputs: GustInputsOpt = False,
) -> None:
    """Linear model x' = A x + B u about a trim: A, B, eigenvalues, modes.

    The trim options are those of 'aerotool trim'. States: V, alpha, theta, q
    by default (--states V,alpha,theta,q,h adds height); inputs: elevator and
    throttle; --gust-inputs adds u_gust and w_gust (ft/s; headwind +, updraft +)
    and their rates u_gust_rate, w_gust_rate (ft/s^2), with V and alpha then
    ground-relative (docs/wind.md). A and B are complex-step derivatives of the
    nonlinear equations (4.16, 4.15), exact to rounding, in ft/s, rad, rad/s, ft (--angles deg:
    degrees; --units si: m/s, m, throttle kW; eigenvalues unchanged). Each mode (short period, phugoid, ...)
    gets its natural frequency, damping ratio, period and time to half or
    double amplitude.

    --speed, --throttle, --gamma, --elevator, --altitude, --x-cm and --set
    KEY=VALUE take a list (a,b,c) or a range (START:STOP:STEP): the
    eigenvalues and modes of the (V, alpha, theta, q) model at every
    combination, as rows (--json rows, --csv FILE, --jsonl; --png the root
    locus). Rows without a trim say why; exit 0 if any row trims.

    Examples:

        aerotool linearize cessna182 --throttle 100

        aerotool linearize transport --x-cm -0.25 --throttle 0.3 --json

        aerotool linearize cessna182 --throttle 100 --states V,alpha,theta,q,h

        aerotool linearize cessna182 --throttle 100 --csv model --mat m.mat

        aerotool linearize cessna182 --throttle 100 --png eig.png

        aerotool linearize cessna182 --throttle 100 --gust-inputs --csv model

        aerotool linearize cessna182 --throttle 100 --set mass.x_cm=-0.3:0.2:0.01 --png locus.png
    """
    if ranges.is_ranged(sets, throttle, speed, elevator, gamma, x_cm, altitude):
        _check_ranged(states, mat, gust_inputs)
        o = TrimOptions(throttle, speed, glide, elevator, gamma, moment)
        _linear_rows(aircraft, o, ranges.Where(x_cm, altitude, density, sets), ranges.RowOutputs(json, csv, jsonl, png))
        return
    if jsonl is not None:
        from aerotool.core.errors import InputError

        raise InputError("--jsonl: one row per point of a list or range (such as --x-cm -0.3:0.2:0.01); "
                         "for one model use --json")
    names = check_states(states.split(","))
    outputs = output_plan(csv, mat, png, json, aircraft)
    ac, h_ft = common.load(aircraft, sets, x_cm, None, altitude, density)
    spec = trim_spec(ac, TrimOptions(throttle, speed, glide, elevator, gamma, moment))
    model = linear_model(ac, spec, h_ft, names, angles.value, gust_inputs=gust_inputs)
    from aerotool.output.console import warn

    for w in model.trim.warnings:
        warn(w)
    write_outputs(model, outputs)
    if outputs.uses_stdout:
        return  # an output went to stdout: no table there
    from aerotool.output.linear_view import linear_record, linear_tables
    from aerotool.output.render import show

    show(model, json, linear_record, linear_tables)


def _check_ranged(states: str, mat: str | None, gust_inputs: bool) -> None:
    """What a range of linear models cannot give (exit 2): other states, a .mat file, the gust columns."""
    from aerotool.core.errors import InputError
    from aerotool.core.linear import DEFAULT_STATES

    if check_states(states.split(",")) != DEFAULT_STATES:
        raise InputError("--states: with lists or ranges the rows are of the V,alpha,theta,q model; "
                         "give one condition for other states")
    if mat is not None:
        raise InputError("--mat: one model per file; with lists or ranges use --json, --jsonl or --csv FILE")
    if gust_inputs:
        raise InputError("--gust-inputs: the gust columns are part of B, which the rows of a list or range do not "
                         "carry; give one condition")


@dataclass
class _Kept:
    """What a range keeps while its rows stream out: the table's rows, the JSON rows, the locus, the failures."""

    shown: set[int]
    keep_all: bool
    locus: bool
    table: list[dict[str, Any]] = field(default_factory=list)
    rows: list[dict[str, Any]] = field(default_factory=list)
    eigenvalues: list[Any] = field(default_factory=list)
    colors: list[float] = field(default_factory=list)
    unsolved: list[str] = field(default_factory=list)
    n_unsolved: int = 0
    n_warned: int = 0
    first_reason: str = ""
    first_warning: str = ""
    count: int = 0

    def add(self, records: list[dict[str, Any]], eig: Any, swept: list[str], color_key: str) -> None:
        if self.locus:
            self.eigenvalues.append(eig)
            self.colors += [r[color_key] for r in records]
        for r in records:
            label = ranges.row_label({k: r[k] for k in swept})
            if self.count in self.shown:
                self.table.append(r)
            if self.keep_all:
                self.rows.append(r)
            if not r["solved"]:
                self.n_unsolved += 1
                self.first_reason = self.first_reason or f"at {label}: {r['reason']}"
                if len(self.unsolved) <= ranges.NAMED_ROWS:
                    self.unsolved.append(label)
            elif r["trim"]["warnings"]:
                self.n_warned += 1
                self.first_warning = self.first_warning or f"at {label}: {r['trim']['warnings'][0]}"
            self.count += 1


def _color_axis(cond: trim_options.Conditions) -> ranges.Axis:
    """The swept quantity the root locus is coloured by: a mass-centre key if swept, else the one with most points."""
    return sorted(cond.axes, key=lambda a: (not a.key.endswith("x_cm"), -a.values.size))[0]


def _linear_rows(ref: str, o: TrimOptions, where: ranges.Where, out: ranges.RowOutputs) -> None:
    """Linear models over the product of every list and range: trims and Jacobians in batches, rows streamed."""
    from aerotool.core.handling import modes_many
    from aerotool.output import linear_view
    from aerotool.output.progress import progress_bar
    from aerotool.output.rows import row_writers

    outputs = out.plan(ref)
    cond = trim_options.trim_conditions(ref, o, where.sets, where.x_cm, None, where.altitude, where.density)
    swept = [a.key for a in cond.axes]
    shown = set(ranges.table_subset(cond.total)) if not out.json and not outputs.uses_stdout else set()
    kept = _Kept(shown, out.json, out.png is not None)
    color = _color_axis(cond)
    columns = [*(a.key for a in cond.variants.axes), *linear_view.ROW_COLUMNS]
    done = 0
    with progress_bar("linearizing", "points") as report, row_writers(outputs, columns, linear_view.csv_record) as w:
        for chunk in cond.chunks(STREAM_ROWS):
            tick = None if report is None else (lambda d, t, base=done: report(base + d, cond.total))
            rows = modes_many(chunk.aircraft, cond.grid.spec, chunk.varying, chunk.x_cm, chunk.h_ft, progress=tick)
            records = linear_view.row_records(rows, chunk.values, chunk.aircraft.name)
            w.write(records)
            kept.add(records, rows.eigenvalues, swept, color.key)
            done += chunk.size
        # drawn before the streamed rows are put in place: a failing plot changes no file
        drawn = out.png is not None and cond.total > kept.n_unsolved
        png = _render_locus(cond, kept, outputs, color) if drawn else None
    _finish(cond, kept, outputs, out, png)


def _finish(cond: trim_options.Conditions, kept: _Kept, outputs: Plan, out: ranges.RowOutputs,
            png: bytes | None) -> None:
    """Warnings, the root locus, then the JSON or the table; exit 1 when no row trims."""
    from aerotool.output import linear_view
    from aerotool.output.console import warn

    total, ac0, spec = cond.total, cond.variants.aircraft[0], cond.grid.spec
    if kept.n_unsolved:
        warn(ranges.unsolved_warning(kept.unsolved, kept.n_unsolved, total))
    if kept.n_warned:
        warn(f"{kept.n_warned} of {total} trims have warnings (each row's trim warnings); "
             f"the first {kept.first_warning}")
    if png is not None:
        from aerotool.output.files import write_all

        write_all(outputs, {"--png": png})
    if out.json:
        from aerotool.output.files import emit_json

        head = linear_view.rows_head(ac0.name, sorted(spec.fixed), ac0.propulsion.throttle_unit,
                                     "exact" if spec.exact_moment else "approx", [a.key for a in cond.axes],
                                     [a.key for a in cond.variants.axes])
        emit_json({**head, "n_rows": total, "n_solved": total - kept.n_unsolved, "rows": kept.rows})
    elif not outputs.uses_stdout:
        linear_view.rows_table(_locus_title(cond), kept.table, [(a.key, ranges.header(a)) for a in cond.axes], total)
    if kept.n_unsolved == total:
        from aerotool.core.errors import NoSolutionError

        raise NoSolutionError(f"no trim at any of the {total} points; the first {kept.first_reason}")


def _locus_title(cond: trim_options.Conditions) -> str:
    """The title of the rows' table and of the root locus."""
    name = cond.variants.aircraft[0].name
    return f"{name}: modes of the linear model (V, alpha, theta, q) about {trim_options.trim_title(cond)}"


def _render_locus(cond: trim_options.Conditions, kept: _Kept, outputs: Plan, color: ranges.Axis) -> bytes:
    """The root locus, rendered to memory."""
    title = _locus_title(cond)
    import numpy as np

    from aerotool.output.figures import figure_format
    from aerotool.output.linear_figure import RootLocus, root_locus_figure

    target = outputs.target("--png")
    assert target is not None
    others = ", ".join(a.key for a in cond.axes if a is not color)
    locus = RootLocus(title, color.label, np.asarray(kept.colors, dtype=float), np.concatenate(kept.eigenvalues),
                      others, color.key)
    return root_locus_figure(locus, figure_format(target.path))


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("linearize")(linearize)
