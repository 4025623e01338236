"""System parameters with the defaults and units of docs/model.md, validated once."""

from __future__ import annotations

import math

from pydantic import BaseModel, ConfigDict, Field

from ..units import J_PER_WH as J_PER_WH  # re-exported: the schema's users read it here
from ..units import mah_to_wh, wh_to_j
from .air import ConstantModel, PowerModelSpec

BITS_PER_MB = 8e6  # 1 MB = 10^6 bytes


class UavParams(BaseModel):
    """A UAV as the API names it; energies in Wh, data in MB, SI otherwise. The bounds keep
    the arithmetic finite; they are far outside any real UAV."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    battery_wh: float = Field(
        mah_to_wh(2550, 11.1),
        strict=True,
        gt=0,
        le=1e6,
        allow_inf_nan=False,
        description="E_max: 2550 mAh at 11.1 V (3S LiPo nominal)",
    )
    storage_mb: float = Field(
        50.0, strict=True, gt=0, le=1e9, allow_inf_nan=False, description="C_max"
    )
    speed_mps: float = Field(10.0, strict=True, ge=0.1, le=500, allow_inf_nan=False)
    altitude_m: float = Field(
        20.0, strict=True, ge=1, le=10_000, allow_inf_nan=False, description="H"
    )
    flight_power_w: float = Field(
        75.0, strict=True, ge=1e-3, le=1e6, allow_inf_nan=False, description="P^F"
    )
    hover_power_w: float = Field(
        50.0, strict=True, ge=0, le=1e6, allow_inf_nan=False, description="P^H"
    )
    transmit_power_w: float = Field(
        10.0, strict=True, ge=1e-3, le=1e6, allow_inf_nan=False, description="P^T"
    )
    reserve_pct: float = Field(
        0.0,
        strict=True,
        ge=0,
        lt=100,
        allow_inf_nan=False,
        description="the share of the battery a route must not use "
        "(landing reserve); 0: the paper's full battery",
    )
    # sorties: how many drones of the type fly the routes, one after another
    airframes: int | None = Field(
        None,
        strict=True,
        ge=1,
        le=10_000,
        description="drones of this type, each flying its sorties "
        "one after another; none: one route a drone "
        "(as many as routes)",
    )
    turnaround_s: float = Field(
        120.0,
        strict=True,
        ge=0,
        le=86_400,
        allow_inf_nan=False,
        description="between two sorties of one airframe: landing, "
        "pack swap and take-off at the depot, s",
    )
    packs: int | None = Field(
        None,
        strict=True,
        ge=1,
        le=100_000,
        description="charged batteries on hand for the mission, each "
        "sortie takes one; none: unlimited",
    )
    recharge_s: float | None = Field(
        None,
        strict=True,
        ge=0,
        le=864_000,
        allow_inf_nan=False,
        description="time to recharge a pack at the depot after "
        "it lands, s; none: packs are not recharged "
        "during the mission",
    )

    power_model: PowerModelSpec = Field(
        default_factory=ConstantModel,
        description="flight power against airspeed: constant (flight_power_w at "
        "speed_mps, the default), rotary_wing or a measured table (docs/wind.md)",
    )
    max_wind_mps: float | None = Field(
        None,
        gt=0,
        le=100,
        allow_inf_nan=False,
        strict=True,
        description="the strongest wind this type flies in; above it its work is "
        "unassigned (code wind_limit); none: no limit",
    )
    route_cost_wh: float = Field(
        0.0,
        ge=0,
        le=1e6,
        allow_inf_nan=False,
        strict=True,
        description="a fixed cost per route of this type, Wh, that the search adds to "
        "the energy (fewer routes for a larger one); 0: the least energy",
    )

    @property
    def battery_j(self) -> float:
        return wh_to_j(self.battery_wh)

    @property
    def usable_j(self) -> float:
        """The battery a route may spend: battery_j less the reserve."""
        if self.reserve_pct == 0:
            return self.battery_j
        return self.battery_j * (1.0 - self.reserve_pct / 100.0)

    @property
    def storage_bits(self) -> float:
        return self.storage_mb * BITS_PER_MB

    @property
    def flight_j_per_m(self) -> float:
        return self.flight_power_w / self.speed_mps


class ChannelParams(BaseModel):
    """Radio channel and harvesting; dB figures as in the paper's table."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    bandwidth_hz: float = Field(
        2e6, strict=True, ge=1e3, le=1e10, allow_inf_nan=False, description="B"
    )
    beta0_db: float = Field(-30.0, strict=True, ge=-100, le=0, description="gain at 1 m, LoS")
    noise_dbw: float = Field(-110.0, strict=True, ge=-200, le=0, description="sigma^2")
    nlos_attenuation: float = Field(0.8, strict=True, gt=0, le=1, description="mu")
    harvest_efficiency: float = Field(0.9, strict=True, gt=0, le=1, description="eta")
    alpha_los: float = Field(2.5, strict=True, ge=1, le=6)
    alpha_nlos: float = Field(3.5, strict=True, ge=1, le=6)
    b1: float = Field(-0.45, strict=True, ge=-100, le=100)
    b2: float = Field(0.04, strict=True, ge=-10, le=10)
    b3: float = Field(-0.63, strict=True, ge=-10, le=10)
    b4: float = Field(1.63, strict=True, ge=-10, le=10)

    @property
    def beta0(self) -> float:
        return 10.0 ** (self.beta0_db / 10.0)

    @property
    def noise_w(self) -> float:
        return 10.0 ** (self.noise_dbw / 10.0)


class Params(BaseModel):
    """Everything the model needs: one UAV type and one channel."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    uav: UavParams = UavParams()
    channel: ChannelParams = ChannelParams()


DEFAULT_PARAMS = Params()
assert math.isclose(DEFAULT_PARAMS.uav.battery_wh, 28.305)
