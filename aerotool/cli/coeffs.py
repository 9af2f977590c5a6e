"""``aerotool coeffs``: coefficient curves over alpha (exercises 14 and 16 (a)-(k)).

With ``--set KEY=LIST|RANGE`` every aircraft variant (every combination of the swept
values, :func:`aerotool.cli.ranges.load_variants`) gets its whole alpha table: JSON rows
of one coefficient record each, a CSV row per variant and alpha, one overlaid sheet.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import typer
from numpy.typing import NDArray

from aerotool.cli import common, options, parsing, ranges
from aerotool.core.aircraft import Aircraft
from aerotool.core.curves import coefficient_table
from aerotool.core.errors import InputError
from aerotool.core.results import CoefficientTable
from aerotool.model import units as u
from aerotool.output.files import FIGURE_SUFFIXES, Plan, Target, plan, write_all


@dataclass(frozen=True)
class _Points:
    """The alphas, the moment points given on the command line (None: each variant's mass centre), the elevator."""

    alpha_rad: NDArray[np.float64]
    x: NDArray[np.float64] | None
    z: float | None
    elevator_rad: float

    def table(self, ac: Aircraft) -> CoefficientTable:
        """The coefficient table of one aircraft variant (its own x_cm, z_cm unless --x-cm, --z-cm)."""
        xs = np.array([ac.x_cm]) if self.x is None else self.x
        z = ac.z_cm if self.z is None else self.z
        common.check_cm("--x-cm", float(np.max(np.abs(xs))))
        common.check_cm("--z-cm", z)
        return coefficient_table(ac, self.alpha_rad, xs, z, self.elevator_rad)


def _points(alpha: str, x_cm: str | None, z_cm: str | None, elevator: str) -> _Points:
    """The options of the alpha tables, read and checked."""
    alphas = parsing.values("--alpha", alpha, u.ANGLE, "deg")
    if not np.all(np.abs(alphas) <= np.pi):
        worst = float(alphas[np.argmax(np.abs(alphas))]) * 180.0 / np.pi
        raise InputError(f"--alpha: expected angles of attack within +-180 deg, got {worst:g} deg")
    xs = None if x_cm is None else parsing.values("--x-cm", x_cm)
    z = None if z_cm is None else parsing.number("--z-cm", z_cm)
    return _Points(alphas, xs, z, parsing.angle_rad("--elevator", elevator))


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
    x_cp (3.22) is dropped where |x_cp| > 5 cbar (CL near 0). --set KEY=LIST|RANGE gives
    the whole table for every combination of values: --json rows, a --csv row per
    combination and alpha, the curves overlaid on --png.

    Examples:

        aerotool coeffs transport --x-cm 0.25,0,-0.2588,-0.5 --png coeffs.png --csv coeffs.csv

        aerotool coeffs cessna182 --alpha -4:16:1 --x-cm 0.25,0,-0.139,-0.25 --json

        aerotool coeffs cessna182 --csv - | head -3

        aerotool coeffs cessna182 --set aero.k=0.04:0.07:0.01 --png polars.png
    """
    outputs = plan([None if csv is None else Target("--csv", str(csv)),
                    None if png is None else Target("--png", str(png), suffixes=FIGURE_SUFFIXES)],
                   json_on_stdout=json, inputs=(aircraft,))
    variants = ranges.load_variants(aircraft, sets)
    points = _points(alpha, x_cm, z_cm, elevator)
    if variants.axes:
        _variant_tables(variants, points, outputs, json)
        return
    ac = variants.aircraft[0]
    result = points.table(ac)
    write_all(outputs, _render(result, outputs, ac.limits.alpha_rad))
    if outputs.uses_stdout:
        return  # the CSV went to stdout: no table after it
    from aerotool.output.records import coefficient_record
    from aerotool.output.render import show
    from aerotool.output.tables import coefficient_tables

    show(result, json, coefficient_record, coefficient_tables)


def _render(result: CoefficientTable, outputs: Plan, alpha_limits_rad: tuple[float, float]) -> dict[str, bytes]:
    """Every file output in memory (the sheet first: a plotting failure leaves nothing written)."""
    rendered: dict[str, bytes] = {}
    png = outputs.target("--png")
    if png is not None:
        from aerotool.output.coeffs_figure import render_coefficient_sheet
        from aerotool.output.figures import figure_format

        rendered["--png"] = render_coefficient_sheet(result, figure_format(png.path), alpha_limits_rad=alpha_limits_rad)
    if outputs.target("--csv") is not None:
        from aerotool.output.files import csv_bytes
        from aerotool.output.records import coefficient_columns

        rendered["--csv"] = csv_bytes(*coefficient_columns(result))
    return rendered


def _variant_tables(variants: ranges.Variants, points: _Points, outputs: Plan, json: bool) -> None:
    """One alpha table per combination of the swept --set values: JSON rows, CSV rows, the overlaid sheet."""
    from aerotool.output import coeffs_rows as view

    tables = [points.table(ac) for ac in variants.aircraft]
    axes = variants.axes
    swept = view.SweptTables(variants.aircraft[0].name, tuple(a.key for a in axes), tuple(a.label for a in axes),
                             tuple(s.values for s in variants.sets), tuple(tables))
    rendered: dict[str, bytes] = {}
    png = outputs.target("--png")
    if png is not None:
        from aerotool.output.coeffs_figure import render_variant_sheet
        from aerotool.output.figures import figure_format

        rendered["--png"] = render_variant_sheet(swept, figure_format(png.path),
                                                 alpha_limits_rad=variants.aircraft[0].limits.alpha_rad)
    if outputs.target("--csv") is not None:
        rendered["--csv"] = view.variant_csv(swept)
    write_all(outputs, rendered)
    if outputs.uses_stdout:
        return
    if json:
        from aerotool.output.files import emit_json

        emit_json(view.variant_json(swept))
    else:
        view.variant_tables(swept)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("coeffs")(coeffs)
