"""The request body: a layout of IoTDs and a depot, with options. Validated once, here."""

from __future__ import annotations

import json
from collections import Counter
from datetime import datetime
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import (
    AwareDatetime,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from .params import ChannelParams, Params, UavParams


def _integral(value: Any) -> Any:
    """JSON Schema's integer: 3 and 3.0 (not 3.5, "3" or true)."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


# strict: true, "3" or 3.5 is an error, not an integer
Integer = Annotated[int, BeforeValidator(_integral), Field(strict=True)]
Id = int | Annotated[str, Field(max_length=200)]
MAX_BODY_BYTES = 8 * 1024 * 1024
Method = Literal["heuristic", "nn2opt", "slm", "agentic"]
Mode = Literal["fast", "quality", "auto"]
COORD_LIMIT_M = 1e7  # |x|, |y| at most 10 000 km: keeps squared distances finite
# strict: a number must be a JSON number ("12.5" or true is an error, not a coordinate)
Finite = Annotated[float, Field(ge=-COORD_LIMIT_M, le=COORD_LIMIT_M, allow_inf_nan=False,
                                strict=True)]


class FieldError(BaseModel):
    loc: str
    msg: str


class InvalidLayout(ValueError):
    """Bad input: every offending field with its reason, and the error's stable code
    (`invalid_layout`, `too_many_iotds`, ...)."""

    def __init__(self, errors: list[FieldError], code: str = "invalid_layout"):
        self.errors = errors
        self.code = code
        super().__init__("; ".join(f"{e.loc}: {e.msg}" for e in errors))

    @classmethod
    def one(cls, loc: str, msg: str, code: str = "invalid_layout") -> InvalidLayout:
        return cls([FieldError(loc=loc, msg=msg)], code)


class Point(BaseModel):
    model_config = ConfigDict(extra="forbid")
    x: Finite
    y: Finite


class Iotd(BaseModel):
    model_config = ConfigDict(extra="forbid")
    id: Id
    x: Finite
    y: Finite
    data_mb: float = Field(ge=1e-6, le=1e6, allow_inf_nan=False, strict=True,
                           description="at least one byte")
    priority: Integer = Field(0, ge=-1_000_000, le=1_000_000,
                          description="higher first: when the UAVs cannot carry everything, "
                                      "the lowest-priority IoTDs are left out first")


class ExplicitHoverPoint(BaseModel):
    model_config = ConfigDict(extra="forbid")
    id: Id
    x: Finite
    y: Finite
    iotd_ids: list[Id] | None = None


class HoverPointSpec(BaseModel):
    """Either a count K for LS-FCM, or explicit points (clustering is skipped)."""

    model_config = ConfigDict(extra="forbid")
    count: Integer | None = Field(None, ge=1, le=100_000)
    points: list[ExplicitHoverPoint] | None = Field(None, min_length=1)

    @model_validator(mode="after")
    def _one_of(self) -> HoverPointSpec:
        if (self.count is None) == (self.points is None):
            raise ValueError("give exactly one of 'count' or 'points'")
        return self


class LayoutRequest(BaseModel):
    """The body of POST /plan and the input of `uavwpt plan`."""

    model_config = ConfigDict(extra="forbid")
    depot: Point = Point(x=500.0, y=500.0)
    iotds: list[Iotd] = Field(min_length=1)
    hover_points: HoverPointSpec | None = None
    uav: UavParams = UavParams()
    channel: ChannelParams = ChannelParams()
    max_uavs: Integer | None = Field(None, ge=1, le=10_000)
    mode: Mode = "auto"
    method: Method | None = None
    time_limit_s: float | None = Field(None, ge=0.01, le=3600, allow_inf_nan=False, strict=True,
                                       description="the whole plan's deadline, s: choosing "
                                                   "hover points, P1 and routing together")
    seed: Integer = Field(0, ge=0, le=2**32 - 1)
    callback_url: Annotated[str, Field(max_length=2000, pattern=r"^https?://")] | None = Field(
        None, description="quality jobs: POST the job view here when it ends (signed; see "
                          "the README's callbacks section); a fast answer has none")
    start_time: AwareDatetime | None = Field(
        None, description="take-off time (RFC 3339, with its offset): every step of the "
                          "plan then carries arrival_time and departure_time")
    agentic_config: Literal["A1", "A2", "A3", "A4", "A5", "A6"] = Field(
        "A6", description="quality mode's agent configuration (the paper's A1..A6)")

    @field_validator("start_time", mode="before")
    @classmethod
    def _rfc3339_text(cls, value: Any) -> Any:
        if value is not None and not isinstance(value, str | datetime):
            raise ValueError("give an RFC 3339 date-time string, e.g. 2026-12-14T08:00:00Z")
        return value

    @model_validator(mode="after")
    def _consistent(self) -> LayoutRequest:
        errors: list[str] = []
        dup = [i for i, c in Counter(d.id for d in self.iotds).items() if c > 1]
        if dup:
            errors.append(f"iotds: duplicate ids {dup[:5]}")
        hp = self.hover_points
        if hp is not None and hp.count is not None and hp.count > len(self.iotds):
            errors.append(f"hover_points.count: {hp.count} hover points for "
                          f"{len(self.iotds)} IoTDs")
        if hp is not None and hp.points is not None:
            if len(hp.points) > len(self.iotds):
                errors.append(f"hover_points.points: {len(hp.points)} hover points for "
                              f"{len(self.iotds)} IoTDs")
            errors.extend(_check_explicit(hp.points, {d.id for d in self.iotds}))
        if errors:
            raise ValueError("; ".join(errors))
        return self

    @property
    def params(self) -> Params:
        return Params(uav=self.uav, channel=self.channel)


def _check_explicit(points: list[ExplicitHoverPoint], iotd_ids: set[Id]) -> list[str]:
    errors = []
    dup = [i for i, c in Counter(p.id for p in points).items() if c > 1]
    if dup:
        errors.append(f"hover_points.points: duplicate ids {dup[:5]}")
    given = [p for p in points if p.iotd_ids is not None]
    if given and len(given) != len(points):
        errors.append("hover_points.points: give iotd_ids for every point or for none")
    if given:
        seen = Counter(i for p in given for i in p.iotd_ids or [])
        unknown = [i for i in seen if i not in iotd_ids]
        twice = [i for i, c in seen.items() if c > 1]
        missing = [i for i in iotd_ids if i not in seen]
        if unknown:
            errors.append(f"hover_points.points.iotd_ids: unknown IoTDs {unknown[:5]}")
        if twice:
            errors.append(f"hover_points.points.iotd_ids: IoTDs assigned twice {twice[:5]}")
        if missing:
            errors.append(f"hover_points.points.iotd_ids: IoTDs not assigned {missing[:5]}")
    return errors


def _errors_of(exc: ValidationError) -> list[FieldError]:
    out = []
    for e in exc.errors():
        loc = ".".join(str(p) for p in e["loc"]) or "body"
        msg = e["msg"].removeprefix("Value error, ")
        out.append(FieldError(loc=loc, msg=msg))
    return out


def parse_layout(body: bytes | str | dict[str, Any],
                 max_bytes: int = MAX_BODY_BYTES) -> LayoutRequest:
    """Validate a request body; raise InvalidLayout naming every bad field."""
    if isinstance(body, bytes | str):
        size = len(body.encode() if isinstance(body, str) else body)
        if size > max_bytes:
            raise InvalidLayout.one("body", f"{size} bytes is over the limit of {max_bytes}")
        try:
            body = json.loads(body)
        except json.JSONDecodeError as exc:
            raise InvalidLayout.one("body", f"not JSON: {exc.msg} at char {exc.pos}") from None
    if not isinstance(body, dict):
        raise InvalidLayout.one("body", "expected a JSON object")
    try:
        return LayoutRequest.model_validate(body)
    except ValidationError as exc:
        raise InvalidLayout(_errors_of(exc)) from None


class LayoutArrays:
    """The numeric view the solvers work on."""

    def __init__(self, req: LayoutRequest):
        self.ids: list[Id] = [d.id for d in req.iotds]
        self.xy = np.array([[d.x, d.y] for d in req.iotds], dtype=float)
        self.data_mb = np.array([d.data_mb for d in req.iotds], dtype=float)
        self.depot = np.array([req.depot.x, req.depot.y], dtype=float)
        self.priority = np.array([d.priority for d in req.iotds], dtype=np.int64)

    @property
    def n(self) -> int:
        return len(self.ids)
