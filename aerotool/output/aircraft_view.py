"""``aircraft show``: every value of the model with its unit, in the units shown (``--units``).

The JSON record's keys carry their units (``weight_lb``, ``chord_ft``, ...) and are
converted where JSON is written; the tables convert each value here and label it with
:func:`aerotool.output.units.unit`. A tabulated aircraft also shows its table.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from aerotool.core.aero import moment_at_neutral_point, neutral_point
from aerotool.core.aircraft import Aircraft
from aerotool.core.constants import DEG_PER_RAD
from aerotool.output import units
from aerotool.output.records import degrees_as_written
from aerotool.output.tables import fmt, print_tables, table


def _aero_rows(ac: Aircraft) -> list[tuple[str, float, str]]:
    """(name, value, unit) of every aerodynamic coefficient; derivatives per rad."""
    a = ac.aero
    per_rad = [("CL_alpha", a.CL_alpha), ("CL_elevator", a.CL_elevator), ("CL_alphadot", a.CL_alphadot),
               ("CL_q", a.CL_q), ("CM_alpha", a.CM_alpha), ("CM_elevator", a.CM_elevator),
               ("CM_alphadot", a.CM_alphadot), ("CM_q", a.CM_q)]
    plain = [("CL0", a.CL0), ("CD_min", a.CD_min), ("CL_at_CD_min", a.CL_at_CD_min), ("k", a.k), ("CM0", a.CM0)]
    return [(k, v, "") for k, v in plain] + [(k, v, "1/rad") for k, v in per_rad]


def _table_record(ac: Aircraft) -> dict[str, Any]:
    """``aero_table`` of a tabulated aircraft (alpha_deg, CL, CM, CD or null) and where its linear values come from."""
    t = ac.aero.table
    if t is None:
        return {}
    return {
        "aero_table": {"alpha_deg": degrees_as_written(np.asarray(t.alpha_rad)).tolist(), "CL": list(t.CL),
                       "CM": list(t.CM), "CD": None if t.CD is None else list(t.CD)},
        "aero_tangent_alpha_deg": float(degrees_as_written(ac.aero.reference_alpha_rad)),
    }


def aircraft_record(ac: Aircraft) -> dict[str, Any]:
    """The aircraft as JSON, key names carrying units (a table aircraft adds ``aero_table``)."""
    p = ac.propulsion
    rec: dict[str, Any] = {
        "name": ac.name,
        "description": ac.description,
        "source": ac.source,
        "weight_lb": ac.weight_lb,
        "mass_slug": ac.mass_slug,
        "pitch_inertia_slug_ft2": ac.pitch_inertia_slug_ft2,
        "x_cm": ac.x_cm,
        "z_cm": ac.z_cm,
        "wing_area_ft2": ac.wing_area_ft2,
        "chord_ft": ac.chord_ft,
        "aero_per_rad": {k: v for k, v, _ in _aero_rows(ac)},
        **_table_record(ac),
        "propulsion": {
            "model": p.model,
            "throttle_unit": p.throttle_unit,
            "efficiency": p.efficiency if p.model == "power" else None,
            "static_thrust_lb": p.static_thrust_lb if p.model == "thrust" else None,
            "thrust_slope_lb_s_ft": p.thrust_slope_lb_s_ft if p.model == "thrust" else None,
            "thrust_angle_deg": p.thrust_angle_rad * DEG_PER_RAD,
            "thrust_moment_arm_ft": p.thrust_moment_arm_ft,
        },
        "gravity_ft_s2": ac.gravity_ft_s2,
        "atmosphere": ac.atmosphere.model,
        "density_slug_ft3": ac.atmosphere.density_slug_ft3,
        "limits": {
            "alpha_deg": [v * DEG_PER_RAD for v in ac.limits.alpha_rad],
            "elevator_deg": [v * DEG_PER_RAD for v in ac.limits.elevator_rad],
            "throttle": list(ac.limits.throttle) if ac.limits.throttle else None,
        },
        "x_np": neutral_point(ac.aero),
        "CM_np": moment_at_neutral_point(ac.aero),
    }
    return rec


def _number(value: float) -> str:
    """A file value to 6 significant digits (``2650``, ``4100000``, ``0.6096``, ``0.002377``)."""
    return fmt(value, 6) if not abs(value) < 1 else f"{value:.6g}"


def _shown(value: float, quantity: units.Quantity) -> list[str]:
    """A value and its unit label in the units shown (6 significant digits)."""
    return [_number(units.value(value, quantity)), units.unit(quantity)]


def _general_rows(ac: Aircraft) -> list[list[str]]:
    """Mass, geometry, gravity, air, neutral point and limits."""
    rows = [
        ["weight W", *_shown(ac.weight_lb, "force")],
        ["mass m = W/g", *_shown(ac.mass_slug, "mass")],
        ["pitch inertia J2", *_shown(ac.pitch_inertia_slug_ft2, "inertia")],
        ["x_cm (+ fwd of R)", fmt(ac.x_cm), "cbar"],
        ["z_cm (+ down)", fmt(ac.z_cm), "cbar"],
        ["wing area S", *_shown(ac.wing_area_ft2, "area")],
        ["chord cbar", *_shown(ac.chord_ft, "length")],
        ["gravity g", *_shown(ac.gravity_ft_s2, "acceleration")],
        ["air density", *_shown(ac.atmosphere.density_slug_ft3, "density")] if ac.atmosphere.model == "constant"
        else ["air density", "ISA", units.unit("density")],
        ["neutral point x_np", fmt(neutral_point(ac.aero)), "cbar"],
        ["alpha limits", " .. ".join(fmt(v * DEG_PER_RAD) for v in ac.limits.alpha_rad), "deg"],
        ["elevator limits", " .. ".join(fmt(v * DEG_PER_RAD) for v in ac.limits.elevator_rad), "deg"],
    ]
    if ac.limits.throttle:
        tu = ac.propulsion.throttle_unit
        rows.append(["throttle limits", " .. ".join(fmt(units.throttle(v, tu)) for v in ac.limits.throttle),
                     units.throttle_unit(tu) if tu == "hp" else "(0..1)"])
    return rows


def _propulsion_rows(ac: Aircraft) -> list[list[str]]:
    """The thrust model, its constants and the thrust line."""
    p = ac.propulsion
    force, length = units.unit("force"), units.unit("length")
    rows = [["model", p.model, ""]]
    if p.model == "power":
        law = "eta*1000*P/V, P in kW, V in m/s" if units.is_si() else "eta*550*P/V, P in hp"
        rows += [["efficiency eta", fmt(p.efficiency), ""], ["thrust", law, force]]
    else:
        slope = units.value(p.thrust_slope_lb_s_ft, "force") / units.value(1.0, "length")
        rows += [["static thrust T0", *_shown(p.static_thrust_lb, "force")],
                 ["thrust slope TV", _number(slope), f"{force}*s/{length}"],
                 ["thrust", "throttle*(T0 + TV*V), throttle 0..1", force]]
    return [*rows, ["thrust angle epsilon", fmt(p.thrust_angle_rad * DEG_PER_RAD), "deg"],
            ["thrust moment arm e_T", *_shown(p.thrust_moment_arm_ft, "length")]]


def _aero_table(ac: Aircraft) -> tuple[Any, ...]:
    """The coefficients (per rad and per deg) and, for a tabulated aircraft, its table."""
    aero = [[k, fmt(v, 5), fmt(v / DEG_PER_RAD, 5) if unit else "", unit + (" | 1/deg" if unit else "")]
            for k, v, unit in _aero_rows(ac)]
    t = ac.aero.table
    if t is None:
        return (table("aerodynamics about R", ["coefficient", "value", "per deg", "unit"], aero),)
    at = fmt(float(degrees_as_written(ac.aero.reference_alpha_rad)))
    polar = ("CD_min, k, CL_at_CD_min: the polar (3.14) fitted to the tabulated CD up to CL_max" if t.CD is not None
             else "CD: the polar (3.14) on the tabulated CL")
    coefficients = table("aerodynamics about R", ["coefficient", "value", "per deg", "unit"], aero,
                         caption=f"tabulated: CL0, CL_alpha, CM0, CM_alpha are the table's tangent at alpha = {at} "
                                 f"deg; {polar}; the elevator and dynamic terms add to the table")
    columns = [degrees_as_written(np.asarray(t.alpha_rad)), t.CL, t.CM] + ([] if t.CD is None else [t.CD])
    rows = [[f"{float(c[i]):.6g}" for c in columns] for i in range(len(t.alpha_rad))]
    tabulated = table("aerodynamic table (static, elevator 0, about R)",
                      ["alpha [deg]", "CL [-]", "CM [-]"] + ([] if t.CD is None else ["CD [-]"]), rows,
                      caption="interpolated by a monotone cubic (PCHIP); no data outside the table")
    return coefficients, tabulated


def aircraft_tables(ac: Aircraft) -> None:
    """Tables of mass and geometry, aerodynamics (per rad and per deg; a table aircraft's table) and propulsion."""
    print_tables(
        table(f"{ac.name}: {ac.description}", ["quantity", "value", "unit"], _general_rows(ac),
              caption=f"source: {ac.source}" if ac.source else None),
        *_aero_table(ac),
        table("propulsion", ["quantity", "value", "unit"], _propulsion_rows(ac)),
    )
