"""Rows streamed as they are computed: CSV and JSON Lines written in chunks, memory flat in the rows.

A run over many conditions hands each chunk of row records (dicts) to :class:`RowWriters`,
which writes them at once to every streamed output: ``--csv`` (one line per row, the
columns fixed up front) and ``--jsonl`` (one JSON object per line). Outputs behave as
:mod:`aerotool.output.files` promises: ``-`` is standard output, a symlink is written
through, a special file (FIFO, device) directly; a regular file is written to a
temporary file beside it and renamed over it only when the run ends well, keeping an
existing file's permission bits -- a failed run leaves the old file untouched.
"""

from __future__ import annotations

import csv
import io
import json
import os
import stat
import tempfile
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from typing import IO, Any

from aerotool.output import units
from aerotool.output.files import STDOUT, OutputError, Plan, clean, show_path, write_stdout


class _Stream:
    """One streamed output: standard output, a special file, or a temporary file renamed at the end."""

    def __init__(self, path: str) -> None:
        self.path = path
        self._tmp: str | None = None
        self._target = path
        self._fh: IO[bytes] | None = None
        if path == STDOUT:
            return
        try:
            st: os.stat_result | None = os.stat(path)
        except OSError:
            st = None
        try:
            if st is not None and not stat.S_ISREG(st.st_mode):
                self._fh = open(path, "wb")  # a FIFO or a device: written directly
                return
            self._target = os.path.realpath(path)
            fd, self._tmp = tempfile.mkstemp(dir=os.path.dirname(self._target) or ".",
                                             prefix=f".{os.path.basename(self._target)}.", suffix=".tmp")
            os.fchmod(fd, stat.S_IMODE(st.st_mode) if st is not None else 0o666 & ~_umask())
            self._fh = os.fdopen(fd, "wb")
        except OSError as exc:
            self.abort()
            raise OutputError(f"cannot write {show_path(path)}: {exc.strerror or exc}") from None

    def write(self, data: bytes) -> None:
        if self._fh is None:
            write_stdout(data)
            return
        try:
            self._fh.write(data)
        except OSError as exc:
            raise OutputError(f"cannot write {show_path(self.path)}: {exc.strerror or exc}") from None

    def commit(self) -> None:
        """Finish the output: close it, and put a regular file in place."""
        if self._fh is None:
            return
        try:
            self._fh.close()
            self._fh = None
            if self._tmp is not None:
                os.replace(self._tmp, self._target)
                self._tmp = None
        except OSError as exc:
            self.abort()
            raise OutputError(f"cannot write {show_path(self.path)}: {exc.strerror or exc}") from None

    def abort(self) -> None:
        """Drop the output: the temporary file is removed, an existing file stays as it was."""
        if self._fh is not None:
            try:
                self._fh.close()
            except OSError:
                pass
            self._fh = None
        if self._tmp is not None:
            try:
                os.unlink(self._tmp)
            except OSError:
                pass
            self._tmp = None


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def csv_field(value: Any) -> Any:
    """A CSV cell: full-precision floats, NaN and None empty, lists of text joined with ' | '."""
    kind = type(value)
    if kind is float:
        return repr(value) if value - value == 0.0 else ""  # inf - inf and NaN - NaN are NaN
    if kind is bool or kind is str or kind is int:
        return value
    if value is None:
        return ""
    if isinstance(value, (list, tuple)):
        return " | ".join(str(v) for v in value)
    if isinstance(value, float):
        return csv_field(float(value))
    return value


def csv_lines(columns: Sequence[str], records: Sequence[dict[str, Any]], header: bool = False) -> bytes:
    """The CSV lines of `records` (the named `columns`, missing ones empty), with the header line first if asked."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    names, factors = units.columns(list(columns))
    if header:
        writer.writerow(names)
    if units.is_si():
        scaled = [(c, f) for c, f in zip(columns, factors)]
        for r in records:
            writer.writerow([csv_field(units.cell(r.get(c), f)) for c, f in scaled])
    else:
        for r in records:
            writer.writerow([csv_field(r.get(c)) for c in columns])
    return buf.getvalue().encode()


def jsonl_lines(records: Sequence[dict[str, Any]]) -> bytes:
    """One compact JSON object per line (NaN as null)."""
    return "".join(json.dumps(clean(units.record(r)), allow_nan=False, separators=(",", ":")) + "\n"
                   for r in records).encode()


class RowWriters:
    """The streamed outputs of a run: ``--csv`` (with its columns) and ``--jsonl``, each optional."""

    def __init__(self, plan: Plan, csv_columns: Sequence[str], csv_record: Callable[[dict[str, Any]], dict[str, Any]]
                 | None = None, csv_option: str = "--csv", jsonl_option: str = "--jsonl") -> None:
        self._columns = list(csv_columns)
        self._flat = csv_record
        self._csv: _Stream | None = None
        self._jsonl: _Stream | None = None
        csv_target, jsonl_target = plan.target(csv_option), plan.target(jsonl_option)
        try:
            if csv_target is not None:
                self._csv = _Stream(csv_target.path)
                self._csv.write(csv_lines(self._columns, [], header=True))
            if jsonl_target is not None:
                self._jsonl = _Stream(jsonl_target.path)
        except BaseException:
            self.abort()
            raise

    @property
    def active(self) -> bool:
        """Some output is streamed (else rows need not be rendered for it)."""
        return self._csv is not None or self._jsonl is not None

    def write(self, records: Sequence[dict[str, Any]]) -> None:
        """Write a chunk of rows to every streamed output."""
        if self._csv is not None:
            flat = records if self._flat is None else [self._flat(r) for r in records]
            self._csv.write(csv_lines(self._columns, flat))
        if self._jsonl is not None:
            self._jsonl.write(jsonl_lines(records))

    def commit(self) -> None:
        for s in (self._csv, self._jsonl):
            if s is not None:
                s.commit()

    def abort(self) -> None:
        for s in (self._csv, self._jsonl):
            if s is not None:
                s.abort()


@contextmanager
def row_writers(plan: Plan, csv_columns: Sequence[str],
                csv_record: Callable[[dict[str, Any]], dict[str, Any]] | None = None) -> Iterator[RowWriters]:
    """:class:`RowWriters` that put their files in place when the block ends well, and drop them otherwise.

    `csv_record` turns a row record into the flat one the CSV columns name (nested keys spread out).
    """
    writers = RowWriters(plan, csv_columns, csv_record)
    try:
        yield writers
    except BaseException:
        writers.abort()
        raise
    writers.commit()
