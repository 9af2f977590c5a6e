"""The ``aerotool`` command: registers the subcommands and is the one error boundary."""

from __future__ import annotations

from typing import Any

import typer
from typer.core import TyperGroup

from aerotool import __version__
from aerotool.core.errors import AerotoolError
from aerotool.output.console import error


class _Boundary(TyperGroup):
    """Catches every :class:`AerotoolError` once: one line on stderr, its exit code."""

    def invoke(self, ctx: Any) -> Any:
        try:
            return super().invoke(ctx)
        except AerotoolError as exc:
            error(str(exc), exc.label)
            raise typer.Exit(exc.exit_code) from None


app = typer.Typer(
    name="aerotool",
    cls=_Boundary,
    help="Longitudinal flight dynamics from the shell: coefficients, neutral point, trim, "
    "cg sweeps, simulation and linear models on an aircraft YAML file.",
    no_args_is_help=True,
    pretty_exceptions_enable=False,
    add_completion=False,
    context_settings={"help_option_names": ["-h", "--help"]},
)


def _version(value: bool) -> None:
    if value:
        print(f"aerotool {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: bool = typer.Option(False, "--version", callback=_version, is_eager=True, help="Show the version."),
) -> None:
    """Longitudinal flight dynamics from the shell."""


def _register() -> None:
    from aerotool.cli import aircraft, coeffs, neutral_point

    app.add_typer(aircraft.app, name="aircraft")
    app.command("coeffs")(coeffs.coeffs)
    app.command("neutral-point")(neutral_point.neutral_point)
    for name in ("trim", "sweep_cm", "simulate", "linearize", "matrix"):
        try:
            module = __import__(f"aerotool.cli.{name}", fromlist=["register"])
        except ModuleNotFoundError as exc:
            if exc.name != f"aerotool.cli.{name}":
                raise
            continue
        module.register(app)


_register()


def main() -> None:
    """Console-script entry point."""
    app()
