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
import statistics
import time
from typing import Any

import numpy as np

from ..flight_events import EVENTS, event_body
from ..recount import recount
from ..schema.plan import Plan
from ..schema.request import parse_layout
from ..solvers.pipeline import allocate_by_type, plan_layout
from ..solvers.prepare import prepare
from ..solvers.replanning.remaining import remaining_work
from ..solvers.replanning.replanner import (
    RouteSearch,
    improve,
    insert_pool,
    off_routes,
    route_search,
)
from ..units import j_to_wh
from .airspace import paper_body
from .machine import machine
from .report import publish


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
    """The re-planner's search from no routes: energy and moves against `before`."""
    s, (layout, rem, prev) = _scratch_search(body)
    insert_pool(s, layout, rem, prev, list(range(rem.hp.xy.shape[0])))
    improve(s)
    routes = [s.R[r, 1 : s.size[r] + 1].tolist() for r in range(len(s.vehicles))]
    fixed = [v.uav if v.start is not None else None for v in s.vehicles]
    return {"energy_j": s.energy_j(), "moves": _moves(rem, before, routes, fixed)}


def _moves(rem, before: dict[Any, int], routes: list[list[int]], fixed: list[int | None]) -> int:
    """Hover points on another route than before: a flying route is its UAV's (fixed), the
    others are matched to the previous routes not flying, most hover points shared first."""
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
        1 for r, hs in enumerate(ids) for h in hs if h in before and before[h] != uav.get(r, -1)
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
    return {
        "energy_j": energy,
        "moves": _moves(rem, before, routes + extra, fixed),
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


def main(args: argparse.Namespace) -> int:
    from .harness import api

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
        f"# Re-planning in flight\n\n{machine()}\n\n"
        f"`uavwpt bench replan --instances {args.instances} --repeats {args.repeats} "
        f"--reference-time {args.reference_time:g}`\n\n" + table(rows) + NOTES
    )
    publish(text, args.output, rows)
    return 0


NOTES = """
Gaps are the re-plan's energy from now on against the reference's (negative: the re-plan
uses less); "its moves" are the reference's hover points on another route than before.
Latency: `plan_layout(parse_layout(body))` in this process, and POST /v1/plan on a warm
`uavwpt serve` on loopback (the body with its previous plan is about 0.2 MB of JSON), the
median of --repeats after one untimed call. PyVRP runs --reference-time from scratch and
again from the repaired previous plan as its initial solution.
"""
