"""`uavwpt bench replan`: re-planning in flight on the paper's K=100 layouts.

Each layout is planned, flown to mid-mission by its own timeline (half the longest route's
duration, `outputs.fleet_state`), then one event: (a) the UAV with the most left to fly is
lost; (b) 10 IoTDs are added (uniform over the square); (c) 10 IoTDs not served yet are
removed; (d) the UAV with the most left to fly has 30% less battery than planned. For each:
the re-plan's energy from now on and its changes (hover points moved to another route plus
started routes reordered), its latency (median of --repeats, in one warm process), and
two plans from scratch of the same remaining work with the UAVs where they are: the
re-planner's own search with no previous routes and no disruption cost, and PyVRP
(start and end depots per UAV, battery as shift duration, storage left as capacity) at
--reference-time. Moves of a plan from scratch: hover points on another route than before
(its routes matched to the previous ones by most hover points shared). Every re-plan is
checked by the independent recount.
"""

from __future__ import annotations

import argparse
import copy
import itertools
import json
import math
import os
import statistics
import time
from typing import Any

import numpy as np

from ..flight_events import EVENTS, event_body, new_iotds
from ..outputs.fleet_state import fleet_state_at
from ..recount import recount
from ..schema.plan import Plan, RouteOut
from ..schema.request import parse_layout
from ..solvers.geo.frame import LocalFrame, placed
from ..solvers.pipeline import allocate_by_type, plan_layout
from ..solvers.prepare import prepare
from ..solvers.replanning.remaining import remaining_work
from ..solvers.replanning.replanner import (
    RouteSearch,
    insert_pool,
    off_routes,
    route_search,
    scratch_search,
)
from ..units import j_to_wh
from .airspace import disc, paper_body
from .machine import machine


def _scratch_search(body: dict) -> tuple[RouteSearch, Any]:
    """The re-plan's remaining work with every hover point off its route, the UAVs where
    they are: (the search, its remaining work)."""
    layout = prepare(parse_layout(body))
    prev = layout.previous
    assert prev is not None  # a re-plan
    rem = remaining_work(layout, prev)
    s = route_search(layout, rem, allocate_by_type(rem.layout, rem.hp), 0.0)
    s.size[:] = 0
    for r, v in enumerate(rem.vehicles):
        s.R[r, 1] = rem.hp.xy.shape[0] + layout.fleet[v.type].depot
    s.prev[:] = -1
    s.started[:] = False
    return s, (layout, rem, prev)


def scratch_plan(body: dict, before: dict[Any, int]) -> dict[str, float]:
    """The re-planner's search from no routes (`scratch_search`): energy and moves against
    `before`."""
    layout = prepare(parse_layout(body))
    prev = layout.previous
    assert prev is not None  # a re-plan
    rem = remaining_work(layout, prev)
    s = scratch_search(layout, rem, allocate_by_type(rem.layout, rem.hp), prev)
    routes = [s.R[r, 1 : s.size[r] + 1].tolist() for r in range(len(s.vehicles))]
    fixed = [v.uav if v.start is not None else None for v in s.vehicles]
    going_on = {v.uav for v in rem.vehicles}
    return {
        "energy_j": s.energy_j(),
        "moves": _moves(rem, before, routes, fixed),
        "kept_moves": _moves(rem, before, routes, fixed, going_on),
    }


def _moves(
    rem,
    before: dict[Any, int],
    routes: list[list[int]],
    fixed: list[int | None],
    only: set[int] | None = None,
) -> int:
    """Hover points on another route than before (only those whose previous route is in
    `only`, when given): a flying route is its UAV's (fixed), the others are matched to
    the previous routes not flying, most hover points shared first."""
    ids = [[rem.pending[p].id for p in r] for r in routes]
    uav = {r: u for r, u in enumerate(fixed) if u is not None}
    free = {v.uav for v in rem.vehicles if v.start is None}
    for r in sorted((r for r in range(len(ids)) if fixed[r] is None), key=lambda r: -len(ids[r])):
        shared = {u: sum(1 for h in ids[r] if before.get(h) == u) for u in free}
        if shared:
            u = max(sorted(shared), key=lambda u: shared[u])
            uav[r] = u
            free.discard(u)
    return sum(
        1
        for r, hs in enumerate(ids)
        for h in hs
        if h in before and before[h] != uav.get(r, -1) and (only is None or before[h] in only)
    )


def _repaired(body: dict) -> list[tuple[int | None, list[int]]]:
    """The repaired previous plan's routes (the re-plan's start): (flying row or None,
    hover points)."""
    layout = prepare(parse_layout(body))
    prev = layout.previous
    assert prev is not None  # a re-plan
    rem = remaining_work(layout, prev)
    s = route_search(layout, rem, allocate_by_type(rem.layout, rem.hp), prev.disruption_j)
    insert_pool(s, layout, rem, prev, off_routes(s))
    return [
        (r if s.vehicles[r].start is not None else None, s.R[r, 1 : s.size[r] + 1].tolist())
        for r in range(len(s.vehicles))
        if s.size[r] or s.vehicles[r].start is not None
    ]


def pyvrp_plan(
    body: dict, before: dict[Any, int], seconds: float, warm: bool = False
) -> dict[str, float]:
    """PyVRP on the same remaining work (one UAV type: the hover energy in metres), from
    scratch or (warm) from the repaired previous plan as its initial solution."""
    from pyvrp import Model, Route, Solution
    from pyvrp.stop import MaxRuntime

    s, (layout, rem, _) = _scratch_search(body)
    P, scale = rem.hp.xy.shape[0], 1000
    fj = float(s.fj[0])
    m = Model()
    n_nodes = s.D.shape[0]
    locs = [m.add_location(x=0.0, y=0.0) for _ in range(n_nodes)]
    depots = {int(n): m.add_depot(locs[n]) for n in range(P, n_nodes)}
    fly_rows = [r for r, v in enumerate(rem.vehicles) if v.start is not None]
    for r in fly_rows:
        m.add_vehicle_type(
            1,
            capacity=[int(s.sto[r] * 1e6)],
            start_depot=depots[int(s.R[r, 0])],
            end_depot=depots[int(s.R[r, s.size[r] + 1])],
            shift_duration=int(s.bat[r] / fj * scale),
        )
    h = P + layout.fleet[0].depot
    m.add_vehicle_type(
        P,
        capacity=[int(layout.fleet[0].params.uav.storage_mb * 1e6)],
        start_depot=depots[h],
        end_depot=depots[h],
        shift_duration=int(layout.fleet[0].params.uav.usable_j / fj * scale),
    )
    for p in range(P):
        m.add_client(
            locs[p],
            delivery=[int(np.ceil(s.dmb[p] * 1e6))],
            service_duration=int(np.ceil(s.E[0, p] / fj * scale)),
        )
    d = np.ceil(s.D * scale).astype(np.int64)
    for i in range(n_nodes):
        for j in range(n_nodes):
            if i != j:
                m.add_edge(locs[i], locs[j], distance=int(d[i, j]), duration=int(d[i, j]))
    initial = None
    if warm:
        data = m.data()
        initial = Solution(
            data,
            [
                Route(data, seq, fly_rows.index(r) if r is not None else len(fly_rows))
                for r, seq in _repaired(body)
            ],
        )
    res = m.solve(stop=MaxRuntime(seconds), display=False, seed=0, initial_solution=initial)
    routes: list[list[int]] = [[] for _ in fly_rows]
    extra = []
    for route in res.best.routes():
        seq = [int(a.idx) for a in route if a.is_client()]
        if route.vehicle_type() < len(fly_rows):
            routes[route.vehicle_type()] = seq
        else:
            extra.append(seq)
    energy = sum(
        fj * (s.D[s.R[r, 0], q[0]] if q else s.D[s.R[r, 0], h])
        for r, q in zip(fly_rows, routes, strict=True)
    )
    energy += sum(
        fj * (s.D[q[-1], h] + sum(s.D[a, b] for a, b in itertools.pairwise(q)))
        + float(s.E[0, q].sum())
        for q in routes
        if q
    )
    energy += sum(fj * s.D[h, q[0]] for q in extra if q)
    energy += sum(
        fj * (s.D[q[-1], h] + sum(s.D[a, b] for a, b in itertools.pairwise(q)))
        + float(s.E[0, q].sum())
        for q in extra
        if q
    )
    fixed = [rem.vehicles[r].uav for r in fly_rows] + [None] * len(extra)
    going_on = {v.uav for v in rem.vehicles}
    return {
        "energy_j": energy,
        "moves": _moves(rem, before, routes + extra, fixed),
        "kept_moves": _moves(rem, before, routes + extra, fixed, going_on),
        "feasible": bool(res.is_feasible()),
    }


def _before(plan: Plan) -> dict[Any, int]:
    return {h: r.uav for r in plan.routes for h in r.hover_point_ids}


def _service_ms(url: str | None, req: dict, repeats: int) -> float | None:
    """The median time of POST /v1/plan for the re-plan on a warm service (loopback)."""
    if url is None:
        return None
    import httpx

    body = json.dumps(req).encode()
    headers = {"Content-Type": "application/json"}
    times = []
    with httpx.Client(timeout=60) as client:
        client.post(f"{url}/v1/plan", content=body, headers=headers)
        for _ in range(repeats):
            t = time.perf_counter()
            r = client.post(f"{url}/v1/plan", content=body, headers=headers)
            times.append((time.perf_counter() - t) * 1e3)
            r.raise_for_status()
    return statistics.median(times)


def event_row(
    seed: int,
    event: str,
    plan: Plan,
    body: dict,
    repeats: int,
    reference_s: float,
    url: str | None = None,
) -> dict[str, Any]:
    req = event_body(body, plan, event, seed)
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        out = plan_layout(parse_layout(req))
        times.append((time.perf_counter() - t) * 1e3)
    assert out.changes is not None
    check = recount(req, json.loads(out.model_dump_json()))
    row: dict[str, Any] = {
        "seed": seed,
        "event": event,
        "energy_j": out.changes.energy_j,
        "repaired_j": out.changes.repaired_energy_j,
        "changes": out.changes.change_count,
        "moved": len(out.changes.moved),
        "p50_ms": statistics.median(times),
        "service_p50_ms": _service_ms(url, req, repeats),
        "feasible": check.feasible and not out.summary.violations,
        "unassigned": len(out.unassigned),
        "problems": check.problems[:3],
    }
    row["scratch"] = scratch_plan(req, _before(plan))
    if reference_s > 0:
        try:
            row["pyvrp"] = pyvrp_plan(req, _before(plan), reference_s)
            row["pyvrp_warm"] = pyvrp_plan(req, _before(plan), reference_s, warm=True)
        except ImportError:
            row["pyvrp"] = row["pyvrp_warm"] = None
    return row


def _gap(row: dict, key: str) -> str:
    ref = row.get(key)
    if not ref:
        return "-"
    return f"{100 * (row['energy_j'] / ref['energy_j'] - 1):+.2f}% / {ref['moves']}"


def _ms(value: float | None) -> str:
    return "-" if value is None else f"{value:.1f}"


def table(rows: list[dict[str, Any]]) -> str:
    out = [
        "| seed | event | re-plan Wh | changes (moved) | p50 ms (in process / service) | "
        "feasible | vs own "
        "scratch: gap / its moves | vs PyVRP: gap / its moves | vs PyVRP from the "
        "repaired plan: gap / its moves |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(
            f"| {r['seed']} | {r['event']} | {j_to_wh(r['energy_j']):.3f} | "
            f"{r['changes']} ({r['moved']}) | {r['p50_ms']:.1f} / "
            f"{_ms(r['service_p50_ms'])} | {r['feasible']} | "
            f"{_gap(r, 'scratch')} | {_gap(r, 'pyvrp')} | {_gap(r, 'pyvrp_warm')} |"
        )
    return "\n".join(out) + "\n"


def _load_note(start: float) -> str:
    """The 1-minute load average at the start and now: other work on the cores shows."""
    return (
        f"1-minute load average {start:.1f} at the start, {os.getloadavg()[0]:.1f} at the end "
        "(above 1: other work shared the cores, and the times are slower for it)"
    )


def main(args: argparse.Namespace) -> int:
    if getattr(args, "events", False):
        return events_main(args)
    from .harness import api

    load = os.getloadavg()[0]
    rows = []
    with api() as url:
        for seed in range(1, args.instances + 1):
            body = paper_body(seed)
            plan = plan_layout(parse_layout(copy.deepcopy(body)), time_limit_s=5.0)
            for event in EVENTS:
                rows.append(
                    event_row(seed, event, plan, body, args.repeats, args.reference_time, url)
                )
    text = (
        f"# Re-planning in flight\n\n{machine()}; {_load_note(load)}\n\n"
        f"`uavwpt bench replan --instances {args.instances} --repeats {args.repeats} "
        f"--reference-time {args.reference_time:g}`\n\n" + table(rows) + NOTES
    )
    publish_section(text, args.output, rows, None)
    return 0


NOTES = """
Gaps are the re-plan's energy from now on against the reference's (negative: the re-plan
uses less); "its moves" are the reference's hover points on another route than before.
Latency: `plan_layout(parse_layout(body))` in this process, and POST /v1/plan on a warm
`uavwpt serve` on loopback (the body with its previous plan is about 0.2 MB of JSON), the
median of --repeats after one untimed call. PyVRP runs --reference-time from scratch and
again from the repaired previous plan as its initial solution.
"""


# --events: five things at once, in lat/lon with no-fly zones

EVENTS_AT = 0.4  # the re-plan's moment: this share of the longest route's duration
EVENTS_PLACE = (69.65, 18.96)  # Tromsø: the layout's (0, 0)


def event_zones(body: dict, clear_m: float = 30.0) -> list[tuple[float, float, float]]:
    """Five discs (centre x, centre y, radius, in the layout's metres), each clear of the
    depot and of every IoTD by clear_m (no IoTD's hover point pushed far off it)."""
    rng = np.random.default_rng(2000)
    iotds = np.array([[d["x"], d["y"]] for d in body["iotds"]])
    depot = (body["depot"]["x"], body["depot"]["y"])
    zones: list[tuple[float, float, float]] = []
    while len(zones) < 5:
        c = rng.uniform(100.0, 900.0, 2)
        r = float(rng.uniform(30.0, 70.0))
        near = float(np.hypot(*(iotds - c).T).min())
        if math.dist(c, depot) > r + 60.0 and near > r + clear_m:
            zones.append((float(c[0]), float(c[1]), r))
    return zones


def events_layout(seed: int) -> tuple[dict, LocalFrame, list[tuple[float, float, float]]]:
    """The paper's K=100 layout in lat/lon (its (0, 0) at EVENTS_PLACE) with five no-fly
    zones (12-gons, [lon, lat]): (body, its frame, the zones in metres)."""
    frame = LocalFrame(*EVENTS_PLACE)
    metres = paper_body(seed)
    zones = event_zones(metres)
    body = placed(metres, frame)
    body["no_fly_zones"] = []
    for i, (cx, cy, r) in enumerate(zones):
        ring = disc(cx, cy, r, 12)["coordinates"][0]
        lat, lon = frame.to_latlon([p[0] for p in ring], [p[1] for p in ring])
        coords = [[float(b), float(a)] for a, b in zip(lat, lon, strict=True)]
        body["no_fly_zones"].append(
            {"id": f"z{i}", "polygon": {"type": "Polygon", "coordinates": [coords]}}
        )
    return body, frame, zones


def _hovering(route: RouteOut, t_s: float) -> bool:
    return any(s.type == "hover" and s.arrival_s <= t_s < s.departure_s for s in route.steps)


def _mid_leg(plan: Plan, uav: int, t_s: float) -> dict:
    """Route uav's state at t_s, or half way along its next leg when it hovers at t_s."""
    route = next(r for r in plan.routes if r.uav == uav)
    if _hovering(route, t_s):
        j = max(i for i, s in enumerate(route.steps) if s.arrival_s <= t_s)
        t_s = (route.steps[j].departure_s + route.steps[j + 1].arrival_s) / 2
    return next(s for s in fleet_state_at(plan, t_s) if s["route"] == uav)


def _outside(frame: LocalFrame, zones: list[tuple], iotd: dict, clear_m: float) -> bool:
    x, y = frame.to_xy(iotd["lat"], iotd["lon"])
    return all(math.dist((float(x), float(y)), (cx, cy)) > r + clear_m for cx, cy, r in zones)


def events_body(
    body: dict, plan: Plan, seed: int, frame: LocalFrame, zones: list[tuple]
) -> dict | None:
    """The re-plan request at EVENTS_AT of five events together: the flying UAV with the
    most left to fly lost (its data with it), the next one's pack 25% below its timeline,
    a third flying mid-leg, 6 new IoTDs (outside the zones by 30 m) and the IoTDs of 3
    hover points not served yet (none a flying UAV's next stop) gone. None with fewer than
    three UAVs in the air."""
    t = EVENTS_AT * max(r.steps[-1].arrival_s for r in plan.routes)
    state = fleet_state_at(plan, t)
    flying = [s for s in state if s["status"] == "flying"]
    if len(flying) < 3:
        return None
    left = {r.uav: len(r.hover_point_ids) for r in plan.routes}
    flying.sort(key=lambda s: (len(s["done"]) - left[s["route"]], s["route"]))
    flying[0].update(status="lost", position=None, battery_left_wh=None)
    flying[1]["battery_left_wh"] *= 0.75
    flying[2].update(_mid_leg(plan, flying[2]["route"], t))
    rng = np.random.default_rng(seed)
    done = {h for s in state for h in s["done"]}
    route_of = {r.uav: r for r in plan.routes}
    nexts = {
        next((h for h in route_of[s["route"]].hover_point_ids if h not in done), None)
        for s in flying
    }
    todo = [h for r in plan.routes for h in r.hover_point_ids if h not in done | nexts]
    gone_h = set(rng.choice(todo, 3, replace=False).tolist())
    gone = {i for h in plan.hover_points if h.id in gone_h for i in h.iotd_ids}
    new = [d for d in new_iotds(body["iotds"], 60, rng) if _outside(frame, zones, d, 30.0)]
    out = {k: v for k, v in body.items() if k != "hover_points"}
    out |= {
        "iotds": [d for d in body["iotds"] if d["id"] not in gone] + new[:6],
        "previous_plan": json.loads(plan.model_dump_json()),
        "fleet_state": state,
    }
    return out


def _kept_moved(out: Plan, going_on: set[int]) -> int:
    """The re-plan's hover points moved between two UAVs that go on."""
    assert out.changes is not None
    return sum(1 for m in out.changes.moved if m.from_route in going_on)


def _replanned(req: dict, repeats: int, disruption_j: float | None = None) -> tuple[Plan, float]:
    """The re-plan (at disruption_j when given) and its median time in this process, ms."""
    if disruption_j is not None:
        req = req | {"replan": {"disruption_j": disruption_j}}
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        out = plan_layout(parse_layout(req))
        times.append((time.perf_counter() - t) * 1e3)
    return out, statistics.median(times)


def events_row(seed: int, repeats: int, reference_s: float) -> dict[str, Any] | None:
    """One compound re-plan (`events_body`) against plans from scratch of its remaining
    work; None when fewer than three UAVs are in the air at EVENTS_AT."""
    body, frame, zones = events_layout(seed)
    plan = plan_layout(parse_layout(copy.deepcopy(body)), time_limit_s=5.0)
    req = events_body(body, plan, seed, frame, zones)
    if req is None:
        return None
    _, (_, rem, _) = _scratch_search(req)
    going_on = {v.uav for v in rem.vehicles}
    before = _before(plan)
    out, ms = _replanned(req, repeats)
    free, _ = _replanned(req, 1, 0.0)
    assert out.changes is not None and free.changes is not None
    check = recount(req, json.loads(out.model_dump_json()))
    row: dict[str, Any] = {
        "seed": seed,
        "hover_points": int(rem.hp.xy.shape[0]),
        "energy_j": out.changes.energy_j,
        "disruption_j": out.changes.disruption_j,
        "moved": _kept_moved(out, going_on),
        "free_energy_j": free.changes.energy_j,
        "free_moved": _kept_moved(free, going_on),
        "p50_ms": ms,
        "feasible": check.feasible and not out.summary.violations,
        "unassigned": len(out.unassigned),
        "scratch": scratch_plan(req, before),
    }
    try:
        row["pyvrp"] = pyvrp_plan(req, before, reference_s)
    except ImportError:
        row["pyvrp"] = None
    return row


def _pct(value: float, ref: dict | None) -> str:
    return "-" if not ref else f"{100 * (value / ref['energy_j'] - 1):+.2f}%"


def events_table(rows: list[dict[str, Any]]) -> str:
    out = [
        "| seed | hover points left | re-plan Wh | moved (limit) | vs PyVRP | PyVRP moved | "
        "disruption_j 0: vs PyVRP / moved | vs own scratch (its moved) | p50 ms | "
        "feasible |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        pv, own = r["pyvrp"], r["scratch"]
        out.append(
            f"| {r['seed']} | {r['hover_points']} | {j_to_wh(r['energy_j']):.3f} | "
            f"{r['moved']} ({r['hover_points'] // 10}) | {_pct(r['energy_j'], pv)} | "
            f"{pv['kept_moves'] if pv else '-'} | "
            f"{_pct(r['free_energy_j'], pv)} / {r['free_moved']} | "
            f"{_pct(r['energy_j'], own)} ({own['kept_moves']}) | {r['p50_ms']:.1f} | "
            f"{r['feasible']} |"
        )
    return "\n".join(out) + "\n"


EVENTS_HEADING = "## Several events at once (`--events`)"


def events_main(args: argparse.Namespace) -> int:
    load = os.getloadavg()[0]
    rows: list[dict[str, Any]] = []
    seed = 0
    while len(rows) < args.instances:
        seed += 1
        row = events_row(seed, args.repeats, args.reference_time)
        if row is not None:
            rows.append(row)
    text = (
        f"{EVENTS_HEADING}\n\n{machine()}; {_load_note(load)}\n\n"
        f"`uavwpt bench replan --events --instances {args.instances} --repeats "
        f"{args.repeats} --reference-time {args.reference_time:g}`\n\n"
        + events_table(rows)
        + EVENTS_NOTES
    )
    publish_section(text, args.output, rows, EVENTS_HEADING)
    return 0


def publish_section(text: str, output: str | None, rows: list, heading: str | None) -> None:
    """`publish`, keeping the rest of output: the section under `heading` (to the next
    "## " heading) replaced by text, or (heading None) everything before the section of
    EVENTS_HEADING; the rows as JSON beside output, named after the section."""
    print(text)
    if not output:
        return
    try:
        with open(output) as f:
            old = f.read()
    except FileNotFoundError:
        old = ""
    at = old.find(EVENTS_HEADING)
    head, tail = (old, "") if at < 0 else (old[:at], old[at:])
    if heading is None:
        new = text.rstrip("\n") + "\n\n" + tail if tail else text
    else:
        rest = tail.find("\n## ", len(heading))
        before = head.rstrip("\n") + "\n\n" if head.strip() else ""
        new = before + text + ("\n" + tail[rest + 1 :] if rest >= 0 else "")
    with open(output, "w") as f:
        f.write(new)
    suffix = "" if heading is None else "-events"
    with open(output.rsplit(".", 1)[0] + suffix + ".json", "w") as f:
        json.dump(rows, f, indent=1, default=float)


EVENTS_NOTES = """
Each row: the paper's K=100 layout of that seed in lat/lon (its (0, 0) at Tromsø, 69.65 N)
with five no-fly zones (12-gons of 30-70 m, clear of every IoTD by 30 m), planned (5 s),
flown by its timeline to 40% of its longest route, then five events at once: the flying
UAV with the most left to fly lost (the data of the hover points it served go with it), the
next one's pack 25% below what its timeline says, a third flying mid-leg (half way along
its next leg when the timeline has it hovering), 6 new IoTDs (outside the zones by 30 m)
and the IoTDs of 3 hover points not served yet gone (none a flying UAV's next stop). Seeds
with fewer than three UAVs in the air then are skipped. "moved": hover points moved
between two UAVs that go on (what the lost UAV released goes wherever it costs least and
is not counted), against its limit, a tenth of the hover points left. PyVRP plans the same
remaining work from scratch for --reference-time: each flying UAV a vehicle type of its
own starting at its position (a depot of its own), ending at its depot, its battery left
(less the reserve) as its shift duration and its storage left as its capacity; new UAVs
from the depot with full packs. "own scratch": the re-planner's own search from no routes
with no price on changes (`scratch_search`). Gaps are the re-plan's energy from now on
against the reference's (negative: the re-plan uses less); p50: the re-plan in this
process, the median of --repeats.
"""
