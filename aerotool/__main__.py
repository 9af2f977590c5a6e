"""``python -m aerotool``."""

from aerotool.cli.app import main

main()
