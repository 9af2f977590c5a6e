"""``aerotool trim``: the equilibrium of the longitudinal equations (4.17)."""

from __future__ import annotations

import typer

from aerotool.cli import common, options
from aerotool.cli.trim_options import TrimOptions, trim_spec
from aerotool.core.trim import trim as solve_trim


def trim(
    aircraft: options.AircraftArg,
    throttle: options.ThrottleOpt = None,
    speed: options.SpeedOpt = None,
    glide: options.GlideOpt = False,
    elevator: options.ElevatorOpt = None,
    gamma: options.GammaOpt = None,
    x_cm: options.XcmOpt = None,
    z_cm: options.ZcmOpt = None,
    moment: options.MomentOpt = options.Moment.approx,
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """Trim: fix two of speed, flight-path angle, elevator, throttle; solve for alpha and the rest.

    One of --throttle, --speed or --elevator alone means level flight (gamma = 0);
    --glide is throttle 0 (elevator 0 unless given). Every equilibrium in alpha
    -20..40 deg is found; the one a pilot would fly is reported, the others are listed.
    Exit 1 with the reason when there is none.

    Examples:

        aerotool trim cessna182 --throttle 100

        aerotool trim cessna182 --glide --elevator 0

        aerotool trim transport --x-cm -0.25 --throttle 0.3 --json

        aerotool trim cessna182 --speed 120kt --gamma 3
    """
    ac, h_ft = common.load(aircraft, sets, x_cm, z_cm, altitude, density)
    spec = trim_spec(ac, TrimOptions(throttle, speed, glide, elevator, gamma, moment))
    result = solve_trim(ac, spec, h_ft)
    from aerotool.output import trim_view
    from aerotool.output.render import show

    show(result, json, trim_view.trim_record, trim_view.trim_table, result.warnings)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("trim")(trim)
