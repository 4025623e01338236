"""The plan JSON (docs/plan.md), as pydantic models."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import AwareDatetime, BaseModel, Field

from .air import Wind
from .ids import Id
from .reasons import ReasonCode, ViolationKind
from .zones import ZoneGeometry


class GeoPoint(BaseModel):
    """WGS84 degrees, on every point of a plan whose request was in lat/lon or gave an
    origin (null otherwise)."""

    lat: float | None = None
    lon: float | None = None


class DepotOut(GeoPoint):
    id: Id
    x: float
    y: float


class HoverPointOut(GeoPoint):
    id: Id
    x: float
    y: float
    uav_type: str | None = Field(
        None,
        description="the UAV type that serves it (its "
        "altitude and transmit power set the times below)",
    )
    iotd_ids: list[Id]
    data_mb: float
    charge_s: float = Field(description="T^E: the common charging time")
    collect_s: float = Field(description="max T^C_i: the collect phase")
    energy_j: float = Field(description="e_k = (P^H + P^T) T^E + P^H max T^C")
    served_before: bool = Field(
        False,
        description="a re-plan: served before it (by a "
        "route's served_hover_point_ids); its figures are the "
        "previous plan's",
    )


class EnergyParts(BaseModel):
    flight: float
    hover: float
    transfer: float
    total: float


class Step(GeoPoint):
    """One stop of a route's timeline. Times are seconds from take-off; the cumulative
    figures are as the UAV leaves the stop (at the end: as it lands)."""

    type: Literal["start", "hover", "via", "end"] = Field(
        description="via: a bend of a leg around a no-fly zone (no hold)"
    )
    hover_point_id: Id | None = Field(None, description="for hover steps")
    x: float
    y: float
    altitude_m: float = Field(description="0 at the depot, the flight altitude at hovers")
    arrival_s: float
    departure_s: float = Field(description="hover: arrival + charge_s + collect_s")
    distance_m: float = Field(description="flown so far")
    energy_used_j: float = Field(description="flight and hover energy spent so far")
    battery_left_j: float
    data_mb: float = Field(description="data on board")
    airspeed_mps: float | None = Field(
        None, description="the leg that leaves this step: its airspeed (mean over its time)"
    )
    ground_speed_mps: float | None = Field(
        None, description="the leg that leaves this step: its length over its time"
    )
    heading_deg: float | None = Field(
        None,
        description="the leg that leaves this step: the nose's direction, degrees "
        "clockwise from north, crabbed into the wind",
    )
    arrival_time: AwareDatetime | None = Field(
        None, description="RFC 3339, when the request gives start_time"
    )
    departure_time: AwareDatetime | None = None


class RouteOut(BaseModel):
    uav: int
    uav_type: str = Field(
        "default", description="the fleet type flying it ('default': the request's `uav`)"
    )
    depot: Id = Field(
        "depot", description="the depot it starts and ends at ('depot': the request's `depot`)"
    )
    hover_point_ids: list[Id] = Field(
        description="visiting order; the depot is implicit at both ends"
    )
    length_m: float
    flight_s: float
    duration_s: float = Field(description="take-off to landing: flight plus every hover")
    data_mb: float
    energy_j: EnergyParts
    battery_used: float = Field(description="total energy / battery, 0..1 when feasible")
    reserve_j: float = Field(
        0.0,
        description="the battery the route must not use: its "
        "type's battery x reserve_pct / 100 (steps[].battery_left_j "
        "stays at or above it)",
    )
    steps: list[Step] = Field(description="start, one hover per hover point, end")
    status: Literal["planned", "flying"] = Field(
        "planned",
        description="flying (a "
        "re-plan): in the air; its steps start "
        "where it is, at the re-plan's time",
    )
    served_hover_point_ids: list[Id] = Field(
        default_factory=list, description="a re-plan: the hover points it served before it"
    )
    end_shift_s: float | None = Field(
        None,
        description="a re-plan: how much later (+) or "
        "sooner (-) it lands than the previous plan had it, "
        "counted from where the UAV is now",
    )
    airframe: str | None = Field(
        None,
        description="the drone flying it, '<uav_type>-<n>' "
        "(one a route when uav.airframes is not given)",
    )
    sortie: int | None = Field(
        None,
        description="its place among its airframe's sorties, "
        "1, 2, ...; steps[].arrival_s count from the mission's start",
    )


class AllocationOut(GeoPoint):
    iotd_id: Id
    hover_point_id: Id
    x: float = Field(description="the IoTD's position")
    y: float
    charge_s: float
    collect_s: float
    harvested_j: float


class Unassigned(GeoPoint):
    """An IoTD the plan does not serve."""

    id: Id = Field(description="the IoTD's id")
    x: float | None = Field(None, description="the IoTD's position")
    y: float | None = None
    code: ReasonCode = Field(description="why, as a stable code (docs/codes.md)")
    reason: str = Field(description="why, in words")
    hover_point_id: Id | None = Field(
        None,
        description="the hover point left out with it, when the whole hover point found no UAV",
    )


class Violation(BaseModel):
    kind: ViolationKind
    subject: str
    detail: str


class Solver(BaseModel):
    method: str
    version: str
    model: str | None = None
    iterations: int | None = None
    stopped_by: Literal["converged", "iterations", "time_limit"] | None = Field(
        None,
        description="why the route search stopped: converged (no better plan in the "
        "last iterations, counted in work: the same request and seed give "
        "the same plan), iterations, or time_limit (the cap on the clock: "
        "only then may two runs differ)",
    )
    start: str | None = Field(
        None,
        description="the start the returned routes grew from: "
        "savings, slm (the SLM's decoded plan), sweep i, ...",
    )
    mode: str | None = None
    mode_reason: str | None = None
    agentic: dict | None = Field(
        None,
        description="quality mode: configuration, back end, "
        "degraded, LLM calls and tokens, tool calls",
    )


class Frame(BaseModel):
    """The metric frame the plan's x, y are in."""

    kind: Literal["local", "aeqd"] = Field(
        description="local: the request's own metres, "
        "no geography; aeqd: azimuthal equidistant "
        "projection of WGS84 centred on origin"
    )
    origin: GeoPoint | None = Field(None, description="the (lat, lon) of the frame's (0, 0)")
    crs: str | None = Field(None, description="the projection as a PROJ string")


class Summary(BaseModel):
    uav_count: int
    hover_point_count: int
    total_length_m: float
    total_energy_wh: float
    energy_wh: EnergyParts
    feasible: bool
    violations: list[Violation]
    solver: Solver
    timings_ms: dict[str, float]
    notes: list[str] = []
    frame: Frame = Frame(kind="local")
    makespan_s: float | None = Field(
        None, description="when the last airframe lands, s from the mission's start"
    )
    makespan_bound_s: float | None = Field(
        None,
        description="a lower bound on the makespan "
        "of these sorties: per type, max(longest sortie, "
        "(sum of sorties + turnarounds) / airframes)",
    )
    packs_used: int | None = Field(
        None, description="distinct packs the schedule flies (a recharged pack counts once)"
    )
    wind: Wind | None = Field(
        None, description="the wind the plan was made for, as the request gave it"
    )


class ZoneOut(BaseModel):
    """A no-fly zone of the request, as the plan was made around it."""

    id: int | str
    floor_m: float
    ceiling_m: float | None
    applies: bool = Field(
        description="whether it applies to a UAV type of the fleet (its "
        "altitude within floor_m..ceiling_m); the legs avoid it when so"
    )
    polygon: ZoneGeometry = Field(description="the request's GeoJSON geometry, as given")
    xy: list[list[Annotated[list[list[float]], Field(min_length=4)]]] = Field(
        description="the zone in the plan's frame, metres: polygons, their rings (closed), [x, y]"
    )


class AirspaceOut(BaseModel):
    given_in: Literal["lonlat", "metres"] = Field(
        description="the kind of the zones' `polygon` positions, as the request's"
    )
    margin_m: float
    zones: list[ZoneOut]
    blocked_legs: int = Field(
        description="legs between hover points and depots whose "
        "straight line a zone blocks (they bend around it)"
    )


class Moved(BaseModel):
    hover_point_id: Id
    from_route: int
    to_route: int


class Added(BaseModel):
    hover_point_id: Id
    to_route: int | None = Field(
        description="null: no UAV could take it (its IoTDs are in unassigned)"
    )
    iotd_ids: list[Id]


class Joined(BaseModel):
    iotd_id: Id
    hover_point_id: Id


class Dropped(BaseModel):
    hover_point_id: Id
    from_route: int | None
    reason: str


class Released(BaseModel):
    hover_point_id: Id
    from_route: int = Field(description="the lost UAV's route")
    to_route: int | None
    iotd_ids: list[Id]
    data_lost: bool = Field(
        description="it had been served: the data collected there went "
        "with the UAV, so its IoTDs are served again (code data_lost "
        "when no UAV can)"
    )


class FinishedRoute(BaseModel):
    route: int
    served_hover_point_ids: list[Id]


class Changes(BaseModel):
    """What a re-plan changed from the previous plan, and why (docs/replan.md)."""

    disruption_j: float = Field(description="the energy each change had to save")
    disruption_default: bool = Field(description="whether disruption_j is the default")
    moved: list[Moved] = Field(description="hover points now flown by another route")
    added: list[Added] = Field(description="new hover points (of new IoTDs)")
    joined: list[Joined] = Field(description="new IoTDs served from a kept hover point")
    dropped: list[Dropped] = Field(description="hover points left with no IoTD")
    iotds_gone: list[Id] = Field(description="IoTDs of the previous plan not in the request")
    reordered_routes: list[int] = Field(
        description="routes whose order of kept hover "
        "points changed (for a started one, or its next "
        "stop: each a change)"
    )
    released_from_lost: list[Released]
    landed: list[FinishedRoute]
    lost: list[FinishedRoute]
    new_routes: list[int]
    idle_routes: list[int] = Field(
        description="routes of the previous plan that no longer "
        "fly: what they had went to others or was dropped"
    )
    change_count: int = Field(description="moves plus reordered started routes")
    energy_j: float = Field(description="the re-plan's energy from now on")
    repaired_energy_j: float = Field(
        description="the repaired previous plan's (previous "
        "routes less what is gone, plus the cheapest insertion "
        "of what is new): the re-plan is never worse by energy "
        "plus disruption_j per change"
    )
    repaired_change_count: int = Field(
        description="the repaired plan's changes (a new "
        "hover point before a started route's next stop is "
        "one)"
    )


class SortieOut(BaseModel):
    """One sortie of an airframe: a route, flown from start_s to end_s on one pack."""

    sortie: int = Field(description="1, 2, ... on this airframe")
    uav: int = Field(description="the route's `uav`")
    pack: int = Field(description="the pack it flies on, 1, 2, ... of its type")
    start_s: float = Field(description="take-off, s from the mission's start")
    end_s: float = Field(description="landing")
    start_time: AwareDatetime | None = Field(None, description="RFC 3339, with start_time")
    end_time: AwareDatetime | None = None


class AirframeOut(BaseModel):
    """One drone's day: its sorties in order."""

    airframe: str
    uav_type: str
    depot: Id
    sorties: list[SortieOut]
    end_s: float = Field(description="its last landing")


SCHEMA_VERSION = "1.5"  # of the plan and job JSON; CHANGELOG.md says what each changed


class Plan(BaseModel):
    schema_version: str = Field(
        SCHEMA_VERSION,
        description="the plan JSON's version: a "
        "minor step adds fields, a major one changes or removes",
    )
    depots: list[DepotOut] = Field(
        default_factory=list,
        description="every depot of the request (one, 'depot', without `depots`)",
    )
    hover_points: list[HoverPointOut]
    routes: list[RouteOut]
    allocations: list[AllocationOut]
    unassigned: list[Unassigned]
    summary: Summary
    airspace: AirspaceOut | None = Field(
        None, description="the no-fly zones and margin the plan keeps clear of; null without zones"
    )
    changes: Changes | None = Field(
        None, description="a re-plan: what changed from previous_plan; null for a plan from scratch"
    )
    schedule: list[AirframeOut] | None = Field(
        None, description="per airframe its sorties in order (one each without uav.airframes)"
    )
