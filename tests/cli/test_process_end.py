"""The console script (:mod:`aerotool.cli.process`) ends its process without the interpreter's teardown:
nothing written is lost, and every exit status is the one the command gave."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from aerotool.cli.app import _status

EXE = Path(sys.executable).with_name("aerotool")


def aerotool(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(EXE), *args], capture_output=True, text=True, timeout=120)


def test_everything_written_reaches_the_reader() -> None:
    """A streamed CSV of 2001 rows and a table in a pipe: every byte arrives before the process ends."""
    done = aerotool("trim", "cessna182", "--speed", "100:300:0.1", "--csv", "-")
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert len(lines) == 2002 and lines[-1].startswith("True,") and done.stdout.endswith("\n")
    version = aerotool("--version")
    assert (version.returncode, version.stdout) == (0, f"aerotool {__import__('aerotool').__version__}\n")


@pytest.mark.parametrize(("args", "status"), [
    (["trim", "cessna182", "--spede", "1"], 2),           # a usage error
    (["trim", "cessna182", "--glide", "--x-cm", "-0.139"], 1),  # no trim
    (["neutral-point", "no-such-aircraft"], 2),           # bad input
    (["handling", "cessna182", "--throttle", "100", "--require-level", "1"], 0),
])
def test_exit_statuses_pass_through(args: list[str], status: int) -> None:
    done = aerotool(*args)
    assert done.returncode == status, done.stderr
    assert "Traceback" not in done.stderr


@pytest.mark.parametrize("args", ["--version", "--help", "trim --help", "aircraft show --help"])
def test_the_version_or_help_on_a_full_disk_is_one_line_exit_1(args: str) -> None:
    """Written while the options are read, before any command: the boundary still says it in one line."""
    done = subprocess.run(["bash", "-c", f"'{EXE}' {args} > /dev/full"], capture_output=True, text=True, timeout=60)
    assert done.returncode == 1
    assert done.stderr == "aerotool: error: cannot write the results to standard output: No space left on device\n"


def test_exit_codes_as_the_interpreter_makes_them(capsys: pytest.CaptureFixture[str]) -> None:
    assert _status(None) == 0 and _status(0) == 0 and _status(3) == 3
    assert _status("a message") == 1
    assert capsys.readouterr().err == "a message\n"


def _probe(code: str, env: dict[str, str]) -> str:
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def _env_without(*prefixes: str) -> dict[str, str]:
    import os

    return {k: v for k, v in os.environ.items() if not k.startswith(prefixes)}


def test_one_blas_thread_unless_the_user_chose() -> None:
    code = ("import os; from aerotool.cli.process import one_blas_thread; "
            "print(one_blas_thread(), os.environ.get('OPENBLAS_NUM_THREADS'))")
    clean = _env_without("OPENBLAS_", "GOTO_", "OMP_", "MKL_")
    assert _probe(code, clean) == "True 1"
    assert _probe(code, {**clean, "OMP_NUM_THREADS": "3"}) == "False None"
    late = "import numpy, os; from aerotool.cli.process import one_blas_thread; print(one_blas_thread())"
    assert _probe(late, clean) == "False"  # too late once numpy is loaded: nothing is changed


def test_the_allocator_is_tuned_only_where_the_user_did_not() -> None:
    code = "from aerotool.cli.process import tune_allocator; print(tune_allocator())"
    clean = _env_without("MALLOC_")
    glibc = sys.platform.startswith("linux") and __import__("platform").libc_ver()[0] == "glibc"
    assert _probe(code, clean) == str(glibc)
    assert _probe(code, {**clean, "MALLOC_ARENA_MAX": "2"}) == "False"


@pytest.mark.parametrize("output", [["--jsonl", "-"], ["--json"], ["--csv", "-"]])
def test_a_reader_that_leaves_early_makes_a_big_range_fail(output: list[str]) -> None:
    """`| head -1` on 10 001 rows written at once: the pipe takes part of the write without an error, the rest
    must still fail (one line, exit 1), not end the run as if everything had been written."""
    proc = subprocess.Popen([str(EXE), "trim", "cessna182", "--speed", "100:300:0.02", *output],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.readline()
    proc.stdout.close()
    status = proc.wait(timeout=120)
    err = proc.stderr.read()
    assert status == 1, err
    assert err.splitlines()[-1] == "aerotool: error: cannot write the results: standard output was closed by the reader"


def test_what_print_left_in_the_buffer_is_flushed_before_the_end() -> None:
    """A bare `aerotool` prints its help with print(): only the end's flush writes it to a pipe."""
    from typer.testing import CliRunner

    from aerotool.cli.app import app

    done = aerotool()
    in_process = CliRunner().invoke(app, [], prog_name="aerotool", env={"COLUMNS": "80"})
    assert done.returncode == 0 and in_process.exit_code == 0, done.stderr
    assert len(done.stdout) > 1000 and done.stdout == in_process.stdout
