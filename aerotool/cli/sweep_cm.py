"""``aerotool sweep-cm``: trim at each mass-centre position (exercises 16 (l)-(o), 19 (b)).

Each aircraft variant (one per combination of ``--set`` lists and ranges, or just the
aircraft) is swept over every ``--x-cm``, :data:`STREAM_ROWS` positions at a time: each chunk
is solved, its rows go straight to ``--csv`` and ``--jsonl`` (and are rendered for ``--json``),
and only what the table, the warnings, the stability boundary and the figures need is kept,
so memory stays flat in the number of points (unless ``--png`` draws them all).
"""

from __future__ import annotations

import math
from contextlib import nullcontext
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
import typer
from numpy.typing import NDArray

from aerotool.cli import common, options, parsing, ranges
from aerotool.cli.trim_options import TrimOptions, trim_spec
from aerotool.core.aircraft import Aircraft
from aerotool.core.errors import InputError
from aerotool.core.sweep import CmSweep, join_sweeps
from aerotool.core.trim_spec import TrimSpec
from aerotool.output.files import STDOUT, Plan

if TYPE_CHECKING:
    from aerotool.core.progress import Progress
    from aerotool.core.stability_sweep import StabilityBoundary, StabilitySweep
    from aerotool.output.json_rows import JsonLists
    from aerotool.output.rows import RowWriters

StabilityOpt = Annotated[
    bool,
    typer.Option("--stability", help="Add the linear model's largest eigenvalue real part and the dynamic "
                 "stability boundary (needs --throttle or --speed)."),
]
STABILITY_SHEET = "--png (stability sheet)"
"""The option name under which NAME-stability.png is planned and written."""
STREAM_ROWS = 10_000
"""Positions solved and written per chunk (memory stays flat in the number of points)."""


def stability_sheet_path(png: str) -> str:
    """Where ``--stability --png NAME.png`` puts the stability figure: NAME-stability.png beside it."""
    path = Path(png)
    return str(path.with_name(f"{path.stem}-stability{path.suffix or '.png'}"))


def output_plan(csv: str | None, png: str | None, stability: bool, json: bool, aircraft: str = "",
                jsonl: str | None = None) -> Plan:
    """Every output of the run, the stability sheet included, checked before any work."""
    from aerotool.output.files import FIGURE_SUFFIXES, Target, plan

    sheet = None
    if png is not None and stability and Path(png).name and not png.endswith("/"):
        if png == STDOUT:
            raise InputError("--png -: with --stability the run draws two figures (NAME and NAME-stability); "
                             "give a file name, not standard output")
        sheet = Target(STABILITY_SHEET, stability_sheet_path(png), suffixes=FIGURE_SUFFIXES)
    return plan([None if csv is None else Target("--csv", str(csv)),
                 None if jsonl is None else Target("--jsonl", str(jsonl)),
                 None if png is None else Target("--png", str(png), suffixes=FIGURE_SUFFIXES), sheet],
                json_on_stdout=json, inputs=(aircraft,))


@dataclass(frozen=True)
class How:
    """What every variant's sweep solves: a full trim (`spec`) or the static one, and whether stability too."""

    spec: TrimSpec | None
    elevator_rad: float = 0.0
    exact_moment: bool = False
    h_ft: float = 0.0
    stability: bool = False


def sweep_how(ac: Aircraft, trim: TrimOptions, stability: bool, h_ft: float) -> How:
    """The static sweep without a flight condition, else the full trim of `trim` (exit 2 on bad options)."""
    if trim.throttle is None and trim.speed is None and not trim.glide and trim.gamma is None:
        if stability:
            raise InputError("--stability needs a flight condition to linearize about: add --throttle or --speed")
        el = 0.0 if trim.elevator is None else parsing.angle_rad("--elevator", trim.elevator)
        return How(None, el, trim.moment == options.Moment.exact, h_ft)
    spec = trim_spec(ac, trim)
    return How(spec, 0.0, spec.exact_moment, h_ft, stability)


@dataclass
class Variant:
    """One aircraft variant's sweep as it streams: counts for the warnings, the rows the table shows,
    the largest real parts for the boundary and, for the figures, every chunk."""

    aircraft: Aircraft
    values: dict[str, float]
    label: str
    shown_at: NDArray
    keep: bool
    n: int = 0
    n_unsolved: int = 0
    n_beyond: int = 0
    beyond_x: list[float] = field(default_factory=list)
    unstable: bool = False
    head: CmSweep | None = None
    stab_head: StabilitySweep | None = None
    shown: list[CmSweep] = field(default_factory=list)
    shown_re: list[NDArray] = field(default_factory=list)
    max_re: list[NDArray] = field(default_factory=list)
    kept: list[CmSweep] = field(default_factory=list)
    kept_stab: list[StabilitySweep] = field(default_factory=list)
    boundaries: tuple[StabilityBoundary, ...] = ()
    boundary_x_cm: float = math.nan

    def add(self, s: CmSweep, stab: StabilitySweep | None, start: int) -> None:
        """Count a chunk of the sweep (its first position is `start`) and keep what is needed of it."""
        if self.head is None:
            self.head = s.take(np.arange(0))
            self.stab_head = None if stab is None else stab.take(np.arange(0))
        self.n += s.x_cm.size
        self.n_unsolved += int((s.n_solutions == 0).sum())
        beyond = s.beyond_alpha_limits
        if beyond.any():
            self.n_beyond += int(beyond.sum())
            self.beyond_x += [float(s.x_cm[beyond].min()), float(s.x_cm[beyond].max())]
        self.unstable |= bool((s.static_margin <= 0).any())
        local = self.shown_at[(self.shown_at >= start) & (self.shown_at < start + s.x_cm.size)] - start
        self.shown.append(s.take(local))
        if stab is not None:
            self.max_re.append(stab.max_real_rad_s)
            self.shown_re.append(stab.max_real_rad_s[local])
        if self.keep:
            self.kept.append(s)
            if stab is not None:
                self.kept_stab.append(stab)

    def finish(self, how: How, xs: NDArray) -> None:
        """Locate the dynamic stability boundaries on every position's largest real part."""
        if how.stability and how.spec is not None:
            from aerotool.core.stability_sweep import dynamic_boundaries

            self.boundaries, self.boundary_x_cm = dynamic_boundaries(
                self.aircraft, how.spec, xs, np.concatenate(self.max_re), how.h_ft)
        self.max_re = []

    def sweep(self) -> CmSweep:
        """The whole sweep (kept only for the figures)."""
        return join_sweeps(self.kept)

    def stability(self) -> StabilitySweep:
        """The whole stability sweep with its boundaries (kept only for the figures)."""
        from aerotool.core.stability_sweep import join_stability

        return join_stability(self.kept_stab, self.boundaries, self.boundary_x_cm)


@dataclass(frozen=True)
class Run:
    """What a run sweeps: the variants, the positions, the solve, the outputs."""

    variants: ranges.Variants
    x_cm: NDArray
    how: How
    outputs: Plan
    json: bool

    @property
    def set_keys(self) -> list[str]:
        return [a.key for a in self.variants.axes]

    @property
    def set_labels(self) -> dict[str, str]:
        return {a.key: a.label for a in self.variants.axes}

    @property
    def total(self) -> int:
        return len(self.variants.aircraft) * self.x_cm.size

    @property
    def throttle_unit(self) -> str:
        return self.variants.aircraft[0].propulsion.throttle_unit


def sweep_variants(run: Run, lists: JsonLists | None, chunk_rows: int | None = None,
                   ) -> tuple[list[Variant], dict[str, bytes]]:
    """Sweep every variant, `chunk_rows` positions at a time (default :data:`STREAM_ROWS`), streaming the
    rows; and render the figures. The rows do not depend on `chunk_rows`, byte for byte.

    The figures are rendered inside the writers' block: if one fails, the streamed files are
    dropped and no existing file changes. Returns the variants and the rendered figures.
    """
    from aerotool.output import sweep_view as view
    from aerotool.output.progress import progress_bar
    from aerotool.output.rows import row_writers

    table = not run.json and not run.outputs.uses_stdout
    shown_variants, shown_x = view.table_positions(run.x_cm, len(run.variants.aircraft)) if table else ([], None)
    keep = run.outputs.target("--png") is not None
    columns = view.row_columns("static" if run.how.spec is None else "full", run.set_keys, run.how.stability)
    done: list[Variant] = []
    with progress_bar("sweeping", "points") as report, row_writers(run.outputs, columns) as writers:
        for k, (ac, one) in enumerate(zip(run.variants.aircraft, run.variants.sets)):
            at = shown_x if shown_x is not None and k in shown_variants else np.arange(0)
            v = Variant(ac, one.values, view.variant_label(one.values, run.set_labels), at, keep)
            tick = None if report is None else (lambda d, _t, base=k * run.x_cm.size: report(base + d, run.total))
            _sweep_one(run, v, k, writers, lists, chunk_rows or STREAM_ROWS, tick)
            done.append(v)
        figures = render_figures(run, done) if keep else {}
    return done, figures


def _sweep_one(run: Run, v: Variant, k: int, writers: RowWriters, lists: JsonLists | None, chunk_rows: int,
               tick: Progress | None) -> None:
    """One variant's sweep, chunk by chunk: solved, its rows written, counted."""
    from aerotool.core.sweep import sweep_chunks
    from aerotool.output import sweep_view

    how = run.how
    start = 0
    for s in sweep_chunks(v.aircraft, run.x_cm, how.spec, how.h_ft, how.elevator_rad, how.exact_moment,
                          chunk_rows, tick):
        stab = None
        if how.stability and how.spec is not None:
            from aerotool.core.stability_sweep import point_stability

            stab = point_stability(v.aircraft, how.spec, s, how.h_ft)
        if writers.active or lists is not None:
            records = sweep_view.row_records(s, v.values, stab)
            writers.write(records)
            if lists is not None:
                lists.add("rows", records)
                if stab is not None:
                    from aerotool.output.linear_view import stability_record

                    lists.add(f"stability-{k}", stability_record(stab)["rows"])
        v.add(s, stab, start)
        start += s.x_cm.size
    v.finish(how, run.x_cm)


def render_figures(run: Run, done: list[Variant]) -> dict[str, bytes]:
    """The sweep sheet and, with --stability, the stability sheet, rendered to memory."""
    from aerotool.output import sweep_view
    from aerotool.output.figures import figure_format

    png = run.outputs.target("--png")
    assert png is not None
    labels = [v.label for v in done] if run.variants.axes else []
    limits = run.variants.aircraft[0].limits
    out = {"--png": sweep_view.render_sweep_figure([v.sweep() for v in done], figure_format(png.path),
                                                   run.throttle_unit, limits, labels)}
    sheet = run.outputs.target(STABILITY_SHEET)
    if sheet is not None and run.how.stability:
        from aerotool.output import stability_figure

        out[STABILITY_SHEET] = stability_figure.stability_figure([v.stability() for v in done],
                                                                 figure_format(sheet.path), run.throttle_unit, labels)
    return out


def warn_about(done: list[Variant]) -> None:
    """Rows without a trim, trims beyond the alpha limits, statically unstable rows (stderr)."""
    from aerotool.output.console import warn
    from aerotool.output.sweep_view import no_trim_reason

    total = sum(v.n for v in done)
    several = len(done) > 1
    missing = [v for v in done if v.n_unsolved]
    if missing:
        first = missing[0]
        assert first.head is not None
        where = f" (the first at {first.label}; {len(missing)} of {len(done)} variants)" if several else ""
        warn(f"no trim at {sum(v.n_unsolved for v in missing)} of {total} x_cm points: "
             f"{no_trim_reason(first.head)}{where}")
    beyond = [x for v in done for x in v.beyond_x]
    if beyond:
        head = done[0].head
        assert head is not None
        lo, hi = (math.degrees(a) for a in head.alpha_limits_rad)
        warn(f"{sum(v.n_beyond for v in done)} of {total} trims have alpha outside the aircraft's limits "
             f"[{lo:g}, {hi:g}] deg (x_cm {min(beyond):.4g} .. {max(beyond):.4g}): beyond stall, the linear lift "
             "model does not hold there")
    unstable = sorted({v.head.x_np for v in done if v.unstable and v.head is not None})
    if unstable:
        where = f"{unstable[0]:.4f}" if len(unstable) == 1 else f"{unstable[0]:.4f} .. {unstable[-1]:.4f}"
        warn(f"x_cm at or behind the neutral point ({where} cbar) give statically unstable trims")


def report_boundary(done: list[Variant], how: How) -> None:
    """Each variant's dynamic stability boundary, or that there is none in range (stderr)."""
    if not how.stability:
        return
    from aerotool.output.console import info, warn

    several = len(done) > 1
    found = [v for v in done if math.isfinite(v.boundary_x_cm)]
    for v in found[:ranges.NAMED_ROWS]:
        assert v.head is not None
        info(f"dynamic stability boundary at x_cm = {v.boundary_x_cm:.5f} cbar "
             f"(neutral point {v.head.x_np:.5f} cbar){f' for {v.label}' if several else ''}; "
             "aft of it the aircraft is dynamically unstable")
    if len(found) > ranges.NAMED_ROWS:
        info(f"... and {len(found) - ranges.NAMED_ROWS} more variants' boundaries (every one in --json)")
    none = [v for v in done if not math.isfinite(v.boundary_x_cm)]
    if none and not several:
        warn("no dynamic stability boundary inside the swept x_cm range")
    elif none:
        more = "; ..." if len(none) > ranges.NAMED_ROWS else ""
        named = "; ".join(v.label for v in none[:ranges.NAMED_ROWS]) + more
        warn(f"no dynamic stability boundary inside the swept x_cm range for {len(none)} of {len(done)} variants "
             f"({named})")


def json_object(run: Run, done: list[Variant], lists: JsonLists) -> dict[str, Any]:
    """``sweep-cm --json`` with placeholders for its row lists: one sweep's record, or the variants' (--set ranges)."""
    from aerotool.output import sweep_view
    from aerotool.output.linear_view import stability_record

    def stability(k: int, v: Variant) -> dict[str, Any]:
        from dataclasses import replace

        assert v.stab_head is not None
        head = replace(v.stab_head, boundaries=v.boundaries, boundary_x_cm=v.boundary_x_cm)
        return {**stability_record(head), "rows": lists.placeholder(f"stability-{k}")}

    heads = []
    for k, v in enumerate(done):
        assert v.head is not None
        head = sweep_view.sweep_head(v.head, v.n_unsolved > 0)
        heads.append(head | ({"stability": stability(k, v)} if run.how.stability else {}))
    if not run.variants.axes:
        return {**{key: val for key, val in heads[0].items() if key != "stability"}, "rows": lists.placeholder("rows"),
                **({"stability": heads[0]["stability"]} if run.how.stability else {})}
    first = heads[0]
    variants = [{**v.values, "x_np": h["x_np"], "no_trim_reason": h["no_trim_reason"],
                 **({"stability": h["stability"]} if run.how.stability else {})} for v, h in zip(done, heads)]
    return {"aircraft": first["aircraft"], "kind": first["kind"], "moment": first["moment"], "fixed": first["fixed"],
            "set": run.set_keys, "n_rows": run.total, "variants": variants, "rows": lists.placeholder("rows")}


def show_table(run: Run, done: list[Variant]) -> None:
    """The readable subset of the rows (every variant's x_np and boundary in the caption)."""
    from aerotool.output import sweep_view

    parts = []
    for v in done:
        parts.append(sweep_view.TablePart(
            rows=join_sweeps(v.shown), values=v.values,
            max_real_rad_s=np.concatenate(v.shown_re) if run.how.stability else None,
            boundary_x_cm=v.boundary_x_cm if run.how.stability else None))
    sweep_view.sweep_table(parts, run.total, run.set_labels, run.throttle_unit)


def load(ref: str, sets: list[str] | None, altitude: str | None, density: str | None) -> ranges.Variants:
    """The aircraft, once per combination of swept ``--set`` values (the mass centre is what is swept)."""
    from aerotool.model.overrides import swept_override

    for s in sets or ():
        swept = swept_override(s)
        if (swept is not None and swept.key == "mass.x_cm") or s.partition("=")[0].strip() == "mass.x_cm":
            raise InputError("--set mass.x_cm: sweep-cm sweeps the mass centre itself; give the positions with --x-cm")
    return ranges.load_variants(ref, sets, None, None, altitude, density)


def sweep_cm(
    aircraft: options.AircraftArg,
    x_cm: options.XcmRangeOpt,
    elevator: options.ElevatorOpt = None,
    throttle: options.ThrottleOpt = None,
    speed: options.SpeedOpt = None,
    glide: options.GlideOpt = False,
    gamma: options.GammaOpt = None,
    moment: options.MomentOpt = options.Moment.approx,
    altitude: options.AltitudeOpt = None,
    density: options.DensityOpt = None,
    sets: options.SetOpt = None,
    stability: StabilityOpt = False,
    csv: options.CsvOpt = None,
    jsonl: ranges.JsonlOpt = None,
    png: options.PngFileOpt = None,
    json: options.JsonOpt = False,
) -> None:
    """Trim at every x_cm of a list or START:STOP:STEP range.

    Without --throttle, --speed, --glide or --gamma: the notes' static trim
    (thrust moment 0, elevator fixed, default 0): alpha_e from CM(alpha_e) = 0
    about the cm, with CL, CD, CL/CD there; no trim at the neutral point.
    With them: the full trim of 'aerotool trim' at each x_cm (adds V, gamma, elevator,
    throttle). --stability (with a flight condition) adds, per x_cm, the
    largest real part of the linear model's eigenvalues and the dynamic
    stability boundary found by bisection; with --png it also writes
    NAME-stability.png beside the sheet. --set KEY=LIST|RANGE sweeps every
    combination of aircraft values, one x_cm sweep each (rows carry the
    values; --png draws one curve per variant). --csv and --jsonl (one JSON
    object per row) are streamed as rows are computed; '-' is stdout.

    Examples:

        aerotool sweep-cm cessna182 --x-cm -0.3:0.3:0.01 --png sweep.png

        aerotool sweep-cm transport --x-cm -0.4:0.1:0.01 --throttle 0.3 \\
            --csv sweep.csv

        aerotool sweep-cm transport --x-cm -0.4:0.1:0.01 --throttle 0.3 \\
            --stability --png sweep.png

        aerotool sweep-cm cessna182 --x-cm -0.1:0.3:0.01 --throttle 100 \\
            --set mass.weight=2000:2600:300 --png weights.png
    """
    outputs = output_plan(csv, png, stability, json, aircraft, jsonl)
    variants = load(aircraft, sets, altitude, density)
    xs = parsing.values("--x-cm", x_cm)
    common.check_cm("--x-cm", float(max(abs(xs.min()), abs(xs.max()))))
    ranges.check_size(len(variants.aircraft) * xs.size)
    how = sweep_how(variants.aircraft[0], TrimOptions(throttle, speed, glide, elevator, gamma, moment), stability,
                    variants.h_ft)
    run = Run(variants, xs, how, outputs, json)
    finish(run, *stream(run))


def stream(run: Run, chunk_rows: int | None = None) -> tuple[list[Variant], dict[str, bytes], JsonLists | None]:
    """:func:`sweep_variants` with the JSON rows gathered when ``--json`` asks for them."""
    from aerotool.output.json_rows import JsonLists

    lists = JsonLists() if run.json else None
    try:
        done, figures = sweep_variants(run, lists, chunk_rows)
    except BaseException:
        if lists is not None:
            lists.close()
        raise
    return done, figures, lists


def finish(run: Run, done: list[Variant], figures: dict[str, bytes], lists: JsonLists | None) -> None:
    """Warnings, the figures, the boundaries, then the JSON or the table."""
    with lists if lists is not None else nullcontext():
        warn_about(done)
        if figures:
            from aerotool.output.console import info
            from aerotool.output.files import write_all

            write_all(run.outputs, figures)
            sheet = run.outputs.target(STABILITY_SHEET)
            if sheet is not None and STABILITY_SHEET in figures:
                info(f"stability plot written to {sheet.path}")
        report_boundary(done, run.how)
        if run.outputs.uses_stdout:
            return  # a streamed output or the figure went to stdout: no table there
        if lists is not None:
            lists.emit(json_object(run, done, lists))
        else:
            show_table(run, done)


def register(app: typer.Typer) -> None:
    """Add the command to the app."""
    app.command("sweep-cm")(sweep_cm)
