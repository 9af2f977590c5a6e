"""``coeffs`` and ``neutral-point`` results -> plain records (dicts and columns).

Key names carry units; they are part of the machine-readable contract (README, "Output
contract"). Each command's records live beside its view (``trim_view``, ``sweep_view``,
``linear_view``, ``simulate_view``); these are the static-coefficient ones.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from aerotool.core.constants import DEG_PER_RAD

if TYPE_CHECKING:
    from aerotool.core.results import CoefficientTable, NeutralPoint
    from aerotool.core.stall import StallPoint


def _scalar_or_list(values: np.ndarray) -> Any:
    """One value as a number, several as a list (JSON of one or many x_cm)."""
    return float(values[0]) if values.size == 1 else values.tolist()


def neutral_point_record(r: NeutralPoint) -> dict[str, Any]:
    """``neutral-point --json``: aircraft, x_np, CM_np, x_cm, static_margin (+ details)."""
    return {
        "aircraft": r.aircraft,
        "x_np": r.x_np,
        "CM_np": r.CM_np,
        "elevator_deg": degrees_as_written(r.elevator_rad),
        "x_cm": _scalar_or_list(r.x_cm),
        "static_margin": _scalar_or_list(r.static_margin),
        "CM_alpha_cm_per_rad": _scalar_or_list(r.CM_alpha_cm),
        "verdict": r.verdict[0] if len(r.verdict) == 1 else list(r.verdict),
        **({} if r.x_np_alpha is None else {
            "x_np_at": "alpha = 0 deg (the table's tangent); x_np varies with alpha: see x_np_alpha",
            "x_np_alpha": {"alpha_deg": degrees_as_written(r.x_np_alpha[0]).tolist(), "x_np": r.x_np_alpha[1]}}),
    }


DEGREE_DIGITS = 12
"""Significant digits of an angle in degrees that came from the user's degrees through radians."""


def degrees_as_written(angle_rad: np.ndarray | float) -> Any:
    """Radians back to degrees without the float residue of the round trip.

    A range point the user wrote in degrees (6 deg) comes back as 6.000000000000001 from
    rad * 180/pi; rounding to :data:`DEGREE_DIGITS` significant digits restores 6.0 and
    keeps every digit the user (or a grid step) could have meant. Only for angles that
    were given, not for computed ones (those keep full precision).
    """
    deg = np.asarray(angle_rad, dtype=float) * DEG_PER_RAD
    rounded = np.array([float(f"{v:.{DEGREE_DIGITS}g}") for v in deg.ravel()]).reshape(deg.shape)
    return float(rounded) if rounded.ndim == 0 else rounded


def x_label(x: float) -> str:
    """Compact label of a position for column names: 0.25, 0, -0.2588."""
    return f"{x:.6g}"


def coefficient_columns(t: CoefficientTable) -> tuple[list[str], list[np.ndarray]]:
    """Header and columns of ``coeffs --csv``: one row per alpha.

    Columns: alpha_deg, CL, CD, L_over_D, CX, CZ, CM_R, x_cp, CMalpha_cp, then for each
    requested point ``CM_exact@x=X`` and ``CM_approx@x=X`` (``@x=X,z=Z`` when z != 0).
    """
    header = ["alpha_deg", "CL", "CD", "L_over_D", "CX", "CZ", "CM_R", "x_cp", "CMalpha_cp"]
    columns = [degrees_as_written(t.alpha_rad), t.CL, t.CD, t.L_over_D, t.CX, t.CZ, t.CM_R, t.x_cp, t.CMalpha_cp]
    for i, (x, z) in enumerate(zip(t.x, t.z)):
        where = f"x={x_label(x)}" + (f",z={x_label(z)}" if z != 0 else "")
        header += [f"CM_exact@{where}", f"CM_approx@{where}"]
        columns += [t.CM_exact[i], t.CM_approx[i]]
    return header, columns


def stall_record(s: StallPoint) -> dict[str, Any]:
    """CL_max of a table: ``CL_max``, ``alpha_CL_max_deg``, ``table_alpha_deg`` (its range) (+ the trim's elevator)."""
    out: dict[str, Any] = {"CL_max": s.CL_max, "alpha_CL_max_deg": s.alpha_CL_max_rad * DEG_PER_RAD}
    if s.trimmed:
        out |= {"elevator_CL_max_deg": s.elevator_rad * DEG_PER_RAD, "x_cm_CL_max": s.x_cm}
    out["table_alpha_deg"] = [float(degrees_as_written(a)) for a in s.alpha_range_rad]
    return out


def coefficient_record(t: CoefficientTable) -> dict[str, Any]:
    """``coeffs --json``: aircraft, elevator_deg, x_np-free curve columns and rows.

    With a tabulated aircraft (``t.stall``) also ``CL_max``, ``alpha_CL_max_deg`` and
    ``table_alpha_deg`` (the table's alpha range) before the rows; alphas outside the
    table have null coefficients.
    """
    header, columns = coefficient_columns(t)
    return {
        "aircraft": t.aircraft,
        "elevator_deg": degrees_as_written(t.elevator_rad),
        "x": t.x.tolist(),
        "z": t.z.tolist(),
        "x_cp_clip": t.x_cp_clip,
        **({} if t.stall is None else stall_record(t.stall)),
        "rows": [dict(zip(header, row)) for row in zip(*(c.tolist() for c in columns))],
    }
