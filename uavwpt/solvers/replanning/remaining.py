"""What is left to fly in a re-plan: the previous plan with each started route's state
applied (what is served stays served; a lost UAV's hover points are released; a landed
UAV is done) and the layout's changes (gone IoTDs leave their hover points, new ones join
a kept hover point when that costs less hover energy than serving them alone, else LS-FCM
gives them hover points of their own), or the request's own hover points in their place."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...schema.ids import Id
from ...schema.plan import Dropped, FinishedRoute, Joined
from ...schema.reasons import Reason
from ...units import wh_to_j
from ..airspace.hover import keep_clear
from ..allocation import allocate
from ..channel import expected_gain, mb_to_bits
from ..clustering import lowest_loss_labels
from ..evaluate import RouteStart
from ..hover_points import HoverPoints, choose_hover_points
from ..layout import Layout
from .previous import PreviousPlan, PreviousRoute

JOIN_CANDIDATES = 3  # the nearest kept hover points a new IoTD may join
REACH = 2.0  # x the plan's cluster radius: how far from a kept hover point a new IoTD joins


@dataclass
class Vehicle:
    """A route of the re-plan: a previous one going on (flying or not started yet) or a
    new one."""

    uav: int
    type: int  # index into layout.fleet
    status: str  # flying | planned | new
    seq: list[int]  # pending hover points (indices into Remaining.hp), in flying order
    start: RouteStart | None = None  # flying: where it is, its pack and data on board
    served: list[Id] = field(default_factory=list)  # served before the re-plan
    was_at_s: float = 0.0  # flying: the previous timeline's time where it is now
    previous_end_s: float | None = None  # the previous plan's landing time


@dataclass
class Pending:
    """A hover point still to serve: its previous route (-1: none) and where it came from."""

    id: Id
    xy: np.ndarray
    iotds: list[int]  # indices into layout
    from_uav: int = -1
    released_from: int | None = None  # a lost UAV's route
    data_lost: bool = False
    new: bool = False


@dataclass
class Remaining:
    layout: Layout  # the IoTDs not served before (what the re-plan plans)
    hp: HoverPoints  # the pending hover points over `layout`
    pending: list[Pending]
    vehicles: list[Vehicle]
    served_hover: list[Id]  # served before the re-plan (their figures are the previous plan's)
    served_iotds: list[int]  # indices into the full layout
    unassigned: dict[int, Reason]  # indices into `layout`: LS-FCM's for new IoTDs
    dropped: list[Dropped] = field(default_factory=list)
    joined: list[Joined] = field(default_factory=list)
    gone: list[Id] = field(default_factory=list)
    landed: list[FinishedRoute] = field(default_factory=list)
    lost: list[FinishedRoute] = field(default_factory=list)


def remaining_work(layout: Layout, prev: PreviousPlan) -> Remaining:
    """The re-plan's hover points, routes and IoTDs from the previous plan and the state."""
    index = {iid: i for i, iid in enumerate(layout.ids)}
    now = _routes_now(layout, prev)
    served_iotds = [index[i] for h in now.served for i in prev.hover[h].iotd_ids if i in index]
    if layout.explicit_ids:  # the request's hover points
        pending, dropped, joined = _explicit_pending(layout, prev, now, set(served_iotds))
        unassigned_full: dict[int, Reason] = {}
    else:
        pending, dropped, joined, unassigned_full = _from_previous(
            layout, prev, now, index, served_iotds
        )
    gone = sorted({i for h in prev.hover.values() for i in h.iotd_ids if i not in index}, key=str)
    keep = np.array(sorted(set(range(layout.n)) - set(served_iotds)), dtype=np.int64)
    sub = layout.only(keep)
    position = {int(i): j for j, i in enumerate(keep.tolist())}
    labels = np.full(sub.n, -1, dtype=np.int64)
    for k, p in enumerate(pending):
        labels[[position[i] for i in p.iotds]] = k
    hp = HoverPoints(
        [p.id for p in pending],
        np.array([p.xy for p in pending]).reshape(-1, 2),
        labels,
        source="re-plan",
    )
    unassigned = {position[i]: r for i, r in unassigned_full.items()}
    for v in now.vehicles:  # in the previous order (pending is built route by route)
        v.seq = [k for k, p in enumerate(pending) if p.from_uav == v.uav]
    return Remaining(
        sub,
        hp,
        pending,
        now.vehicles,
        now.served,
        served_iotds,
        unassigned,
        dropped,
        joined,
        gone,
        now.landed,
        now.lost,
    )


def _from_previous(
    layout: Layout, prev: PreviousPlan, now: _RoutesNow, index: dict[Id, int], served: list[int]
) -> tuple[list[Pending], list[Dropped], list[Joined], dict[int, Reason]]:
    """The previous plan's hover points left to fly, new IoTDs joined to them or given
    their own by LS-FCM, and what LS-FCM left out (indices into layout)."""
    pending, dropped = _pending(prev, now, index)
    known = set(served) | {i for p in pending for i in p.iotds}
    new = [i for i in range(layout.n) if i not in known]
    joined = _join(layout, pending, new)
    joined_set = {index[j.iotd_id] for j in joined}
    fresh = [i for i in new if i not in joined_set]
    return pending, dropped, joined, _new_hover_points(layout, pending, fresh, prev)


def _explicit_pending(
    layout: Layout, prev: PreviousPlan, now: _RoutesNow, served: set[int]
) -> tuple[list[Pending], list[Dropped], list[Joined]]:
    """A re-plan's explicit hover points (checked: `checks.replan_points`): a previous
    plan's id is that hover point, at the position given, on its route; a new id is a new
    hover point; a pending one left out is gone (dropped), its IoTDs served from the
    points given. Those served before stay served, given or not."""
    ids = layout.explicit_ids
    given = {h: k for k, h in enumerate(ids)}
    done = set(now.served)
    todo = [k for k, h in enumerate(ids) if h not in done]
    members = _explicit_members(layout, prev, todo, served)
    out: list[Pending] = []
    dropped: list[Dropped] = []
    items = _previous_items(now)
    for h, uav, released_from, data_lost in items:
        from_route = uav if uav >= 0 else released_from
        k = given.get(h)
        if k is None or not members.get(k):
            why = "left out of hover_points.points" if k is None else "no IoTD assigned to it"
            dropped.append(Dropped(hover_point_id=h, from_route=from_route, reason=why))
            continue
        xy = layout.explicit_xy[k].copy()
        out.append(Pending(h, xy, members[k], uav, released_from, data_lost))
    kept = {h for h, *_ in items}
    for k in todo:
        if ids[k] not in kept and members.get(k):
            out.append(Pending(ids[k], layout.explicit_xy[k].copy(), members[k], new=True))
    before = {i for h in prev.hover.values() for i in h.iotd_ids}
    joined = [
        Joined(iotd_id=layout.ids[i], hover_point_id=p.id)
        for p in out
        if not p.new
        for i in p.iotds
        if layout.ids[i] not in before
    ]
    return out, dropped, joined


def _explicit_members(
    layout: Layout, prev: PreviousPlan, todo: list[int], served: set[int]
) -> dict[int, list[int]]:
    """The IoTDs not served yet of each explicit point left to fly (indices into
    layout): as iotd_ids gives them; without, each keeps its previous hover point where
    that is given, the others (new, or a left-out point's) go to the best channel's."""
    labels = layout.explicit_labels
    if labels is not None:
        return {
            k: [i for i in np.flatnonzero(labels == k).tolist() if i not in served] for k in todo
        }
    out: dict[int, list[int]] = {k: [] for k in todo}
    point = {layout.explicit_ids[k]: k for k in todo}
    was = {i: point[h.id] for h in prev.hover_points if h.id in point for i in h.iotd_ids}
    left = []
    for i in range(layout.n):
        if i in served:
            continue
        k = was.get(layout.ids[i])
        if k is None:
            left.append(i)
        else:
            out[k].append(i)
    if todo and left:
        best = lowest_loss_labels(layout.xy[left], layout.explicit_xy[todo], layout.params)
        for i, b in zip(left, best.tolist(), strict=True):
            out[todo[b]].append(i)
    return out


@dataclass
class _RoutesNow:
    served: list[Id] = field(default_factory=list)  # hover points served before
    vehicles: list[Vehicle] = field(default_factory=list)
    todo: dict[int, list[Id]] = field(default_factory=dict)  # uav -> pending, in order
    # uav -> (served, not served, lost): the hover points of routes that ended
    released: dict[int, tuple[list[Id], list[Id], bool]] = field(default_factory=dict)
    landed: list[FinishedRoute] = field(default_factory=list)
    lost: list[FinishedRoute] = field(default_factory=list)


def _routes_now(layout: Layout, prev: PreviousPlan) -> _RoutesNow:
    """Per previous route, by its state: the hover points served before (kept), the routes
    going on and what each still has to serve, and the hover points of the routes that
    ended (landed: not served yet; lost: all, with what it had collected)."""
    now = _RoutesNow(served=[h.id for h in prev.hover_points if h.served_before])
    for r in prev.routes.values():
        st = prev.state.get(r.uav)
        status = st.status if st else "planned"
        done_set = set(st.done) if st else set()
        done = [h for h in r.hover_point_ids if h in done_set]
        rest = [h for h in r.hover_point_ids if h not in done_set]
        earlier = list(r.served_hover_point_ids)
        if status == "lost":
            now.served = [h for h in now.served if h not in set(earlier)]
            now.released[r.uav] = (earlier + done, rest, True)
            now.lost.append(FinishedRoute(route=r.uav, served_hover_point_ids=earlier + done))
            continue
        now.served += [h for h in done if h not in now.served]
        if status == "landed":
            now.released[r.uav] = ([], rest, False)
            now.landed.append(FinishedRoute(route=r.uav, served_hover_point_ids=earlier + done))
            continue
        now.todo[r.uav] = rest
        now.vehicles.append(_vehicle(layout, prev, r.uav, status, rest, earlier + done))
    return now


def _vehicle(
    layout: Layout, prev: PreviousPlan, uav: int, status: str, rest: list[Id], served: list[Id]
) -> Vehicle:
    route = prev.routes[uav]
    t = prev.route_type[uav]
    # a later sortie not yet flown: its landing is on the mission's clock, not from now
    later = status != "flying" and bool(route.steps) and route.steps[0].arrival_s > 0
    v = Vehicle(
        uav,
        t,
        status,
        [],
        served=served,
        previous_end_s=route.steps[-1].arrival_s if route.steps and not later else None,
    )
    st = prev.state.get(uav)
    if status == "flying" and st is not None and st.xy is not None:
        xy = st.xy
        assert st.battery_left_wh is not None
        v.start = RouteStart(xy, wh_to_j(st.battery_left_wh), st.data_mb)
        v.was_at_s = _time_at(route, set(st.done), xy, layout.fleet[t].params.uav.speed_mps)
    return v


def _time_at(route: PreviousRoute, done: set[Id], xy: np.ndarray, speed_mps: float) -> float:
    """When the previous timeline had the UAV where it is now: leaving the last hover
    point it served (or the depot), then flying straight there."""
    last = route.steps[0] if route.steps else None
    for s in route.steps:
        if s.type == "hover" and s.hover_point_id in done:
            last = s
    if last is None:
        return 0.0
    return last.departure_s + float(np.hypot(xy[0] - last.x, xy[1] - last.y)) / speed_mps


def _pending(
    prev: PreviousPlan, now: _RoutesNow, index: dict[Id, int]
) -> tuple[list[Pending], list[Dropped]]:
    """The hover points to serve, route by route in their order, then the released ones,
    with the IoTDs of each that still exist (a hover point left with none is dropped)."""
    out: list[Pending] = []
    dropped: list[Dropped] = []
    for h, uav, released_from, data_lost in _previous_items(now):
        hover = prev.hover[h]
        iotds = [index[i] for i in hover.iotd_ids if i in index]
        if not iotds:
            from_route = uav if uav >= 0 else released_from
            dropped.append(
                Dropped(
                    hover_point_id=h,
                    from_route=from_route,
                    reason="none of its IoTDs is in the request",
                )
            )
            continue
        out.append(
            Pending(h, np.array([hover.x, hover.y], float), iotds, uav, released_from, data_lost)
        )
    return out, dropped


def _previous_items(now: _RoutesNow) -> list[tuple[Id, int, int | None, bool]]:
    """The previous hover points not served: (id, its route going on or -1, the lost
    route it was released from, whether its data went with it), route by route in their
    order, then the released ones."""
    items: list[tuple[Id, int, int | None, bool]] = [
        (h, uav, None, False) for uav, hs in now.todo.items() for h in hs
    ]
    for uav, (was, rest, lost) in now.released.items():
        items += [(h, -1, uav if lost else None, h in set(was)) for h in [*was, *rest]]
    return items


def _hover_energy(layout: Layout, xy: np.ndarray, iotds: list[int], params) -> float:
    """P1's hover energy of one hover point at xy serving these IoTDs."""
    horizontal = np.hypot(*(layout.xy[iotds] - xy).T)
    alloc = allocate(
        expected_gain(horizontal, params),
        mb_to_bits(layout.data_mb[iotds]),
        np.zeros(len(iotds), dtype=np.int64),
        1,
        params,
    )
    return float(alloc.hover_energy_j[0])


def cluster_radius_m(layout: Layout, pending: list[Pending]) -> float:
    """The median over kept hover points of their farthest IoTD's horizontal distance: how
    far the plan's hover points reach (the design altitude when there are none)."""
    owner = np.concatenate(
        [np.full(len(p.iotds), k) for k, p in enumerate(pending)] or [np.zeros(0)]
    )
    if not owner.size:
        return layout.params.uav.altitude_m
    owner = owner.astype(np.int64)
    iotds = np.concatenate([p.iotds for p in pending]).astype(np.int64)
    centres = np.array([p.xy for p in pending])
    far = np.zeros(len(pending))
    np.maximum.at(far, owner, np.hypot(*(layout.xy[iotds] - centres[owner]).T))
    return float(np.median(far[[bool(p.iotds) for p in pending]]))


def _join(layout: Layout, pending: list[Pending], new: list[int]) -> list[Joined]:
    """New IoTDs joined to a kept hover point within reach (REACH x the plan's cluster
    radius) when that adds less hover energy than a hover point of their own would spend,
    within the design type's storage."""
    if not pending or not new:
        return []
    params = layout.params
    storage = params.uav.storage_mb
    xy = np.array([p.xy for p in pending])
    reach = REACH * cluster_radius_m(layout, pending)
    out = []
    for i in new:
        dist = np.hypot(*(xy - layout.xy[i]).T)
        near = np.argsort(dist, kind="stable")[:JOIN_CANDIDATES]
        near = near[dist[near] <= reach]
        if not near.size:
            continue
        best, pick = _hover_energy(layout, layout.xy[i], [i], params), -1
        for k in near.tolist():
            p = pending[k]
            if layout.data_mb[[*p.iotds, i]].sum() > storage:
                continue
            extra = _hover_energy(layout, p.xy, [*p.iotds, i], params) - _hover_energy(
                layout, p.xy, p.iotds, params
            )
            if extra < best:
                best, pick = extra, k
        if pick >= 0:
            pending[pick].iotds.append(i)
            out.append(Joined(iotd_id=layout.ids[i], hover_point_id=pending[pick].id))
    return out


def _groups(xy: np.ndarray, radius_m: float) -> int:
    """How many hover points the new IoTDs need: greedy groups of IoTDs within twice the
    radius of a group's first one (the K their LS-FCM runs with)."""
    left = list(range(xy.shape[0]))
    n = 0
    while left:
        first = xy[left[0]]
        left = [i for i in left if np.hypot(*(xy[i] - first)) > 2 * radius_m]
        n += 1
    return n


def _new_hover_points(
    layout: Layout, pending: list[Pending], fresh: list[int], prev: PreviousPlan
) -> dict[int, Reason]:
    """LS-FCM over the new IoTDs that joined no kept hover point; new ids after the
    previous plan's. Returns what it left out (indices into layout)."""
    if not fresh:
        return {}
    idx = np.array(fresh, dtype=np.int64)
    sub = layout.only(idx, hover_count=_groups(layout.xy[idx], cluster_radius_m(layout, pending)))
    hp = keep_clear(choose_hover_points(sub), sub, sub.params)  # out of the zones
    ids = _fresh_ids(prev, hp.xy.shape[0])
    for k in range(hp.xy.shape[0]):
        members = [fresh[i] for i in np.flatnonzero(hp.labels == k).tolist()]
        if members:
            pending.append(Pending(ids[k], hp.xy[k].copy(), members, new=True))
    return {fresh[i]: r for i, r in hp.unassigned.items()}


def _fresh_ids(prev: PreviousPlan, n: int) -> list[Id]:
    """Hover point ids no previous hover point has: the next integers."""
    taken = [h for h in prev.hover if isinstance(h, int)]
    start = max(taken, default=-1) + 1
    names = set(map(str, prev.hover))
    out: list[Id] = []
    k = start
    while len(out) < n:
        if str(k) not in names:
            out.append(k)
        k += 1
    return out
