"""Positions in a request: x, y in metres (a local frame) or lat, lon in WGS84 degrees."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field, model_validator

COORD_LIMIT_M = 1e7  # |x|, |y| at most 10 000 km: keeps squared distances finite
# strict: a number must be a JSON number ("12.5" or true is an error, not a coordinate)
Finite = Annotated[
    float, Field(ge=-COORD_LIMIT_M, le=COORD_LIMIT_M, allow_inf_nan=False, strict=True)
]
Latitude = Annotated[
    float, Field(ge=-90, le=90, allow_inf_nan=False, strict=True, description="WGS84 degrees")
]
Longitude = Annotated[
    float, Field(ge=-180, le=180, allow_inf_nan=False, strict=True, description="WGS84 degrees")
]


class Located(BaseModel):
    """A position: x, y in metres (a local frame), or lat, lon in WGS84 degrees."""

    model_config = ConfigDict(extra="forbid")
    x: Finite | None = Field(None, description="metres, with y (or give lat, lon)")
    y: Finite | None = None
    lat: Latitude | None = Field(None, description="WGS84 degrees, with lon (or give x, y)")
    lon: Longitude | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> Located:
        metres = (self.x is not None, self.y is not None)
        geo = (self.lat is not None, self.lon is not None)
        if any(metres) and any(geo):
            raise ValueError("give x, y (metres) or lat, lon (degrees), not both")
        if any(metres) and not all(metres):
            raise ValueError("give both x and y")
        if any(geo) and not all(geo):
            raise ValueError("give both lat and lon")
        if not any(metres) and not any(geo):
            raise ValueError("give x, y (metres) or lat, lon (WGS84 degrees)")
        return self

    @property
    def geographic(self) -> bool:
        return self.lat is not None
