"""`sweep-cm` streams (issue 12): rows written a chunk at a time, byte for byte what one chunk writes,
and nothing kept per point that the outputs do not need."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from aerotool.cli import sweep_cm
from aerotool.cli.app import app

runner = CliRunner()

CASES = {
    "static, gap at the neutral point": ["cessna182", "--x-cm", "-0.3:0.3:0.01"],
    "static exact, elevator given": ["cessna182", "--x-cm", "-0.3:0.3:0.03", "--moment", "exact", "--elevator", "2"],
    "level flight, stability": ["transport", "--x-cm", "-0.4:0.1:0.02", "--throttle", "0.3", "--stability"],
    "variants, stability": ["transport", "--x-cm", "-0.3:-0.2:0.01", "--throttle", "0.3", "--stability",
                            "--set", "propulsion.thrust_moment_arm=0,2"],
    "variants, static": ["cessna182", "--x-cm", "-0.2:0.2:0.05", "--set", "aero.CM_alpha=-0.5,-0.6,-0.7"],
}


def outputs(tmp: Path, args: list[str], extra: list[str]) -> dict[str, bytes]:
    """stdout, stderr, the CSV and the JSON Lines of one run."""
    csv, jsonl = tmp / "s.csv", tmp / "s.jsonl"
    r = runner.invoke(app, ["sweep-cm", *args, *extra, "--csv", str(csv), "--jsonl", str(jsonl)])
    assert r.exit_code == 0, r.stderr
    return {"stdout": r.stdout.encode(), "stderr": r.stderr.encode(), "csv": csv.read_bytes(),
            "jsonl": jsonl.read_bytes()}


@pytest.mark.parametrize("args", CASES.values(), ids=CASES.keys())
@pytest.mark.parametrize("extra", [["--json"], []], ids=["json", "table"])
def test_chunks_write_byte_for_byte_what_one_chunk_writes(tmp_path, monkeypatch, args, extra):
    one = outputs(tmp_path, args, extra)  # every sweep here fits in one chunk of STREAM_ROWS
    monkeypatch.setattr(sweep_cm, "STREAM_ROWS", 3)
    chunked = outputs(tmp_path, args, extra)
    for name in one:
        assert chunked[name] == one[name], name
    n_rows = len(one["csv"].splitlines()) - 1
    assert n_rows == len(one["jsonl"].splitlines()) > 3
    if extra:
        assert len(json.loads(one["stdout"])["rows"]) == n_rows


def test_rows_are_written_a_chunk_at_a_time(tmp_path, monkeypatch):
    from aerotool.output import rows

    written: list[int] = []
    real = rows.RowWriters.write

    def counting(self, records):
        written.append(len(records))
        real(self, records)

    monkeypatch.setattr(rows.RowWriters, "write", counting)
    monkeypatch.setattr(sweep_cm, "STREAM_ROWS", 7)
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "-0.3:0.3:0.02", "--set", "mass.weight=2000,2600",
                            "--csv", str(tmp_path / "s.csv")])
    assert r.exit_code == 0, r.stderr
    assert written == [7, 7, 7, 7, 3] * 2  # 31 positions per variant
    assert len((tmp_path / "s.csv").read_text().splitlines()) == 1 + 62


def run_for(args: list[str], json: bool = False) -> sweep_cm.Run:
    """The Run the command builds for a transport sweep at throttle 0.3 (the options parsed as it parses them)."""
    from aerotool.cli import ranges
    from aerotool.cli.trim_options import TrimOptions
    from aerotool.output.files import plan

    variants = ranges.load_variants("transport", args)
    xs = np.linspace(-0.4, 0.1, 2001)
    how = sweep_cm.sweep_how(variants.aircraft[0], TrimOptions(throttle="0.3"), True, 0.0)
    return sweep_cm.Run(variants, xs, how, plan([]), json)


def test_only_the_shown_rows_and_one_number_per_point_are_kept():
    done, figures, lists = sweep_cm.stream(run_for(["propulsion.thrust_moment_arm=0,2"]), chunk_rows=100)
    assert lists is None and figures == {}
    for v in done:
        assert v.kept == [] and v.kept_stab == [] and v.max_re == []  # nothing per point once the boundary is found
        assert sum(s.x_cm.size for s in v.shown) <= 20 and sum(r.size for r in v.shown_re) <= 20
        assert v.n == 2001 and len(v.shown) == 21  # one (small) piece per chunk
    assert done[1].boundary_x_cm == pytest.approx(-0.2481, abs=1e-4)  # exercise 19 (b) for e_T = 2 ft


def test_json_rows_are_rendered_as_they_come():
    done, _, lists = sweep_cm.stream(run_for([], json=True), chunk_rows=500)
    assert lists is not None
    try:
        assert lists.count("rows") == 2001 and lists.count("stability-0") == 2001
        assert not done[0].kept and sum(s.x_cm.size for s in done[0].shown) == 0  # no table under --json
    finally:
        lists.close()


def test_jsonl_to_stdout_prints_no_table():
    r = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3,-0.25,0", "--throttle", "0.3", "--stability",
                            "--jsonl", "-"])
    assert r.exit_code == 0, r.stderr
    rows = [json.loads(line) for line in r.stdout.splitlines()]
    assert [row["x_cm"] for row in rows] == [-0.3, -0.25, 0.0]
    assert [row["dynamically_stable"] for row in rows] == [False, False, True]  # boundary -0.2481
    both = runner.invoke(app, ["sweep-cm", "transport", "--x-cm", "-0.3,0", "--throttle", "0.3", "--jsonl", "-",
                               "--csv", "-"])
    assert both.exit_code == 2 and "standard output" in both.stderr


def test_a_failing_plot_leaves_the_streamed_files_alone(tmp_path, monkeypatch):
    from aerotool.output import sweep_view

    def broken(*args, **kwargs):
        raise RuntimeError("the plot failed")

    monkeypatch.setattr(sweep_view, "render_sweep_figure", broken)
    monkeypatch.setattr(sweep_cm, "STREAM_ROWS", 4)
    old_csv, old_jsonl = tmp_path / "s.csv", tmp_path / "s.jsonl"
    old_csv.write_text("old csv")
    old_jsonl.write_text("old jsonl")
    r = runner.invoke(app, ["sweep-cm", "cessna182", "--x-cm", "-0.2:0.2:0.05", "--set", "mass.weight=2000,2600",
                            "--csv", str(old_csv), "--jsonl", str(old_jsonl), "--png", str(tmp_path / "s.png")])
    assert r.exit_code == 1 and "internal error: RuntimeError" in r.stderr
    assert old_csv.read_text() == "old csv" and old_jsonl.read_text() == "old jsonl"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.csv", "s.jsonl"]
