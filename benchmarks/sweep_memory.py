"""Peak memory of long cg sweeps (issue 12): rows streamed in chunks, memory flat in the number of points.

Each measurement runs ``aerotool sweep-cm`` in its own subprocess and reads that child's peak
resident set size (``resource.getrusage(RUSAGE_CHILDREN).ru_maxrss``: the largest child so far, so
one fresh measuring process per run) and the wall time. Prints figures; asserts nothing.
Run: python benchmarks/sweep_memory.py [--quick]  (--quick: 10x fewer points)

Goal (issue 12): a 10^6-point sweep to CSV or JSON Lines under 300 MB peak. Before the
streaming, a 10^6-point static sweep peaked at 350 MB to --csv and 2.8 GB to --json (9.9 GB
with --moment exact), a 10^5-point --stability at about 1 GB to --json.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

GOAL_MB = 300.0

_CHILD = """
import json, resource, subprocess, sys, time
t0 = time.perf_counter()
done = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
wall = time.perf_counter() - t0
peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss  # kB on Linux
print(json.dumps({"rc": done.returncode, "wall_s": wall, "peak_kb": peak, "stderr": done.stderr.decode()[-300:]}))
"""


def measure(args: list[str]) -> dict[str, float]:
    """Peak RSS (MB) and wall time (s) of one ``aerotool`` run, in a fresh measuring process."""
    command = [sys.executable, "-m", "aerotool", *args]
    out = subprocess.run([sys.executable, "-c", _CHILD, *command], capture_output=True, text=True, check=True,
                         env={**os.environ, "MPLBACKEND": "Agg"})
    result = json.loads(out.stdout)
    if result["rc"] != 0:
        raise SystemExit(f"aerotool {' '.join(args)} failed ({result['rc']}): {result['stderr']}")
    return {"peak_mb": result["peak_kb"] / 1024.0, "wall_s": result["wall_s"]}


def main() -> None:
    quick = "--quick" in sys.argv[1:]
    million = "-0.5:0.499999:1e-5" if quick else "-0.5:0.499999:1e-6"  # 10^5 or 10^6 positions
    stab = "-0.5:0.49999:1e-4" if quick else "-0.5:0.49999:1e-5"       # 10^4 or 10^5 positions
    n, m = ("10^5", "10^4") if quick else ("10^6", "10^5")
    with tempfile.TemporaryDirectory() as tmp:
        csv, jsonl = os.path.join(tmp, "s.csv"), os.path.join(tmp, "s.jsonl")
        runs = [
            (f"{n}-point static sweep to --csv", ["cessna182", "--x-cm", million, "--csv", csv], True),
            (f"{n}-point static sweep to --jsonl", ["cessna182", "--x-cm", million, "--jsonl", jsonl], True),
            (f"{n}-point static sweep, --moment exact, to --csv",
             ["cessna182", "--x-cm", million, "--moment", "exact", "--csv", csv], True),
            (f"{n}-point static sweep to --json (one object)", ["cessna182", "--x-cm", million, "--json"], False),
            (f"{m}-point --stability sweep (transport, throttle 0.3) to --jsonl",
             ["transport", "--x-cm", stab, "--throttle", "0.3", "--stability", "--jsonl", jsonl], True),
            (f"{m}-point --stability sweep to --json",
             ["transport", "--x-cm", stab, "--throttle", "0.3", "--stability", "--json"], False),
        ]
        print(f"{'run':66s} {'peak RSS':>10s} {'wall':>9s}")
        for what, args, goal in runs:
            r = measure(["sweep-cm", *args])
            mark = ("  (goal < 300 MB: " + ("met" if r["peak_mb"] < GOAL_MB else "NOT met") + ")") if goal else ""
            print(f"{what:66s} {r['peak_mb']:7.0f} MB {r['wall_s']:7.1f} s{mark}")
    t0 = time.perf_counter()
    base = measure(["aircraft", "list"])
    print(f"{'for scale: aerotool aircraft list (start-up only)':66s} {base['peak_mb']:7.0f} MB "
          f"{time.perf_counter() - t0:7.1f} s")


if __name__ == "__main__":
    main()
