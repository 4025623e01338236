"""The request body of POST /v1/plan and the input of `uavwpt plan`: a layout of IoTDs,
depots and a fleet, with options; the schema's own checks (every field, and the
cross-field ones), run when it is parsed. The checks that need the layout's numbers run
in `solvers.prepare`."""

from __future__ import annotations

import json
from collections import Counter
from datetime import datetime
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    AwareDatetime,
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from .air import Wind
from .errors import ERROR_SEPARATOR, FieldError, InvalidInput, field_errors
from .ids import Id
from .params import ChannelParams, Params, UavParams
from .plan import Plan
from .points import Latitude, Located, Longitude
from .replan import INVALID_PREVIOUS_PLAN, ReplanOptions, RouteState, check_plan_version
from .zones import AirspaceOptions, NoFlyZone, ZoneFeatureCollection, features_as_zones


def _integral(value: Any) -> Any:
    """JSON Schema's integer: 3 and 3.0 (not 3.5, "3" or true)."""
    if isinstance(value, float) and value.is_integer():
        return int(value)
    return value


# strict: true, "3" or 3.5 is an error, not an integer
Integer = Annotated[int, BeforeValidator(_integral), Field(strict=True)]
MAX_BODY_BYTES = 8 * 1024 * 1024
# the whole plan's deadline when neither the request nor the caller names one (the route
# search stops when it has converged, usually well before): the core's and fast mode's
DEFAULT_TIME_LIMIT_S = 5.0
Method = Literal["heuristic", "nn2opt", "slm", "agentic"]
Mode = Literal["fast", "quality", "auto"]
MAX_DEPOTS = 100
DEFAULT_DEPOT_ID = "depot"  # the id of the request's `depot`
DEFAULT_TYPE_ID = "default"  # the UAV type of the request's `uav`
DEFAULT_MAKESPAN_TOLERANCE_PCT = 3.0  # measured in docs/bench-sorties.md


class Point(Located):
    pass


class GeoOrigin(BaseModel):
    model_config = ConfigDict(extra="forbid")
    lat: Latitude
    lon: Longitude


class Depot(Located):
    id: Id


class FleetEntry(BaseModel):
    """`count` airframes of one UAV type, based at one depot, each flying one route."""

    model_config = ConfigDict(extra="forbid")
    id: Annotated[str, Field(min_length=1, max_length=100)] = Field(
        description="the type's name: routes[].uav_type"
    )
    depot: Id | None = Field(
        None,
        description="a depot id (of `depots`, or 'depot' for "
        "`depot`); may be left out when there is one depot",
    )
    count: Integer = Field(ge=1, le=10_000, description="airframes of this type there")
    uav: UavParams = UavParams()


class Iotd(Located):
    id: Id
    data_mb: float = Field(
        ge=1e-6, le=1e6, allow_inf_nan=False, strict=True, description="at least one byte"
    )
    priority: Integer = Field(
        0,
        ge=-1_000_000,
        le=1_000_000,
        description="higher first: when the UAVs cannot carry everything, "
        "the lowest-priority IoTDs are left out first",
    )


class ExplicitHoverPoint(Located):
    id: Id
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
    depot: Point | None = Field(
        None,
        description="the depot (id 'depot'); default x=500, "
        "y=500 when neither depot nor depots is given",
    )
    depots: list[Depot] | None = Field(
        None,
        min_length=1,
        max_length=MAX_DEPOTS,
        description="depots with ids, next to or instead of `depot`",
    )
    origin: GeoOrigin | None = Field(
        None,
        description="metre requests: the (lat, lon) of (0, 0); the plan then carries lat, lon too",
    )
    fleet: list[FleetEntry] | None = Field(
        None,
        min_length=1,
        max_length=100,
        description="UAV types by depot, instead of `uav` and `max_uavs`",
    )
    iotds: list[Iotd] = Field(min_length=1)
    hover_points: HoverPointSpec | None = None
    uav: UavParams = UavParams()
    channel: ChannelParams = ChannelParams()
    max_uavs: Integer | None = Field(None, ge=1, le=10_000)
    mode: Mode = "auto"
    method: Method | None = None
    time_limit_s: float | None = Field(
        None,
        ge=0.01,
        le=3600,
        allow_inf_nan=False,
        strict=True,
        description="the whole plan's deadline, s: choosing hover points, P1 and routing together",
    )
    seed: Integer = Field(0, ge=0, le=2**32 - 1)
    callback_url: Annotated[str, Field(max_length=2000, pattern=r"^https?://")] | None = Field(
        None,
        description="quality jobs: POST the job view here when it ends (signed; see "
        "Callbacks in docs/service.md); a fast answer has none",
    )
    start_time: AwareDatetime | None = Field(
        None,
        description="take-off time (RFC 3339, with its offset): every step of the "
        "plan then carries arrival_time and departure_time",
    )
    agentic_config: Literal["A1", "A2", "A3", "A4", "A5", "A6"] = Field(
        "A6", description="quality mode's agent configuration (the paper's A1..A6)"
    )
    no_fly_zones: (
        Annotated[
            list[NoFlyZone],
            BeforeValidator(
                features_as_zones, json_schema_input_type=list[NoFlyZone] | ZoneFeatureCollection
            ),
        ]
        | None
    ) = Field(
        None,
        description="airspace no leg or hover point may enter (with airspace.margin_m): "
        "a list of zones, or a GeoJSON FeatureCollection of Polygon / "
        "MultiPolygon features (properties id, floor_m, ceiling_m)",
    )
    airspace: AirspaceOptions = AirspaceOptions()
    wind: Wind | None = Field(
        None,
        description="the wind the UAVs fly in: {speed_mps, from_deg}, {u_mps, v_mps} or "
        "a field {points}; none: still air (docs/wind.md). A re-plan may give a new one",
    )
    previous_plan: Annotated[Plan, AfterValidator(check_plan_version)] | None = Field(
        None,
        description="a re-plan: the plan being flown, as this service returned it "
        "(any schema_version 1.x); the body's IoTDs and fleet are the "
        "layout as it is now (docs/replan.md)",
    )
    fleet_state: list[RouteState] | None = Field(
        None,
        max_length=10_000,
        description="a re-plan: one entry per started route of "
        "previous_plan (routes without one have not "
        "started)",
    )
    replan: ReplanOptions | None = None
    objective: Literal["energy", "makespan"] = Field(
        "energy",
        description="energy: the least total energy, the routes then scheduled onto "
        "the airframes; makespan: the earliest time the last airframe "
        "lands, energy second (see uav.airframes)",
    )
    makespan_limit_s: float | None = Field(
        None,
        gt=0,
        le=1e7,
        allow_inf_nan=False,
        strict=True,
        description="the mission must end by then, s from the start: over it, the energy "
        "objective says so (violation makespan_limit), the makespan objective "
        "leaves IoTDs out (unassigned, code makespan_limit)",
    )
    makespan_tolerance_pct: float = Field(
        DEFAULT_MAKESPAN_TOLERANCE_PCT,
        ge=0,
        le=50,
        allow_inf_nan=False,
        strict=True,
        description="the makespan objective: its energy phase may lengthen the best "
        "makespan found by up to this many percent to save energy (0: strictly "
        "the makespan first, energy second); makespan_limit_s still holds",
    )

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
            errors.append(
                f"hover_points.count: {hp.count} hover points for {len(self.iotds)} IoTDs"
            )
        if hp is not None and hp.points is not None:
            if len(hp.points) > len(self.iotds):
                errors.append(
                    f"hover_points.points: {len(hp.points)} hover points for "
                    f"{len(self.iotds)} IoTDs"
                )
            replan = self.previous_plan is not None
            errors.extend(_check_explicit(hp.points, {d.id for d in self.iotds}, replan))
        errors += _check_places(self) + _check_fleet(self) + _check_replan(self)
        if errors:
            raise ValueError(ERROR_SEPARATOR.join(errors))
        return self

    @property
    def geographic(self) -> bool:
        """Whether the points are in lat/lon (one kind per request)."""
        return self.iotds[0].geographic

    @property
    def previous(self) -> Plan | None:
        """The plan being flown (a re-plan), else None."""
        return self.previous_plan

    def depot_list(self) -> list[Depot]:
        """Every depot with its id: `depot` ('depot') first, then `depots`."""
        out = []
        if self.depot is not None or self.depots is None:
            d = self.depot or Point(x=500.0, y=500.0)
            out.append(Depot(id=DEFAULT_DEPOT_ID, x=d.x, y=d.y, lat=d.lat, lon=d.lon))
        return out + list(self.depots or [])

    def fleet_list(self) -> list[FleetEntry]:
        """The UAV types: `fleet`, or `uav` (count max_uavs) at the only depot."""
        if self.fleet is not None:
            return list(self.fleet)
        # count None: as many as needed (model_construct does not check it)
        return [
            FleetEntry.model_construct(
                id=DEFAULT_TYPE_ID,
                depot=None,
                count=self.max_uavs,  # type: ignore[arg-type]
                uav=self.uav,
            )
        ]

    @property
    def design_index(self) -> int:
        """The fleet type hover points are chosen for: the largest storage (the first of
        equals), so that a cluster is split only when no type could carry it."""
        fleet = self.fleet_list()
        return max(range(len(fleet)), key=lambda i: (fleet[i].uav.storage_mb, -i))

    @property
    def params(self) -> Params:
        """The model's parameters for the design type (the only one without `fleet`)."""
        return Params(uav=self.fleet_list()[self.design_index].uav, channel=self.channel)

    @property
    def is_fleet(self) -> bool:
        """Several types or depots."""
        return len(self.fleet_list()) > 1 or len(self.depot_list()) > 1


def _check_explicit(
    points: list[ExplicitHoverPoint], iotd_ids: set[Id], replan: bool = False
) -> list[str]:
    """Unique ids; iotd_ids for every point or none, each IoTD once (and every one, but
    in a re-plan, where the IoTDs served before need none: `checks.replan_points`)."""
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
        if missing and not replan:
            errors.append(f"hover_points.points.iotd_ids: IoTDs not assigned {missing[:5]}")
    return errors


def _check_places(req: LayoutRequest) -> list[str]:
    """One coordinate kind per request; depot ids unique; origin only with metres."""
    places: list[tuple[str, Located]] = [("depot", req.depot)] if req.depot else []
    places += [(f"depots.{i}", d) for i, d in enumerate(req.depots or [])]
    places += [(f"iotds.{i}", d) for i, d in enumerate(req.iotds)]
    pts = req.hover_points.points if req.hover_points and req.hover_points.points else []
    places += [(f"hover_points.points.{i}", p) for i, p in enumerate(pts)]
    geo = [loc for loc, p in places if p.geographic]
    metres = [loc for loc, p in places if not p.geographic]
    errors = []
    if geo and metres:
        first, other = (metres, geo) if len(metres) <= len(geo) else (geo, metres)
        kind = "x/y" if first is metres else "lat/lon"
        errors.append(
            f"{first[0]}: mixed coordinate kinds, {', '.join(first[:3])} in {kind} "
            f"but {', '.join(other[:3])} not (one kind per request)"
        )
    if geo and req.origin is not None:
        errors.append(
            "origin: only for requests in x/y metres (lat/lon requests are "
            "projected about their own centre)"
        )
    if geo and req.depot is None and req.depots is None:
        errors.append("depot: a lat/lon request must give its depot (or depots) in lat/lon")
    ids = [d.id for d in req.depots or []] + ([DEFAULT_DEPOT_ID] if req.depot else [])
    dup = [i for i, c in Counter(ids).items() if c > 1]
    if dup:
        errors.append(f"depots: duplicate ids {dup[:5]} ('depot' is the id of `depot`)")
    return errors


def _check_fleet(req: LayoutRequest) -> list[str]:
    """Fleet types named once, each at a known depot; fleet replaces uav and max_uavs."""
    depots = [d.id for d in req.depot_list()]
    if req.fleet is None:
        if len(depots) > 1:
            return ["fleet: with several depots, give the fleet (which UAVs are based where)"]
        return []
    errors = []
    for name in ("uav", "max_uavs"):
        if name in req.model_fields_set:
            errors.append(f"{name}: give either fleet or uav and max_uavs, not both")
    dup = [i for i, c in Counter(f.id for f in req.fleet).items() if c > 1]
    if dup:
        errors.append(f"fleet: duplicate type ids {dup[:5]}")
    for i, entry in enumerate(req.fleet):
        if entry.depot is None and len(depots) > 1:
            errors.append(f"fleet.{i}.depot: name one of the depots {depots[:10]}")
        elif entry.depot is not None and entry.depot not in depots:
            errors.append(f"fleet.{i}.depot: unknown depot {entry.depot!r} (depots: {depots[:10]})")
    if sum(f.count for f in req.fleet) > 10_000:
        errors.append("fleet: more than 10000 UAVs in all")
    return errors


def _check_replan(req: LayoutRequest) -> list[str]:
    """fleet_state and replan only with previous_plan; no hover_points.count beside it
    (its explicit points are checked against it in `solvers.checks`); one entry per
    route; a lat/lon position only where there is a geographic frame."""
    if req.previous_plan is None:
        return [
            f"{name}: only with previous_plan (a re-plan)"
            for name in ("fleet_state", "replan")
            if getattr(req, name) is not None
        ]
    errors = []
    if req.hover_points is not None and req.hover_points.count is not None:
        errors.append(
            "hover_points.count: a re-plan keeps the previous plan's hover points, so "
            "there is no count to cluster for; give hover_points.points (the previous "
            "plan's ids at their positions, new ids for new points) or leave "
            "hover_points out"
        )
    states = req.fleet_state or []
    dup = [r for r, c in Counter(s.route for s in states).items() if c > 1]
    if dup:
        errors.append(f"fleet_state: routes given twice {dup[:5]}")
    for i, s in enumerate(states):  # x, y: the previous plan's frame; lat, lon need one
        if (
            s.position is not None
            and s.position.geographic
            and not (req.geographic or req.origin is not None)
        ):
            errors.append(
                f"fleet_state.{i}.position: lat/lon needs a geographic layout "
                "(or origin); give x, y in the plan's metres"
            )
    return errors


def _errors_of(exc: ValidationError) -> list[FieldError]:
    out = []
    for e in exc.errors():
        out += field_errors(".".join(str(p) for p in e["loc"]) or "body", e["msg"])
    return out


def parse_layout(
    body: bytes | str | dict[str, Any], max_bytes: int = MAX_BODY_BYTES
) -> LayoutRequest:
    """Validate a request body; raise InvalidInput naming every bad field. Text is parsed
    and validated in one pass by pydantic's JSON parser, with no json.loads before it
    (docs/measured.md: what that saves on a re-plan's body)."""
    if isinstance(body, bytes | str):
        size = len(body.encode() if isinstance(body, str) else body)
        if size > max_bytes:
            raise InvalidInput.one("body", f"{size} bytes is over the limit of {max_bytes}")
        try:
            return LayoutRequest.model_validate_json(body)
        except ValidationError as exc:
            if not any(
                e["type"] in ("json_invalid", "model_type") and not e["loc"] for e in exc.errors()
            ):
                errors = _errors_of(exc)
                raise InvalidInput(errors, error_code([e.loc for e in errors])) from None
        try:  # not a JSON object: say so as json.loads does
            body = json.loads(body)
        except json.JSONDecodeError as exc:
            raise InvalidInput.one("body", f"not JSON: {exc.msg} at char {exc.pos}") from None
    if not isinstance(body, dict):
        raise InvalidInput.one("body", "expected a JSON object")
    try:
        return LayoutRequest.model_validate(body)
    except ValidationError as exc:
        errors = _errors_of(exc)
        raise InvalidInput(errors, error_code([e.loc for e in errors])) from None


def error_code(locs: list[str]) -> str:
    """invalid_previous_plan when every bad field is in previous_plan, else invalid_layout."""
    if locs and all(loc.startswith("previous_plan") for loc in locs):
        return INVALID_PREVIOUS_PLAN
    return "invalid_layout"
