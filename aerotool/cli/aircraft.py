"""``aerotool aircraft list|show|validate``: the bundled aircraft and file checking."""

from __future__ import annotations

import typer

from aerotool.cli import options

app = typer.Typer(
    help="List, show and validate aircraft files.",
    epilog="Examples:  aerotool aircraft list  |  aerotool aircraft show transport  |  "
    "aerotool aircraft validate my_plane.yaml",
    no_args_is_help=True,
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

    Examples:

        aerotool aircraft show transport

        aerotool aircraft show cessna182 --set aero.CM_alpha=-0.7 --json
    """
    from aerotool.cli.common import load
    from aerotool.output.aircraft_view import aircraft_record, aircraft_tables

    ac, _ = load(aircraft, sets)
    if json:
        from aerotool.output.files import emit_json

        emit_json(aircraft_record(ac))
    else:
        aircraft_tables(ac)


@app.command("validate")
def validate(files: list[str] = typer.Argument(..., metavar="FILE...", help="Aircraft YAML files.")) -> None:
    """Check aircraft files: exit 0 if all are valid, else one line per problem and exit 2.

    Example:

        aerotool aircraft validate my_plane.yaml
    """
    from aerotool.core.errors import AerotoolError
    from aerotool.model.loader import load_aircraft
    from aerotool.output.console import error, info

    bad = 0
    for f in files:
        try:
            ac = load_aircraft(f)
        except AerotoolError as exc:
            error(str(exc))
            bad += 1
        else:
            info(f"{f}: valid ({ac.name})")
    if bad:
        raise typer.Exit(2)


command_group = app
"""This module is a command group: the app mounts it whole as ``aerotool aircraft``."""
