"""The plan being flown, read against the request of a re-plan: its routes by `uav`, their
fleet types and depots, its hover points, and each started route's state, checked (a
mismatch is an InvalidInput with code invalid_previous_plan naming the field)."""

from __future__ import annotations

from dataclasses import dataclass

from ...schema.errors import FieldError, InvalidInput
from ...schema.ids import Id
from ...schema.plan import AllocationOut, HoverPointOut, Plan, RouteOut
from ...schema.replan import INVALID_PREVIOUS_PLAN, RouteState
from ..layout import Layout

DEFAULT_DISRUPTION_SHARE = 0.01  # of the previous plan's mean route energy


@dataclass
class PreviousPlan:
    plan: Plan
    hover: dict[Id, HoverPointOut]
    routes: dict[int, RouteOut]  # by uav
    route_type: dict[int, int]  # uav -> index into layout.fleet
    allocation: dict[Id, AllocationOut]  # by IoTD
    state: dict[int, RouteState]  # uav -> its state (started routes)
    disruption_j: float
    disruption_default: bool


def read_previous(layout: Layout) -> PreviousPlan:
    """The layout's previous plan and fleet state, checked against the request."""
    plan = layout.previous
    assert plan is not None
    errors: list[FieldError] = []
    types = {m.name: t for t, m in enumerate(layout.fleet)}
    hover = {h.id: h for h in plan.hover_points}
    route_type: dict[int, int] = {}
    for i, r in enumerate(plan.routes):
        errors += _route_errors(layout, f"previous_plan.routes.{i}", r, types, hover)
        if r.uav_type in types:
            route_type[r.uav] = types[r.uav_type]
    routes = {r.uav: r for r in plan.routes}
    if len(routes) != len(plan.routes):
        errors.append(FieldError(loc="previous_plan.routes", msg="two routes with one uav"))
    state = {s.route: s for s in layout.fleet_state}
    for i, s in enumerate(layout.fleet_state):
        errors += _state_errors(f"fleet_state.{i}", s, routes)
    for t, member in enumerate(layout.fleet):
        frames = member.params.uav.airframes
        aloft = sum(
            1 for s in layout.fleet_state if s.status == "flying" and route_type.get(s.route) == t
        )
        if frames is not None and aloft > frames:
            errors.append(
                FieldError(
                    loc="fleet_state",
                    msg=f"{aloft} routes of "
                    f"{member.name!r} in flight, more than its {frames} "
                    "airframes",
                )
            )
    if errors:
        raise InvalidInput(errors, INVALID_PREVIOUS_PLAN)
    energies = [r.energy_j.total for r in plan.routes if r.hover_point_ids]
    default = layout.disruption_j is None
    dj = (
        (DEFAULT_DISRUPTION_SHARE * sum(energies) / len(energies) if energies else 0.0)
        if default
        else float(layout.disruption_j or 0.0)
    )
    return PreviousPlan(
        plan,
        hover,
        routes,
        route_type,
        {a.iotd_id: a for a in plan.allocations},
        state,
        dj,
        default,
    )


def _route_errors(
    layout: Layout, loc: str, route: RouteOut, types: dict[str, int], hover: dict[Id, HoverPointOut]
) -> list[FieldError]:
    """A previous route of a type the fleet has, based where the type is, over known
    hover points."""
    if route.uav_type not in types:
        return [
            FieldError(
                loc=f"{loc}.uav_type",
                msg=f"UAV type {route.uav_type!r} is not in the request's fleet {list(types)[:10]}",
            )
        ]
    member = layout.fleet[types[route.uav_type]]
    out = []
    if route.depot != layout.depot_ids[member.depot]:
        out.append(
            FieldError(
                loc=f"{loc}.depot",
                msg=f"depot {route.depot!r}, the request "
                f"bases {route.uav_type!r} at "
                f"{layout.depot_ids[member.depot]!r}",
            )
        )
    unknown = [h for h in [*route.hover_point_ids, *route.served_hover_point_ids] if h not in hover]
    if unknown:
        out.append(
            FieldError(loc=f"{loc}.hover_point_ids", msg=f"unknown hover points {unknown[:5]}")
        )
    return out


def _state_errors(loc: str, state: RouteState, routes: dict[int, RouteOut]) -> list[FieldError]:
    """A state of a route the previous plan has, done on that route."""
    route = routes.get(state.route)
    if route is None:
        return [
            FieldError(
                loc=f"{loc}.route",
                msg=f"unknown route {state.route} (the "
                f"previous plan's routes[].uav: {sorted(routes)[:10]})",
            )
        ]
    own = set(route.hover_point_ids) | set(route.served_hover_point_ids)
    other = [h for h in state.done if h not in own]
    if other:
        return [
            FieldError(
                loc=f"{loc}.done", msg=f"hover points {other[:5]} are not on route {state.route}"
            )
        ]
    return []
