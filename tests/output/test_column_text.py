"""Rows written from columns are byte for byte what the record-at-a-time writers give, in both unit systems.

The reference is the generic path every other command uses: a dict per row through
``rows.csv_lines``, ``rows.jsonl_lines`` and ``files.json_text`` (with their own unit
conversion); the fast path formats whole columns. Rows with and without a trim, warnings,
other solutions, swept --set keys and pull-up keys are all in the chunks compared.
"""

from __future__ import annotations

import json
from collections.abc import Iterator

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from aerotool.core.pull_up_rows import pull_up_rows
from aerotool.core.trim import trim_many
from aerotool.core.trim_spec import TrimSpec
from aerotool.output import column_text as ct
from aerotool.output import units
from aerotool.output.files import json_text
from aerotool.output.rows import csv_lines, jsonl_lines
from aerotool.output.trim_view import csv_columns, csv_record, row_columns, row_layout, row_records


@pytest.fixture(params=["imperial", "si"])
def system(request: pytest.FixtureRequest) -> Iterator[str]:
    units.use(request.param)
    units.use_throttle("hp")
    yield request.param
    units.use("imperial")
    units.use_throttle(None)


def _chunks(cessna, transport):  # type: ignore[no-untyped-def]
    """(aircraft, rows, extra, pull-up) of several kinds: unsolved rows, warnings, two solutions, pull-ups."""
    level = trim_many(cessna, TrimSpec.level(throttle=100.0), {"throttle": np.array([10.0, 20.0, 100.0, 150.0, 260.0])})
    pull = trim_many(cessna, TrimSpec(V_ft_s=150.0, gamma_rad=0.0, load_factor=2.5),
                     {"V_ft_s": np.array([90.0, 150.0, 200.0, 260.0])}, np.array([-0.3, 0.0, 0.1, 0.2]))
    two = trim_many(transport, TrimSpec.level(throttle=0.3), {"throttle": np.array([0.2, 0.3, 0.9])},
                    np.array([-0.25, -0.25, -0.1]), h_ft=5000.0)
    return [(cessna, level, {"mass.weight": 2400.0}, None), (cessna, pull, {}, pull_up_rows(cessna, pull)),
            (transport, two, {"aero.CM_q": -10.0, "mass.x_cm": -0.25}, None)]


def test_csv_jsonl_and_json_equal_the_record_writers(cessna, transport, system: str) -> None:
    kinds = set()
    for ac, rows, extra, pull in _chunks(cessna, transport):
        units.use_throttle(ac.propulsion.throttle_unit)
        cols = row_columns(rows, extra, pull)
        layout = row_layout(extra, pull is not None)
        records = row_records(rows, extra, pull)
        names = csv_columns(extra, pull is not None)
        kinds |= {"unsolved" if not r["solved"] else "others" if r["other_solutions"] else
                  "warned" if r["warnings"] else "plain" for r in records}
        assert ct.csv_text(names, cols) == csv_lines(names, [csv_record(r) for r in records])
        assert ct.jsonl_text(cols, layout) == jsonl_lines(records)
        head = {"aircraft": ac.name, "throttle_unit": ac.propulsion.throttle_unit, "n_rows": len(records)}
        unit = ac.propulsion.throttle_unit
        assert ct.json_document(head, ct.json_rows(cols, layout, unit)) == json_text({**head, "rows": records}).encode()
    assert kinds == {"unsolved", "others", "warned", "plain"}  # every kind of row was compared


def test_si_really_converts(cessna, system: str) -> None:
    """The comparison above can fail: in SI the speed column is renamed and scaled (x 0.3048 exactly)."""
    rows = trim_many(cessna, TrimSpec.level(V_ft_s=150.0), {"V_ft_s": np.array([150.0, 200.0])})
    line = json.loads(ct.jsonl_text(row_columns(rows), row_layout()).splitlines()[1])
    if system == "si":
        assert line["V_m_s"] == 200.0 * 0.3048 and "V_ft_s" not in line
        assert line["residual"].keys() == {"along_N", "normal_N", "moment_N_m"}
        assert line["throttle"] == pytest.approx(rows.throttle[1] * 0.74569987158227, rel=1e-12)
    else:
        assert line["V_ft_s"] == 200.0 and line["throttle"] == rows.throttle[1]


def test_texts_are_quoted_and_numbers_keep_every_bit() -> None:
    """CSV quoting of commas, quotes and newlines; -0.0, NaN, inf, tiny and huge numbers; repeated values."""
    n = 40
    rng = np.random.default_rng(3)
    values = np.concatenate([[-0.0, 0.0, np.nan, np.inf, -np.inf, 1e-300, 1e300, 0.1 + 0.2], rng.normal(size=n - 8)])
    repeated = np.repeat([1.5, -0.0, 0.0, 2.0], n // 4)  # few distinct values: formatted once each
    texts = ['a "quoted", text', "two\nlines", "", None, "plain"] * (n // 5)
    cols = {"x_ft": ct.number(values), "r": ct.number(repeated), "count": ct.number(np.arange(n)),
            "ok": ct.Column("bool", np.arange(n) % 2 == 0), "note": ct.Column("text", texts),
            "list": ct.Column("texts", [("one", "t,wo"), ()] * (n // 2))}
    layout = ["x_ft", "r", "count", "ok", "note", "list"]
    records = ct.records(cols, layout, range(n))
    assert records[0]["x_ft"] == 0.0 and str(records[0]["x_ft"]) == "-0.0" and records[2]["x_ft"] is None
    names = [*layout, "absent"]  # a column no row has: empty fields
    assert ct.csv_text(names, cols) == csv_lines(names, records)
    assert ct.jsonl_text(cols, layout) == jsonl_lines(records)
    assert ct.json_document({"a": 1}, ct.json_rows(cols, layout)) == json_text({"a": 1, "rows": records}).encode()


@given(st.lists(st.text(), max_size=4), st.sampled_from([None, "", "    ", "      "]))
def test_a_list_of_texts_is_written_as_json_dumps_writes_it(texts, indent):
    """A row's warnings: compact as in JSON Lines, indented as in a document's rows (any text, any escape)."""
    expected = (json.dumps(texts, separators=(",", ":")) if indent is None
                else json.dumps(texts, indent=2).replace("\n", "\n" + indent))
    assert ct._texts(texts, indent) == expected


@pytest.mark.parametrize("n", [1, 3])
def test_percent_signs_in_keys_and_in_values_the_same_in_every_row(n):
    """A value the same in every row is written into the row template: '%' in it, or in a key, stays text."""
    cols = {"a%b": ct.number(np.arange(float(n))), "c%sd": ct.Column("text", ["x%sy"] * n),
            "e%%": ct.Column("text", ["%"] * n), "f": ct.Column("texts", [("50% of %s",)] * n)}
    layout = ["a%b", "c%sd", "e%%", "f"]
    records = ct.records(cols, layout, range(n))
    assert ct.jsonl_text(cols, layout) == jsonl_lines(records)
    document = ct.json_document({"rows_of": "%s"}, ct.json_rows(cols, layout))
    assert document.decode() == json_text({"rows_of": "%s", "rows": records})
