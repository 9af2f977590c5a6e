"""``python -m aerotool``: the console script."""

from aerotool.cli.process import console

console()
