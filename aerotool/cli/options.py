"""Options shared by several commands, defined once."""

from __future__ import annotations

from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer


class Units(str, Enum):
    """The units results are shown in (never how inputs are read)."""

    imperial = "imperial"
    si = "si"


def _use_units(ctx: typer.Context, value: Units) -> Units:
    """Set the display units: the option, else ``AEROTOOL_UNITS``, else imperial.

    The environment variable is read here as well as by click's ``envvar``, because typer
    0.26 (the lowest version allowed) passes the default instead.
    """
    import os

    from aerotool.output.units import ENV, SYSTEMS, use

    source = ctx.get_parameter_source("units")
    if source is not None and source.name == "DEFAULT" and os.environ.get(ENV):
        chosen = os.environ[ENV].strip().lower()
        if chosen not in SYSTEMS:
            raise typer.BadParameter(f"{ENV}={os.environ[ENV]!r}: expected one of {', '.join(SYSTEMS)}")
        value = Units(chosen)
    use(value.value)
    return value


UnitsOpt = Annotated[
    Units,
    typer.Option(
        "--units",
        envvar="AEROTOOL_UNITS",
        callback=_use_units,
        expose_value=False,
        is_eager=True,
        case_sensitive=False,
        help="Show results in imperial (ft, lb, slug, hp) or si (m, N, kg, kW) units: tables, plots, CSV and "
             "JSON keys (V_ft_s becomes V_m_s). Inputs are read as always: a bare number keeps its default unit.",
    ),
]
"""``--units``: added to every command by :func:`aerotool.cli.app` (see :func:`units_option`)."""


def units_option() -> object:
    """The click parameter of ``--units``, built once from :data:`UnitsOpt` through typer's public API."""
    probe = typer.Typer()

    @probe.command()
    def _probe(units: UnitsOpt = Units.imperial) -> None:  # pragma: no cover - never called
        """Carries the option."""

    return typer.main.get_command(probe).params[0]


class Moment(str, Enum):
    """How the pitching moment is transferred from R to the mass centre."""

    approx = "approx"
    exact = "exact"


def complete_aircraft(incomplete: str) -> list[str]:
    """Shell completion of AIRCRAFT: the bundled names, then YAML files matching what was typed."""
    import glob

    from aerotool.model.bundled import bundled_names

    names = [n for n in bundled_names() if n.startswith(incomplete)]
    files = sorted(glob.glob(glob.escape(incomplete) + "*.y*ml")) + sorted(
        p + "/" for p in glob.glob(glob.escape(incomplete) + "*") if Path(p).is_dir()
    )
    return names + files


AircraftArg = Annotated[
    str,
    typer.Argument(
        metavar="AIRCRAFT",
        help="Aircraft YAML file, or the name of a bundled one (see 'aerotool aircraft list').",
        show_default=False,
        autocompletion=complete_aircraft,
    ),
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print exactly one JSON object on stdout.")]
CsvOpt = Annotated[
    Optional[str],
    typer.Option("--csv", metavar="FILE",
                 help="Write the results as CSV ('-' for stdout; an existing file is replaced)."),
]
PngFileOpt = Annotated[
    Optional[str],
    typer.Option("--png", metavar="FILE",
                 help="Save the plots: .png, .svg or .pdf by the name's ending (an existing file is replaced)."),
]
SetOpt = Annotated[
    Optional[list[str]],
    typer.Option(
        "--set",
        metavar="KEY=VALUE",
        help="Override an aircraft-file value, with units if you like: --set aero.CM_alphadot=-22. A list or "
             "START:STOP:STEP sweeps it, one result per combination, where the command takes ranges (coeffs, "
             "neutral-point, trim, sweep-cm, simulate, linearize, handling, response). Repeatable.",
    ),
]
XcmListOpt = Annotated[
    Optional[str],
    typer.Option(
        "--x-cm",
        metavar="LIST|START:STOP:STEP",
        help="Mass-centre position(s), fraction of cbar, + forward of R (default: the file's).",
    ),
]
XcmRangeOpt = Annotated[
    str,
    typer.Option(
        "--x-cm",
        metavar="START:STOP:STEP|LIST",
        help="Mass-centre positions to sweep, fractions of cbar, + forward of R (e.g. -0.3:0.3:0.01).",
        show_default=False,
    ),
]
XcmOpt = Annotated[
    Optional[str],
    typer.Option(
        "--x-cm", metavar="X", help="Mass-centre position, fraction of cbar, + forward of R (default: the file's)."
    ),
]
ZcmOpt = Annotated[
    Optional[str],
    typer.Option("--z-cm", metavar="Z", help="Mass centre below R, fraction of cbar (default: the file's)."),
]
MomentOpt = Annotated[
    Moment,
    typer.Option("--moment", help="Moment transfer to the cm: approx CM_R - CL x (3.20) or exact (3.17)."),
]
ElevatorOpt = Annotated[
    Optional[str],
    typer.Option("--elevator", metavar="ANGLE", help="Elevator deflection, deg unless a unit is given (0.02rad)."),
]
ElevatorZeroOpt = Annotated[
    str, typer.Option("--elevator", metavar="ANGLE", help="Elevator deflection, deg unless a unit is given (0.02rad).")
]
AltitudeOpt = Annotated[
    Optional[str],
    typer.Option(
        "--altitude", metavar="H", help="Fly in the ISA atmosphere at this height (ft unless a unit is given)."
    ),
]
DensityOpt = Annotated[
    Optional[str],
    typer.Option("--density", metavar="RHO", help="Constant air density (slug/ft^3 unless a unit is given)."),
]
ThrottleOpt = Annotated[
    Optional[str],
    typer.Option("--throttle", metavar="T", help="Throttle: engine power in hp (power model) or 0..1 (thrust model)."),
]
SpeedOpt = Annotated[
    Optional[str], typer.Option("--speed", metavar="V", help="Airspeed, ft/s unless a unit is given (90kt, 50m/s).")
]
GammaOpt = Annotated[
    Optional[str], typer.Option("--gamma", metavar="ANGLE", help="Flight-path angle, deg (+ climb); default 0 = level.")
]
AlphaRangeOpt = Annotated[
    str,
    typer.Option("--alpha", metavar="START:STOP:STEP|LIST", help="Angles of attack, deg unless a unit is given."),
]
LoadFactorOpt = Annotated[
    Optional[str],
    typer.Option("--load-factor", metavar="N|LIST|START:STOP:STEP",
                 help="A steady pull-up at the bottom of the manoeuvre: load factor N in g (gamma 0, pitch rate "
                      "q = (N-1) g/V); reports the elevator per g. A list or range gives one row per value. "
                      "Default 1: steady flight."),
]
GlideOpt = Annotated[bool, typer.Option("--glide", help="Gliding trim: throttle 0, elevator fixed (4.18).")]

