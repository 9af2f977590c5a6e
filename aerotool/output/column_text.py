"""Rows held as columns, written as CSV, JSON Lines or indented JSON at array speed.

A range of 10 000 trims is 10 000 rows of some 25 values. Writing them one record (dict)
at a time costs more than solving them; here each column is formatted at once (numbers
through one ``repr`` of the column's list, texts once per distinct value) and the rows are
put together with one string template. The bytes are exactly those of the record-at-a-time
writers, units of the display included: :func:`aerotool.output.rows.csv_lines`,
:func:`aerotool.output.rows.jsonl_lines` and :func:`aerotool.output.files.json_text` of the
records :func:`records` gives (the tests compare them).

A :class:`Column` is numbers (an array: NaN and inf are ``null`` in JSON and empty in CSV),
booleans, texts (``str`` or ``None``), lists of texts (a row's warnings: a JSON list, in CSV
joined by `` | ``) or any JSON value (a row's other solutions). A *layout* says which columns
a JSON object holds under which keys, in order: a name, or ``(key, ((subkey, name), ...))``
for a nested object.
"""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from json.encoder import encode_basestring_ascii
from typing import Any, Literal, Union

import numpy as np

from aerotool.output import units
from aerotool.output.files import Plan, clean, json_text
from aerotool.output.rows import RowWriters, csv_field

Kind = Literal["number", "bool", "text", "texts", "json"]


@dataclass(frozen=True)
class Column:
    """One column of rows: its kind and its values (an array for numbers and booleans, else a sequence)."""

    kind: Kind
    values: Any


Layout = Sequence[Union[str, tuple[str, Sequence[tuple[str, str]]]]]
"""The keys of a JSON row in order: a column name, or ``(key, ((subkey, column name), ...))`` (a nested object
of number columns under a key without a unit of its own, as a trim's ``residual``)."""


def number(values: Any) -> Column:
    """A column of numbers (floats or integers)."""
    return Column("number", np.asarray(values))


def constant(value: float, n: int) -> Column:
    """A column with one number in every row."""
    return Column("number", np.full(n, value))


def _size(columns: Mapping[str, Column]) -> int:
    for c in columns.values():
        return len(c.values)
    return 0


def records(columns: Mapping[str, Column], layout: Layout, rows: Iterable[int]) -> list[dict[str, Any]]:
    """The rows `rows` as records (dicts in `layout` order; NaN as None), for tables and the generic writers."""
    out = []
    for i in rows:
        record: dict[str, Any] = {}
        for entry in layout:
            if isinstance(entry, str):
                record[entry] = _value(columns[entry], i)
            else:
                record[entry[0]] = {sub: _value(columns[name], i) for sub, name in entry[1]}
        out.append(record)
    return out


def _value(c: Column, i: int) -> Any:
    v = c.values[i]
    if c.kind == "number":
        v = v.item()
        return v if not isinstance(v, float) or v - v == 0.0 else None
    if c.kind == "bool":
        return bool(v)
    if c.kind == "texts":
        return list(v)
    return v


# --- cells -------------------------------------------------------------------------------------------------------

def _reprs(values: np.ndarray) -> list[str]:
    """``repr`` of every element (Python's float repr: the shortest text that reads back the same float),
    computed once per distinct value (bit for bit: -0.0 is not 0.0)."""
    if values.size == 0:
        return []
    if values.size > 16 and values.dtype.itemsize == 8:
        raw = values.view(np.int64)
        if (raw == raw[0]).all():  # a given quantity, the height, the density
            return [repr(values[:1].tolist()[0])] * values.size
        sample = np.sort(raw[:64])  # (np.unique without an index would import numpy.ma: 14 ms)
        if 2 * (1 + np.count_nonzero(sample[1:] != sample[:-1])) <= sample.size:  # else a full sort would not pay
            bits, inverse = np.unique(raw, return_inverse=True)
            if 2 * bits.size <= values.size:  # swept --set values, counts: a few distinct values
                texts = repr(bits.view(values.dtype).tolist())[1:-1].split(", ")
                return list(map(texts.__getitem__, inverse.ravel().tolist()))
    return repr(values.tolist())[1:-1].split(", ")


Memo = dict[tuple[bytes, str, str], list[str]]
"""Number cells already written in one call, by the values' bytes (theta is alpha in level flight)."""


def _numbers(values: np.ndarray, factor: float, missing: str, memo: Memo | None = None) -> list[str]:
    """Number cells: each value times `factor` (as the record writers scale), `missing` for NaN and inf."""
    a = np.asarray(values)
    if factor != 1.0:
        a = a.astype(float) * factor
    key = (a.tobytes(), a.dtype.str, missing)
    if memo is not None and key in memo:
        return memo[key]
    cells = _reprs(a)
    if a.dtype.kind == "f":
        with np.errstate(invalid="ignore"):
            bad = np.flatnonzero(~np.isfinite(a))
        for i in bad.tolist():
            cells[i] = missing
    if memo is not None:
        memo[key] = cells
    return cells


def _distinct(values: Sequence[Any], encode: Callable[[Any], str]) -> list[str]:
    """`encode` of each value, computed once per distinct value (texts repeat: kinds, warnings, reasons)."""
    table = {v: encode(v) for v in dict.fromkeys(values)}
    return list(map(table.__getitem__, values))


class _CsvField:
    """One CSV field as :func:`csv.writer` writes it among others (quoted only where it must be)."""

    def __init__(self) -> None:
        self._buf = io.StringIO()
        self._writer = csv.writer(self._buf, lineterminator="\n")

    def __call__(self, text: Any) -> str:
        if text == "":
            return ""  # alone on a line the writer would quote it; among other fields it is nothing
        self._buf.seek(0)
        self._buf.truncate()
        self._writer.writerow([text])
        return self._buf.getvalue()[:-1]


def _csv_cells(c: Column | None, factor: float, n: int, memo: Memo) -> list[str]:
    if c is None:
        return [""] * n
    if c.kind == "number":
        return _numbers(c.values, factor, "", memo)
    if c.kind == "bool":
        return ["True" if v else "False" for v in np.asarray(c.values).tolist()]
    field = _CsvField()
    return _distinct(c.values, lambda v: field(csv_field(units.cell(v, factor))))


def _json_cells(c: Column, factor: float, throttle_unit: str | None, indent: str | None, memo: Memo) -> list[str]:
    """JSON values of a column; `indent` is the indentation of the key (None: compact)."""
    if c.kind == "number":
        return _numbers(c.values, factor, "null", memo)
    if c.kind == "bool":
        return ["true" if v else "false" for v in np.asarray(c.values).tolist()]

    def encode(v: Any) -> str:
        if c.kind == "texts":
            return _texts(units.record(list(v), throttle_unit), indent)
        if indent is None:
            return json.dumps(clean(units.record(v, throttle_unit)), allow_nan=False, separators=(",", ":"))
        return json.dumps(clean(units.record(v, throttle_unit)), indent=2, allow_nan=False).replace("\n",
                                                                                                   "\n" + indent)

    if c.kind == "json":  # most rows have no other solutions
        return ["[]" if isinstance(v, (list, tuple)) and not v else encode(v) for v in c.values]
    return _distinct(c.values, encode)


def _texts(texts: list[str], indent: str | None) -> str:
    """A list of texts as ``json.dumps`` writes it (compact, or indented at `indent`): each text encoded by
    json's own string encoder, the list put together here (json.dumps costs ten times more for a row's warnings)."""
    if not texts:
        return "[]"
    if not all(isinstance(t, str) for t in texts):  # (a row's warnings are texts; anything else as json writes it)
        return (json.dumps(clean(texts), separators=(",", ":")) if indent is None
                else json.dumps(clean(texts), indent=2).replace("\n", "\n" + indent))
    items = [encode_basestring_ascii(t) for t in texts]
    if indent is None:
        return "[" + ",".join(items) + "]"
    inner = indent + "  "
    return "[\n" + inner + (",\n" + inner).join(items) + "\n" + indent + "]"


# --- CSV -----------------------------------------------------------------------------------------------------------

def csv_text(names: Sequence[str], columns: Mapping[str, Column]) -> bytes:
    """CSV lines (no header) of the named columns: what :func:`aerotool.output.rows.csv_lines` writes for
    the same rows as records. Names without a column are empty fields."""
    n = _size(columns)
    if n == 0:
        return b""
    _, factors = units.columns(list(names))
    memo: Memo = {}
    cells = [_csv_cells(columns.get(name), f, n, memo) for name, f in zip(names, factors)]
    return ("\n".join(map(",".join, zip(*cells))) + "\n").encode()


# --- JSON ----------------------------------------------------------------------------------------------------------

def _flat_names(layout: Layout) -> list[str]:
    names: list[str] = []
    for entry in layout:
        names.extend([entry] if isinstance(entry, str) else [name for _, name in entry[1]])
    return names


def _template(layout: Layout, keys: dict[str, str], depth: int | None, fixed: Sequence[str | None]) -> str:
    """The %-template of one JSON row: its keys written out, and for each value its text where `fixed` gives
    one (a value the same in every row), else ``%s``."""
    def key(k: str) -> str:
        return json.dumps(keys.get(k, k)).replace("%", "%%")

    slots = iter(fixed)

    def value() -> str:
        text = next(slots)
        return "%s" if text is None else text.replace("%", "%%")

    if depth is None:
        parts = [f"{key(e)}:{value()}" if isinstance(e, str) else
                 f"{key(e[0])}:{{" + ",".join(f"{key(s)}:{value()}" for s, _ in e[1]) + "}" for e in layout]
        return "{" + ",".join(parts) + "}"
    pad, inner = "  " * (depth + 1), "  " * (depth + 2)
    parts = [f"{pad}{key(e)}: {value()}" if isinstance(e, str) else
             f"{pad}{key(e[0])}: {{\n" + ",\n".join(f"{inner}{key(s)}: {value()}" for s, _ in e[1]) + f"\n{pad}}}"
             for e in layout]
    return "  " * depth + "{\n" + ",\n".join(parts) + "\n" + "  " * depth + "}"


def _json_rows(columns: Mapping[str, Column], layout: Layout, throttle_unit: str | None,
               depth: int | None) -> list[str]:
    """Each row as a JSON object (compact, or indented as ``json.dumps(indent=2)`` at `depth`)."""
    if _size(columns) == 0:
        return []
    names = _flat_names(layout)
    json_keys = [k for e in layout for k in ([e] if isinstance(e, str) else [e[0], *(s for s, _ in e[1])])]
    shown, factors = units.columns(json_keys)
    keys, factor = dict(zip(json_keys, shown)), dict(zip(json_keys, factors))
    if throttle_unit is not None and "throttle" in factor:  # the record writers scale it by the rows' unit
        factor["throttle"] = units.throttle(1.0, throttle_unit)
    value_keys = [k for e in layout for k in ([e] if isinstance(e, str) else [s for s, _ in e[1]])]
    indent = None if depth is None else "  " * (depth + 1)
    memo: Memo = {}
    cells = [_json_cells(columns[name], factor[k], throttle_unit, indent, memo) for name, k in zip(names, value_keys)]
    n = len(cells[0])
    same = [c.count(c[0]) == n for c in cells]  # given quantities, the height, most flags: written into the template
    template = _template(layout, keys, depth, [c[0] if k else None for c, k in zip(cells, same)])
    varying = [c for c, k in zip(cells, same) if not k]
    return list(map(template.__mod__, zip(*varying))) if varying else [template % ()] * n


def jsonl_text(columns: Mapping[str, Column], layout: Layout, throttle_unit: str | None = None) -> bytes:
    """One compact JSON object per line: what :func:`aerotool.output.rows.jsonl_lines` writes for the records."""
    rows = _json_rows(columns, layout, throttle_unit, None)
    return ("\n".join(rows) + "\n").encode() if rows else b""


def json_rows(columns: Mapping[str, Column], layout: Layout, throttle_unit: str | None = None) -> list[str]:
    """The rows as the items of ``"rows"`` in an indented JSON document (see :func:`json_document`)."""
    return _json_rows(columns, layout, throttle_unit, 2)


def json_document(head: dict[str, Any], rows: Sequence[str]) -> bytes:
    """``json_text({**head, "rows": [...]})`` from rows already written by :func:`json_rows`."""
    text = json_text({**head, "rows": []})
    empty = '"rows": []\n}\n'
    assert text.endswith(empty)
    if not rows:
        return text.encode()
    return (text[:-len(empty)] + '"rows": [\n' + ",\n".join(rows) + "\n  ]\n}\n").encode()


# --- streamed ------------------------------------------------------------------------------------------------------

class ColumnWriters(RowWriters):
    """:class:`aerotool.output.rows.RowWriters` fed whole columns: ``--csv`` and ``--jsonl`` of rows in chunks.

    The same outputs, with the same guarantees (standard output, symlinks, atomic replacement,
    nothing left behind by a failed run), the same header, and the same bytes as writing the
    chunk's records (:func:`records`) would give. (It writes to the streams of its base class;
    a public ``write_text`` there would let it do without them.)
    """

    def __init__(self, plan: Plan, csv_columns: Sequence[str], layout: Layout) -> None:
        super().__init__(plan, csv_columns)
        self._names = list(csv_columns)
        self._layout = layout

    def write_columns(self, columns: Mapping[str, Column]) -> None:
        """Write a chunk of rows to every streamed output."""
        if self._csv is not None:
            self._csv.write(csv_text(self._names, columns))
        if self._jsonl is not None:
            self._jsonl.write(jsonl_text(columns, self._layout))


@contextmanager
def column_writers(plan: Plan, csv_columns: Sequence[str], layout: Layout) -> Iterator[ColumnWriters]:
    """:class:`ColumnWriters` that put their files in place when the block ends well, and drop them otherwise
    (as :func:`aerotool.output.rows.row_writers`)."""
    writers = ColumnWriters(plan, csv_columns, layout)
    try:
        yield writers
    except BaseException:
        writers.abort()
        raise
    writers.commit()
