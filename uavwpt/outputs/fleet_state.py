"""A plan flown to a moment by its own timeline: each route's state as a re-plan's
`fleet_state` takes it (`uavwpt fly`, the replan bench and its tests)."""

from __future__ import annotations

from typing import Any

from ..schema.plan import Plan, RouteOut, Step
from ..units import j_to_wh


def fleet_state_at(plan: Plan, t_s: float) -> list[dict[str, Any]]:
    """The state of every route started by t_s seconds into the plan: landed once its last
    step is reached, else flying, where its timeline has it (a UAV hovering counts the
    hover point as served once it leaves it). Routes not started by t_s (a sortie whose
    airframe takes off later; at 0, any route not already flying) have no entry."""
    out = []
    geographic = (
        plan.summary.frame.kind == "aeqd" and plan.depots and plan.depots[0].lat is not None
    )
    for route in plan.routes:
        steps = route.steps
        if len(steps) < 2:
            continue
        begins = steps[0].arrival_s
        if t_s < begins or (t_s <= begins and route.status != "flying"):
            continue
        if t_s >= steps[-1].arrival_s:
            out.append(
                {"route": route.uav, "status": "landed", "done": list(route.hover_point_ids)}
            )
            continue
        out.append(_flying(route, steps, t_s, bool(geographic)))
    return out


def _flying(route: RouteOut, steps: list[Step], t_s: float, geographic: bool) -> dict[str, Any]:
    """Where the route's timeline has the UAV at t_s: between two steps (flying the leg at
    its speed), or at a hover point (from its arrival until it leaves)."""
    done = [s.hover_point_id for s in steps if s.type == "hover" and s.departure_s <= t_s]
    j = max(i for i, s in enumerate(steps) if s.arrival_s <= t_s)
    here, nxt = steps[j], steps[j + 1]
    j_per_m = route.energy_j.flight / route.length_m if route.length_m > 0 else 0.0
    if t_s < here.departure_s:  # holding at a hover point: as it arrived there
        x, y, lat, lon = here.x, here.y, here.lat, here.lon
        before = steps[j - 1]
        energy = before.energy_used_j + (here.distance_m - before.distance_m) * j_per_m
        data = before.data_mb
    else:
        span = nxt.arrival_s - here.departure_s
        f = 0.0 if span <= 0 else (t_s - here.departure_s) / span
        x, y = here.x + f * (nxt.x - here.x), here.y + f * (nxt.y - here.y)
        energy = here.energy_used_j + f * (nxt.distance_m - here.distance_m) * j_per_m
        data = here.data_mb
        lat = None if here.lat is None or nxt.lat is None else here.lat + f * (nxt.lat - here.lat)
        lon = None if here.lon is None or nxt.lon is None else _lon_between(here.lon, nxt.lon, f)
    battery = steps[0].battery_left_j - energy
    position = {"lat": lat, "lon": lon} if geographic else {"x": x, "y": y}
    return {
        "route": route.uav,
        "status": "flying",
        "position": position,
        "battery_left_wh": j_to_wh(battery),
        "data_mb": data,
        "done": done,
    }


def _lon_between(a: float, b: float, f: float) -> float:
    """The longitude a share f of the way from a to b, the short way round."""
    d = (b - a + 180.0) % 360.0 - 180.0
    return (a + f * d + 180.0) % 360.0 - 180.0
