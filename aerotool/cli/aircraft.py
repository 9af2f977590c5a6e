"""``aerotool aircraft list|show|validate``: the bundled aircraft and file checking."""

from __future__ import annotations

import typer

from aerotool.cli import options

app = typer.Typer(
    help="List, show and validate aircraft files.",
    epilog="Examples:  aerotool aircraft list  |  aerotool aircraft show transport  |  "
    "aerotool aircraft validate my_plane.yaml",
    no_args_is_help=True,
    rich_markup_mode="markdown",
)


@app.command("list")
def list_(json: options.JsonOpt = False) -> None:
    """List the bundled aircraft (usable by name in every command).

    Example:

        aerotool aircraft list
    """
    from aerotool.model.bundled import bundled_names, bundled_path
    from aerotool.model.loader import load_aircraft

    rows = [(n, load_aircraft(n), str(bundled_path(n))) for n in bundled_names()]
    if json:
        from aerotool.output.files import emit_json

        emit_json({"aircraft": [{"name": n, "title": a.name, "description": a.description, "path": p}
                                for n, a, p in rows]})
        return
    from aerotool.output.tables import print_tables, table

    print_tables(table("bundled aircraft", ["name", "aircraft", "description"],
                       [[n, a.name, a.description] for n, a, _ in rows]))


@app.command("show")
def show(aircraft: options.AircraftArg, sets: options.SetOpt = None, json: options.JsonOpt = False) -> None:
    """Every value of an aircraft, in one unit system (ft, slug, lb, s; angles in deg and rad).

    --units si shows it in m, kg, N, s (and kW for a power model). A tabulated
    aircraft also shows its table (alpha, CL, CM, CD).

    Examples:

        aerotool aircraft show transport

        aerotool aircraft show cessna182-stall --units si

        aerotool aircraft show cessna182 --set aero.CM_alpha=-0.7 --json
    """
    from aerotool.cli.common import load
    from aerotool.output.aircraft_view import aircraft_record, aircraft_tables

    ac, _ = load(aircraft, sets)  # warns about implausible values
    if json:
        from aerotool.output.files import emit_json

        emit_json(aircraft_record(ac))
    else:
        aircraft_tables(ac)


@app.command("validate")
def validate(
    files: list[str] = typer.Argument(..., metavar="FILE...", help="Aircraft YAML files ('-': standard input)."),
) -> None:
    """Check aircraft files: exit 0 if all are valid, else one line per problem and exit 2.

    Lists every problem (file:line, key, what was expected), not only the first.

    Values far outside anything real are warned about; they do not fail a valid file.

    Example:

        aerotool aircraft validate my_plane.yaml
    """
    from aerotool.model.bundled import STDIN_DISPLAY
    from aerotool.model.loader import check_aircraft
    from aerotool.model.plausibility import plausibility_warnings
    from aerotool.model.quoting import display_name
    from aerotool.output.console import error, info, warn

    bad = 0
    for f in files:
        checked = check_aircraft(f)
        for problem in checked.problems:  # in file order
            error(str(problem))
        if checked.aircraft is None:
            bad += 1
            continue
        shown = STDIN_DISPLAY if f == "-" else display_name(f)
        info(f"{shown}: valid ({display_name(checked.aircraft.name)})")
        for warning in plausibility_warnings(checked.aircraft):
            warn(f"{shown}: {warning}")
    if bad:
        raise typer.Exit(2)


from aerotool.cli.import_avl import register as _register_import_avl  # noqa: E402  (after the group exists)

_register_import_avl(app)

command_group = app
"""This module is a command group: the app mounts it whole as ``aerotool aircraft``."""
