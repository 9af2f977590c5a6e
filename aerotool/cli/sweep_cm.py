"""``aerotool sweep-cm``: trim at each mass-centre position (exercises 16 (l)-(o), 19 (b))."""

from __future__ import annotations

import sys

import typer

from aerotool.cli import common, options, parsing
from aerotool.cli.trim_options import TrimOptions, trim_spec
from aerotool.core.sweep import full_sweep, static_sweep
from aerotool.output.files import check_writable


def sweep_cm(
    aircraft: options.AircraftArg,
    x_cm: options.XcmRangeOpt,
    elevator: options.ElevatorOpt = None,
    throttle: options.ThrottleOpt = None,
    speed: options.SpeedOpt = None,
    glide: options.GlideOpt = False,
    gamma: options.GammaOpt = None,
    moment: options.MomentOpt = options.Moment.approx,
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    csv: options.CsvOpt = None,
    png: options.PngFileOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """Trim at every x_cm of a list or START:STOP:STEP range.

    Without --throttle, --speed, --glide or --gamma: the notes' static trim
    (thrust moment 0, elevator fixed, default 0): alpha_e from CM(alpha_e) = 0 about the
    cm, with CL, CD, CL/CD there; no trim at the neutral point. With them: the full
    trim of `trim` at each x_cm (adds V, gamma, elevator, throttle).

    Examples:

        aerotool sweep-cm cessna182 --x-cm -0.3:0.3:0.01 --png sweep.png

        aerotool sweep-cm transport --x-cm -0.4:0.1:0.01 --throttle 0.3 --csv sweep.csv
    """
    for path, option in ((csv, "--csv"), (png, "--png")):
        if path is not None:
            check_writable(path, option)
    ac, h_ft = common.load(aircraft, sets, None, None, altitude, density)
    xs = parsing.values("--x-cm", x_cm)
    if throttle is None and speed is None and not glide and gamma is None:
        el = 0.0 if elevator is None else parsing.angle_rad("--elevator", elevator)
        result = static_sweep(ac, xs, el, moment == options.Moment.exact)
    else:
        spec = trim_spec(ac, TrimOptions(throttle, speed, glide, elevator, gamma, moment))
        result = full_sweep(ac, spec, xs, h_ft, progress=_progress_bar() if xs.size > 4000 else None)
    from aerotool.output import sweep_view
    from aerotool.output.console import warn

    if not (result.n_solutions > 0).all():
        missing = int((result.n_solutions == 0).sum())
        warn(f"no trim at {missing} of {xs.size} x_cm points: {result.no_trim_reason}")
    if (result.static_margin <= 0).any():
        warn(f"x_cm at or behind the neutral point ({result.x_np:.4f} cbar) give statically unstable trims")
    png_bytes = sweep_view.render_sweep_figure(result) if png is not None else None  # draw before writing
    if csv is not None:
        from aerotool.output.files import write_csv

        write_csv(csv, *sweep_view.sweep_columns(result))
    if png is not None and png_bytes is not None:
        from aerotool.output.files import write_atomic

        write_atomic(png, png_bytes)
    if json:
        from aerotool.output.files import emit_json

        emit_json(sweep_view.sweep_record(result))
    else:
        sweep_view.sweep_table(result)


def _progress_bar():  # type: ignore[no-untyped-def]
    """A progress callback on stderr, only when stderr is a terminal."""
    if not sys.stderr.isatty():
        return None

    def report(done: int, total: int) -> None:
        sys.stderr.write(f"\raerotool: trimmed {done}/{total} x_cm points")
        if done == total:
            sys.stderr.write("\n")
        sys.stderr.flush()

    return report


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("sweep-cm")(sweep_cm)
