"""``aerotool handling``: MIL-F-8785C longitudinal handling-qualities levels about a trim."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum
from typing import TYPE_CHECKING, Annotated, Any, Optional

import typer

from aerotool.cli import common, options, ranges, trim_options
from aerotool.cli.trim_options import TrimOptions, trim_spec

if TYPE_CHECKING:
    from aerotool.core.handling import HandlingReport
    from aerotool.output.files import Plan


class CategoryChoice(str, Enum):
    """MIL-F-8785C flight-phase categories."""

    A = "A"
    B = "B"
    C = "C"


CategoryOpt = Annotated[
    CategoryChoice,
    typer.Option("--category", case_sensitive=False,
                 help="Flight-phase category: A (rapid maneuvering, precision tracking), B (climb, cruise, "
                      "descent), C (take-off, approach, landing)."),
]
RequireOpt = Annotated[
    Optional[int],
    typer.Option("--require-level", metavar="N", min=1, max=3,
                 help="Exit 3 when the overall level is worse than N (1, 2 or 3): a CI gate; with lists or ranges, "
                      "when any point is worse than N or has no trim."),
]
PngOpt = Annotated[
    Optional[str],
    typer.Option("--png", metavar="FILE", help="The CAP / damping chart of the category with the point marked; with "
                                               "lists or ranges, the map of the levels over the swept quantities "
                                               "(.png, .svg or .pdf; an existing file is replaced)."),
]
STREAM_ROWS = 10_000
"""Conditions trimmed, rated and written per chunk of a range (memory stays flat in the number of points)."""



def handling(
    aircraft: options.AircraftArg,
    throttle: options.ThrottleOpt = None,
    speed: options.SpeedOpt = None,
    glide: options.GlideOpt = False,
    elevator: options.ElevatorOpt = None,
    gamma: options.GammaOpt = None,
    x_cm: options.XcmOpt = None,
    moment: options.MomentOpt = options.Moment.approx,
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    category: CategoryOpt = CategoryChoice.B,
    require_level: RequireOpt = None,
    json: options.JsonOpt = False,
    csv: options.CsvOpt = None,
    jsonl: ranges.JsonlOpt = None,
    png: PngOpt = None,
) -> None:
    """Handling qualities per MIL-F-8785C: short-period damping, CAP and phugoid, rated Level 1-3.

    The trim options are those of 'aerotool trim'. From the linear model (V, alpha, theta,
    q) about the trim: short-period wn and zeta, n/alpha = qbar S CL_alpha / W (g/rad),
    CAP = wn_sp^2 / (n/alpha), phugoid zeta or its time to double amplitude; each rated for
    the flight-phase category (Level 4 = worse than Level 3; overall = the worst). Real
    roots: wn = sqrt(l1 l2), zeta = -(l1 + l2)/(2 wn) of the pair (said on stderr).

    --speed, --throttle, --gamma, --elevator, --altitude, --x-cm and --set
    KEY=VALUE take a list (a,b,c) or a range (START:STOP:STEP): one rating per
    combination, as rows (--json rows, --csv, --jsonl; --png the level map).
    --require-level then gates the whole envelope: exit 3 if any point is worse
    or has no trim, naming them.

    Examples:

        aerotool handling cessna182 --throttle 100

        aerotool handling transport --x-cm -0.25 --throttle 0.3 --category C --json

        aerotool handling cessna182 --throttle 100 --require-level 1

        aerotool handling cessna182 --throttle 100 --png handling.png

        aerotool handling cessna182 --throttle 100 --set mass.x_cm=-0.1:0.1:0.05 --require-level 1 --png map.png
    """
    o = TrimOptions(throttle, speed, glide, elevator, gamma, moment)
    out = ranges.RowOutputs(json, csv, jsonl, png)
    if ranges.is_ranged(sets, throttle, speed, elevator, gamma, x_cm, altitude):
        _envelope(aircraft, o, ranges.Where(x_cm, altitude, density, sets), category.value, require_level, out)
        return
    outputs = out.plan(aircraft)
    ac, h_ft = common.load(aircraft, sets, x_cm, None, altitude, density)
    spec = trim_spec(ac, o)
    from aerotool.core.handling import handling_qualities

    report = handling_qualities(ac, spec, h_ft, category.value)
    from aerotool.output.handling_view import render_handling, requirement_failure

    render_handling(report, outputs, json, _row_files(report, outputs))
    reason = None if require_level is None else requirement_failure(report, require_level)
    if reason is not None:
        from aerotool.cli.errors import CriterionNotMetError

        raise CriterionNotMetError(reason)


def _row_files(report: HandlingReport, outputs: Plan) -> dict[str, bytes]:
    """--csv / --jsonl of a single rating: one row each, rendered."""
    from aerotool.output.handling_view import ROW_COLUMNS, csv_record, row_record
    from aerotool.output.rows import csv_lines, jsonl_lines

    record = row_record(report, {})
    contents: dict[str, bytes] = {}
    if outputs.target("--csv") is not None:
        contents["--csv"] = csv_lines(ROW_COLUMNS, [csv_record(record)], header=True)
    if outputs.target("--jsonl") is not None:
        contents["--jsonl"] = jsonl_lines([record])
    return contents


@dataclass
class _Kept:
    """What a range keeps while its rows stream out: the table's rows, the JSON rows, the map, the failures."""

    shown: set[int]
    keep_all: bool
    map_keys: tuple[str, ...]
    required: int | None
    table: list[dict[str, Any]] = field(default_factory=list)
    rows: list[dict[str, Any]] = field(default_factory=list)
    map: dict[str, list[Any]] = field(default_factory=dict)
    unsolved: list[str] = field(default_factory=list)
    failing: list[str] = field(default_factory=list)
    n_unsolved: int = 0
    n_failing: int = 0
    n_warned: int = 0
    first_reason: str = ""
    first_warning: str = ""
    count: int = 0

    def add(self, records: list[dict[str, Any]], swept: list[str]) -> None:
        for r in records:
            label = ranges.row_label({k: r[k] for k in swept})
            if self.count in self.shown:
                self.table.append(r)
            if self.keep_all:
                self.rows.append(r)
            if self.map_keys:
                for k, v in {**{k: r[k] for k in self.map_keys}, **_levels(r)}.items():
                    self.map.setdefault(k, []).append(v)
            self._count(r, label)
            self.count += 1

    def _count(self, r: dict[str, Any], label: str) -> None:
        """Count the row if it has no trim, warnings, or fails the required level (naming the first ones)."""
        from aerotool.output.handling_view import failing_label

        if not r["solved"]:
            self.n_unsolved += 1
            self.first_reason = self.first_reason or f"at {label}: {r['reason']}"
            if len(self.unsolved) <= ranges.NAMED_ROWS:
                self.unsolved.append(label)
        elif r["trim"]["warnings"] or r["notes"]:
            self.n_warned += 1
            self.first_warning = self.first_warning or f"at {label}: {[*r['trim']['warnings'], *r['notes']][0]}"
        failed = None if self.required is None else failing_label(r, label, self.required)
        if failed is not None:
            self.n_failing += 1
            if len(self.failing) <= ranges.NAMED_ROWS:
                self.failing.append(failed)


def _levels(r: dict[str, Any]) -> dict[str, int]:
    """A row's levels for the map (0 where it has no trim)."""
    if not r["solved"]:
        return {"level": 0, "level_damping": 0, "level_CAP": 0, "level_phugoid": 0}
    sp = r["short_period"]
    return {"level": r["level"], "level_damping": sp["level_damping"], "level_CAP": sp["level_CAP"],
            "level_phugoid": r["phugoid"]["level"]}


def _envelope(ref: str, o: TrimOptions, where: ranges.Where, category: str, required: int | None,
              out: ranges.RowOutputs) -> None:
    """Ratings over the product of every list and range: trimmed and rated in batches, rows streamed."""
    from aerotool.core.handling import check_category, handling_many
    from aerotool.output import handling_view
    from aerotool.output.progress import progress_bar
    from aerotool.output.rows import row_writers

    outputs = out.plan(ref)
    cond = trim_options.trim_conditions(ref, o, where.sets, where.x_cm, None, where.altitude, where.density)
    cat = check_category(category)
    swept = [a.key for a in cond.axes]
    shown = set(ranges.table_subset(cond.total)) if not out.json and not outputs.uses_stdout else set()
    kept = _Kept(shown, out.json, tuple(swept) if out.png is not None else (), required)
    columns = [*(a.key for a in cond.variants.axes), *handling_view.ROW_COLUMNS]
    done = 0
    with progress_bar("rating", "points") as report, row_writers(outputs, columns, handling_view.csv_record) as w:
        for chunk in cond.chunks(STREAM_ROWS):
            tick = None if report is None else (lambda d, t, base=done: report(base + d, cond.total))
            rated = handling_many(chunk.aircraft, cond.grid.spec, chunk.varying, chunk.x_cm, chunk.h_ft, cat,
                                  progress=tick)
            records = handling_view.row_records(rated, chunk.values)
            w.write(records)
            kept.add(records, swept)
            done += chunk.size
        # drawn before the streamed rows are put in place: a failing plot changes no file
        png = _render_map(cond, cat, kept, outputs) if out.png is not None and cond.total > kept.n_unsolved else None
    _finish(cond, cat, kept, outputs, out, png)


def _finish(cond: trim_options.Conditions, category: str, kept: _Kept, outputs: Plan, out: ranges.RowOutputs,
            png: bytes | None) -> None:
    """Warnings, the level map, then the JSON or the table; exit 1 when no row trims, 3 when the gate fails."""
    from aerotool.output import handling_view
    from aerotool.output.console import warn

    total, ac0 = cond.total, cond.variants.aircraft[0]
    if kept.n_unsolved:
        warn(ranges.unsolved_warning(kept.unsolved, kept.n_unsolved, total))
    if kept.n_warned:
        warn(f"{kept.n_warned} of {total} ratings have warnings or notes (each row's trim warnings and notes); "
             f"the first {kept.first_warning}")
    if png is not None:
        from aerotool.output.files import write_all

        write_all(outputs, {"--png": png})
    spec = cond.grid.spec
    if out.json:
        from aerotool.output.files import emit_json

        head = handling_view.rows_head(ac0.name, category, sorted(spec.fixed), ac0.propulsion.throttle_unit,
                                       "exact" if spec.exact_moment else "approx", [a.key for a in cond.axes],
                                       [a.key for a in cond.variants.axes])
        emit_json({**head, "n_rows": total, "n_solved": total - kept.n_unsolved, "rows": kept.rows})
    elif not outputs.uses_stdout:
        title = f"{ac0.name}: MIL-F-8785C Category {category}, {trim_options.trim_title(cond)}"
        handling_view.rows_table(title, kept.table,
                                 [(a.key, ranges.header(a)) for a in cond.axes], total, category)
    if kept.n_unsolved == total:
        from aerotool.core.errors import NoSolutionError

        raise NoSolutionError(f"no trim at any of the {total} points; the first {kept.first_reason}")
    reason = (None if kept.required is None else
              handling_view.envelope_failure(category, kept.required, kept.failing, kept.n_failing, total,
                                             kept.n_unsolved, ranges.NAMED_ROWS))
    if reason is not None:
        from aerotool.cli.errors import CriterionNotMetError

        raise CriterionNotMetError(reason)


def _render_map(cond: trim_options.Conditions, category: str, kept: _Kept, outputs: Plan) -> bytes:
    """The level map, rendered to memory."""
    import numpy as np

    from aerotool.output.figures import figure_format
    from aerotool.output.handling_figure import LevelMap, level_map_bytes
    from aerotool.output.units import axis_shown, words

    target = outputs.target("--png")
    assert target is not None
    ac0 = cond.variants.aircraft[0]
    level_map = LevelMap(
        title=words(f"{ac0.name}: MIL-F-8785C Category {category} levels, {trim_options.trim_title(cond)}"),
        category=category, axes=tuple((a.key, *axis_shown(a.key, a.label, a.values)) for a in cond.axes),
        values={k: np.asarray(v, dtype=float) for k, v in kept.map.items() if not k.startswith("level")},
        levels={k: np.asarray(v, dtype=int) for k, v in kept.map.items() if k.startswith("level")},
    )
    return level_map_bytes(level_map, figure_format(target.path))


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("handling")(handling)
