"""A UAV type's power in forward flight as a function of its airspeed (docs/wind.md).

Three models, each a frozen dataclass with `power_w(airspeed)` over numpy arrays:
`ConstantPower` (one flight power at one airspeed, one hover power), `RotaryWingPower`
(Zeng, Xu, Zhang 2019, eq. 12) and `TablePower` (a measured curve, interpolated by PCHIP,
which keeps it monotone between the measured points). `kernel_model` packs a model into
the arrays the numba kernels read.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.interpolate import PchipInterpolator

# the model's kind as the kernels read it
CONSTANT, ROTARY_WING, TABLE = 0, 1, 2


@dataclass(frozen=True)
class ConstantPower:
    """`flight_power_w` at airspeed `speed_mps` (no other airspeed is flown),
    `hover_power_w` when hovering, in wind or not."""

    flight_power_w: float
    speed_mps: float
    hover_power_w: float

    def __post_init__(self) -> None:
        if not (self.speed_mps > 0 and np.isfinite(self.speed_mps)):
            raise ValueError("speed_mps must be a positive number")
        if not (self.flight_power_w > 0 and np.isfinite(self.flight_power_w)):
            raise ValueError("flight_power_w must be a positive number")

    @property
    def min_airspeed_mps(self) -> float:
        return self.speed_mps

    @property
    def max_airspeed_mps(self) -> float:
        return self.speed_mps

    def power_w(self, airspeed: Any) -> np.ndarray:
        """The flight power whatever the airspeed (the model flies only `speed_mps`)."""
        return np.full(np.shape(airspeed), float(self.flight_power_w))


@dataclass(frozen=True)
class RotaryWingPower:
    """P(V) = P0 (1 + 3V^2/U^2) + Pi (sqrt(1 + V^4/(4 v0^4)) - V^2/(2 v0^2))^(1/2)
    + d0 rho s A V^3 / 2, flown at airspeeds in [min_airspeed_mps, max_airspeed_mps];
    the defaults are the paper's table."""

    blade_profile_w: float = 79.86  # P0
    induced_w: float = 88.63  # Pi
    tip_speed_mps: float = 120.0  # U
    mean_induced_velocity_mps: float = 4.03  # v0
    fuselage_drag_ratio: float = 0.6  # d0
    air_density: float = 1.225  # rho, kg/m^3
    rotor_solidity: float = 0.05  # s
    rotor_disc_area_m2: float = 0.503  # A
    min_airspeed_mps: float = 0.0
    max_airspeed_mps: float = 30.0

    def __post_init__(self) -> None:
        positive = (
            self.tip_speed_mps,
            self.mean_induced_velocity_mps,
            self.air_density,
            self.max_airspeed_mps,
        )
        others = (
            self.blade_profile_w,
            self.induced_w,
            self.fuselage_drag_ratio,
            self.rotor_solidity,
            self.rotor_disc_area_m2,
            self.min_airspeed_mps,
        )
        if not all(np.isfinite(x) and x > 0 for x in positive):
            raise ValueError("tip speed, induced velocity, air density, max airspeed: > 0")
        if not all(np.isfinite(x) and x >= 0 for x in others):
            raise ValueError("the rotary-wing model's powers, ratios and area must be >= 0")
        if self.min_airspeed_mps > self.max_airspeed_mps:
            raise ValueError("min_airspeed_mps must be at most max_airspeed_mps")

    @property
    def parasite_coef(self) -> float:
        """d0 rho s A / 2: the parasite power is this times V^3."""
        return (
            0.5
            * self.fuselage_drag_ratio
            * self.air_density
            * self.rotor_solidity
            * self.rotor_disc_area_m2
        )

    def power_w(self, airspeed: Any) -> np.ndarray:
        v = np.asarray(airspeed, dtype=float)
        v0 = self.mean_induced_velocity_mps
        x = v * v / (2.0 * v0 * v0)
        # sqrt(1 + x^2) - x written as 1 / (sqrt(1 + x^2) + x): no cancellation at speed
        induced = self.induced_w * np.sqrt(1.0 / (np.sqrt(1.0 + x * x) + x))
        profile = self.blade_profile_w * (1.0 + 3.0 * v * v / self.tip_speed_mps**2)
        return profile + induced + self.parasite_coef * v**3


@dataclass(frozen=True)
class TablePower:
    """A measured curve: powers_w[i] at airspeeds_mps[i], the airspeeds strictly increasing
    from 0 (the hover power); flown at airspeeds from the first to the last."""

    airspeeds_mps: tuple[float, ...]
    powers_w: tuple[float, ...]
    _curve: PchipInterpolator = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        v = np.asarray(self.airspeeds_mps, dtype=float)
        p = np.asarray(self.powers_w, dtype=float)
        if v.ndim != 1 or v.shape != p.shape or v.size < 2:
            raise ValueError("a power table needs as many powers as airspeeds, at least 2")
        if not (np.all(np.isfinite(v)) and np.all(np.isfinite(p))):
            raise ValueError("a power table's airspeeds and powers must be finite")
        if np.any(np.diff(v) <= 0):
            raise ValueError("a power table's airspeeds must be strictly increasing")
        if v[0] != 0.0:
            raise ValueError("a power table starts at airspeed 0 (its hover power)")
        if np.any(p <= 0):
            raise ValueError("a power table's powers must be positive")
        object.__setattr__(self, "airspeeds_mps", tuple(float(x) for x in v))
        object.__setattr__(self, "powers_w", tuple(float(x) for x in p))
        object.__setattr__(self, "_curve", PchipInterpolator(v, p, extrapolate=False))

    @property
    def min_airspeed_mps(self) -> float:
        return self.airspeeds_mps[0]

    @property
    def max_airspeed_mps(self) -> float:
        return self.airspeeds_mps[-1]

    @property
    def coefficients(self) -> np.ndarray:
        """The curve's cubic on each interval, (4, m - 1), highest power first, in
        (V - airspeeds_mps[i])."""
        return np.ascontiguousarray(self._curve.c, dtype=float)

    def power_w(self, airspeed: Any) -> np.ndarray:
        """The interpolated power; NaN outside the table's airspeeds."""
        return np.asarray(self._curve(np.asarray(airspeed, dtype=float)), dtype=float)


PowerModel = ConstantPower | RotaryWingPower | TablePower


def hover_power_w(model: PowerModel, wind_speed_mps: float) -> float:
    """The power of holding position in a wind of this speed: the constant model's hover
    power; on a curve P(|w|), the airspeed that cancels the wind (inf when that is over
    the model's max airspeed: the UAV cannot hold)."""
    if isinstance(model, ConstantPower):
        return float(model.hover_power_w)
    w = abs(float(wind_speed_mps))
    if w > model.max_airspeed_mps:
        return float("inf")
    return float(model.power_w(w))


def kernel_model(model: PowerModel) -> tuple[int, np.ndarray, np.ndarray, np.ndarray]:
    """(kind, prm, xs, coef) for the kernels: prm = [min airspeed, max airspeed, ...] then
    the constant model's flight power or the rotary-wing's P0, Pi, U, v0, d0 rho s A / 2,
    1 / v0^2, 1 / U^2;
    a table's airspeeds xs and its cubics coef (4, m - 1); empty arrays where unused."""
    none = np.zeros((4, 0))
    if isinstance(model, ConstantPower):
        prm = [model.speed_mps, model.speed_mps, model.flight_power_w]
        return CONSTANT, np.array(prm, dtype=float), np.zeros(0), none
    if isinstance(model, RotaryWingPower):
        prm = [
            model.min_airspeed_mps,
            model.max_airspeed_mps,
            model.blade_profile_w,
            model.induced_w,
            model.tip_speed_mps,
            model.mean_induced_velocity_mps,
            model.parasite_coef,
            1.0 / model.mean_induced_velocity_mps**2,
            1.0 / model.tip_speed_mps**2,
        ]
        return ROTARY_WING, np.array(prm, dtype=float), np.zeros(0), none
    xs = np.array(model.airspeeds_mps, dtype=float)
    prm = [model.min_airspeed_mps, model.max_airspeed_mps]
    return TABLE, np.array(prm, dtype=float), xs, model.coefficients
