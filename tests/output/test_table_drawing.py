"""The shortcuts of :func:`aerotool.output.tables.print_tables` (fixed column widths, one row of multi-line
cells) draw exactly what rich draws without them, whatever the cells and the terminal width."""

from __future__ import annotations

import io

import pytest
from rich.console import Console

from aerotool.output import tables

ROWS = [[f"{100 + 5.1 * i:.1f}", f"{12.8 - 0.3 * i:.3f}", "—" if i % 7 == 3 else f"{-4.96 + 0.2 * i:.3f}",
         "!" if i > 30 else ""] for i in range(40)]
HEADERS = ["V\n[ft/s]", "alpha\n[deg]", "elevator\n[deg]", "note"]

CASES = {
    "numbers": (HEADERS, ROWS),
    "one row": (HEADERS, ROWS[:1]),
    "no rows": (HEADERS, []),
    "a tab": (HEADERS, [*ROWS[:3], ["1.0\t2", "3", "4", "x"], *ROWS[3:6]]),
    "other line breaks": (HEADERS, [["a\u2028b", "c\x0bd", "e\x85f", "g\x0ch"], *ROWS[:4]]),
    "wide characters": (HEADERS, [["日本語", "✈", "e\u0301", "ok"], *ROWS[:4]]),
    "an empty row": (HEADERS, [*ROWS[:2], ["", "", "", ""], *ROWS[2:4]]),
    "an empty last row": (HEADERS, [*ROWS[:3], ["", "", "", ""]]),
    "long text": (["quantity", "value"], [["a long description of a quantity " * 3, "1.0"], ["b", "2.0"]]),
}


def drawn(monkeypatch: pytest.MonkeyPatch, make, width: int, shortcuts: bool) -> str:
    buf = io.StringIO()
    monkeypatch.setattr(tables, "stdout_console",
                        lambda: Console(file=buf, width=width, highlight=False, soft_wrap=False))
    if not shortcuts:
        monkeypatch.setattr(tables, "_fixed_widths", lambda t, cells: None)
        monkeypatch.setattr(tables, "_one_row", lambda t, cells: t)
    tables.print_tables(make())
    monkeypatch.undo()
    return buf.getvalue()


@pytest.mark.parametrize("case", CASES)
@pytest.mark.parametrize("compact", [True, False])
@pytest.mark.parametrize("width", [20, 44, 80, 200])
def test_the_same_text_with_and_without_the_shortcuts(monkeypatch, case, compact, width):
    headers, rows = CASES[case]

    def make():
        return tables.table("A title that is long enough to wrap in a narrow terminal", headers, rows,
                            caption="a caption", compact=compact)

    assert drawn(monkeypatch, make, width, True) == drawn(monkeypatch, make, width, False)


def test_a_column_set_after_the_table_is_made_keeps_its_settings(monkeypatch):
    def make():
        t = tables.table("title", HEADERS, ROWS, compact=True)
        t.columns[1].style = "bold"
        t.columns[2].no_wrap = True
        t.columns[3].max_width = 3
        return t

    for width in (30, 80):
        assert drawn(monkeypatch, make, width, True) == drawn(monkeypatch, make, width, False)


def test_the_shortcut_is_taken_for_an_ordinary_table(monkeypatch):
    """(So that the comparisons above compare something.)"""
    t = tables.table("title", HEADERS, ROWS, compact=True)
    monkeypatch.setattr(tables, "stdout_console", lambda: Console(file=io.StringIO(), width=120))
    drawn_as = tables._fit_width(t, tables.stdout_console())
    assert len(drawn_as) == 1 and len(drawn_as[0].rows) == 1
    assert [c.width for c in drawn_as[0].columns] == [6, 6, 8, 4]
