"""Where messages go: results to stdout, everything else (warnings, progress) to stderr."""

from __future__ import annotations

import sys
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from rich.console import Console


def stdout_console() -> Console:
    """A rich console on stdout (rich imported only when a table is drawn).

    A reader that closes the pipe (``| head -1``) or a failing write (``> /dev/full``)
    ends the run with :class:`aerotool.output.files.OutputError` (one line, exit 1), as
    every other output does.
    """
    import os

    from rich.console import Console

    from aerotool.output.files import OutputError

    if sys.stdout is None:  # started with stdout closed (>&-)
        raise OutputError("cannot write the results: standard output is closed")

    class _StdoutConsole(Console):
        def on_broken_pipe(self) -> None:
            self.quiet = True
            _silence_stdout()
            raise OutputError("cannot write the results: standard output was closed by the reader")

        def _check_buffer(self) -> None:
            try:
                super()._check_buffer()  # type: ignore[misc]
            except OutputError:
                raise
            except OSError as exc:
                self.quiet = True
                raise OutputError(f"cannot write the results to standard output: {exc.strerror or exc}") from None

    # piped output has no terminal width: use a wide one rather than rich's 80 columns
    width = None if sys.stdout.isatty() or "COLUMNS" in os.environ else 160
    return _StdoutConsole(file=sys.stdout, highlight=False, soft_wrap=False, width=width)


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def error(message: str, label: str = "error") -> None:
    """One line on stderr: ``aerotool: error: ...``."""
    from aerotool.output.units import words

    print(f"aerotool: {label}: {words(message)}", file=sys.stderr)


def warn(message: str) -> None:
    """One warning line on stderr."""
    from aerotool.output.units import words

    print(f"aerotool: warning: {words(message)}", file=sys.stderr)


def info(message: str) -> None:
    """A progress or information line on stderr."""
    from aerotool.output.units import words

    print(f"aerotool: {words(message)}", file=sys.stderr)
