"""``aerotool coeffs``: coefficient curves over alpha (exercises 14 and 16 (a)-(k))."""

from __future__ import annotations

import numpy as np
import typer

from aerotool.cli import common, options, parsing
from aerotool.core.curves import coefficient_table
from aerotool.model import units as u
from aerotool.output.files import check_writable


def coeffs(
    aircraft: options.AircraftArg,
    alpha: options.AlphaRangeOpt = "-5:20:0.5",
    x_cm: options.XcmListOpt = None,
    z_cm: options.ZcmOpt = None,
    elevator: options.ElevatorZeroOpt = "0",
    sets: options.SetOpt = None,
    csv: options.CsvOpt = None,
    png: options.PngFileOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """CL, CD, L/D, CX, CZ, CM about R and about each x, x_cp and CMalpha_cp over alpha.

    CM is given about each --x-cm point both exactly (3.17) and approximately (3.20);
    x_cp (3.22) is dropped where |x_cp| > 5 cbar (CL near 0).

    Examples:

        aerotool coeffs transport --x-cm 0.25,0,-0.2588,-0.5 --png coeffs.png --csv coeffs.csv

        aerotool coeffs cessna182 --alpha -4:16:1 --x-cm 0.25,0,-0.139,-0.25 --json
    """
    for path, option in ((csv, "--csv"), (png, "--png")):
        if path is not None:
            check_writable(path, option)
    ac, _ = common.load(aircraft, sets)
    alphas = parsing.values("--alpha", alpha, u.ANGLE, "deg")
    xs = np.array([ac.x_cm]) if x_cm is None else parsing.values("--x-cm", x_cm)
    z = ac.z_cm if z_cm is None else parsing.number("--z-cm", z_cm)
    result = coefficient_table(ac, alphas, xs, z, parsing.angle_rad("--elevator", elevator))
    # draw first, write after: a failure while plotting leaves no CSV behind
    png_bytes = None
    if png is not None:
        from aerotool.output.coeffs_figure import render_coefficient_sheet

        png_bytes = render_coefficient_sheet(result)
    if csv is not None:
        from aerotool.output.files import write_csv
        from aerotool.output.records import coefficient_columns

        write_csv(csv, *coefficient_columns(result))
    if png is not None and png_bytes is not None:
        from aerotool.output.files import write_atomic

        write_atomic(png, png_bytes)
    from aerotool.output.records import coefficient_record
    from aerotool.output.render import show
    from aerotool.output.tables import coefficient_tables

    show(result, json, coefficient_record, coefficient_tables)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("coeffs")(coeffs)
