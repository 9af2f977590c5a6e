"""What a trim question fixes and what it solves for (notes 4.3.3)."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from aerotool.core.errors import InputError

VARIABLES = ("V", "gamma", "elevator", "throttle")
"""The four trim variables besides alpha; a trim fixes two and solves for alpha and two."""


@dataclass(frozen=True)
class TrimSpec:
    """The fixed quantities of a trim (internal units); ``None`` means "solve for it".

    Attributes
    ----------
    V_ft_s, gamma_rad, elevator_rad, throttle : float or None
    exact_moment : bool
        Exact moment transfer (3.17) instead of (4.6).
    """

    V_ft_s: float | None = None
    gamma_rad: float | None = None
    elevator_rad: float | None = None
    throttle: float | None = None
    exact_moment: bool = False

    @classmethod
    def from_options(
        cls,
        speed_ft_s: float | None = None,
        gamma_rad: float | None = None,
        elevator_rad: float | None = None,
        throttle: float | None = None,
        glide: bool = False,
        exact_moment: bool = False,
    ) -> TrimSpec:
        """Resolve command-line choices into exactly two fixed variables.

        ``--glide`` fixes throttle = 0 (and elevator = 0 if nothing else is given);
        one of speed, throttle or elevator alone means level flight (gamma = 0).

        Raises
        ------
        InputError
            Contradictory or too many/few fixed quantities.
        """
        throttle_option = "--glide" if glide else "--throttle"
        if glide:
            if throttle is not None:
                raise InputError("--glide means throttle 0; do not give --throttle with it")
            throttle = 0.0
            if speed_ft_s is None and gamma_rad is None and elevator_rad is None:
                elevator_rad = 0.0
        given = {"V": speed_ft_s, "gamma": gamma_rad, "elevator": elevator_rad, "throttle": throttle}
        fixed = [k for k, v in given.items() if v is not None]
        if len(fixed) == 1 and fixed[0] != "gamma":
            gamma_rad = 0.0
            fixed.append("gamma")
        if len(fixed) != 2:
            names = {"V": "--speed", "gamma": "--gamma", "elevator": "--elevator", "throttle": throttle_option}
            got = ", ".join(names[k] for k in fixed) or "nothing"
            raise InputError(
                "trim fixes two of --speed, --gamma, --elevator, --throttle (or one of --speed, "
                f"--elevator, --throttle for level flight, or --glide); got {got}"
            )
        return cls(speed_ft_s, gamma_rad, elevator_rad, throttle, exact_moment)

    @cached_property
    def fixed(self) -> dict[str, float]:
        """The fixed variables and their values."""
        values = {"V": self.V_ft_s, "gamma": self.gamma_rad, "elevator": self.elevator_rad, "throttle": self.throttle}
        return {k: v for k, v in values.items() if v is not None}

    @cached_property
    def unknowns(self) -> tuple[str, str]:
        """The two variables solved for besides alpha, in :data:`VARIABLES` order."""
        free = tuple(k for k in VARIABLES if k not in self.fixed)
        assert len(free) == 2, "a TrimSpec fixes exactly two variables"
        return free[0], free[1]

    def describe(self) -> str:
        """Plain words: 'level flight at throttle 100', 'glide with elevator 0 deg', ..."""
        f = self.fixed
        if f.get("throttle") == 0.0:
            kind = "glide"
        elif f.get("gamma") == 0.0:
            kind = "level flight"
        elif "gamma" in f:
            kind = "climb" if f["gamma"] > 0 else "descent"
        else:
            kind = "steady flight"
        return kind
