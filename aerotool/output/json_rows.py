"""One JSON object with long lists of rows, the rows rendered as they are computed: memory flat in the rows.

``--json`` prints exactly one object, which for a long run holds lists of many rows (``sweep-cm
--json`` over 10^6 positions). Keeping those rows as Python objects until the end costs about a
kilobyte each; :class:`JsonLists` instead renders each chunk of rows to JSON text as soon as it is
computed and keeps the text in a temporary file (in memory while it is small). The object around
the lists is built at the end, with :meth:`JsonLists.placeholder` where each list goes, and
:meth:`JsonLists.emit` writes it out: text for text what :func:`aerotool.output.files.json_text`
gives for the object with the lists in place (indented, NaN as null, in the units shown).
"""

from __future__ import annotations

import json
import re
import secrets
import tempfile
from collections.abc import Callable, Sequence
from json.encoder import encode_basestring_ascii
from typing import Any

from aerotool.output import units
from aerotool.output.files import OutputError, clean, json_text, write_stdout

IN_MEMORY_BYTES = 8 << 20
"""Rendered rows kept in memory before the temporary file goes to disk."""
WRITE_BYTES = 1 << 20
"""Bytes written to the output at a time."""


def _item_text(item: Any, throttle_unit: str | None) -> str:
    """One item as :func:`json.dumps` writes it at indent 2, at the left margin (NaN as null).

    An object's plain values (the usual row) are written here one by one as :mod:`json`
    writes each: its indenting encoder is pure Python and several times slower.
    """
    value = units.record(item, throttle_unit)
    if not isinstance(value, dict) or not value:
        return json.dumps(clean(value), indent=2, allow_nan=False)
    lines = []
    for k, v in value.items():
        text = _scalar(v)
        if text is None:
            text = json.dumps(clean(v), indent=2, allow_nan=False).replace("\n", "\n  ")
        lines.append(f"  {encode_basestring_ascii(str(k))}: {text}")
    return "{\n" + ",\n".join(lines) + "\n}"


def _scalar(v: Any) -> str | None:
    """A plain Python scalar as :func:`json.dumps` writes it after :func:`~aerotool.output.files.clean`
    (NaN and inf as null), or None for anything else (containers, numpy values)."""
    kind = type(v)
    if kind is float:
        return float.__repr__(v) if v - v == 0.0 else "null"
    if kind is str:
        return encode_basestring_ascii(v)
    if kind is bool:
        return "true" if v else "false"
    if kind is int:
        return int.__repr__(v)
    if v is None:
        return "null"
    return None


class JsonLists:
    """Named lists of JSON items, rendered as they are added, for one object written at the end.

    Parameters
    ----------
    throttle_unit : str, optional
        The items' throttle unit for SI output (``"hp"``: engine power); default the loaded aircraft's.
    in_memory_bytes : int
        Rendered text kept in memory before it spills to a temporary file.
    """

    def __init__(self, throttle_unit: str | None = None, in_memory_bytes: int = IN_MEMORY_BYTES) -> None:
        self._file = tempfile.SpooledTemporaryFile(max_size=in_memory_bytes)
        self._segments: dict[str, list[tuple[int, int]]] = {}
        self._counts: dict[str, int] = {}
        self._end = 0
        self._throttle_unit = throttle_unit
        # a placeholder no text of the results can contain: NUL and a token of this run
        self._prefix = f"\x00aerotool-list-{secrets.token_hex(8)}:"
        self._marks = re.compile(re.escape(json.dumps(self._prefix)[:-1]) + r'[^"\\]*\\u0000"')

    def __enter__(self) -> JsonLists:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Drop the rendered text."""
        self._file.close()

    def _start(self, name: str) -> None:
        self._segments.setdefault(name, [])
        self._counts.setdefault(name, 0)

    def add(self, name: str, items: Sequence[Any]) -> None:
        """Render `items` and append them to the list `name` (the first call for a name starts it)."""
        self._start(name)
        if not items:
            return
        text = ",\n".join(_item_text(item, self._throttle_unit) for item in items)
        data = (",\n" + text if self._counts[name] else text).encode()
        try:
            self._file.seek(self._end)
            self._file.write(data)
        except OSError as exc:
            raise OutputError(f"cannot keep the JSON rows in a temporary file: {exc.strerror or exc}") from None
        self._segments[name].append((self._end, len(data)))
        self._end += len(data)
        self._counts[name] += len(items)

    def count(self, name: str) -> int:
        """Items in the list `name` so far."""
        return self._counts.get(name, 0)

    def placeholder(self, name: str) -> str:
        """What to put in the object where the list `name` goes (an empty list if nothing was added)."""
        if not (name.isascii() and name.isprintable()) or '"' in name or "\\" in name:
            raise ValueError(f"name: expected printable ASCII without quotes or backslashes, got {name!r}")
        self._start(name)
        return f"{self._prefix}{name}\x00"

    def emit(self, obj: dict[str, Any], write: Callable[[bytes], None] = write_stdout) -> None:
        """Write `obj` with every placeholder replaced by its list, as one indented JSON object."""
        text = json_text(obj)
        out = _Buffer(write)
        done = 0
        for mark in self._marks.finditer(text):
            out.add(text[done:mark.start()].encode())
            self._write_list(json.loads(mark.group(0))[len(self._prefix):-1], _indent_at(text, mark.start()), out)
            done = mark.end()
        out.add(text[done:].encode())
        out.flush()

    def _write_list(self, name: str, indent: int, out: _Buffer) -> None:
        if not self._counts.get(name):
            out.add(b"[]")
            return
        pad = b"\n" + b" " * (indent + 2)
        out.add(b"[" + pad)
        for offset, length in self._segments[name]:
            self._file.seek(offset)
            while length > 0:
                block = self._file.read(min(WRITE_BYTES, length))
                length -= len(block)
                out.add(block.replace(b"\n", pad))
        out.add(b"\n" + b" " * indent + b"]")


def _indent_at(text: str, at: int) -> int:
    """The indentation of the line holding position `at`."""
    start = text.rfind("\n", 0, at) + 1
    return len(text[start:at]) - len(text[start:at].lstrip(" "))


class _Buffer:
    """Bytes gathered into writes of about :data:`WRITE_BYTES`."""

    def __init__(self, write: Callable[[bytes], None]) -> None:
        self._write = write
        self._parts: list[bytes] = []
        self._size = 0

    def add(self, data: bytes) -> None:
        self._parts.append(data)
        self._size += len(data)
        if self._size >= WRITE_BYTES:
            self.flush()

    def flush(self) -> None:
        if self._parts:
            self._write(b"".join(self._parts))
            self._parts, self._size = [], 0
