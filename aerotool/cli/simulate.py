"""``aerotool simulate``: fly the nonlinear longitudinal model (4.16, 4.15), or the pivot (3.36).

The options are defined and parsed in :mod:`aerotool.cli.simulate_options`; the pivoted
weathercock's path is :mod:`aerotool.cli.pivot`. Both follow one order: check every output
path, parse, one core call, render every output to memory, then write.
"""

from __future__ import annotations

import typer

from aerotool.cli import options
from aerotool.cli.simulate_options import (
    AirOptions,
    Alpha0Opt,
    BatchRun,
    CsvOpt,
    DtOpt,
    DurationOpt,
    ElevatorInputOpt,
    FlightOptions,
    GustOpt,
    GustUOpt,
    HeightOpt,
    InitialOpt,
    OutputOptions,
    PerturbOpt,
    PivotOpt,
    PivotOptions,
    PngOpt,
    Rate0Opt,
    RunOptions,
    ScheduleOpt,
    SeedOpt,
    SimulateOptions,
    ThrottleInputOpt,
    TurbulenceOpt,
    WindOpt,
    WindShearOpt,
    batch_run,
    flight_plan,
    flight_run,
    is_batch,
    run_inputs,
)
from aerotool.cli.trim_options import TrimOptions
from aerotool.core.errors import InputError
from aerotool.core.trajectory import Trajectory
from aerotool.output.files import Plan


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
    wind: WindOpt = None,
    wind_shear: WindShearOpt = None,
    gust: GustOpt = None,
    gust_u: GustUOpt = None,
    turbulence: TurbulenceOpt = None,
    seed: SeedOpt = None,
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
    csv: CsvOpt = None,
    png: PngOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """Fly the nonlinear model (4.16 with 4.15) in time, or the pivoted weathercock (3.36).

    Free flight starts from a trim (the trim options as 'aerotool trim' takes them,
    --load-factor aside) or from --initial STATE, optionally --perturb'ed. Controls move with
    --elevator-input / --throttle-input SPEC (repeatable, they add up) and --schedule FILE:

        step:AMP@T          AMP from time T on

        pulse:AMP@T,WIDTH   AMP from T to T+WIDTH, then back

        doublet:AMP@T,WIDTH +AMP for WIDTH, then -AMP for WIDTH, then back

    The air may move: --wind HEAD (headwind +), --wind-shear, discrete 1-cos gusts
    (--gust vertical, --gust-u horizontal) and Dryden --turbulence (--seed N repeats a
    flight); aerodynamics then use the air-relative velocity, navigation the ground-relative
    one (docs/wind.md).

    The run stops at ground contact (h = 0) or when the state leaves the model (V below
    5 ft/s, |alpha| above 60 deg), and says when (exit 0); exit 1 if the integration
    fails, the model is stiff (step size below 1e-5 s), or the run would take more than
    300000 derivative evaluations. With --altitude the ISA density follows h along the
    flight. Outputs: --csv FILE ('-' for stdout) and --png replace existing files; every
    path is checked before the run, and nothing is written if it fails.

    Lists and ranges (a,b,c or START:STOP:STEP, units allowed) in --throttle, --speed,
    --elevator, --gamma, --x-cm, a --perturb value (alpha=0:2:0.5), an input's amplitude
    (step:0:2:0.5deg@2s) or --set KEY=... fly every combination as one batched array
    integration, each flight with its own steps and events, through the same --wind,
    --wind-shear, gusts and --schedule as a single flight (a gust's length flown at that
    flight's starting airspeed) and the same --turbulence seed for every flight (drawn once
    and printed when --seed is not given; each flight meets that frozen field at its own
    airspeed). --x-cm or --set mass.x_cm=LIST|RANGE stays one batch; any other swept --set
    key builds one aircraft per value and one batch each. A flight without a result (no
    trim, a start outside the model, the state left the model, the integration failed)
    gets solved false and its reason in its row, the others fly on; exit 0 with a warning
    naming them, exit 1 if no flight has a result. Output: a summary row per flight (table,
    --json rows, --csv FILE), --csv DIR/ one time history per flight (named by its values),
    --png DIR flights.png (alpha, q, theta, V, h of every flight).

    --pivot integrates J alpha'' - qbar S cbar^2/2V CM_alphadot alpha' - qbar S cbar CM(alpha) = 0
    at a fixed --speed for every --x-cm pivot position together, and classifies each:
    oscillates about alpha_e (O ahead of the aerodynamic centre), diverges (behind), neutral.

    Examples:

        aerotool simulate cessna182 --throttle 100 --duration 300 --png flight/ --csv flight.csv

        aerotool simulate cessna182 --throttle 100 --elevator-input doublet:1deg@2s,1s

        aerotool simulate cessna182 --glide --elevator 0 --perturb alpha=2 --height 8000

        aerotool simulate cessna182 --initial V=150,alpha=2,theta=0,h=5000 --throttle 0 --elevator 0

        aerotool simulate transport --x-cm -0.25 --throttle 0.3 --throttle-input step:0.05@10s --json

        aerotool simulate cessna182 --throttle 100 --gust 1-cos:15ft/s@5s,300ft --csv gust.csv

        aerotool simulate cessna182 --throttle 100 --turbulence moderate --seed 7 --png rough/

        aerotool simulate cessna182 --throttle 100 --perturb alpha=1 --set mass.x_cm=-0.1:0.1:0.002 --png cg/

        aerotool simulate cessna182 --throttle 80:160:20 --x-cm 0,0.1 --gust 1-cos:15ft/s@5s,300ft

        aerotool simulate transport --pivot --speed 400 --x-cm 0.25,0,-0.2588,-0.5 --png pivot.png

        aerotool simulate transport --pivot --speed 400 --x-cm 0.25 --set aero.CM_alphadot=-22 --json
    """
    opts = SimulateOptions(
        run=RunOptions(aircraft, x_cm, sets or [], altitude, density, duration, dt),
        trim=TrimOptions(throttle, speed, glide, elevator, gamma, moment),
        flight=FlightOptions(initial, perturb, height, elevator_input or [], throttle_input or [], schedule, z_cm,
                             AirOptions(wind, wind_shear, gust or [], gust_u or [], turbulence, seed)),
        pivot=PivotOptions(pivot, alpha0, rate0),
        outputs=OutputOptions(csv, png, json),
    )
    if opts.pivot.on:
        from aerotool.cli.pivot import run_pivot

        air = opts.flight.air
        if air.given or air.turbulence is not None or air.seed is not None:
            raise InputError("--pivot: --wind, --wind-shear, --gust, --gust-u, --turbulence and --seed are for free "
                             "flight (the pivoted model has a fixed wind speed, --speed)")

        run_pivot(opts)
        return
    if is_batch(opts):
        _run_batch(opts)
        return
    outputs = flight_plan(opts.outputs, run_inputs(opts))
    run = flight_run(opts)
    from aerotool.core.simulate import simulate as fly
    from aerotool.output.progress import progress_bar

    with progress_bar("simulating", "s") as progress:
        tr = fly(run.ac, run.start, run.inputs, run.duration_s, run.dt_s, run.exact_moment, progress, wind=run.wind)
    _render(tr, outputs, opts)


def _render(tr: Trajectory, outputs: Plan, opts: SimulateOptions) -> None:
    """Warnings on stderr; every output rendered to memory, then written; then the tables or JSON."""
    from aerotool.output.console import info, warn
    from aerotool.output.files import csv_bytes, write_all
    from aerotool.output.render import show
    from aerotool.output.simulate_view import flight_columns, flight_record, flight_tables

    for w in (*(tr.trim.warnings if tr.trim is not None else ()), *tr.warnings):
        warn(w)
    if tr.trim is not None and tr.trim.static_margin < 0 and not opts.flight.disturbed:
        warn("the run starts exactly at a statically unstable trim and nothing disturbs it, so it stays there; "
             "add --perturb alpha=0.1 (or an input) to see it diverge")
    turbulence = tr.wind.turbulence if tr.wind is not None else None
    if turbulence is not None and opts.flight.air.seed is None:
        info(f"turbulence seed {turbulence.seed} (repeat this flight with --seed {turbulence.seed})")
    stop = tr.stopped
    if stop is not None:
        (warn if stop.left_model else info)(stop.message)
    contents: dict[str, bytes | dict[str, bytes]] = {}
    if outputs.target("--csv") is not None:
        contents["--csv"] = csv_bytes(*flight_columns(tr))
    if outputs.target("--png") is not None:
        from aerotool.output.simulate_figures import flight_figures

        contents["--png"] = flight_figures(tr)
    write_all(outputs, contents)
    if not outputs.uses_stdout:
        show(tr, opts.outputs.json, flight_record, flight_tables)


def _batch_plan(o: OutputOptions, inputs: tuple[str, ...] = ()) -> Plan:
    """--csv FILE (one row per flight) or DIR/ (one time history per flight), --png DIR (the overlay)."""
    import os

    from aerotool.cli.simulate_options import BATCH_FIGURE, folder_target, outputs_plan
    from aerotool.output.files import Target

    csv = None
    if o.csv is not None:
        is_dir = o.csv.endswith(("/", os.sep)) or os.path.isdir(o.csv)
        csv = folder_target("--csv", o.csv, ()) if is_dir else Target("--csv", o.csv)
    png = None if o.png is None else folder_target("--png", o.png, (BATCH_FIGURE,))
    return outputs_plan([csv, png], o.json, (BATCH_FIGURE,), inputs)


def _run_batch(opts: SimulateOptions) -> None:
    """Every combination of the lists and ranges: one batched integration per aircraft variant, then the outputs."""
    from aerotool.core.batch_flight import simulate_batch
    from aerotool.output.progress import progress_bar

    outputs = _batch_plan(opts.outputs, run_inputs(opts))
    run = batch_run(opts)
    flights: list[tuple[dict[str, float], Trajectory | Exception]] = []
    with progress_bar("simulating", "s") as progress:
        for ac, starts, inputs, xs, values in run.groups:
            result = simulate_batch(ac, starts, inputs, xs, run.duration_s, run.dt_s, run.exact_moment, progress,
                                    wind=run.wind)
            flights += list(zip(values, result, strict=True))
    _batch_messages(run, flights, opts)
    _render_batch(run, flights, outputs, opts)


def _batch_messages(run: BatchRun, flights: list[tuple[dict[str, float], Trajectory | Exception]],
                    opts: SimulateOptions) -> None:
    """On stderr: the flights without a result (by their values), the flights with warnings, the turbulence seed."""
    from aerotool.cli.ranges import NAMED_ROWS
    from aerotool.output.console import info, warn
    from aerotool.output.simulate_view import end_text, flight_failure, flight_label

    failed = [f"{flight_label(v)}: {end_text(tr)}" for v, tr in flights if flight_failure(tr) is not None]
    if failed:
        named = "; ".join(failed[:NAMED_ROWS]) + ("; ..." if len(failed) > NAMED_ROWS else "")
        warn(f"{len(failed)} of {len(flights)} flights have no result ({named}); each row's reason says why")
    warned = [(v, tr) for v, tr in flights
              if isinstance(tr, Trajectory) and (tr.warnings or (tr.trim is not None and tr.trim.warnings))]
    if warned:
        v, tr = warned[0]
        first = (*(tr.trim.warnings if tr.trim is not None else ()), *tr.warnings)[0]
        warn(f"{len(warned)} of {len(flights)} flights have warnings (each row's warnings); the first "
             f"({flight_label(v)}): {first}")
    turbulence = run.wind.turbulence if run.wind is not None else None
    if turbulence is not None and opts.flight.air.seed is None:
        info(f"turbulence seed {turbulence.seed}, the same for every flight (repeat them with --seed "
             f"{turbulence.seed})")


def _render_batch(run: BatchRun, flights: list[tuple[dict[str, float], Trajectory | Exception]], outputs: Plan,
                  opts: SimulateOptions) -> None:
    """Every output rendered to memory, then written; the JSON or the table; exit 1 if no flight has a result."""
    from aerotool.output.files import csv_bytes, emit_json, write_all
    from aerotool.output.simulate_view import (
        batch_columns,
        batch_record,
        batch_tables,
        flight_columns,
        flight_file_name,
    )

    ac = run.groups[0][0]
    flown = [(v, tr) for v, tr in flights if isinstance(tr, Trajectory)]
    contents: dict[str, bytes | dict[str, bytes]] = {}
    target = outputs.target("--csv")
    if target is not None:
        if target.kind == "dir":
            contents["--csv"] = {flight_file_name(v): csv_bytes(*flight_columns(tr)) for v, tr in flown}
        else:
            contents["--csv"] = csv_bytes(*batch_columns(run.keys, flights))
    if outputs.target("--png") is not None and flown:
        from aerotool.cli.simulate_options import BATCH_FIGURE
        from aerotool.output.simulate_figures import batch_figure

        contents["--png"] = {BATCH_FIGURE: batch_figure(ac.name, flights, run.keys, run.headers)}
    write_all(outputs, contents)
    if not outputs.uses_stdout:
        if opts.outputs.json:
            emit_json(batch_record(ac.name, run.keys, flights, run.duration_s, run.dt_s,
                                   ac.propulsion.throttle_unit))
        else:
            batch_tables(ac.name, run.keys, flights, run.headers)
    _none_solved(flights)


def _none_solved(flights: list[tuple[dict[str, float], Trajectory | Exception]]) -> None:
    """Exit 1 (or 2 for starts outside the model) when no flight has a result: the first one's reason."""
    from aerotool.core.errors import AerotoolError, NoSolutionError
    from aerotool.output.simulate_view import flight_failure, flight_label

    reasons = [flight_failure(tr) for _, tr in flights]
    if any(r is None for r in reasons):
        return
    kinds = {type(tr) for _, tr in flights}
    kind: type[AerotoolError] = NoSolutionError  # mixed reasons, no trim, or every flight left the model
    if len(kinds) == 1 and issubclass(first := kinds.pop(), AerotoolError):
        kind = first  # every flight failed alike: its exit code (2 for starts outside the model)
    raise kind(f"none of the {len(flights)} flights has a result; the first ({flight_label(flights[0][0])}): "
               f"{reasons[0]}")


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("simulate")(simulate)
