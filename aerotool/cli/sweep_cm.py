"""``aerotool sweep-cm``: trim at each mass-centre position (exercises 16 (l)-(o), 19 (b))."""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from typing import Annotated

import typer

from aerotool.cli import common, options, parsing
from aerotool.cli.trim_options import TrimOptions, trim_spec
from aerotool.core.errors import InputError
from aerotool.core.sweep import full_sweep, static_sweep
from aerotool.output.files import check_writable

StabilityOpt = Annotated[
    bool,
    typer.Option("--stability", help="Add the linear model's largest eigenvalue real part and the dynamic "
                 "stability boundary (needs --throttle or --speed)."),
]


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
    stability: StabilityOpt = False,
    csv: options.CsvOpt = None,
    png: options.PngFileOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """Trim at every x_cm of a list or START:STOP:STEP range.

    Without --throttle, --speed, --glide or --gamma: the notes' static trim
    (thrust moment 0, elevator fixed, default 0): alpha_e from CM(alpha_e) = 0 about the
    cm, with CL, CD, CL/CD there; no trim at the neutral point. With them: the full
    trim of `trim` at each x_cm (adds V, gamma, elevator, throttle).
    --stability (with a flight condition) adds, per x_cm, the largest real part of the
    linear model's eigenvalues and the dynamic stability boundary found by bisection;
    with --png it also writes NAME-stability.png beside the sheet.

    Examples:

        aerotool sweep-cm cessna182 --x-cm -0.3:0.3:0.01 --png sweep.png

        aerotool sweep-cm transport --x-cm -0.4:0.1:0.01 --throttle 0.3 --csv sweep.csv

        aerotool sweep-cm transport --x-cm -0.4:0.1:0.01 --throttle 0.3 --stability --png sweep.png
    """
    for path, option in ((csv, "--csv"), (png, "--png")):
        if path is not None:
            check_writable(path, option)
    ac, h_ft = common.load(aircraft, sets, None, None, altitude, density)
    xs = parsing.values("--x-cm", x_cm)
    common.check_cm("--x-cm", float(max(abs(xs.min()), abs(xs.max()))))
    stab = None
    if throttle is None and speed is None and not glide and gamma is None:
        if stability:
            raise InputError("--stability needs a flight condition to linearize about: add --throttle or --speed")
        el = 0.0 if elevator is None else parsing.angle_rad("--elevator", elevator)
        result = static_sweep(ac, xs, el, moment == options.Moment.exact)
    else:
        spec = trim_spec(ac, TrimOptions(throttle, speed, glide, elevator, gamma, moment))
        result = full_sweep(ac, spec, xs, h_ft, progress=_progress_bar() if xs.size > 4000 else None)
        if stability:
            from aerotool.core.linear import stability_sweep

            stab = stability_sweep(ac, spec, xs, h_ft)
    from aerotool.output import sweep_view
    from aerotool.output.console import info, warn

    if not (result.n_solutions > 0).all():
        missing = int((result.n_solutions == 0).sum())
        warn(f"no trim at {missing} of {xs.size} x_cm points: {result.no_trim_reason}")
    beyond = result.beyond_alpha_limits
    if beyond.any():
        lo, hi = (math.degrees(v) for v in result.alpha_limits_rad)
        warn(f"{int(beyond.sum())} of {xs.size} trims have alpha outside the aircraft's limits [{lo:g}, {hi:g}] deg "
             f"(x_cm {result.x_cm[beyond].min():.4g} .. {result.x_cm[beyond].max():.4g}): beyond stall, the linear "
             "lift model does not hold there")
    if (result.static_margin <= 0).any():
        warn(f"x_cm at or behind the neutral point ({result.x_np:.4f} cbar) give statically unstable trims")
    png_bytes = sweep_view.render_sweep_figure(result) if png is not None else None  # draw before writing
    if csv is not None:
        from aerotool.output.files import write_csv

        header, columns = sweep_view.sweep_columns(result)
        if stab is not None:
            header = [*header, "max_real_rad_s", "dynamically_stable"]
            columns = [*columns, stab.max_real_rad_s, stab.stable]
        write_csv(csv, header, columns)
    if png is not None and png_bytes is not None:
        from aerotool.output.files import write_atomic

        write_atomic(png, png_bytes)
        if stab is not None:
            from aerotool.output.stability_figure import save_stability_figure

            extra = png.with_name(f"{png.stem}-stability{png.suffix or '.png'}")
            save_stability_figure(stab, extra)
            info(f"stability plot written to {extra}")
    if stab is not None:
        if stab.boundary_x_cm == stab.boundary_x_cm:
            info(f"dynamic stability boundary at x_cm = {stab.boundary_x_cm:.5f} cbar "
                 f"(neutral point {stab.x_np:.5f} cbar); aft of it the aircraft is dynamically unstable")
        else:
            warn("no dynamic stability boundary inside the swept x_cm range")
    if json:
        from aerotool.output.files import emit_json

        record = sweep_view.sweep_record(result)
        if stab is not None:
            from aerotool.output.linear_view import stability_record

            record["stability"] = stability_record(stab)
        emit_json(record)
    else:
        sweep_view.sweep_table(result, stab)


def _progress_bar() -> Callable[[int, int], None] | None:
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
