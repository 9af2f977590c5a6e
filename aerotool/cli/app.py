"""The ``aerotool`` command: finds the subcommands lazily and is the one error boundary.

Each subcommand lives in its own module with a ``register(app)`` function; only the
module of the command being run is imported, which keeps start-up lean.
"""

from __future__ import annotations

import importlib
import sys
from typing import Any, Literal, NoReturn

import typer
from typer.core import TyperGroup

from aerotool import __version__
from aerotool.cli.errors import translate
from aerotool.core.errors import AerotoolError
from aerotool.model.quoting import excerpt
from aerotool.output.console import error

COMMANDS: dict[str, str] = {
    "aircraft": "aerotool.cli.aircraft",
    "neutral-point": "aerotool.cli.neutral_point",
    "coeffs": "aerotool.cli.coeffs",
    "trim": "aerotool.cli.trim",
    "sweep-cm": "aerotool.cli.sweep_cm",
    "simulate": "aerotool.cli.simulate",
    "linearize": "aerotool.cli.linearize",
    "handling": "aerotool.cli.handling",
    "response": "aerotool.cli.response",
    "matrix": "aerotool.cli.matrix",
}
"""Subcommand name -> module defining ``register(app)``, in the order help lists them."""


def _load_command(name: str) -> Any:
    module = importlib.import_module(COMMANDS[name])
    group = getattr(module, "command_group", None)
    if group is not None:
        command = typer.main.get_command(group)
    else:
        sub = typer.Typer(add_completion=False, pretty_exceptions_enable=False, rich_markup_mode=HELP_MARKUP)
        module.register(sub)
        command = typer.main.get_command(sub)
    command.name = name
    _add_units(command)
    return command


def _add_units(command: Any) -> None:
    """Give `command` (and each subcommand of a group) the shared ``--units`` option."""
    from aerotool.cli.options import units_option

    subcommands = getattr(command, "commands", None)
    if subcommands:
        for sub in subcommands.values():
            _add_units(sub)
        return
    if not any(getattr(p, "name", None) == "units" for p in command.params):
        command.params.append(units_option())


UsageError: type[Exception] = next(c for c in typer.BadParameter.__mro__ if c.__name__ == "UsageError")
"""click's usage error, reached through typer's public ``BadParameter`` (typer vendors click from 0.26 on)."""
_CLICK_FLOW: tuple[type[BaseException], ...] = (
    next(c for c in typer.BadParameter.__mro__ if c.__name__ == "ClickException"), typer.Exit, typer.Abort,
)
"""click's own exceptions, which steer the command line and are not errors of aerotool."""
HELP_MARKUP: Literal["markdown"] = "markdown"
"""Help texts are Markdown: lines of a paragraph are joined and rewrapped to the terminal,
indented blocks (the examples) are kept as written."""
DEBUG_ENV = "AEROTOOL_DEBUG"
"""Set to 1 to see the traceback of an internal error."""


class _Boundary(TyperGroup):
    """Lazy subcommands; catches every :class:`AerotoolError` and usage error once.

    An aerotool error becomes one line on stderr and the exit code of
    :mod:`aerotool.cli.errors`; a command-line usage error (unknown option, missing
    argument) one line and exit 2.
    """

    def list_commands(self, ctx: Any) -> list[str]:
        return list(COMMANDS)

    def get_command(self, ctx: Any, cmd_name: str) -> Any:
        if cmd_name not in COMMANDS:
            import difflib

            close = difflib.get_close_matches(cmd_name, list(COMMANDS), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; commands: {', '.join(COMMANDS)}"
            raise UsageError(f"no such command {excerpt(cmd_name)}{hint}", ctx)  # type: ignore[call-arg]
        return _load_command(cmd_name)

    def invoke(self, ctx: Any) -> Any:
        try:
            return super().invoke(ctx)
        except AerotoolError as exc:
            label, message, code = translate(exc)
            error(message, label)
            raise typer.Exit(code) from None
        except _CLICK_FLOW:
            raise
        except OSError as exc:
            if not _help_write_failed(exc):
                raise _bug(exc) from None
            raise typer.Exit(1) from None
        except Exception as exc:  # a bug: one line, not a traceback (unless asked for)
            import os

            if os.environ.get(DEBUG_ENV):
                raise
            raise _bug(exc) from None

    def main(self, *args: Any, **kwargs: Any) -> Any:
        standalone = kwargs.pop("standalone_mode", True)
        try:
            rv = super().main(*args, **{**kwargs, "standalone_mode": False})
        except (UsageError, AerotoolError, OSError, KeyboardInterrupt) as exc:
            code = _before_the_command(exc)
            if not standalone:
                raise
            sys.exit(code)
        # without standalone mode, click returns an Exit's code instead of exiting
        if standalone:
            sys.exit(rv if isinstance(rv, int) else 0)
        return rv


def _before_the_command(exc: BaseException) -> int:
    """Say in one line what ended a run while its options were read (the exit status); re-raise what is not ours.

    A usage error (2; a bare group's help is 0), an error of an option's callback such as
    ``--version`` writing to a full disk, click failing to write ``--help`` (1), an interrupt (130).
    """
    if isinstance(exc, UsageError):
        if type(exc).__name__ == "NoArgsIsHelpError":  # a bare group (`aerotool aircraft`): its help, exit 0
            return 0
        ctx = getattr(exc, "ctx", None)
        hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
        error(f"{exc.format_message()}{hint}")  # type: ignore[attr-defined]
        return 2
    if isinstance(exc, AerotoolError):
        label, message, code = translate(exc)
        error(message, label)
        return code
    if isinstance(exc, OSError):
        if not _help_write_failed(exc):
            raise exc
        return 1
    error("interrupted")
    return 130


_WRITE_ERRNOS = frozenset({"EPIPE", "ENOSPC", "EIO", "EFBIG", "EDQUOT", "EBADF"})
"""Errors of a write to standard output (a closed pipe, a full disk, a closed descriptor)."""


def _help_write_failed(exc: OSError) -> bool:
    """Say in one line that click could not write help or usage to stdout (its own writes are not ours: they
    raise OSError); False for any other OSError (a bug)."""
    import errno

    if exc.errno is None or errno.errorcode.get(exc.errno) not in _WRITE_ERRNOS:
        return False
    from aerotool.output.console import _silence_stdout

    _silence_stdout()
    if isinstance(exc, BrokenPipeError):
        error("cannot write the results: standard output was closed by the reader")
    else:
        error(f"cannot write the results to standard output: {exc.strerror or exc}")
    return True


def _bug(exc: BaseException) -> typer.Exit:
    """Say in one line that `exc` is a bug in aerotool; the exit to raise."""
    error(f"{type(exc).__name__}: {excerpt(str(exc), 200)} (a bug in aerotool: please report it; "
          f"{DEBUG_ENV}=1 shows the traceback)", "internal error")
    return typer.Exit(1)


app = typer.Typer(
    name="aerotool",
    cls=_Boundary,
    help="Longitudinal flight dynamics from the shell: coefficients, neutral point, trim, "
    "cg sweeps and envelopes, simulation through still or turbulent air, linear models, handling "
    "qualities and responses, on an aircraft YAML file.",
    epilog="Examples:  aerotool aircraft list  |  aerotool neutral-point cessna182  |  "
    "aerotool trim cessna182 --throttle 100  |  aerotool trim cessna182 --speed 120:240:10 --png curves.png  |  "
    "aerotool sweep-cm cessna182 --x-cm -0.3:0.3:0.01 --png sweep.png  |  aerotool simulate cessna182 "
    "--throttle 100 --png flight/  |  aerotool linearize transport --x-cm -0.25 --throttle 0.3 --json  |  "
    "aerotool handling cessna182 --throttle 100 --require-level 1  |  aerotool response cessna182 "
    "--throttle 100 --output q --bode.  AIRCRAFT is a YAML file or a bundled name; angles are degrees and "
    "speeds ft/s unless a unit is written (0.02rad, 90kt); every command takes --units si to show its results "
    "in SI units (or set AEROTOOL_UNITS=si).",
    invoke_without_command=True,
    rich_markup_mode=HELP_MARKUP,
    pretty_exceptions_enable=False,
    add_completion=True,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        from aerotool.output.files import write_stdout

        write_stdout(f"aerotool {__version__}\n".encode())
        raise typer.Exit()


@app.callback()
def _root(
    ctx: typer.Context,
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Show the version."),
) -> None:
    """Longitudinal flight dynamics from the shell."""
    if ctx.invoked_subcommand is None and not ctx.resilient_parsing:
        print(ctx.get_help())  # a bare `aerotool`: the help, exit 0 (as `aerotool --help`)
        raise typer.Exit(0)


def _terminate(signum: int, frame: Any) -> None:
    """SIGTERM/SIGHUP: unwind like an interrupt, so a half-written output is removed."""
    raise SystemExit(128 + signum)


def run() -> int:
    """The command line of ``sys.argv`` as the console script runs it: the exit status, returned
    (for a program that embeds aerotool, and for tests that look at the process afterwards)."""
    import signal
    import warnings

    # numpy's floating-point RuntimeWarnings are not messages for a user: every result is
    # checked for finiteness and explained (the test suite still sees them: it calls `app`)
    warnings.simplefilter("ignore", RuntimeWarning)
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            signal.signal(getattr(signal, name), _terminate)
    try:
        app()
    except SystemExit as stop:
        return _status(stop.code)
    return 0


def _status(code: Any) -> int:
    """The exit status of a :class:`SystemExit` code, as the interpreter makes it (a message is printed, 1)."""
    if code is None:
        return 0
    if isinstance(code, int):
        return code
    print(code, file=sys.stderr)
    return 1


def main() -> NoReturn:
    """The command line of ``sys.argv``, ending in :class:`SystemExit` with its status (as a typer app does).

    The console script is :func:`aerotool.cli.process.console`: the same, in a process set up
    and ended for speed.
    """
    sys.exit(run())
