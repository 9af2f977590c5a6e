"""The aircraft shipped inside the package, found by name after any kind of install."""

from __future__ import annotations

import difflib
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from aerotool.model.errors import AircraftFileError
from aerotool.model.reading import STDIN

if TYPE_CHECKING:
    from importlib.resources.abc import Traversable

_PACKAGE = "aerotool.aircraft"

STDIN_DISPLAY = "<stdin>"
"""How standard input (``-``) is named in messages."""


def _folder() -> Path | Traversable:
    """The folder of the bundled files: next to the package's module where it is on disk (every ordinary
    install), else what :mod:`importlib.resources` finds (which costs a few ms at each start)."""
    import aerotool.aircraft as package

    origin = getattr(package, "__file__", None)
    if origin is not None and Path(origin).parent.is_dir():
        return Path(origin).parent
    from importlib import resources

    return resources.files(_PACKAGE)


def bundled_names() -> list[str]:
    """Names of the bundled aircraft (file stems), sorted."""
    return sorted(p.name[: -len(".yaml")] for p in _folder().iterdir() if p.name.endswith(".yaml"))


def bundled_path(name: str) -> Path:
    """Path of a bundled aircraft file."""
    return Path(str(_folder().joinpath(f"{name}.yaml")))


def _exists(path: Path) -> bool:
    """Whether something is at `path`; True where the check itself fails (the reader then says why)."""
    try:
        return path.exists()
    except (OSError, ValueError):  # a name too long, a folder that cannot be searched, a NUL byte
        return True


def resolve_aircraft(ref: str, read: Callable[[Path, str], str]) -> tuple[str, str]:
    """Text and display name of `ref`: ``-`` (standard input), an existing path, else a bundled name.

    A reference that looks like a path (has a separator or a .yaml/.yml suffix) and does
    not exist is a missing file; anything else is looked up among the bundled names.
    """
    if ref == STDIN:
        return read(Path(STDIN), STDIN_DISPLAY), STDIN_DISPLAY
    names = bundled_names()
    if not ref.strip():
        raise AircraftFileError(repr(ref), f"empty name; expected an aircraft YAML file or a bundled name "
                                f"({', '.join(names)})")
    path = Path(ref)
    looks_like_path = "/" in ref or "\\" in ref or path.suffix in (".yaml", ".yml")
    if looks_like_path or _exists(path):
        return read(path, ref), ref
    if ref in names:
        return read(bundled_path(ref), f"{ref} (bundled)"), f"{ref} (bundled)"
    close = difflib.get_close_matches(ref, names, n=1) if len(ref) <= 100 else []
    hint = f"; did you mean {close[0]!r}?" if close else ""
    raise AircraftFileError(ref, f"no such file, nor a bundled aircraft (bundled: {', '.join(names)}){hint}")
