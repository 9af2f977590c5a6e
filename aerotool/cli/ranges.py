"""Ranges everywhere: any option value as one value, a list ``a,b,c`` or a range ``START:STOP:STEP``.

The one mechanism every command shares to run over many conditions:

- :func:`is_multi` tells a list or range from a single value (a ``,`` or ``:`` in it);
  a command with no list or range anywhere keeps its single-point output exactly.
- :func:`option_axis` parses an option's values with units
  (:func:`aerotool.cli.parsing.values`) and checks each value, into an :class:`Axis`
  that knows the row key it fills (``V_ft_s``, ``gamma_deg``, ...).
- :func:`load_variants` expands ``--set KEY=LIST|RANGE`` into one aircraft per
  combination (the cartesian product of every swept key; the file read once), each
  carrying the values that made it.
- :func:`grid` is the cartesian product of several axes (the first slowest), one
  array per row key, for one batched core call per aircraft variant.

A command adopts it in a few lines: parse its ranged options into axes, load the
variants, and for each variant make one core call on the grid (see ``aerotool.cli.trim``).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Annotated, Optional

import numpy as np
import typer
from numpy.typing import NDArray

from aerotool.cli import common, parsing
from aerotool.core.aircraft import Aircraft
from aerotool.core.errors import InputError
from aerotool.model import units as u
from aerotool.model.overrides import OverrideSet, override_sets, swept_override
from aerotool.model.quoting import excerpt

if TYPE_CHECKING:
    from aerotool.output.files import Plan


@dataclass(frozen=True)
class Where:
    """The aircraft options of a command with ranges: mass centre, air, overrides (text as given)."""

    x_cm: str | None
    altitude: str | None
    density: str | None
    sets: list[str] | None
    z_cm: str | None = None


@dataclass(frozen=True)
class RowOutputs:
    """The outputs of a command with ranges: JSON, a CSV file and JSON Lines of rows, a figure."""

    json: bool
    csv: str | None
    jsonl: str | None
    png: str | None

    def plan(self, aircraft: str) -> Plan:
        """Every output checked before any work (none may replace the aircraft file)."""
        from aerotool.output.files import FIGURE_SUFFIXES, Target, plan

        return plan([None if self.csv is None else Target("--csv", self.csv),
                     None if self.jsonl is None else Target("--jsonl", self.jsonl),
                     None if self.png is None else Target("--png", self.png, suffixes=FIGURE_SUFFIXES)],
                    json_on_stdout=self.json, inputs=(aircraft,))

JsonlOpt = Annotated[
    Optional[str],
    typer.Option("--jsonl", metavar="FILE",
                 help="Write one JSON object per row (JSON Lines; '-' for stdout), streamed as rows are computed."),
]

MAX_ROWS = 10_000_000
"""Most rows (points times aircraft variants) one run computes."""
MAX_VARIANTS = 10_000
"""Most aircraft variants (combinations of --set values) one run builds."""
NAMED_ROWS = 8
"""Rows named in a warning about unsolved rows before '...'."""


def is_multi(text: str | None) -> bool:
    """Whether an option's text is a list (``a,b``) or a range (``a:b:s``) rather than one value."""
    return text is not None and ("," in text or ":" in text)


@dataclass(frozen=True)
class Axis:
    """One swept quantity: the option that gave it, the row key it fills, its values in that key's unit.

    Attributes
    ----------
    option : str
        ``--speed``, ``--set mass.weight``: for messages.
    key : str
        The row key (``V_ft_s``, ``gamma_deg``, ``h_ft``, ``x_cm``, or the ``--set`` key).
    values : ndarray
        In the unit of `key` (ft/s, deg, ...).
    label : str
        For tables and figures, with the unit: ``airspeed V [ft/s]``.
    internal : ndarray
        The same values in internal units (rad for angles), what the core takes.
    """

    option: str
    key: str
    values: NDArray
    label: str
    internal: NDArray = field(default_factory=lambda: np.empty(0))


def option_values(option: str, text: str, dimension: u.Dimension, unit: str,
                  check: Callable[[NDArray], NDArray] | None = None, expected: str = "") -> NDArray:
    """The values of an option (one, a list or a range, with units) in internal units, each checked.

    Raises
    ------
    InputError
        Unreadable values, or one that fails `check`: ``{option}: expected {expected}, got {text}``.
    """
    values = parsing.values(option, text, dimension, unit)
    if check is not None and not np.all(check(values)):
        raise InputError(f"{option}: expected {expected}, got {excerpt(text)}")
    return values


def option_axis(option: str, key: str, label: str, text: str, dimension: u.Dimension, unit: str,
                factor: float = 1.0, check: Callable[[NDArray], NDArray] | None = None,
                expected: str = "") -> Axis:
    """An :class:`Axis` from an option's text; `factor` takes internal units to the key's (deg per rad)."""
    internal = option_values(option, text, dimension, unit, check, expected)
    shown = internal * factor
    if factor != 1.0:
        shown = np.array([float(f"{v:.12g}") for v in shown])  # 6 deg back as 6.0, not 6.000000000000001
    return Axis(option, key, shown, label, internal)


def grid(axes: Sequence[Axis]) -> dict[str, NDArray]:
    """The cartesian product of the axes (the first slowest): each axis' internal values, one per row."""
    if not axes:
        return {}
    mesh = np.meshgrid(*(a.internal for a in axes), indexing="ij")
    return {a.key: m.ravel() for a, m in zip(axes, mesh)}


def grid_size(axes: Sequence[Axis]) -> int:
    """Rows of the product of `axes` (1 for none)."""
    return int(np.prod([a.internal.size for a in axes], dtype=float)) if axes else 1


def check_size(rows: int, what: str = "points") -> None:
    """Refuse a product of ranges larger than :data:`MAX_ROWS` (exit 2)."""
    if rows > MAX_ROWS:
        raise InputError(f"the ranges make {rows:.3g} {what}, more than {MAX_ROWS}; use larger steps or fewer ranges")


@dataclass(frozen=True)
class Variants:
    """The aircraft of a run, one per combination of swept ``--set`` values.

    Attributes
    ----------
    aircraft : tuple of Aircraft
    sets : tuple of OverrideSet
        Per variant: the values of the swept keys (``{"mass.weight": 2200.0}``); empty without.
    axes : tuple of Axis
        The swept ``--set`` keys (empty without).
    h_ft : float
        The single ``--altitude`` (0 without).
    """

    aircraft: tuple[Aircraft, ...]
    sets: tuple[OverrideSet, ...]
    axes: tuple[Axis, ...]
    h_ft: float


def _set_axes(sets: Sequence[str]) -> tuple[list[str], list[Axis]]:
    """The plain ``--set`` assignments and the swept ones as axes (in their bare-number unit)."""
    plain: list[str] = []
    axes: list[Axis] = []
    for assignment in sets:
        swept = swept_override(assignment)
        if swept is None:
            plain.append(assignment)
            continue
        if any(a.key == swept.key for a in axes):
            raise InputError(f"--set {swept.key}: given twice with several values; give it once")
        assert swept.field.dimension is not None
        option = f"--set {swept.key}"
        values = option_values(option, swept.text, swept.field.dimension, swept.field.unit)
        unit = swept.field.unit or {u.ANGLE: "rad", u.PER_ANGLE: "1/rad"}.get(swept.field.dimension) or (
            "cbar" if swept.key in ("mass.x_cm", "mass.z_cm") else "-")
        from aerotool.output.units import use_key

        dim = swept.field.dimension
        use_key(swept.key, dim[0], dim[1], unit)
        axes.append(Axis(option, swept.key, values, f"{swept.key}{f' [{unit}]' if unit else ''}", values))
    return plain, axes


def load_variants(ref: str, sets: Sequence[str] | None, x_cm: str | None = None, z_cm: str | None = None,
                  altitude: str | None = None, density: str | None = None) -> Variants:
    """The aircraft as :func:`aerotool.cli.common.load` gives it, once per combination of swept ``--set`` values.

    Without a swept ``--set`` this is exactly ``common.load``. With them, the first
    combination goes through ``common.load`` (so every option is checked as always) and
    the others are built from the same file with the same ``--x-cm``, ``--z-cm``,
    ``--altitude`` and ``--density``; plausibility warnings are printed once each.
    """
    plain, axes = _set_axes(sets or ())
    if not axes:
        ac, h_ft = common.load(ref, list(sets or ()), x_cm, z_cm, altitude, density)
        return Variants((ac,), (OverrideSet((), {}),), (), h_ft)
    if ref == "-":
        raise InputError("--set: a list or range of values needs the aircraft from a file or a bundled name "
                         "(standard input can be read only once)")
    count = grid_size(axes)
    if count > MAX_VARIANTS:
        raise InputError(f"--set: the lists and ranges make {count} aircraft variants, more than {MAX_VARIANTS}")
    combos = override_sets(plain, [(a.key, a.values.tolist()) for a in axes])
    first, h_ft = common.load(ref, list(combos[0].assignments), x_cm, z_cm, altitude, density)
    from aerotool.model.loader import load_variants as build_variants

    built = [first] + [_as_first(ac, first, x_cm, z_cm, altitude, density) for ac in build_variants(ref, combos[1:])]
    _warn_once(built[1:], first)
    return Variants(tuple(built), tuple(combos), tuple(axes), h_ft)


def _as_first(ac: Aircraft, first: Aircraft, x_cm: str | None, z_cm: str | None, altitude: str | None,
              density: str | None) -> Aircraft:
    """A variant with the mass centre and air of the command line, as the first variant has them."""
    if x_cm is not None or z_cm is not None:
        ac = ac.with_cm(first.x_cm if x_cm is not None else None, first.z_cm if z_cm is not None else None)
    if altitude is not None or density is not None:
        ac = ac.with_atmosphere(first.atmosphere)
    return ac


def _warn_once(variants: Sequence[Aircraft], first: Aircraft) -> None:
    """The plausibility warnings of the variants that the first variant did not already print."""
    from aerotool.model.plausibility import plausibility_warnings
    from aerotool.output.console import warn

    seen = set(plausibility_warnings(first))
    for ac in variants:
        for w in plausibility_warnings(ac):
            if w not in seen:
                seen.add(w)
                warn(w)


def row_label(values: dict[str, float]) -> str:
    """The values that made a row, for messages: ``V_ft_s=120 mass.weight=2200`` (``V_m_s=36.58`` in SI units)."""
    from aerotool.output.units import column, is_si, key_factor

    if not is_si():
        return " ".join(f"{k}={v:.6g}" for k, v in values.items())
    return " ".join(f"{column(k)[0]}={v * key_factor(k):.6g}" for k, v in values.items())


def unsolved_warning(labels: Sequence[str], count: int, total: int, what: str = "trim") -> str:
    """``no trim at 3 of 13 points (V_ft_s=60; V_ft_s=70; ...); each row's reason says why``.

    `labels` names the first unsolved rows (at most :data:`NAMED_ROWS` are written), `count` is how many there are.
    """
    named = "; ".join(labels[:NAMED_ROWS]) + ("; ..." if count > NAMED_ROWS else "")
    return f"no {what} at {count} of {total} points ({named}); each row's reason says why"


# --- helpers for commands that trim over ranges (handling, linearize) ------------------------------------------

TABLE_ROWS = 40
"""Rows a range's table shows at most (evenly spaced)."""


def altitude_axis(text: str | None) -> Axis | None:
    """The --altitude list or range, each height checked as a single one is (None for a single height)."""
    if not is_multi(text):
        return None
    assert text is not None
    return option_axis("--altitude", "h_ft", "height h [ft]", text, u.LENGTH, "ft",
                       check=lambda h: (h >= -1000.0) & (h <= 65000.0), expected="heights from -1000 ft to 65000 ft")


def grid_values(axes: Sequence[Axis]) -> dict[str, NDArray]:
    """The cartesian product of the axes as :func:`grid` orders it, in each row key's unit (the axes' `values`)."""
    if not axes:
        return {}
    mesh = np.meshgrid(*(a.values for a in axes), indexing="ij")
    return {a.key: m.ravel() for a, m in zip(axes, mesh)}


def table_subset(total: int, most: int = TABLE_ROWS) -> list[int]:
    """The rows a range's table shows: all up to `most`, else evenly spaced ones (first and last among them)."""
    if total <= most:
        return list(range(total))
    return sorted(set(np.linspace(0, total - 1, most).round().astype(int).tolist()))


def header(a: Axis) -> str:
    """A table header with the unit on its second line: ``V\\n[ft/s]``, ``mass.weight\\n[lb]``."""
    name, _, unit = a.label.rpartition(" [")
    if not name:
        return a.label
    from aerotool.output.units import key_unit

    unit = key_unit(a.key, unit.rstrip("]")) + "]" if unit.endswith("]") else unit
    short = {"airspeed V": "V", "flight-path angle gamma": "gamma", "height h": "h"}.get(name, name)
    unit = "cbar]" if unit.startswith("cbar") else unit  # x_cm [cbar, + fwd of R]: the sign convention is the docs'
    return f"{short}\n[{unit}" if unit else short


@dataclass(frozen=True)
class Chunk:
    """A batch of trim conditions of one aircraft variant at one height.

    Attributes
    ----------
    aircraft : Aircraft
    h_ft : float
    varying : dict
        TrimSpec field name -> per-condition values (internal units), for ``trim_many``.
    x_cm : ndarray or None
        Per-condition mass centres, or None for the aircraft's.
    values : list of dict
        Per row: the swept values that made it (``--set`` keys, ``h_ft``, trim quantities), in the rows' units.
    """

    aircraft: Aircraft
    h_ft: float
    varying: dict[str, NDArray]
    x_cm: NDArray | None
    values: list[dict[str, float]]

    @property
    def size(self) -> int:
        return len(self.values)


def is_ranged(sets: Sequence[str] | None, *texts: str | None) -> bool:
    """Some option text is a list or range, or some ``--set`` sweeps a key."""
    return any(swept_override(s) is not None for s in sets or ()) or any(is_multi(t) for t in texts)
