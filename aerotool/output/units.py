"""The units results are shown in: the tool's own (ft, lb, slug, hp) or SI (m, N, kg, kW).

The core always computes in its internal units (ft, lb, slug, s, rad). What a person or a
script sees is converted here, in one place, by ``--units si|imperial`` (or the
``AEROTOOL_UNITS`` environment variable), which the command line sets with :func:`use`:

- tables and plots ask :func:`value` and :func:`unit` for each dimensional number they show;
- JSON, JSON Lines and CSV are converted by their unit-carrying names (``V_ft_s`` becomes
  ``V_m_s``, its values times 0.3048) in :func:`record` and :func:`column`, so no key can be
  missed and a script reads the unit from the name;
- messages (warnings, explanations, errors), written by the core in its own units, are
  rewritten number by number in :func:`words`.

Inputs are never affected: a bare ``--speed 50`` is still 50 ft/s, and ``50m/s`` is read
whatever the output units are. The factors are exact (ft = 0.3048 m, lbf = 4.4482216152605 N,
hp = 550 ft lbf/s).
"""

from __future__ import annotations

import re
from contextvars import ContextVar
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Literal

System = Literal["imperial", "si"]
SYSTEMS: tuple[System, ...] = ("imperial", "si")
ENV = "AEROTOOL_UNITS"
"""The environment variable that sets the default of ``--units``."""

M_PER_FT = 0.3048
N_PER_LB = 4.4482216152605
KG_PER_SLUG = N_PER_LB / M_PER_FT
KW_PER_HP = 550.0 * M_PER_FT * N_PER_LB / 1000.0

Quantity = Literal["speed", "length", "force", "moment", "density", "mass", "inertia", "area", "power",
                   "acceleration", "rate_per_length", "pressure"]


@dataclass(frozen=True)
class _Unit:
    imperial: str
    si: str
    si_per_imperial: float


UNITS: dict[str, _Unit] = {
    "speed": _Unit("ft/s", "m/s", M_PER_FT),
    "length": _Unit("ft", "m", M_PER_FT),
    "force": _Unit("lb", "N", N_PER_LB),
    "moment": _Unit("lb*ft", "N*m", N_PER_LB * M_PER_FT),
    "density": _Unit("slug/ft^3", "kg/m^3", KG_PER_SLUG / M_PER_FT**3),
    "mass": _Unit("slug", "kg", KG_PER_SLUG),
    "inertia": _Unit("slug*ft^2", "kg*m^2", KG_PER_SLUG * M_PER_FT**2),
    "area": _Unit("ft^2", "m^2", M_PER_FT**2),
    "power": _Unit("hp", "kW", KW_PER_HP),
    "acceleration": _Unit("ft/s^2", "m/s^2", M_PER_FT),
    "rate_per_length": _Unit("ft/s per ft", "m/s per m", 1.0),
    "pressure": _Unit("lb/ft^2", "N/m^2", N_PER_LB / M_PER_FT**2),
}
"""Each dimensional quantity: its label in either system and the SI value of one imperial unit."""

_KEY_UNITS: tuple[tuple[tuple[str, ...], tuple[str, ...], float], ...] = (
    (("ft", "s", "per", "ft"), ("m", "s", "per", "m"), 1.0),
    (("lb", "s", "ft"), ("N", "s", "m"), N_PER_LB / M_PER_FT),
    (("slug", "ft3"), ("kg", "m3"), UNITS["density"].si_per_imperial),
    (("slug", "ft2"), ("kg", "m2"), UNITS["inertia"].si_per_imperial),
    (("lb", "ft2"), ("N", "m2"), UNITS["pressure"].si_per_imperial),
    (("lb", "ft"), ("N", "m"), UNITS["moment"].si_per_imperial),
    (("ft", "s2"), ("m", "s2"), M_PER_FT),
    (("ft", "s"), ("m", "s"), M_PER_FT),
    (("ft2",), ("m2",), M_PER_FT**2),
    (("slug",), ("kg",), KG_PER_SLUG),
    (("lb",), ("N",), N_PER_LB),
    (("ft",), ("m",), M_PER_FT),
    (("hp",), ("kW",), KW_PER_HP),
)
"""Unit tokens of a result's name (``_``-separated), longest first: imperial, SI, factor."""


@dataclass(frozen=True)
class Display:
    """What results are shown in: the unit system and the throttle's unit (hp for a power model)."""

    system: System = "imperial"
    throttle_unit: str | None = None

    @property
    def si(self) -> bool:
        return self.system == "si"


_DISPLAY: ContextVar[Display] = ContextVar("aerotool_display", default=Display())  # noqa: B039 (frozen)


_NAMED_KEYS: dict[str, tuple[float, str, str]] = {}
"""Result keys without a unit token (the ``--set`` keys: ``mass.weight``) -> (SI factor, imperial and SI label)."""

_SI_LABELS = {u.imperial: u.si for u in UNITS.values()} | {"lb*s/ft": "N*s/m", "ft*lb/s": "W"}


def use(system: str) -> None:
    """Show results in `system` from now on (the command line's ``--units``); forgets keys named by :func:`use_key`."""
    if system not in SYSTEMS:
        raise ValueError(f"system: expected one of {', '.join(SYSTEMS)}, got {system!r}")
    _DISPLAY.set(Display(system, _DISPLAY.get().throttle_unit))  # type: ignore[arg-type]
    _NAMED_KEYS.clear()


def use_key(key: str, length_power: int, mass_power: int, imperial_label: str) -> None:
    """Results under `key` (an aircraft-file key swept by ``--set``) are in internal units of this dimension.

    Parameters
    ----------
    key : str
        The result key, e.g. ``"mass.weight"``.
    length_power, mass_power : int
        The powers of length and mass in its dimension (force: 1, 1); time and angle need no factor.
    imperial_label : str
        Its internal unit as written (``"lb"``); the SI label is derived from it.
    """
    factor = M_PER_FT**length_power * KG_PER_SLUG**mass_power
    if factor != 1.0:
        _NAMED_KEYS[key] = (factor, imperial_label, _SI_LABELS.get(imperial_label, "SI"))


def key_unit(key: str, imperial_label: str) -> str:
    """The label of a result key's unit in the units shown (a ``--set`` key's, or `imperial_label` reworded)."""
    named = _NAMED_KEYS.get(key)
    if named is not None:
        return named[2] if is_si() else named[1]
    return _SI_LABELS.get(imperial_label, imperial_label) if is_si() else imperial_label


def use_throttle(throttle_unit: str | None) -> None:
    """The loaded aircraft's throttle unit (``"hp"`` for the power model), for throttle columns."""
    _DISPLAY.set(Display(_DISPLAY.get().system, throttle_unit))


def current() -> Display:
    """The units results are shown in now."""
    return _DISPLAY.get()


def is_si() -> bool:
    """Results are shown in SI units."""
    return _DISPLAY.get().si


# --- tables and plots -----------------------------------------------------------------------------------------

def unit(quantity: Quantity) -> str:
    """The label of `quantity` in the units shown: ``unit("speed")`` is ``"ft/s"`` or ``"m/s"``."""
    u = UNITS[quantity]
    return u.si if is_si() else u.imperial


def value(x: Any, quantity: Quantity) -> Any:
    """`x`, in internal units, in the units shown (a float, an array, or None as given)."""
    if x is None or not is_si():
        return x
    factor = UNITS[quantity].si_per_imperial
    import numpy as np

    return float(x) * factor if np.ndim(x) == 0 else np.asarray(x, dtype=float) * factor


def throttle_unit(throttle_unit: str | None) -> str:
    """The label of a throttle setting: ``hp`` or ``kW`` for the power model, ``0..1`` for the thrust model."""
    if throttle_unit == "hp":
        return unit("power")
    return "0..1"


def throttle(x: Any, throttle_unit: str | None) -> Any:
    """A throttle setting in the units shown (engine power converted, a 0..1 fraction as is)."""
    return value(x, "power") if throttle_unit == "hp" else x


# --- JSON, JSON Lines and CSV -----------------------------------------------------------------------------------

_KEY_CACHE: dict[str, tuple[str, float]] = {}


def column(name: str) -> tuple[str, float]:
    """The SI name of a result's key or CSV column and the factor on its values (``V_ft_s`` -> ``V_m_s``, 0.3048).

    Names without an imperial unit come back as they are, with factor 1. ``throttle`` of a
    power-model aircraft keeps its name, its values converted from hp to kW.
    """
    named = _NAMED_KEYS.get(name)
    if named is not None:
        return name, named[0]
    hit = _KEY_CACHE.get(name)
    if hit is not None:
        return hit
    tokens = name.split("_")
    out: list[str] = []
    factor = 1.0
    i = 0
    while i < len(tokens):
        for imperial, si, f in _KEY_UNITS:
            if tuple(tokens[i:i + len(imperial)]) == imperial and i > 0:
                out.extend(si)
                factor *= f
                i += len(imperial)
                break
        else:
            out.append(tokens[i])
            i += 1
    result = ("_".join(out), factor)
    _KEY_CACHE[name] = result
    return result


def _scaled(v: Any, factor: float) -> Any:
    if factor == 1.0 or v is None or isinstance(v, (bool, str)):
        return v
    if isinstance(v, (int, float)) or _is_numpy_number(v):
        return float(v) * factor
    if type(v).__name__ == "ndarray":
        return v * factor if v.dtype.kind in "fiu" else v
    if isinstance(v, (list, tuple)):
        return [_scaled(x, factor) for x in v]
    if isinstance(v, dict):
        return {k: _scaled(x, factor) for k, x in v.items()}
    return v


def _throttle_factor(throttle_unit: Any) -> float:
    return KW_PER_HP if throttle_unit == "hp" else 1.0


_KEY_LISTS = ("swept",)
"""Keys whose value is a list of other keys' names (renamed with them)."""


def record(obj: Any, throttle_unit: str | None = None) -> Any:
    """A JSON value (object, list, number, text) in the units shown: keys renamed, numbers scaled, texts reworded.

    In imperial units it is returned unchanged. An object's ``throttle_unit`` (or the
    loaded aircraft's) tells whether its ``throttle`` values are engine power.
    """
    if not is_si():
        return obj
    return _record(obj, throttle_unit or _DISPLAY.get().throttle_unit)


def _record(obj: Any, throttle_unit: str | None) -> Any:
    if isinstance(obj, dict):
        tu = obj.get("throttle_unit", throttle_unit)
        tu = tu if isinstance(tu, str) else throttle_unit
        out: dict[str, Any] = {}
        for k, v in obj.items():
            if k == "throttle_unit" and v == "hp":
                out[k] = "kW"
                continue
            name, factor = column(str(k))
            if name == "throttle":
                factor = _throttle_factor(tu)
            if k in _KEY_LISTS and isinstance(v, list):
                out[name] = [column(x)[0] if isinstance(x, str) else x for x in v]
                continue
            out[name] = v if k in _VERBATIM_KEYS and isinstance(v, str) else _record(_scaled(v, factor), tu)
        return out
    if isinstance(obj, (list, tuple)):
        return [_record(v, throttle_unit) for v in obj]
    if isinstance(obj, str):
        return words(obj)
    return obj


_VERBATIM_KEYS = frozenset({"aircraft", "name", "description", "source", "file", "path"})
"""Keys whose text is somebody's words (the aircraft file's), quoted as written in any units."""


def key_factor(key: str) -> float:
    """The factor on a result key's values in the units shown (1 in imperial units; a throttle's hp to kW)."""
    if not is_si():
        return 1.0
    name, factor = column(key)
    return _throttle_factor(_DISPLAY.get().throttle_unit) if name == "throttle" else factor


def key_values(key: str, values: Any) -> Any:
    """Values of a row key (``V_ft_s``, ``h_ft``, ``throttle``, a ``--set`` key) in the units shown, as the
    JSON and CSV show them (a float, an array, or None as given)."""
    factor = key_factor(key)
    if factor == 1.0 or values is None:
        return values
    import numpy as np

    return float(values) * factor if np.ndim(values) == 0 else np.asarray(values, dtype=float) * factor


_BRACKET = re.compile(r"\[(?P<unit>[^\],]+)(?P<rest>[^\]]*)\]$")


def key_label(key: str, label: str) -> str:
    """A label ending in ``[unit]`` (or ``[unit, words]``) with the unit of row key `key` in the units shown.

    ``key_label("V_ft_s", "airspeed V [ft/s]")`` is ``"airspeed V [m/s]"`` in SI units;
    ``throttle [hp]`` becomes ``throttle [kW]``; units without a dimension (deg, cbar, 0..1) stay.
    """
    m = _BRACKET.search(label)
    if m is None or not is_si():
        return label
    unit_text = m.group("unit").strip()
    if key == "throttle":
        shown = unit("power") if unit_text == "hp" else unit_text
    else:
        shown = key_unit(key, unit_text)
    return f"{label[:m.start()]}[{shown}{m.group('rest')}]"


def axis_shown(key: str, label: str, values: Any) -> tuple[str, Any]:
    """A swept quantity's label and values (an array) in the units shown."""
    import numpy as np

    return key_label(key, label), np.asarray(values, dtype=float) * key_factor(key)


def columns(names: list[str] | tuple[str, ...]) -> tuple[list[str], list[float]]:
    """CSV header names in the units shown, and the factor on each column's values."""
    if not is_si():
        return list(names), [1.0] * len(names)
    tu = _DISPLAY.get().throttle_unit
    out = [column(n) for n in names]
    return [n for n, _ in out], [_throttle_factor(tu) if n == "throttle" else f for n, f in out]


def cell(v: Any, factor: float) -> Any:
    """A CSV cell in the units shown: a number scaled by its column's `factor`, a text reworded (:func:`words`)."""
    if isinstance(v, str):
        return words(v)
    if isinstance(v, (list, tuple)) and all(isinstance(x, str) for x in v):
        return [words(x) for x in v]
    if factor == 1.0 or v is None or isinstance(v, bool) or type(v).__name__ == "bool_":
        return v
    return float(v) * factor if isinstance(v, (int, float)) or _is_numpy_number(v) else v


def _is_numpy_number(v: Any) -> bool:
    """A numpy integer or float scalar (told without importing numpy)."""
    kind = getattr(getattr(v, "dtype", None), "kind", None)
    return kind in ("f", "i", "u") and getattr(v, "ndim", None) == 0


# --- messages -----------------------------------------------------------------------------------------------

_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_TEXT_UNITS: tuple[tuple[str, str], ...] = (
    ("slug/ft^3", "density"), ("slug*ft^2", "inertia"), ("ft/s^2", "acceleration"), ("ft/s", "speed"),
    ("lb/ft^2", "pressure"), ("lb*ft", "moment"), ("ft^2", "area"), ("slug", "mass"), ("lb", "force"),
    ("hp", "power"), ("ft", "length"),
)
_UNIT = r"(?P<unit>" + "|".join(re.escape(t) for t, _ in _TEXT_UNITS) + r")(?![A-Za-z0-9^*/])"
_START = r"(?<![A-Za-z0-9_.])"
@lru_cache(maxsize=1)
def _patterns() -> tuple[re.Pattern[str], re.Pattern[str], re.Pattern[str], re.Pattern[str]]:
    """The message patterns, compiled on first use (most runs show imperial units and never need them).

    A number and its unit (``91.2 ft/s``); two numbers sharing one (``60 to 120 ft/s``,
    ``[0, 230] hp``, ``20..150 lb/ft^2``); a number per unit (``0.0003 g per ft/s^2``); a
    quoted excerpt of the input (``'-5 lb'``; an apostrophe inside a word, AVL's, is no quote).
    """
    text = re.compile(rf"{_START}(?P<num>{_NUMBER})(?P<sep> ?){_UNIT}")
    span = re.compile(rf"(?:(?P<open>\[){_START}(?P<low>{_NUMBER})(?P<join>, )(?P<num>{_NUMBER})(?P<close>\])"
                      rf"|{_START}(?P<low2>{_NUMBER})(?P<join2>\.\.| \.\. | to | and )(?P<num2>{_NUMBER}))"
                      rf"(?P<sep> ?){_UNIT}")
    per = re.compile(rf"{_START}(?P<num>{_NUMBER})(?P<mid> (?:[A-Za-z]+ )?per ){_UNIT}")
    quoted = re.compile(r"((?<![A-Za-z0-9])'[^'\n]*'(?![A-Za-z0-9])|\"[^\"\n]*\")")
    return text, span, per, quoted


_TEXT_KIND = dict(_TEXT_UNITS)


def _number_text(x: float, digits: int) -> str:
    """`x` to about `digits` significant digits, without an exponent for everyday magnitudes."""
    text = f"{x:.{digits}g}"
    if "e" in text and 1.0 <= abs(x) < 1e15:
        text = f"{x:.0f}"
    return text


def _significant(text: str) -> int:
    digits = re.sub(r"[eE].*$", "", text).lstrip("+-").replace(".", "").lstrip("0")
    return max(3, min(len(digits), 6))


def _converted(number: str, unit_text: str) -> str:
    factor = UNITS[_TEXT_KIND[unit_text]].si_per_imperial
    return _number_text(float(number) * factor, _significant(number))


def _reworded(m: re.Match[str]) -> str:
    unit_text = m.group("unit")
    return f"{_converted(m.group('num'), unit_text)}{m.group('sep')}{UNITS[_TEXT_KIND[unit_text]].si}"


def _reworded_span(m: re.Match[str]) -> str:
    unit_text = m.group("unit")
    bracket = m.group("open") is not None
    low, join, high = (m.group("low"), m.group("join"), m.group("num")) if bracket else (
        m.group("low2"), m.group("join2"), m.group("num2"))
    span = f"{_converted(low, unit_text)}{join}{_converted(high, unit_text)}"
    return f"{'[' + span + ']' if bracket else span}{m.group('sep')}{UNITS[_TEXT_KIND[unit_text]].si}"


def _reworded_per(m: re.Match[str]) -> str:
    quantity = UNITS[_TEXT_KIND[m.group("unit")]]
    converted = _number_text(float(m.group("num")) / quantity.si_per_imperial, _significant(m.group("num")))
    return f"{converted}{m.group('mid')}{quantity.si}"


def words(text: str) -> str:
    """A message in the units shown: ``"V = 91.2 ft/s"`` becomes ``"V = 27.8 m/s"`` in SI units.

    Each number followed by an imperial unit is converted, keeping about as many
    significant digits as it was written with (at least three); two numbers sharing a unit
    (``60 to 120 ft/s``, ``[0, 230] hp``) are both converted, and a number per unit
    (``0.0003 g per ft/s^2``) divided. Quoted input is left as typed.
    """
    if not is_si() or not text:
        return text
    parts = _patterns()[3].split(text)  # quoted input ('-5 lb', as the user typed it) stays as written
    return "".join(p if i % 2 else _reword(p) for i, p in enumerate(parts))


def _reword(text: str) -> str:
    number, span, per, _ = _patterns()
    return number.sub(_reworded, span.sub(_reworded_span, per.sub(_reworded_per, text)))


