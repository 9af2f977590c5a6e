"""``aerotool response`` with lists or ranges: what the rows keep while they stream, and the end of the run."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from aerotool.cli import ranges, trim_options

if TYPE_CHECKING:
    from aerotool.core.response import Question, ResponseResult
    from aerotool.output.files import Plan


@dataclass
class Kept:
    """What a range keeps while its rows stream out: the table's rows, the JSON rows, the curves drawn, the failures.

    `shown`, `drawn`: the row numbers the table shows and the figure draws; `keep_all`: every record (--json);
    `swept`: the swept row keys; `headers`: (row key, table header) per swept quantity.
    """

    shown: set[int]
    keep_all: bool
    drawn: set[int]
    swept: list[str]
    headers: list[tuple[str, str]]
    table: list[dict[str, Any]] = field(default_factory=list)
    rows: list[dict[str, Any]] = field(default_factory=list)
    curves: list[tuple[str, ResponseResult]] = field(default_factory=list)
    unsolved: list[str] = field(default_factory=list)
    n_unsolved: int = 0
    n_warned: int = 0
    first_reason: str = ""
    first_warning: str = ""
    count: int = 0

    def add(self, records: list[dict[str, Any]], results: tuple[ResponseResult | None, ...]) -> None:
        from aerotool.output.response_rows import curve_label
        from aerotool.output.response_view import display_result

        for r, result in zip(records, results):
            label = ranges.row_label({k: r[k] for k in self.swept})
            if self.count in self.shown:
                self.table.append(r)
            if self.keep_all:
                self.rows.append(r)
            if self.count in self.drawn and result is not None:
                self.curves.append((curve_label(r, self.headers), display_result(result)))
            if not r["solved"]:
                self.n_unsolved += 1
                self.first_reason = self.first_reason or f"at {label}: {r['reason']}"
                if len(self.unsolved) <= ranges.NAMED_ROWS:
                    self.unsolved.append(label)
            elif r["warnings"]:
                self.n_warned += 1
                self.first_warning = self.first_warning or f"at {label}: {r['warnings'][0]}"
            self.count += 1

    def render(self, cond: trim_options.Conditions, q: Question, outputs: Plan) -> bytes:
        """The curves overlaid, rendered to memory."""
        from aerotool.output.figures import figure_format
        from aerotool.output.response_figure import Overlay, overlay_figure_bytes

        target = outputs.target("--png")
        assert target is not None
        drawn = len(self.curves)
        note = f"{drawn} of {cond.total} rows, evenly spaced" if drawn < cond.total else ""
        return overlay_figure_bytes(Overlay(title(cond, q), tuple(self.curves), note), figure_format(target.path))


def title(cond: trim_options.Conditions, q: Question) -> str:
    """The title of the rows' table and figure: ``Cessna 182: q/elevator about level flight trims (...)``."""
    from aerotool.output.units import words

    return words(f"{cond.variants.aircraft[0].name}: {q.output_name}/{q.input_name} about "
                 f"{trim_options.trim_title(cond)}")


def finish(cond: trim_options.Conditions, q: Question, kept: Kept, outputs: Plan, out: ranges.RowOutputs,
           png: bytes | None) -> None:
    """Warnings, the figure, then the JSON or the table; exit 1 when no row has a result."""
    from aerotool.output import response_rows as view
    from aerotool.output.console import warn

    total, ac0, spec = cond.total, cond.variants.aircraft[0], cond.grid.spec
    if kept.n_unsolved:
        warn(ranges.unsolved_warning(kept.unsolved, kept.n_unsolved, total, "result"))
    if kept.n_warned:
        warn(f"{kept.n_warned} of {total} rows have warnings (each row's warnings); the first {kept.first_warning}")
    if png is not None:
        from aerotool.output.files import write_all

        write_all(outputs, {"--png": png})
    if out.json:
        from aerotool.output.files import emit_json

        head = view.rows_head(ac0.name, q.input_name, q.output_name, sorted(spec.fixed), ac0.propulsion.throttle_unit,
                              "exact" if spec.exact_moment else "approx", [a.key for a in cond.axes],
                              [a.key for a in cond.variants.axes])
        emit_json({**head, "n_rows": total, "n_solved": total - kept.n_unsolved, "rows": kept.rows})
    elif not outputs.uses_stdout:
        view.rows_table(title(cond, q), kept.table, kept.headers, total)
    if kept.n_unsolved == total:
        from aerotool.core.errors import NoSolutionError

        raise NoSolutionError(f"no result at any of the {total} points; the first {kept.first_reason}")
