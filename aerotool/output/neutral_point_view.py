"""``neutral-point``: the stick-fixed manoeuvre point (record and tables) and the rows of swept ``--set`` values.

The neutral point itself is dimensionless (:func:`aerotool.output.tables.neutral_point_table`);
the manoeuvre point depends on the density and the weight, which the captions give in the
units shown (``--units``). The JSON keys carry their units (``density_slug_ft3``,
``weight_lb``, ``h_ft``) and are converted where JSON is written.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from aerotool.core.manoeuvre import ManoeuvrePoint
from aerotool.output import units
from aerotool.output.tables import fmt, print_tables, table


def manoeuvre_record(m: ManoeuvrePoint) -> dict[str, Any]:
    """The keys ``neutral-point --json`` adds: x_mp, manoeuvre_margin and the density and weight they hold for."""
    margin = m.manoeuvre_margin
    return {
        "x_mp": m.x_mp,
        "manoeuvre_margin": float(margin[0]) if margin.size == 1 else margin.tolist(),
        "h_ft": m.h_ft,
        "density_slug_ft3": m.rho_slug_ft3,
        "weight_lb": m.weight_lb,
    }


def _air_and_weight(rho_slug_ft3: float, h_ft: float, weight_lb: float | None) -> str:
    """``the density (0.0021751 slug/ft^3 at 3000 ft) and the weight (2650 lb)`` in the units shown."""
    at = f" at {units.value(h_ft, 'length'):g} {units.unit('length')}" if h_ft else ""
    words = f"the density ({units.value(rho_slug_ft3, 'density'):.5g} {units.unit('density')}{at})"
    if weight_lb is not None:
        words += f" and the weight ({units.value(weight_lb, 'force'):.6g} {units.unit('force')})"
    return words


def manoeuvre_table(m: ManoeuvrePoint) -> None:
    """The stick-fixed manoeuvre point and the manoeuvre margin at each x_cm."""
    rows = [["x_mp  [cbar, + fwd of R]", fmt(m.x_mp, 5)], ["x_mp - x_np  [cbar]", fmt(m.x_mp - m.x_np, 5)]]
    rows += [[f"manoeuvre margin at x_cm = {fmt(x)}  [cbar]", fmt(mm)] for x, mm in zip(m.x_cm, m.manoeuvre_margin)]
    caption = (f"stick fixed, pull-up (4.16, q = (n-1) g/V); depends on "
               f"{_air_and_weight(m.rho_slug_ft3, m.h_ft, m.weight_lb)}")
    print_tables(table(f"{m.aircraft}: manoeuvre point", ["quantity", "value"], rows, caption=caption))


def _shown(key: str, value: float) -> float:
    """A swept ``--set`` value in the units shown (a weight in N with ``--units si``)."""
    return value * (units.column(key)[1] if units.is_si() else 1.0)


def _header(key: str, label: str) -> str:
    """``mass.weight\\n[N]`` from ``mass.weight [lb]`` in SI units."""
    _, _, unit = label.rpartition(" [")
    return f"{key}\n[{units.key_unit(key, unit.rstrip(']') or '-')}]"


def manoeuvre_rows_table(aircraft: str, rows: list[dict[str, Any]], labels: list[str], keys: list[str]) -> None:
    """Neutral and manoeuvre points per combination of swept ``--set`` values, a line per x_cm.

    `labels` are the swept keys with the unit of their values (``mass.weight [lb]``), `keys`
    the keys themselves; the values are shown in the units shown (N for a weight in SI).
    """
    headers = [_header(k, label) for k, label in zip(keys, labels)] + [
        "x_np\n[cbar]", "x_mp\n[cbar]", "x_cm\n[cbar]", "static\nmargin", "manoeuvre\nmargin"]
    out = []
    for r in rows:
        per_x = zip(np.atleast_1d(r["x_cm"]), np.atleast_1d(r["static_margin"]), np.atleast_1d(r["manoeuvre_margin"]))
        for x, sm, mm in per_x:
            out.append([f"{_shown(k, r[k]):.6g}" for k in keys] + [fmt(r["x_np"], 5), fmt(r["x_mp"], 5), fmt(float(x)),
                                                                    fmt(float(sm)), fmt(float(mm))])
    print_tables(table(f"{aircraft}: neutral and manoeuvre points", headers, out, caption=_rows_caption(rows),
                       compact=True, keys=len(keys)))


def _rows_caption(rows: list[dict[str, Any]]) -> str | None:
    """What the margins are, and the density and weight x_mp holds for (when every row has the same)."""
    if not rows:
        return None
    densities = {r["density_slug_ft3"] for r in rows}
    weights = {r["weight_lb"] for r in rows}
    if len(densities) > 1:
        held = "each row's density and weight (--json)"
    else:
        weight = weights.pop() if len(weights) == 1 else None
        held = _air_and_weight(rows[0]["density_slug_ft3"], rows[0]["h_ft"], weight)
    return f"margins = x_cm - x_np, x_cm - x_mp (cbar); x_mp for {held}"
