"""``aerotool aircraft import-avl``: an aircraft file from AVL's stability-derivative output (``st``)."""

from __future__ import annotations

import re
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from aerotool.cli import options, parsing
from aerotool.core.errors import InputError, ParameterError
from aerotool.model import units as u
from aerotool.model.avl import ImportChoices, ImportedAircraft

_FLAGS = {"control": "--elevator", "cd_min": "--cd-min", "k": "--k", "x_cm": "--x-cm"}
"""The model's parameter names for this command's flags."""


class LengthUnit(str, Enum):
    """The unit of AVL's lengths (AVL itself has none)."""

    m = "m"
    ft = "ft"


RunArg = Annotated[str, typer.Argument(
    metavar="RUN.st", show_default=False,
    help="AVL's stability-derivative output: in AVL's OPER menu, ST then a file name ('-': standard input).")]
OutputOpt = Annotated[str, typer.Option(
    "--output", "-o", metavar="FILE.yaml", show_default=False,
    help="The aircraft file to write ('-' for stdout; an existing file is replaced).")]
WeightOpt = Annotated[Optional[str], typer.Option(
    "--weight", metavar="W", help="Weight (AVL gives none): 2400lb, 10.5kN; lb unless a unit is given.")]
InertiaOpt = Annotated[Optional[str], typer.Option(
    "--pitch-inertia", metavar="J",
    help="Pitch moment of inertia J2 about the cg (AVL gives none): 1300slug*ft^2, 1760kg*m^2; slug*ft^2 unless "
         "a unit is given.")]
LengthUnitOpt = Annotated[Optional[LengthUnit], typer.Option(
    "--length-unit", case_sensitive=False, help="The unit of AVL's lengths (Sref, Cref, Bref, Xref): m or ft.")]
ControlOpt = Annotated[Optional[str], typer.Option(
    "--elevator", metavar="NAME|d01", help="The AVL control that is the elevator, by name or column (default: the "
    "first); the others stay at their run-case deflections.")]
CdMinOpt = Annotated[Optional[str], typer.Option(
    "--cd-min", metavar="CD", help="Minimum drag coefficient CD_min (default: AVL's CDvis).")]
KOpt = Annotated[Optional[str], typer.Option(
    "--k", metavar="K", help="Drag-polar factor k (default: 1/(pi e AR) from AVL's e, Bref and Sref).")]
XcmOpt = Annotated[Optional[str], typer.Option(
    "--x-cm", metavar="X", help="Mass centre, fraction of cbar, + forward of AVL's Xref (default 0: the cg at "
    "Xref); for a cg at AVL's X = Xcg give (Xref - Xcg)/Cref.")]


def _required(option: str, text: str | None, what: str, example: str) -> str:
    if text is None:
        raise InputError(f"{option}: AVL's file gives no {what}; give it, e.g. {option} {example}")
    return text


def _positive(option: str, text: str, dimension: u.Dimension, unit: str) -> float:
    value = parsing.quantity(option, text, dimension, unit)
    if not value > 0:
        raise InputError(f"{option}: expected a positive value, got {text!r}")
    return value


def _not_negative(option: str, text: str | None) -> float | None:
    if text is None:
        return None
    value = parsing.number(option, text)
    if value < 0:
        raise InputError(f"{option}: expected a value of 0 or more, got {text!r}")
    return value


def _choices(weight: str | None, inertia: str | None, length_unit: LengthUnit | None, control: str | None,
             cd_min: str | None, k: str | None, x_cm: str | None) -> ImportChoices:
    """The options read and checked (a missing weight, inertia or length unit is one clear line)."""
    from aerotool.cli.common import check_cm

    weight_lb = _positive("--weight", _required("--weight", weight, "weight", "2400lb"), u.FORCE, "lb")
    inertia_text = _required("--pitch-inertia", inertia, "pitch moment of inertia", "1300slug*ft^2")
    inertia_slug_ft2 = _positive("--pitch-inertia", inertia_text, u.INERTIA, "slug*ft^2")
    if length_unit is None:
        raise InputError("--length-unit: AVL's lengths have no unit; say which they are: --length-unit m or ft")
    x = 0.0 if x_cm is None else parsing.number("--x-cm", x_cm)
    check_cm("--x-cm", x)
    return ImportChoices(weight_lb, inertia_slug_ft2, length_unit.value, control,
                         _not_negative("--cd-min", cd_min), _not_negative("--k", k), x)


def _imported(run: str, choices: ImportChoices) -> ImportedAircraft:
    """Read and convert the AVL file; the model's parameter errors named by this command's flags."""
    from aerotool.model.avl import MAX_ST_BYTES, WHAT, build_import, parse_st
    from aerotool.model.bundled import STDIN_DISPLAY
    from aerotool.model.reading import STDIN, read_text_file

    display = STDIN_DISPLAY if run == STDIN else run
    avl = parse_st(read_text_file(Path(run), display, MAX_ST_BYTES, WHAT), display)
    try:
        return build_import(avl, choices)
    except ParameterError as exc:
        raise InputError(f"{_FLAGS.get(exc.parameter, exc.parameter)}: {exc.detail}") from None


def _checked(text: str, output: str) -> list[str]:
    """The written text read back as an aircraft file (it must validate): its plausibility warnings."""
    from aerotool.model.loader import build_aircraft, parse_tree
    from aerotool.model.plausibility import plausibility_warnings

    return plausibility_warnings(build_aircraft(parse_tree(text, output)))


_SI_UNITS = {"lb": ("N", "force"), "slug*ft^2": ("kg*m^2", "inertia"), "ft^2": ("m^2", "area"), "ft": ("m", "length"),
             "lb*s/ft": ("N*s/m", "")}
"""The imperial units of the written file's values and their SI replacements (the quantity of :mod:`units`)."""
_VALUE_LINE = re.compile(r"^(?P<key>  [A-Za-z_]+: )(?P<num>[-+0-9.eE]+) (?P<unit>lb\*s/ft|slug\*ft\^2|ft\^2|ft|lb)"
                         r"(?: +(?P<comment># .*))?$")


def _in_si(text: str) -> str:
    """The aircraft file with its values in SI units (``weight: 10675.73 N``); comments, AVL's own values, stay."""
    from aerotool.model.aircraft_writer import COMMENT_COLUMN
    from aerotool.output import units

    lines = []
    for line in text.split("\n"):
        m = _VALUE_LINE.match(line)
        if m is not None:
            si, quantity = _SI_UNITS[m["unit"]]
            factor = units.UNITS[quantity].si_per_imperial if quantity else units.N_PER_LB / units.M_PER_FT
            line = f"{m['key']}{float(m['num']) * factor:.15g} {si}"  # 15 digits: reloads to the value as given
            if m["comment"]:
                line = f"{line.ljust(COMMENT_COLUMN - 1)} {m['comment']}"
        lines.append(line)
    return "\n".join(lines)


def import_avl(
    run: RunArg,
    output: OutputOpt,
    weight: WeightOpt = None,
    pitch_inertia: InertiaOpt = None,
    length_unit: LengthUnitOpt = None,
    elevator: ControlOpt = None,
    cd_min: CdMinOpt = None,
    k: KOpt = None,
    x_cm: XcmOpt = None,
    json: options.JsonOpt = False,
) -> None:
    r"""Write an aircraft file from AVL's stability derivatives (OPER command ST).

    CL_alpha, CM_alpha, CL_q, CM_q are AVL's CLa, Cma, CLq, Cmq (per rad; q per
    q cbar/2V), the elevator's derivatives its CLdNN, CmdNN (per deg); CL0 and CM0
    reproduce AVL's CLtot and Cmtot at the run case. R is AVL's Xref, S its Sref,
    cbar its Cref. Drag: --cd-min and --k, else AVL's CDvis, e and Bref.

    AVL gives no weight, inertia, alpha-dot derivatives (set to 0) or propulsion
    (no thrust until you add it). --json prints the values imported. With --units si
    the file's values are written in SI units (N, kg*m^2, m^2, m).

    Examples:

        aerotool aircraft import-avl cruise.st --length-unit ft \
            --weight 2400lb --pitch-inertia 1300 --output plane.yaml

        aerotool aircraft import-avl tx2.st --length-unit m --elevator elevator \
            --weight 10.5kN --pitch-inertia '1760 kg*m^2' --cd-min 0.025 \
            --output tx2.yaml --json
    """
    from aerotool.model.aircraft_writer import aircraft_yaml, import_record
    from aerotool.output.console import info, warn
    from aerotool.output.files import Target, emit_json, plan, write_all
    from aerotool.output.units import is_si

    choices = _choices(weight, pitch_inertia, length_unit, elevator, cd_min, k, x_cm)
    outputs = plan([Target("--output", output, suffixes=(".yaml", ".yml"))], json_on_stdout=json, inputs=(run,))
    imported = _imported(run, choices)
    text = aircraft_yaml(imported)
    if is_si():
        text = _in_si(text)
    for warning in (*imported.warnings, *_checked(text, output)):
        warn(warning)
    write_all(outputs, {"--output": text.encode()})
    if json:
        emit_json(import_record(imported, output))
    elif not outputs.uses_stdout:
        info(f"wrote {output}: {imported.name}, x_np = {imported.x_np:.6g} cbar (+ forward of AVL's Xref)")


def register(app: typer.Typer) -> None:
    """Add the command to an app (the lead registers it in ``aerotool.cli.aircraft`` as ``import-avl``)."""
    app.command("import-avl")(import_avl)
