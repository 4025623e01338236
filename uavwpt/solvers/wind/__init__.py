"""The wind physics of a leg (docs/wind.md): power models, winds and wind fields, and the
cost of directed legs flown crabbed at the cheapest allowed airspeed."""

from .field import ConstantWind, Wind, WindField
from .power import ConstantPower, PowerModel, RotaryWingPower, TablePower, hover_power_w
from .wind_legs import Legs, fly_legs, leg_matrix

__all__ = [
    "ConstantPower",
    "ConstantWind",
    "Legs",
    "PowerModel",
    "RotaryWingPower",
    "TablePower",
    "Wind",
    "WindField",
    "fly_legs",
    "hover_power_w",
    "leg_matrix",
]
