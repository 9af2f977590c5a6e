"""``table(..., keys=N)``: a table too wide for the terminal repeats its first N columns in every part."""

from __future__ import annotations

import pytest

from aerotool.output.tables import print_tables, table


def _parts(out: str) -> list[list[list[str]]]:
    """The body rows (cells) of each printed part; a part starts at its title line."""
    parts: list[list[list[str]]] = []
    for line in (text.replace("│", " ") for text in out.splitlines()):
        if line.startswith("wide"):
            parts.append([])
        elif line.strip().startswith("r") and parts:
            parts[-1].append(line.split())
    return parts


@pytest.mark.parametrize("keys", [1, 2, 3])
def test_every_part_repeats_the_key_columns(keys: int, monkeypatch: pytest.MonkeyPatch,
                                           capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("COLUMNS", "60")
    headers = [f"key{j}" for j in range(3)] + [f"value{j}" for j in range(12)]
    rows = [[f"r{i}{j}" for j in range(3)] + [f"{i}.{j:02d}00" for j in range(12)] for i in range(1, 4)]
    print_tables(table("wide", headers, rows, compact=True, keys=keys))
    parts = _parts(capsys.readouterr().out)
    assert len(parts) >= 2
    seen = set()
    for part in parts:
        for i, cells in enumerate(part):
            assert cells[:keys] == rows[i][:keys]  # the key columns, in every part
            seen |= set(cells[keys:])
    assert set().union(*(r[keys:] for r in rows)) <= seen  # every other cell is printed once somewhere


def test_default_repeats_the_first_column(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setenv("COLUMNS", "40")
    print_tables(table("wide", ["a", "b", "c", "d", "e"], [["r1", "2.00000000", "3.00000000", "4.00000000", "5.0000"]]))
    parts = _parts(capsys.readouterr().out)
    assert len(parts) >= 2 and all(p[0][0] == "r1" and len(p[0]) > 1 for p in parts)
