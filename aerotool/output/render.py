"""The one way a command hands its result to the user: JSON for scripts or tables."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import Any, TypeVar

from aerotool.output.console import warn
from aerotool.output.files import emit_json

R = TypeVar("R")


def show(
    result: R,
    json: bool,
    record: Callable[[R], dict[str, Any]],
    tables: Callable[[R], None],
    warnings: Iterable[str] = (),
) -> None:
    """Warnings on stderr, then exactly one JSON object (``--json``) or the tables on stdout.

    Parameters
    ----------
    result : object
        A core result.
    json : bool
        ``--json`` was given.
    record, tables : callable
        Turn the result into a JSON-ready dict, or print it as tables.
    warnings : iterable of str
        Printed on stderr either way (the JSON records carry them too where they matter).
    """
    for w in warnings:
        warn(w)
    if json:
        emit_json(record(result))
    else:
        tables(result)
