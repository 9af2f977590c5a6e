"""``aerotool neutral-point``: x_np, CM_np and the static margin (notes 3.5.1, 3.7), and the
stick-fixed manoeuvre point x_mp with the manoeuvre margin (pull-up, 4.16)."""

from __future__ import annotations

from typing import Any

import numpy as np
import typer

from aerotool.cli import common, options, parsing, ranges
from aerotool.core.curves import neutral_point_report
from aerotool.core.manoeuvre import manoeuvre_point
from aerotool.core.results import NeutralPoint


def neutral_point(
    aircraft: options.AircraftArg,
    x_cm: options.XcmListOpt = None,
    elevator: options.ElevatorZeroOpt = "0",
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """Neutral point x_np = CM_alpha/CL_alpha, CM about it, and the static margin.

    Static margin = x_cm - x_np (fractions of cbar, + = cg ahead of the neutral point =
    statically stable). Several --x-cm values may be given as a list or a range.
    Also the stick-fixed manoeuvre point x_mp = x_np + rho S cbar/(4m) (CM_q - x_np
    CL_q), where a steady pull-up needs no elevator per g, and the manoeuvre margin
    x_cm - x_mp: they depend on the density (--altitude, --density) and the weight.
    --set KEY=LIST|RANGE gives one row per combination of values (--json rows).

    Examples:

        aerotool neutral-point cessna182

        aerotool neutral-point transport --x-cm 0.25,0,-0.2588,-0.5 --json

        aerotool neutral-point cessna182 --set mass.weight=2000:2600:200
    """
    variants = ranges.load_variants(aircraft, sets, None, None, altitude, density)
    if variants.axes:
        _variant_rows(variants, x_cm, elevator, json)
        return
    ac, h_ft = variants.aircraft[0], variants.h_ft
    xs = np.array([ac.x_cm]) if x_cm is None else parsing.values("--x-cm", x_cm)
    common.check_cm("--x-cm", float(np.max(np.abs(xs))))
    result = neutral_point_report(ac, xs, parsing.angle_rad("--elevator", elevator))
    mp = manoeuvre_point(ac, xs, h_ft)
    from aerotool.output.neutral_point_view import manoeuvre_record, manoeuvre_table
    from aerotool.output.records import neutral_point_record
    from aerotool.output.render import show
    from aerotool.output.tables import neutral_point_table

    def record(r: NeutralPoint) -> dict[str, Any]:
        return {**neutral_point_record(r), **manoeuvre_record(mp)}

    def tables(r: NeutralPoint) -> None:
        neutral_point_table(r)
        manoeuvre_table(mp)

    show(result, json, record, tables)


def _variant_rows(variants: ranges.Variants, x_cm: str | None, elevator: str, json: bool) -> None:
    """One neutral-point record per combination of the swept --set values (the values that made it first)."""
    from aerotool.output.neutral_point_view import manoeuvre_record, manoeuvre_rows_table
    from aerotool.output.records import neutral_point_record

    el = parsing.angle_rad("--elevator", elevator)
    given = None if x_cm is None else parsing.values("--x-cm", x_cm)
    if given is not None:
        common.check_cm("--x-cm", float(np.max(np.abs(given))))
    rows = []
    for ac, one in zip(variants.aircraft, variants.sets):
        xs = np.array([ac.x_cm]) if given is None else given
        rows.append({**one.values, **neutral_point_record(neutral_point_report(ac, xs, el)),
                     **manoeuvre_record(manoeuvre_point(ac, xs, variants.h_ft))})
    keys = [a.key for a in variants.axes]
    if json:
        from aerotool.output.files import emit_json

        emit_json({"aircraft": variants.aircraft[0].name, "swept": keys, "set": keys, "rows": rows})
    else:
        manoeuvre_rows_table(variants.aircraft[0].name, rows, [a.label for a in variants.axes], keys)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("neutral-point")(neutral_point)
