"""``aerotool linearize``: the linear model about a trim, its eigenvalues and modes (chapter 5)."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from aerotool.cli import common, options
from aerotool.cli.trim_options import TrimOptions, trim_spec
from aerotool.core.linear import check_states
from aerotool.core.linear import linearize as linear_model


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
    Optional[Path], typer.Option("--csv", metavar="DIR", help="Write A.csv, B.csv, eigenvalues.csv into DIR.")
]
MatOpt = Annotated[
    Optional[Path], typer.Option("--mat", metavar="FILE", help="Write A, B, C, D and the names as a MATLAB .mat file.")
]
PngOpt = Annotated[
    Optional[Path], typer.Option("--png", metavar="FILE", help="Plot the eigenvalues in the complex plane.")
]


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
    mat: MatOpt = None,
    png: PngOpt = None,
) -> None:
    """Linear model x' = A x + B u about a trim: A, B, eigenvalues, short period, phugoid.

    The trim options are those of 'aerotool trim'. States: V, alpha, theta, q by default
    (--states V,alpha,theta,q,h adds height); inputs: elevator and throttle. A and B are
    complex-step derivatives of the nonlinear equations (4.16, 4.15), exact to rounding,
    in ft/s, rad, rad/s, ft (--angles deg: degrees; eigenvalues unchanged). Each mode
    gets its natural frequency, damping ratio, period and time to half or double amplitude.

    Examples:

        aerotool linearize cessna182 --throttle 100

        aerotool linearize transport --x-cm -0.25 --throttle 0.3 --json

        aerotool linearize cessna182 --throttle 100 --states V,alpha,theta,q,h

        aerotool linearize cessna182 --throttle 100 --csv model --mat model.mat

        aerotool linearize cessna182 --throttle 100 --png eig.png
    """
    names = check_states(states.split(","))
    from aerotool.output.files import check_writable
    from aerotool.output.linear_view import check_csv_dir

    if csv is not None:
        check_csv_dir(csv)
    for path, option in ((mat, "--mat"), (png, "--png")):
        if path is not None:
            check_writable(path, option)
    ac, h_ft = common.load(aircraft, sets, x_cm, None, altitude, density)
    spec = trim_spec(ac, TrimOptions(throttle, speed, glide, elevator, gamma, moment))
    model = linear_model(ac, spec, h_ft, names, angles.value)
    from aerotool.output.console import warn

    for w in model.trim.warnings:
        warn(w)
    if csv is not None:
        from aerotool.output.linear_view import write_linear_csv

        write_linear_csv(model, csv)
    if mat is not None:
        from aerotool.output.linear_view import write_mat

        write_mat(model, mat)
    if png is not None:
        from aerotool.output.linear_figure import save_eigenvalue_figure

        save_eigenvalue_figure(model, png)
    from aerotool.output.linear_view import linear_record, linear_tables
    from aerotool.output.render import show

    show(model, json, linear_record, linear_tables)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("linearize")(linearize)
