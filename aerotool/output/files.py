"""Where results go: stdout, and output paths that behave as a shell user expects.

- ``-`` is standard output (for one output of a run; not together with ``--json``).
- A symlink is written through to its target; the link itself stays.
- A special file (FIFO, character device, ``/dev/stdout``, process substitution) is written
  directly, in one go.
- A regular file is written atomically: to a temporary file beside the target, then
  renamed over it, keeping an existing file's permission bits. An interrupted or failed
  write (including SIGTERM/SIGHUP, see ``aerotool.cli.app``) leaves no temporary file and
  the old file untouched.
- Every output path of a run is checked before anything is computed (:func:`plan`), and
  nothing is written until everything has been rendered in memory (:func:`write_all`).
"""

from __future__ import annotations

import csv
import errno
import io
import json
import math
import os
import stat
import sys
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from aerotool.core.errors import AerotoolError, InputError
from aerotool.output import units
from aerotool.output.values import finite_or_none

STDOUT = "-"
"""The path that means standard output."""

FIGURE_SUFFIXES = (".png", ".svg", ".pdf")
"""What ``--png`` accepts: matplotlib writes each format by its extension."""


class OutputError(AerotoolError, OSError):
    """An output could not be written (disk full, closed pipe, ...): exit code 1."""


def clean(value: Any) -> Any:
    """Make a value JSON-safe: numpy to Python, NaN/inf to None, tuples to lists."""
    if isinstance(value, dict):
        return {str(k): clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean(v) for v in value]
    if isinstance(value, np.ndarray):
        return [clean(v) for v in value.tolist()]
    if isinstance(value, (np.floating, float)):
        return finite_or_none(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.bool_):
        return bool(value)
    return value


def json_text(obj: dict[str, Any]) -> str:
    """One JSON object (NaN as null), indented, with a final newline."""
    return json.dumps(clean(units.record(obj)), indent=2, allow_nan=False) + "\n"


def emit_json(obj: dict[str, Any]) -> None:
    """Print exactly one JSON object on stdout."""
    write_stdout(json_text(obj).encode())


def write_stdout(data: bytes) -> None:
    """Write bytes to standard output; a closed or failing stdout is an :class:`OutputError`."""
    stream = sys.stdout
    if stream is None:
        raise OutputError("cannot write the results: standard output is closed")
    try:
        stream.flush()
        buffer = getattr(stream, "buffer", None)
        if buffer is not None:
            _write_all(buffer, data)
            buffer.flush()
        else:  # a text-only stream (tests capture stdout so)
            stream.write(data.decode())
            stream.flush()
    except BrokenPipeError:
        raise OutputError("cannot write the results: standard output was closed by the reader") from None
    except (OSError, ValueError) as exc:
        raise OutputError(f"cannot write the results to standard output: {_reason(exc)}") from None


def _write_all(buffer: Any, data: bytes) -> None:
    """Write all of `data`: a pipe whose reader has gone takes part of a big write without an error (the
    rest then raises), and a write that takes nothing more is a failure."""
    view = memoryview(data)
    while view:
        written = buffer.write(view)
        if not written:
            raise OSError(errno.EPIPE, "standard output takes no more data")
        view = view[written:]


def _reason(exc: BaseException) -> str:
    return exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc) or type(exc).__name__


def show_path(path: str | Path) -> str:
    """A path as it goes into a one-line message: escaped, and cut if very long."""
    text = repr(str(path))[1:-1]
    return text if len(text) <= 120 else text[:80] + "..." + text[-30:]


@dataclass(frozen=True)
class Target:
    """One output a run will write.

    Attributes
    ----------
    option : str
        The option that named it (``--csv``), for messages.
    path : str
        As the user wrote it; ``-`` is stdout.
    kind : {"file", "dir"}
        A single file, or a folder that the run fills with `names`.
    names : tuple of str
        For a folder: the files written in it.
    suffixes : tuple of str
        For a file: the extensions accepted (empty: any).
    """

    option: str
    path: str
    kind: Literal["file", "dir"] = "file"
    names: tuple[str, ...] = ()
    suffixes: tuple[str, ...] = ()

    @property
    def to_stdout(self) -> bool:
        """The target is standard output."""
        return self.kind == "file" and self.path == STDOUT


@dataclass(frozen=True)
class Plan:
    """The checked outputs of a run (:func:`plan`)."""

    targets: tuple[Target, ...] = field(default_factory=tuple)

    @property
    def uses_stdout(self) -> bool:
        """One of the outputs is standard output (tables must then stay off stdout)."""
        return any(t.to_stdout for t in self.targets)

    def target(self, option: str) -> Target | None:
        """The target named by `option`, if that output was asked for."""
        return next((t for t in self.targets if t.option == option), None)


def plan(targets: Iterable[Target | None], json_on_stdout: bool = False, inputs: Iterable[str] = ()) -> Plan:
    """Check every output of a run before any work is done.

    Parameters
    ----------
    targets : iterable of Target or None
        The outputs asked for (``None``: not asked for).
    json_on_stdout : bool
        ``--json`` prints on stdout.
    inputs : iterable of str
        Files the run reads (the aircraft file, a schedule): no output may replace one.

    Raises
    ------
    InputError
        A path that cannot be written, a folder where a file is expected or the reverse,
        an unsupported extension, two outputs on one path, an output on an input, or two
        outputs on stdout.
    """
    chosen = tuple(t for t in targets if t is not None)
    on_stdout = [t.option for t in chosen if t.to_stdout] + (["--json"] if json_on_stdout else [])
    if len(on_stdout) > 1:
        raise InputError(f"{' and '.join(on_stdout)} would both write to standard output; send one to a file")
    seen: dict[str, str] = {}
    for source in inputs:
        if source and source != STDOUT and os.path.isfile(source):
            seen[os.path.realpath(source)] = f"the input {show_path(source)}"
    for t in chosen:
        for where in _check_file(t) if t.kind == "file" else _check_dir(t):
            key = os.path.realpath(where)
            if key in seen:
                what = "is read by this run" if seen[key].startswith("the input") else "writes there too"
                raise InputError(f"{t.option} {show_path(where)}: {seen[key]} {what}; give each output its own path")
            seen[key] = f"{t.option} {show_path(t.path)}" if where == t.path else f"{t.option} ({Path(where).name})"
    return Plan(chosen)


def _check_file(t: Target) -> list[str]:
    if t.to_stdout:
        return []
    where = f"{t.option} {show_path(t.path)}"
    if not t.path:
        raise InputError(f"{t.option}: expected a file name, got an empty path")
    if t.path.endswith(("/", os.sep)):
        raise InputError(f"{where}: a trailing slash means a folder; expected a file name")
    _check_writable_file(t.path, where)
    if t.suffixes and Path(t.path).suffix.lower() not in t.suffixes and not _is_special(t.path):
        raise InputError(f"{where}: expected a file name ending in {' or '.join(t.suffixes)}")
    return [t.path]


def _is_special(path: str) -> bool:
    """An existing FIFO or device (written directly, in the default format)."""
    try:
        return not stat.S_ISREG(os.stat(path).st_mode) and not stat.S_ISDIR(os.stat(path).st_mode)
    except OSError:
        return False


def _check_writable_file(path: str, where: str) -> None:
    try:
        st = os.stat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise InputError(f"{where}: cannot be written: {_reason(exc)}") from None
    if st is not None and stat.S_ISDIR(st.st_mode):
        raise InputError(f"{where}: is a directory; expected a file name")
    if st is not None and not stat.S_ISREG(st.st_mode):
        return  # a FIFO, a device, /dev/stdout: written directly
    parent = os.path.dirname(os.path.realpath(path)) or "."
    if not os.path.isdir(parent):
        raise InputError(f"{where}: folder {show_path(os.path.dirname(path) or '.')} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise InputError(f"{where}: folder {show_path(os.path.dirname(path) or '.')} is not writable")


def _check_dir(t: Target) -> list[str]:
    where = f"{t.option} {show_path(t.path)}"
    if not t.path or t.path == STDOUT:
        raise InputError(f"{t.option}: expected a folder (the run writes {', '.join(t.names)}), got {t.path!r}")
    try:
        st = os.stat(t.path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise InputError(f"{where}: cannot be used as a folder: {_reason(exc)}") from None
    if st is not None and not stat.S_ISDIR(st.st_mode):
        raise InputError(f"{where}: is a file; expected a folder ({', '.join(t.names)} go in it)")
    inside = [os.path.join(t.path, n) for n in t.names]
    if st is None:  # created when written: nothing inside it to check yet
        _check_creatable_dir(t.path, where)
        return inside
    for p in inside:
        _check_writable_file(p, f"{t.option} {show_path(p)}")
    return inside


def _check_creatable_dir(path: str, where: str) -> None:
    probe = Path(path).absolute()
    while not probe.exists():
        probe = probe.parent
    if not probe.is_dir():
        raise InputError(f"{where}: {show_path(probe)} is not a directory")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(f"{where}: folder {show_path(probe)} is not writable")


def write_all(outputs: Plan, contents: Mapping[str, bytes | Mapping[str, bytes]]) -> list[str]:
    """Write every rendered output of a run; returns the paths written (for messages).

    `contents` maps each target's option to its bytes (a file) or to name -> bytes (a
    folder). Call it only when everything has been rendered.
    """
    written: list[str] = []
    for t in outputs.targets:
        data = contents.get(t.option)
        if data is None:
            continue
        if isinstance(data, Mapping):
            _make_dir(t.path)
            for name, blob in data.items():
                path = os.path.join(t.path, name)
                write_output(path, blob)
                written.append(path)
        else:
            write_output(t.path, data)
            written.append(t.path)
    return written


def _make_dir(path: str) -> None:
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as exc:
        raise OutputError(f"cannot create folder {show_path(path)}: {_reason(exc)}") from None


def write_output(path: str | Path, data: bytes) -> None:
    """Write `data` to `path`: ``-`` is stdout, special files directly, regular files atomically."""
    path = str(path)
    if path == STDOUT:
        write_stdout(data)
        return
    try:
        st = os.stat(path)
    except OSError:
        st = None
    try:
        if st is not None and not stat.S_ISREG(st.st_mode):
            with open(path, "wb") as fh:  # a FIFO or a device: no rename, no temporary file
                fh.write(data)
        else:
            _replace_atomically(os.path.realpath(path), data, None if st is None else stat.S_IMODE(st.st_mode))
    except OSError as exc:
        raise OutputError(f"cannot write {show_path(path)}: {_reason(exc)}") from None


def _replace_atomically(target: str, data: bytes, mode: int | None) -> None:
    folder = os.path.dirname(target) or "."
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{os.path.basename(target)}.", suffix=".tmp")
    try:
        if mode is None:  # a new file gets the usual mode (mkstemp makes 0600)
            umask = os.umask(0)
            os.umask(umask)
            mode = 0o666 & ~umask
        os.fchmod(fd, mode)
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def csv_text(header: Sequence[str], rows: Iterable[Sequence[Any]]) -> str:
    """CSV text with full-precision numbers; NaN written as an empty field."""
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")
    names, factors = units.columns(list(header))
    writer.writerow(names)
    if units.is_si():
        rows = ([units.cell(v, f) for v, f in zip(row, factors)] for row in rows)
    for row in rows:
        writer.writerow([_csv_field(v) for v in row])
    return buf.getvalue()



def _csv_field(v: Any) -> Any:
    if isinstance(v, (float, np.floating)):
        f = float(v)
        return repr(f) if math.isfinite(f) else ""
    return "" if v is None else v


def csv_bytes(header: Sequence[str], columns: Sequence[Any]) -> bytes:
    """CSV of equal-length columns, as bytes ready for :func:`write_all`."""
    return csv_text(header, zip(*columns)).encode()
