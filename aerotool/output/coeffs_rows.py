"""``coeffs --set KEY=LIST|RANGE``: the alpha tables of several aircraft variants as rows.

Each variant (one combination of the swept ``--set`` values) has a whole coefficient
table. ``--json`` gives one row per variant: the swept values, then the variant's usual
``coeffs --json`` record (:func:`aerotool.output.records.coefficient_record`). ``--csv``
gives one line per variant and alpha: the swept values as leading columns, then the
columns of ``coeffs --csv``. The terminal gets a readable subset of variants and alphas
and a line per variant with its best lift-to-drag ratio (and CL_max for a table).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from aerotool.core.constants import DEG_PER_RAD
from aerotool.core.results import CoefficientTable
from aerotool.output import units
from aerotool.output.files import csv_text
from aerotool.output.records import coefficient_columns, coefficient_record, degrees_as_written
from aerotool.output.tables import column_format, fmt, print_tables, subset, table

TABLE_ROWS = 40
"""Most lines (variant and alpha) the terminal table shows."""
MIN_ALPHAS = 5
"""Alphas shown per variant at least (fewer variants are shown instead), when the grid has them."""
CM_AT_CM = ("CM_exact@cm", "CM_approx@cm")
"""CSV names of the moment about each variant's own mass centre, when the variants' centres differ."""


@dataclass(frozen=True)
class SweptTables:
    """The coefficient tables of every aircraft variant and the values that made each.

    Attributes
    ----------
    aircraft : str
    keys : tuple of str
        The swept ``--set`` keys, slowest first.
    labels : tuple of str
        Per key, its name with the unit of its values: ``mass.weight [lb]``.
    values : tuple of dict
        Per variant: key -> value (in the unit of a bare number in the file).
    tables : tuple of CoefficientTable
        Per variant, its alpha table.
    """

    aircraft: str
    keys: tuple[str, ...]
    labels: tuple[str, ...]
    values: tuple[dict[str, float], ...]
    tables: tuple[CoefficientTable, ...]

    def shown(self, i: int, key: str) -> float:
        """The value of `key` for variant `i` in the units shown (a weight in N with ``--units si``)."""
        return self.values[i][key] * (units.column(key)[1] if units.is_si() else 1.0)

    def unit(self, j: int) -> str:
        """The unit of the `j`-th swept key in the units shown (``lb`` or ``N``; ``-`` for none)."""
        _, _, unit = self.labels[j].rpartition(" [")
        return units.key_unit(self.keys[j], unit.rstrip("]") or "-")

    def headers(self) -> list[str]:
        """Table headers of the swept keys, the unit on a second line: ``mass.weight\\n[N]``."""
        return [f"{k}\n[{self.unit(j)}]" for j, k in enumerate(self.keys)]

    def label(self, i: int) -> str:
        """The values of variant `i` in words: ``mass.weight = 2000 lb, aero.k = 0.05``."""
        return ", ".join(f"{k} = {self.shown(i, k):.6g}" + ("" if self.unit(j) == "-" else f" {self.unit(j)}")
                         for j, k in enumerate(self.keys))


def variant_json(s: SweptTables) -> dict[str, Any]:
    """``coeffs --json`` with swept ``--set`` keys: aircraft, swept, set, n_rows, rows (one per variant)."""
    rows = [{**values, **coefficient_record(t)} for values, t in zip(s.values, s.tables)]
    return {"aircraft": s.aircraft, "swept": list(s.keys), "set": list(s.keys), "n_rows": len(rows), "rows": rows}


def _csv_columns(s: SweptTables) -> tuple[list[str], list[tuple[list[str], list[np.ndarray]]]]:
    """The CSV header and each variant's columns of ``coeffs --csv``.

    When the moment points differ between variants (no --x-cm or --z-cm, and the mass
    centre is swept), each variant has one point, its own mass centre, and its two CM
    columns are called ``CM_exact@cm``, ``CM_approx@cm``.
    """
    per_variant = [coefficient_columns(t) for t in s.tables]
    header = per_variant[0][0]
    if any(h != header for h, _ in per_variant):
        assert all(t.x.size == 1 for t in s.tables)
        header = [*header[:-2], *CM_AT_CM]
    return [*s.keys, *header], per_variant


def variant_csv(s: SweptTables) -> bytes:
    """``coeffs --csv`` with swept ``--set`` keys: a line per variant and alpha, the swept values first."""
    header, per_variant = _csv_columns(s)

    def lines() -> Any:
        for values, (_, columns) in zip(s.values, per_variant):
            lead = [values[k] for k in s.keys]
            for row in zip(*(c.tolist() for c in columns)):
                yield [*lead, *row]

    return csv_text(header, lines()).encode()


def _shown(s: SweptTables) -> tuple[list[int], np.ndarray]:
    """The variants and the alphas (indices) the table shows: at most :data:`TABLE_ROWS` lines."""
    n_var, alpha = len(s.tables), s.tables[0].alpha_rad
    if n_var * alpha.size <= TABLE_ROWS:
        return list(range(n_var)), np.arange(alpha.size)
    per_variant = min(alpha.size, max(TABLE_ROWS // n_var, MIN_ALPHAS))
    idx = subset(alpha, per_variant)
    most = max(TABLE_ROWS // idx.size, 1)
    if n_var <= most:
        return list(range(n_var)), idx
    return sorted(set(np.linspace(0, n_var - 1, most).round().astype(int).tolist())), idx


def _point_names(s: SweptTables) -> list[str]:
    """The moment points' headers: ``x=0.25`` (``,z=0.1``), or ``cm`` when each variant has its own."""
    first = s.tables[0]
    same = all(np.array_equal(t.x, first.x) and np.array_equal(t.z, first.z) for t in s.tables)
    if not same:
        return ["cm"]
    return [f"x={x:.6g}" + (f",z={z:.6g}" if z != 0 else "") for x, z in zip(first.x, first.z)]


def _curve_lines(s: SweptTables, variants: list[int], idx: np.ndarray) -> list[list[float]]:
    """Per shown line: the swept values, alpha (deg), CL, CD, L/D, CM_R, CM approximate about each point."""
    out = []
    for v in variants:
        t = s.tables[v]
        alpha_deg = degrees_as_written(t.alpha_rad)
        for i in idx:
            curves = (float(c[i]) for c in (t.CL, t.CD, t.L_over_D, t.CM_R))
            out.append([*(s.shown(v, k) for k in s.keys), float(alpha_deg[i]), *curves,
                        *(float(c) for c in t.CM_approx[:, i])])
    return out


def _best(t: CoefficientTable) -> list[str]:
    """Best L/D and its alpha, and CL_max and its alpha for a table (else '—'), as text."""
    from aerotool.output.coeffs_figure import best_lift_to_drag

    best = best_lift_to_drag(t)
    cells = ["—", "—"] if best is None else [fmt(best[1]), fmt(best[0])]
    stall = t.stall
    if stall is not None:
        cells += [fmt(stall.CL_max), fmt(stall.alpha_CL_max_rad * DEG_PER_RAD)]
    return cells


def variant_tables(s: SweptTables) -> None:
    """The readable subset of the variants' curves, then one line per variant with its best L/D (and CL_max)."""
    variants, idx = _shown(s)
    n_alpha = s.tables[0].alpha_rad.size
    names = _point_names(s)
    swept_headers = s.headers()
    headers = [*swept_headers, "alpha\n[deg]", "CL\n[-]", "CD\n[-]", "L/D\n[-]", "CM_R\n[-]",
               *(f"CM approx\n{n}" for n in names)]
    lines = _curve_lines(s, variants, idx)
    writers = [column_format([r[j] for r in lines]) for j in range(len(headers))]
    writers[: len(s.keys)] = [lambda v: f"{v:.6g}"] * len(s.keys)
    notes = []
    if len(variants) < len(s.tables) or idx.size < n_alpha:
        notes.append(f"{len(variants)} of {len(s.tables)} variants x {idx.size} of {n_alpha} alphas shown; "
                     "--csv or --json for all")
    notes.append("CM approx = CM_R - CL x (3.20) about x (fraction of cbar, + fwd of R"
                 + ("; cm: each variant's mass centre)" if names == ["cm"] else ")") + "; exact CM in --csv/--json")
    curves = table(f"{s.aircraft}: static coefficients of {len(s.tables)} variants (elevator "
                   f"{fmt(degrees_as_written(s.tables[0].elevator_rad))} deg)", headers,
                   [[w(float(c)) for w, c in zip(writers, r)] for r in lines], caption="; ".join(notes), compact=True,
                   keys=len(s.keys) + 1)
    stall = s.tables[0].stall is not None
    summary_headers = [*swept_headers, "best L/D\n[-]", "at alpha\n[deg]"] + (
        ["CL_max\n[-]", "at alpha\n[deg]"] if stall else [])
    shown = range(len(s.tables)) if len(s.tables) <= TABLE_ROWS else variants
    summary = table("per variant", summary_headers,
                    [[f"{s.shown(v, k):.6g}" for k in s.keys] + _best(s.tables[v]) for v in shown],
                    caption="best L/D within the alphas computed (exact for the notes' polar, else refined "
                            "between grid points)", compact=True, keys=len(s.keys))
    print_tables(curves, summary)
