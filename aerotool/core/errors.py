"""The one error hierarchy of aerotool.

Every error the tool raises on purpose derives from :class:`AerotoolError` and carries
the exit code the command-line boundary uses. The boundary (``aerotool.cli.app``)
catches them once and prints one line on stderr.
"""

from __future__ import annotations


class AerotoolError(Exception):
    """Base class of every deliberate aerotool error."""

    exit_code: int = 1
    label: str = "error"


class InputError(AerotoolError):
    """Bad input: the command line or an aircraft file (exit code 2)."""

    exit_code = 2


class AircraftFileError(InputError):
    """An aircraft file that cannot be read or does not validate.

    Parameters
    ----------
    source : str
        The file (or ``--set``) the problem is in.
    message : str
        What is wrong and what was expected.
    line : int, optional
        1-based line number, where YAML gives one.
    key : str, optional
        Dotted key path such as ``aero.CL_alpha``.
    """

    def __init__(
        self, source: str, message: str, line: int | None = None, key: str | None = None
    ) -> None:
        self.source = source
        self.line = line
        self.key = key
        self.detail = message
        where = source if line is None else f"{source}:{line}"
        what = f"{key}: {message}" if key else message
        super().__init__(f"{where}: {what}")


class NoSolutionError(AerotoolError):
    """A question with no answer: no trim exists, no convergence (exit code 1)."""

    exit_code = 1
    label = "no solution"


class SimulationError(AerotoolError):
    """The numerical integration failed (exit code 1)."""

    exit_code = 1
    label = "simulation failed"
