"""The air a request's UAVs fly in: its `wind` (a constant vector in either form, or a field
of measured points) and each UAV type's `power_model` (docs/wind.md)."""

from __future__ import annotations

from collections import Counter
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from .points import Located

MAX_WIND_MPS = 100.0  # the largest wind a request may give, m/s
MAX_FIELD_POINTS = 10_000

# strict finite numbers: "3" or NaN is an error
WindComponent = Annotated[
    float, Field(ge=-MAX_WIND_MPS, le=MAX_WIND_MPS, allow_inf_nan=False, strict=True)
]
Positive = Annotated[float, Field(gt=0, le=1e6, allow_inf_nan=False, strict=True)]
Airspeed = Annotated[float, Field(ge=0, le=500, allow_inf_nan=False, strict=True)]


class WindPoint(Located):
    """A measured or forecast wind at a point: (u, v) towards the east and the north, m/s."""

    u_mps: WindComponent
    v_mps: WindComponent


class Wind(BaseModel):
    """One of three forms: {speed_mps, from_deg} (meteorological: where it blows from,
    degrees clockwise from true north), {u_mps, v_mps} (towards the east and the north), or
    {points: [...]} (a field, linear over the points' Delaunay triangulation, the nearest
    point's wind outside it)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    speed_mps: float | None = Field(
        None, ge=0, le=MAX_WIND_MPS, allow_inf_nan=False, strict=True, description="m/s"
    )
    from_deg: float | None = Field(
        None,
        ge=0,
        lt=360,
        allow_inf_nan=False,
        strict=True,
        description="where it blows from, degrees clockwise from true north",
    )
    u_mps: WindComponent | None = Field(None, description="towards the east, m/s")
    v_mps: WindComponent | None = Field(None, description="towards the north, m/s")
    points: list[WindPoint] | None = Field(
        None,
        min_length=3,
        max_length=MAX_FIELD_POINTS,
        description="a wind field: at least 3 points, each at its own place",
    )

    @model_validator(mode="after")
    def _one_form(self) -> Wind:
        polar = (self.speed_mps is not None, self.from_deg is not None)
        uv = (self.u_mps is not None, self.v_mps is not None)
        forms = [any(polar), any(uv), self.points is not None]
        if sum(forms) != 1:
            raise ValueError(
                "give one of {speed_mps, from_deg}, {u_mps, v_mps} or {points}, not "
                + ("several" if sum(forms) else "none")
            )
        if any(polar) and not all(polar):
            raise ValueError("give both speed_mps and from_deg")
        if any(uv) and not all(uv):
            raise ValueError("give both u_mps and v_mps")
        if all(uv) and float(self.u_mps or 0.0) ** 2 + float(self.v_mps or 0.0) ** 2 > (
            MAX_WIND_MPS**2
        ):
            raise ValueError(f"a wind of more than {MAX_WIND_MPS:g} m/s")
        return self

    @field_validator("points")
    @classmethod
    def _check_points(cls, points: list[WindPoint] | None) -> list[WindPoint] | None:
        if points is None:
            return None
        kinds = {p.geographic for p in points}
        if len(kinds) > 1:
            raise ValueError("all in x, y or all in lat, lon")
        places = Counter((p.x, p.y, p.lat, p.lon) for p in points)
        twice = [k for k, c in places.items() if c > 1]
        if twice:
            x, y, lat, lon = twice[0]
            where = f"lat {lat}, lon {lon}" if lat is not None else f"x {x}, y {y}"
            raise ValueError(f"two winds at one place ({where})")
        for i, p in enumerate(points):
            if p.u_mps**2 + p.v_mps**2 > MAX_WIND_MPS**2:
                raise ValueError(f"[{i}]: a wind of more than {MAX_WIND_MPS:g} m/s")
        return points

    @property
    def is_field(self) -> bool:
        return self.points is not None

    @property
    def geographic(self) -> bool:
        return bool(self.points) and self.points[0].geographic  # type: ignore[index]


class ConstantModel(BaseModel):
    """`flight_power_w` at airspeed `speed_mps` on every leg, `hover_power_w` when hovering
    (the paper's model, and the default)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    kind: Literal["constant"] = "constant"


class RotaryWingModel(BaseModel):
    """Zeng, Xu, Zhang 2019, eq. 12, with the defaults of its table; each leg flies the
    airspeed in [min_airspeed_mps, max_airspeed_mps] that costs the least per metre."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    kind: Literal["rotary_wing"]
    blade_profile_w: Positive = Field(79.86, description="P0, blade profile power, W")
    induced_w: Positive = Field(88.63, description="Pi, induced power in hover, W")
    tip_speed_mps: Positive = Field(120.0, description="U, rotor blade tip speed")
    mean_induced_velocity_mps: Positive = Field(
        4.03, description="v0, mean rotor induced velocity in hover"
    )
    fuselage_drag_ratio: Positive = Field(0.6, description="d0")
    air_density: Positive = Field(1.225, description="rho, kg/m^3")
    rotor_solidity: Positive = Field(0.05, description="s")
    rotor_disc_area_m2: Positive = Field(0.503, description="A, m^2")
    min_airspeed_mps: Airspeed = Field(0.0, description="the slowest airspeed a leg is flown at")
    max_airspeed_mps: Annotated[float, Field(gt=0, le=500, allow_inf_nan=False, strict=True)] = (
        Field(30.0, description="the fastest airspeed a leg is flown at")
    )

    @model_validator(mode="after")
    def _range(self) -> RotaryWingModel:
        if self.min_airspeed_mps > self.max_airspeed_mps:
            raise ValueError(
                f"min_airspeed_mps {self.min_airspeed_mps:g} is above max_airspeed_mps "
                f"{self.max_airspeed_mps:g}"
            )
        return self


class TableModel(BaseModel):
    """A measured power curve: power_w[i] at airspeed_mps[i], from airspeed 0 (the hover
    power) strictly increasing, interpolated monotonically (PCHIP)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    kind: Literal["table"]
    airspeed_mps: list[Airspeed] = Field(min_length=2, max_length=1000)
    power_w: list[Positive] = Field(min_length=2, max_length=1000)

    @model_validator(mode="after")
    def _curve(self) -> TableModel:
        v = self.airspeed_mps
        if len(v) != len(self.power_w):
            raise ValueError(
                f"{len(v)} airspeeds for {len(self.power_w)} powers: give one power each"
            )
        if v[0] != 0:
            raise ValueError("airspeed_mps: the table starts at 0 m/s (the hover power)")
        for i in range(1, len(v)):
            if not v[i] > v[i - 1]:
                raise ValueError(f"airspeed_mps: not increasing at [{i}] ({v[i - 1]:g}, {v[i]:g})")
        return self


PowerModelSpec = Annotated[
    ConstantModel | RotaryWingModel | TableModel, Field(discriminator="kind")
]
