"""The console script's process: set up for array work before the command runs, ended without teardown after.

:func:`aerotool.cli.app.run` is the command line itself; :func:`console` (the ``aerotool``
script and ``python -m aerotool``) wraps it in what only the owner of a process should do:

- numpy's BLAS gets one thread unless the user set a count: aerotool's linear algebra is on
  3x3 to 6x6 matrices (stacked for batches), where BLAS threads never help, and starting
  them costs every command about 0.1 s of processor time at numpy's import;
- glibc's malloc keeps :data:`HEAP_PAD_BYTES` of slack at the top of its heap unless the
  user tunes malloc: a batch makes and frees many arrays of a few MB, which the default
  slack of 128 KB hands back to the system and faults in again page by page (about a
  fifth of a 10 000-point solve);
- the process ends with :func:`os._exit` once stdout and stderr are flushed: freeing every
  module's objects costs a command tens of milliseconds (numpy's alone some 30 ms) and does
  nothing for it, since each command has closed and put in place its output files by
  then. mypy ends its runs the same way. Under a tracer, a profiler, coverage or ``python
  -i``, whose work is done at exit, the normal exit is kept.
"""

from __future__ import annotations

import os
import sys
from typing import NoReturn

from aerotool.cli.app import run
from aerotool.output.console import error

BLAS_THREAD_VARIABLES = ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
"""A thread count the user set in any of these is kept."""
HEAP_PAD_BYTES = 64 << 20
"""Slack that glibc's malloc keeps when its heap grows or shrinks (``M_TOP_PAD``). It raises a big range's
peak resident size by up to some 20 MB (a 10 000-point trim range: about 90 MB instead of 70 MB)."""


def console() -> NoReturn:
    """The ``aerotool`` console script: :func:`aerotool.cli.app.run` in a process set up and ended for speed."""
    one_blas_thread()
    tune_allocator()
    end(run())


def one_blas_thread() -> bool:
    """Ask numpy's BLAS for one thread (only before numpy is imported); whether it was asked."""
    if "numpy" in sys.modules or any(name in os.environ for name in BLAS_THREAD_VARIABLES):
        return False
    os.environ["OPENBLAS_NUM_THREADS"] = "1"
    return True


def tune_allocator() -> bool:
    """Let glibc's malloc keep :data:`HEAP_PAD_BYTES` at the top of its heap; whether it was set.

    Only on Linux, and not when the user tunes malloc (any ``MALLOC_*`` variable).
    """
    if not sys.platform.startswith("linux") or any(k.startswith("MALLOC_") for k in os.environ):
        return False
    try:
        import ctypes

        mallopt = ctypes.CDLL(None).mallopt
    except (OSError, AttributeError):  # not glibc, or no such function
        return False
    m_top_pad = -2  # <malloc.h>
    return bool(mallopt(m_top_pad, HEAP_PAD_BYTES))


def _observed() -> bool:
    """Whether something that does its work at exit watches the process (tracer, profiler, coverage, -i)."""
    return (sys.gettrace() is not None or sys.getprofile() is not None or bool(sys.flags.inspect)
            or "coverage" in sys.modules)


def end(status: int) -> NoReturn:
    """End the process with `status` once the standard streams are flushed, without the interpreter's teardown.

    What is still buffered on stdout and cannot be written makes a successful run fail with
    one line, as a failing write does (exit 1).
    """
    if _observed():
        sys.exit(status)
    try:
        if sys.stdout is not None:
            sys.stdout.flush()
    except (OSError, ValueError) as exc:
        from aerotool.output.console import _silence_stdout

        _silence_stdout()
        if status == 0:
            reason = "was closed by the reader" if isinstance(exc, BrokenPipeError) else f"failed: {exc}"
            try:
                error(f"cannot write the results: standard output {reason}")
            except (OSError, ValueError):
                pass
            status = 1
    try:
        if sys.stderr is not None:
            sys.stderr.flush()
    except (OSError, ValueError):
        pass
    os._exit(status)
