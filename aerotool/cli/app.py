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
        except BrokenPipeError:  # the reader went away while click wrote (a subcommand's --help | head)
            from aerotool.output.console import _silence_stdout

            _silence_stdout()
            error("cannot write the results: standard output was closed by the reader")
            raise typer.Exit(1) from None
        except Exception as exc:  # a bug: one line, not a traceback (unless asked for)
            import os

            if os.environ.get(DEBUG_ENV):
                raise
            error(f"{type(exc).__name__}: {excerpt(str(exc), 200)} (a bug in aerotool: please report it; "
                  f"{DEBUG_ENV}=1 shows the traceback)", "internal error")
            raise typer.Exit(1) from None

    def main(self, *args: Any, **kwargs: Any) -> Any:
        standalone = kwargs.pop("standalone_mode", True)
        try:
            rv = super().main(*args, **{**kwargs, "standalone_mode": False})
        except UsageError as exc:
            if type(exc).__name__ == "NoArgsIsHelpError":  # a bare group (`aerotool aircraft`): its help, exit 0
                if not standalone:
                    raise
                sys.exit(0)
            ctx = getattr(exc, "ctx", None)
            hint = f" (see '{ctx.command_path} --help')" if ctx is not None else ""
            error(f"{exc.format_message()}{hint}")  # type: ignore[attr-defined]
            if not standalone:
                raise
            sys.exit(2)
        except AerotoolError as exc:  # from an eager option's callback (--version), before any command runs
            label, message, code = translate(exc)
            error(message, label)
            if not standalone:
                raise
            sys.exit(code)
        except KeyboardInterrupt:
            error("interrupted")
            if not standalone:
                raise
            sys.exit(130)
        # without standalone mode, click returns an Exit's code instead of exiting
        if standalone:
            sys.exit(rv if isinstance(rv, int) else 0)
        return rv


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
    """Console-script entry point: :func:`run`, then the end of the process (:func:`_end`)."""
    _one_blas_thread()
    _tune_allocator()
    _end(run())


_BLAS_THREADS = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def _one_blas_thread() -> bool:
    """Ask numpy's BLAS for one thread (before numpy is imported); whether it was asked.

    aerotool's linear algebra is on 3x3 to 6x6 matrices (stacked for batches), where BLAS
    threads never help; starting them costs every command about 0.1 s of processor time
    at numpy's import. A thread count the user set (any of :data:`_BLAS_THREADS`) is kept.
    """
    import os

    if "numpy" in sys.modules or any(name in os.environ for name in _BLAS_THREADS):
        return False
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    return True


HEAP_PAD_BYTES = 64 << 20
"""Slack that glibc's malloc keeps when its heap grows or shrinks (``M_TOP_PAD``), for the console script."""


def _tune_allocator() -> bool:
    """Let glibc's malloc keep :data:`HEAP_PAD_BYTES` of slack at the top of its heap; whether it was set.

    A batch of trims makes and frees many arrays of a few MB; with the default slack of
    128 KB the heap is handed back to the system and faulted in again page by page at every
    one, which costs a 10 000-point range about a fifth of its solve. This is the process's
    own allocator, so only the console script sets it (not :func:`run`, not the library),
    only on Linux, and not when the user tunes malloc (any ``MALLOC_*`` variable). The memory
    stays virtual until used: a run's peak resident size does not grow.
    """
    import os

    if not sys.platform.startswith("linux") or any(k.startswith("MALLOC_") for k in os.environ):
        return False
    try:
        import ctypes

        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # not glibc, or no such function
        return False
    m_top_pad = -2  # <malloc.h>
    return bool(mallopt(m_top_pad, HEAP_PAD_BYTES))


def _end(status: int) -> NoReturn:
    """End the process with `status` once the standard streams are flushed, without the interpreter's
    teardown.

    Freeing every module's objects at exit costs a command tens of milliseconds (numpy's
    alone some 30 ms) and does nothing for it: each command has closed and put in place its
    own output files by then. mypy ends its runs the same way. Under coverage measurement,
    whose data an exit handler writes, the normal exit is kept.
    """
    import os

    if "coverage" in sys.modules:
        sys.exit(status)
    try:
        if sys.stdout is not None:
            sys.stdout.flush()
    except (OSError, ValueError) as exc:  # what is left in the buffer cannot be written
        from aerotool.output.console import _silence_stdout

        _silence_stdout()
        if status == 0:
            reason = "closed by the reader" if isinstance(exc, BrokenPipeError) else str(exc)
            error(f"cannot write the results: standard output {reason}")
            status = 1
    try:
        if sys.stderr is not None:
            sys.stderr.flush()
    except (OSError, ValueError):
        pass
    os._exit(status)
