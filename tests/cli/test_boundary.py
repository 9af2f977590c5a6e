"""The one error boundary: internal errors are one line, bare `aerotool` is help and exit 0."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from aerotool.cli.app import DEBUG_ENV, app


def test_unexpected_exception_is_one_line_exit_1(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.output.coeffs_figure as figure

    def broken(*args: object, **kwargs: object) -> bytes:
        raise RuntimeError("plot failed\nsecond line")

    monkeypatch.setattr(figure, "render_coefficient_sheet", broken)
    monkeypatch.delenv(DEBUG_ENV, raising=False)
    out = tmp_path / "c.png"
    result = CliRunner().invoke(app, ["coeffs", "cessna182", "--png", str(out)])
    assert result.exit_code == 1
    assert result.stderr.count("\n") == 1 and result.stderr.startswith("aerotool: internal error: RuntimeError")
    assert "Traceback" not in result.stderr and not out.exists()


def test_debug_env_lets_the_traceback_through(monkeypatch: pytest.MonkeyPatch) -> None:
    import aerotool.output.coeffs_figure as figure

    def broken(*args: object, **kwargs: object) -> bytes:
        raise RuntimeError("plot failed")

    monkeypatch.setattr(figure, "render_coefficient_sheet", broken)
    monkeypatch.setenv(DEBUG_ENV, "1")
    result = CliRunner().invoke(app, ["coeffs", "cessna182", "--png", "/tmp/never-written.png"])
    assert isinstance(result.exception, RuntimeError)


def test_bare_command_shows_help_and_exits_0() -> None:
    result = CliRunner().invoke(app, [])
    assert result.exit_code == 0
    assert "Usage" in result.stdout and "trim" in result.stdout and result.stderr == ""


@pytest.mark.parametrize(("words", "expected"), [("aerotool tr", "trim"), ("aerotool trim cess", "cessna182"),
                                                 ("aerotool trim cessna182 --thr", "--throttle"),
                                                 ("aerotool aircraft import", "import-avl")])
def test_bash_completion(words: str, expected: str, monkeypatch: pytest.MonkeyPatch) -> None:
    env = {"_AEROTOOL_COMPLETE": "complete_bash", "COMP_WORDS": words, "COMP_CWORD": str(len(words.split()) - 1)}
    result = CliRunner().invoke(app, [], env=env, prog_name="aerotool")
    assert result.exit_code == 0
    assert expected in result.stdout.split(), result.stdout


def test_zsh_completion() -> None:
    env = {"_AEROTOOL_COMPLETE": "complete_zsh", "_TYPER_COMPLETE_ARGS": "aerotool sweep"}
    result = CliRunner().invoke(app, [], env=env, prog_name="aerotool")
    assert result.exit_code == 0 and "sweep-cm" in result.stdout


def test_help_into_a_closed_pipe_is_not_an_internal_error() -> None:
    import os
    import subprocess
    import sys

    read_end, write_end = os.pipe()
    os.close(read_end)  # the reader is gone before anything is written
    try:
        done = subprocess.run([sys.executable, "-m", "aerotool", "simulate", "--help"], stdout=write_end,
                              stderr=subprocess.PIPE, text=True, timeout=60)
    finally:
        os.close(write_end)
    assert "internal error" not in done.stderr
    assert done.returncode == 1
