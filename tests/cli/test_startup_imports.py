"""Commands that do not plot never import matplotlib; scipy only where needed (design, 4).

A correctness test, not a timing one (the timing is ``benchmarks/startup.py``): each
command runs in a fresh interpreter, and the test looks at ``sys.modules`` afterwards.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

WRAPPER = """
import json, sys
out, args = sys.argv[1], sys.argv[2:]
sys.argv = ["aerotool", *args]
from aerotool.cli.app import run
code = run()
with open(out, "w", encoding="utf-8") as fh:
    json.dump({"code": code, "modules": sorted(sys.modules)}, fh)
"""


def imported_by(tmp_path: Path, *args: str) -> tuple[set[str], str]:
    """Top-level packages imported by ``aerotool ARGS`` in a fresh interpreter, and its stdout."""
    out = tmp_path / "modules.json"
    proc = subprocess.run([sys.executable, "-c", WRAPPER, str(out), *args], capture_output=True, text=True,
                          cwd=tmp_path, timeout=120)
    assert proc.returncode == 0, proc.stderr
    record = json.loads(out.read_text(encoding="utf-8"))
    assert record["code"] == 0, proc.stderr
    return {m.split(".")[0] for m in record["modules"]}, proc.stdout


def test_neutral_point_json_is_lean(tmp_path: Path) -> None:
    top, stdout = imported_by(tmp_path, "neutral-point", "cessna182", "--json")
    assert json.loads(stdout)["x_np"] == pytest.approx(-0.613 / 4.41)
    assert "numpy" in top and "yaml" in top  # the wrapper really ran the command
    for heavy in ("matplotlib", "scipy", "rich", "PIL"):
        assert heavy not in top, f"{heavy} imported by neutral-point --json"


@pytest.mark.parametrize(
    "args",
    [
        ["neutral-point", "transport"],
        ["coeffs", "cessna182", "--json"],
        ["coeffs", "transport", "--csv", "c.csv"],
        ["aircraft", "show", "cessna182", "--json"],
        ["aircraft", "validate", "cessna182"],
    ],
    ids=lambda a: " ".join(a),
)
def test_commands_that_do_not_plot_never_import_matplotlib(tmp_path: Path, args: list[str]) -> None:
    top, _ = imported_by(tmp_path, *args)
    assert "matplotlib" not in top
    assert "scipy" not in top


def test_png_does_import_matplotlib(tmp_path: Path) -> None:
    """The check above can fail: with --png the same machinery sees matplotlib."""
    top, _ = imported_by(tmp_path, "coeffs", "cessna182", "--png", "s.png", "--json")
    assert "matplotlib" in top
    assert (tmp_path / "s.png").is_file()
