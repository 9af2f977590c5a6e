"""JSBSim's c182 at 5000 ft and 110 kt, engine running: the anchor the trim benchmarks measure against.

Imported by ``trim_bench.py`` and ``trim_range_bench.py`` (run as scripts from this folder).
"""

from __future__ import annotations

from typing import Any


def c182_ready() -> Any | None:
    """A JSBSim FDM with the c182 loaded, initialised and run 20 frames (None if jsbsim is not installed)."""
    try:
        import jsbsim  # type: ignore[import-not-found]
    except ImportError:
        return None
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    fdm.load_model("c182")
    fdm["ic/h-sl-ft"] = 5000
    fdm["ic/vc-kts"] = 110
    fdm["ic/gamma-deg"] = 0
    fdm.run_ic()
    fdm["propulsion/set-running"] = -1
    fdm["fcs/mixture-cmd-norm"] = 1.0
    fdm["fcs/throttle-cmd-norm"] = 0.8
    for _ in range(20):
        fdm.run()
    return fdm
