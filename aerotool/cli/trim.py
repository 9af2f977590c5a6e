"""``aerotool trim``: the equilibrium of the longitudinal equations (4.17), at one condition or a range of them."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import typer

from aerotool.cli import common, options, ranges
from aerotool.cli.trim_options import Conditions, TrimGrid, TrimOptions, grid_title, trim_conditions, trim_spec
from aerotool.core.chunks import chunk_slices
from aerotool.core.errors import InputError, NoSolutionError
from aerotool.core.trim import trim as solve_trim
from aerotool.output import units

if TYPE_CHECKING:
    from aerotool.core.aircraft import Aircraft
    from aerotool.core.pull_up_rows import PullUpRows
    from aerotool.core.trim import TrimRows
    from aerotool.core.trim_spec import TrimSpec
    from aerotool.output.column_text import Column, Layout
    from aerotool.output.files import Plan

STREAM_ROWS = 20_000
"""Most conditions solved and written per chunk of a range (memory stays flat in the number of points); the
chunks are of equal size (no small last one: a batch solves faster whole)."""


def trim(
    aircraft: options.AircraftArg,
    throttle: options.ThrottleOpt = None,
    speed: options.SpeedOpt = None,
    glide: options.GlideOpt = False,
    elevator: options.ElevatorOpt = None,
    gamma: options.GammaOpt = None,
    x_cm: options.XcmOpt = None,
    z_cm: options.ZcmOpt = None,
    moment: options.MomentOpt = options.Moment.approx,
    load_factor: options.LoadFactorOpt = None,
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    json: options.JsonOpt = False,
    csv: options.CsvOpt = None,
    jsonl: ranges.JsonlOpt = None,
    png: options.PngFileOpt = None,
) -> None:
    """Trim: fix two of speed, flight-path angle, elevator, throttle; solve for alpha and the rest.

    One of --throttle, --speed or --elevator alone means level flight (gamma = 0);
    --glide is throttle 0 (elevator 0 unless given). Every equilibrium in alpha
    -20..40 deg is found; the one a pilot would fly is reported, the others are listed.
    Exit 1 with the reason when there is none.

    --speed, --throttle, --gamma, --elevator, --altitude, --x-cm, --load-factor and
    --set KEY=VALUE take a list (a,b,c) or a range (START:STOP:STEP, units allowed):
    one trim per combination, as rows (--json rows, --csv, --jsonl one JSON object per
    line, streamed; --png the trim curves). Rows without a trim say why; exit 0 if
    any row trims, with a warning naming the others.

    Examples:

        aerotool trim cessna182 --throttle 100

        aerotool trim cessna182 --glide --elevator 0

        aerotool trim transport --x-cm -0.25 --throttle 0.3 --json

        aerotool trim cessna182 --speed 120kt --gamma 3

        aerotool trim cessna182 --speed 200 --load-factor 2     # a 2 g pull-up: elevator per g

        aerotool trim cessna182 --speed 120:240:10 --png curves.png

        aerotool trim cessna182 --speed 150 --set mass.weight=2000:2600:200 --csv -
    """
    o = TrimOptions(throttle, speed, glide, elevator, gamma, moment, load_factor)
    if (ranges.is_ranged(sets, throttle, speed, elevator, gamma, x_cm, altitude, load_factor)
            or csv is not None or jsonl is not None or png is not None):
        where = ranges.Where(x_cm, altitude, density, sets, z_cm)
        _trim_rows(aircraft, o, where, ranges.RowOutputs(json, csv, jsonl, png))
        return
    ac, h_ft = common.load(aircraft, sets, x_cm, z_cm, altitude, density)
    result = solve_trim(ac, trim_spec(ac, o), h_ft)
    from aerotool.output import trim_view
    from aerotool.output.render import show

    show(result, json, trim_view.trim_record, trim_view.trim_table, result.warnings)


@dataclass
class _Collected:
    """What a range keeps while its rows stream out: the table's rows, the JSON rows, the curves, the failures."""

    shown: np.ndarray
    keep_json: bool
    curve_keys: tuple[str, ...]
    layout: Layout
    throttle_unit: str
    table: list[dict[str, Any]] = field(default_factory=list)
    json_rows: list[str] = field(default_factory=list)
    curves: dict[str, list[np.ndarray]] = field(default_factory=dict)
    unsolved: list[str] = field(default_factory=list)
    n_unsolved: int = 0
    n_warned: int = 0
    first_warning: str = ""
    first_reason: str = ""
    count: int = 0

    def add(self, cols: dict[str, Column], swept: list[str]) -> None:
        """Keep what the table, the JSON, the figure and the warnings need of a chunk of rows (as columns)."""
        from aerotool.output import column_text as ct

        n = len(cols["solved"].values)
        local = self.shown[(self.shown >= self.count) & (self.shown < self.count + n)] - self.count
        self.table.extend(ct.records(cols, self.layout, local.tolist()))
        if self.keep_json:
            self.json_rows.extend(ct.json_rows(cols, self.layout, self.throttle_unit))
        solved = np.asarray(cols["solved"].values, dtype=bool)
        for k in self.curve_keys:
            self.curves.setdefault(k, []).append(np.asarray(cols[k].values, dtype=float))
        if self.curve_keys:
            self.curves.setdefault("_solved", []).append(solved)
        self._failures(cols, swept, np.flatnonzero(~solved))
        warned = [i for i in np.flatnonzero(solved).tolist() if cols["warnings"].values[i]]
        if warned and not self.first_warning:
            self.first_warning = f"at {_label(cols, swept, warned[0])}: {cols['warnings'].values[warned[0]][0]}"
        self.n_warned += len(warned)
        self.count += n

    def _failures(self, cols: dict[str, Column], swept: list[str], bad: np.ndarray) -> None:
        if not bad.size:
            return
        if not self.first_reason:
            self.first_reason = f"at {_label(cols, swept, int(bad[0]))}: {cols['reason'].values[bad[0]]}"
        room = max(ranges.NAMED_ROWS + 1 - len(self.unsolved), 0)
        self.unsolved.extend(_label(cols, swept, i) for i in bad[:room].tolist())
        self.n_unsolved += int(bad.size)


def _label(cols: dict[str, Column], swept: list[str], i: int) -> str:
    """The values that made row `i` of a chunk, for messages."""
    return ranges.row_label({k: float(cols[k].values[i]) for k in swept})


def _trim_rows(ref: str, o: TrimOptions, where: ranges.Where, out: ranges.RowOutputs) -> None:
    """Trims over the product of every list and range: batched per aircraft variant and height, rows streamed."""
    outputs = out.plan(ref)
    cond = trim_conditions(ref, o, where.sets, where.x_cm, where.z_cm, where.altitude, where.density)
    if out.png is not None and not cond.axes:
        raise InputError("--png: the trim curves need a list or range, such as --speed 120:240:10")
    ac0 = cond.variants.aircraft[0]

    def figure(kept: _Collected) -> bytes | None:  # drawn before the streamed rows are put in place
        drawn = out.png is not None and kept.n_unsolved < cond.total
        return _render_figure(ac0, cond.grid, list(cond.axes), kept, outputs) if drawn else None

    collected, png = _collect(cond, outputs, out, figure)
    _finish(ac0, cond.grid, list(cond.axes), collected, outputs, out, cond.total, png)


def _batches(cond: Conditions) -> Iterator[tuple[Aircraft, dict[str, float], float, TrimSpec, slice]]:
    """Every batch of a run: aircraft variant (and its --set values), height, spec (load factor), rows of the grid."""
    for ac, one in zip(cond.variants.aircraft, cond.variants.sets):
        for h in cond.heights.tolist():
            for spec in cond.grid.specs():
                for part in chunk_slices(cond.grid.size, STREAM_ROWS, 1):
                    yield ac, one.values, h, spec, part


def _collect(cond: Conditions, outputs: Plan, out: ranges.RowOutputs,
             figure: Callable[[_Collected], bytes | None]) -> tuple[_Collected, bytes | None]:
    """Solve every chunk of conditions, stream its rows, keep what the table, JSON and figure need.

    The figure is rendered inside the writers' block: if it fails, the streamed files are
    dropped and no existing file changes."""
    from aerotool.core.trim import trim_many
    from aerotool.output import trim_view
    from aerotool.output.column_text import column_writers
    from aerotool.output.progress import progress_bar

    grid, total = cond.grid, cond.total
    table_rows = not out.json and not outputs.uses_stdout
    curve_keys = ("alpha_deg", "elevator_deg", "throttle", "L_over_D", "V_ft_s", "gamma_deg",
                  *(a.key for a in cond.axes)) if out.png is not None else ()
    set_keys = [a.key for a in cond.variants.axes]
    layout = trim_view.row_layout(set_keys, grid.pull_up)
    shown = np.asarray(ranges.table_subset(total) if table_rows else [], dtype=int)
    kept = _Collected(shown, out.json, tuple(dict.fromkeys(curve_keys)), layout,
                      cond.variants.aircraft[0].propulsion.throttle_unit)
    swept = [a.key for a in cond.axes]
    with progress_bar("trimming", "points") as report, \
            column_writers(outputs, trim_view.csv_columns(set_keys, grid.pull_up), layout) as w:
        for ac, extra, h, spec, part in _batches(cond):
            tick = None if report is None else (lambda d, t, base=kept.count: report(base + d, total))
            rows = trim_many(ac, spec, {k: v[part] for k, v in grid.varying.items()},
                             None if grid.x_cm is None else grid.x_cm[part], h, progress=tick)
            cols = trim_view.row_columns(rows, extra, _pull_up(ac, rows, h) if grid.pull_up else None)
            w.write_columns(cols)
            kept.add(cols, swept)
        png = figure(kept)
    return kept, png


def _pull_up(ac: Aircraft, rows: TrimRows, h_ft: float) -> PullUpRows:
    """The pitch rates and elevator per g of pull-up rows (imported only for them)."""
    from aerotool.core.pull_up_rows import pull_up_rows

    return pull_up_rows(ac, rows, h_ft)


def _finish(ac0: Aircraft, grid: TrimGrid, axes: list[ranges.Axis], kept: _Collected, outputs: Plan,
            out: ranges.RowOutputs, total: int, png: bytes | None) -> None:
    """Warnings, the figure, then the JSON or the table; exit 1 when no row trims."""
    from aerotool.output import trim_view
    from aerotool.output.console import warn

    if kept.n_unsolved:
        warn(ranges.unsolved_warning(kept.unsolved, kept.n_unsolved, total))
    if kept.n_warned:
        warn(f"{kept.n_warned} of {total} trims have warnings (each row's warnings); the first {kept.first_warning}")
    if png is not None:
        from aerotool.output.files import write_all

        write_all(outputs, {"--png": png})
    unit = ac0.propulsion.throttle_unit
    if out.json:
        from aerotool.output.column_text import json_document
        from aerotool.output.files import write_stdout

        head = trim_view.rows_head(ac0.name, grid.spec, unit, [a.key for a in axes],
                                   [a.key for a in axes if a.option.startswith("--set")])
        write_stdout(json_document({**head, "n_rows": total, "n_solved": total - kept.n_unsolved}, kept.json_rows))
    elif not outputs.uses_stdout:
        solved = [{"V": "V_ft_s", "gamma": "gamma_deg", "elevator": "elevator_deg", "throttle": "throttle"}[k]
                  for k in grid.spec.unknowns]
        headers = [(a.key, ranges.header(a)) for a in axes]
        trim_view.rows_table(f"{ac0.name}: {grid_title(grid, unit)}", kept.table, headers, solved, unit, total)
    if kept.n_unsolved == total:
        raise NoSolutionError(f"no trim at any of the {total} points; the first {kept.first_reason}")


_GIVEN = {"V_ft_s": "V", "gamma_deg": "gamma", "elevator_deg": "elevator", "throttle": "throttle"}
"""Row key of a trim quantity -> its name in a TrimSpec."""


def _render_figure(ac0: Aircraft, grid: TrimGrid, axes: list[ranges.Axis], kept: _Collected, outputs: Plan) -> bytes:
    """The trim curves, rendered to memory."""
    from aerotool.output.figures import figure_format
    from aerotool.output.trim_figure import TrimCurves, render_trim_figure
    from aerotool.output.trim_view import shown_label

    target = outputs.target("--png")
    assert target is not None
    x_axis = max([*grid.axes, *(a for a in axes if a not in grid.axes)], key=lambda a: a.values.size)  # most points
    others = [a for a in axes if a is not x_axis]
    values = {k: np.concatenate(v) for k, v in kept.curves.items()}
    solved = values["_solved"].astype(bool)
    groups = np.array([ranges.row_label({a.key: float(values[a.key][i]) for a in others}) for i in range(solved.size)])
    lim = ac0.limits
    limits = {"alpha_deg": tuple(np.degrees(lim.alpha_rad)), "elevator_deg": tuple(np.degrees(lim.elevator_rad))}
    if lim.throttle is not None:
        limits["throttle"] = lim.throttle
    unit = ac0.propulsion.throttle_unit
    power = "power required" if "throttle" in grid.spec.unknowns else "throttle"
    curves = TrimCurves(
        title=f"{ac0.name}: {grid_title(grid, unit)}", x_key=x_axis.key,
        x_label=shown_label(x_axis.key, x_axis.label, unit), groups=groups,
        values={k: v for k, v in values.items() if k != "_solved"}, solved=solved,
        limits={k: (float(v[0]), float(v[1])) for k, v in limits.items()},
        throttle_label=f"{power} [{units.unit('power')}]" if unit == "hp" else f"{power} [fraction 0..1]",
        given=tuple(k for k, name in _GIVEN.items() if name in grid.spec.fixed and k not in {a.key for a in axes}),
        throttle_unit=unit,
    )
    return render_trim_figure(curves, figure_format(target.path))


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("trim")(trim)
