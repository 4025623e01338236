"""`uavwpt bench routing --layouts fleet|geo`: real fleets and WGS84 layouts.

fleet: the paper's layout flown by fleets (FLEET_LAYOUTS): two depots and two UAV types
unlike in every parameter at K=100 (a quadrotor and a VTOL wing: battery, storage, speed,
altitude, flight, hover and transmit power), three depots with 9.4 Wh quads at K=200
(the battery binds), three types from three depots at K=300; P1 per type; the heuristic
to convergence and stopped at half that time, against PyVRP with one vehicle type and
routing profile per UAV type (cost = energy). Every plan is evaluated and recounted
independently.

geo: the same layouts placed in lat/lon at three places (Munich, Tromso at 70 N, across
the antimeridian) and planned from lat/lon: route lengths against the WGS84 geodesic
length of depot -> hover points -> depot, and the plan's energy against the plan of the
same layout given in metres.
"""

from __future__ import annotations

import argparse
import json
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..recount import recount
from ..schema.plan import RouteOut, Solver
from ..schema.request import LayoutRequest, parse_layout
from ..solvers.assemble import routes_plan
from ..solvers.evaluate import evaluate, hover_types
from ..solvers.generate import (
    generate_battery_fleet_layout,
    generate_fleet_layout,
    generate_layout,
    generate_three_type_layout,
)
from ..solvers.geo.frame import LocalFrame, geodesic_length_m, placed
from ..solvers.pipeline import (
    plan_layout,
    serving_charge_s,
    stages_before_routing,
)
from ..solvers.prepare import layout_of
from ..solvers.routing.heuristic import solve_heuristic
from ..solvers.routing.reference import pyvrp_fleet_routes
from ..units import j_to_wh
from .machine import machine
from .report import publish

PLACES = {"Munich": (48.137, 11.575), "Tromso 70N": (69.65, 18.96), "antimeridian": (-16.5, 179.95)}


def problem_of(req: LayoutRequest) -> tuple[Any, ...]:
    """(layout, hover points, P1 per type, P2 over every hover point, straight legs)."""
    layout = layout_of(req)
    return (layout, *stages_before_routing(layout))


# the fleet layouts: (name, generator); each row's PyVRP runs with one vehicle type and
# routing profile per UAV type
FLEET_LAYOUTS: list[tuple[str, Callable[[int], LayoutRequest]]] = [
    ("two types K=100", generate_fleet_layout),
    ("battery, 3 depots K=200", generate_battery_fleet_layout),
    ("three types K=300", generate_three_type_layout),
]


def fleet_rows(seed: int, time_limit: float, ref_time: float) -> list[dict]:
    rows = []
    for name, make in FLEET_LAYOUTS:
        rows += fleet_layout_rows(name, make(seed), seed, time_limit, ref_time)
    return rows


def fleet_layout_rows(
    name: str, req: LayoutRequest, seed: int, time_limit: float, ref_time: float
) -> list[dict]:
    """The heuristic (capped at time_limit), the heuristic stopped at half the time it
    took, and PyVRP at ref_time, each evaluated and recounted."""
    layout, hp, allocs, problem = problem_of(req)
    nodes = np.arange(hp.xy.shape[0])
    rows: list[dict] = []

    def timed(solver: str, fn: Callable[[], Any]) -> float:
        t = time.perf_counter()
        res = fn()
        routes, types = (res.routes, res.route_types) if hasattr(res, "routes") else res
        dt = time.perf_counter() - t
        hover_routes = [[int(nodes[i - 1]) for i in r] for r in routes]
        htype = hover_types(hp.xy.shape[0], hover_routes, types, layout.design)
        charge = serving_charge_s(allocs, htype)
        ev = evaluate(
            layout,
            req.params,
            hp.xy,
            hp.ids,
            hp.labels,
            hover_routes,
            charge,
            route_types=types,
            fleet=layout.fleet,
        )
        plan = routes_plan(
            layout, hp, hover_routes, ev, Solver(method=solver, version="bench"), route_types=types
        )
        rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
        rows.append(
            {
                "layout": name,
                "k": int(hp.xy.shape[0]),
                "seed": seed,
                "solver": solver,
                "time_s": dt,
                "energy_wh": j_to_wh(ev.total.total),
                "recount_wh": j_to_wh(rc.total_energy_j),
                "routes": len(routes),
                "uavs": {m.name: types.count(t) for t, m in enumerate(layout.fleet)},
                "stopped_by": getattr(res, "stopped_by", "time_limit"),
                "feasible": ev.feasible and rc.feasible,
            }
        )
        return dt

    took = timed("heuristic", lambda: solve_heuristic(problem, time_limit_s=time_limit, seed=0))
    timed(
        "heuristic, half its time", lambda: solve_heuristic(problem, time_limit_s=took / 2, seed=0)
    )
    if ref_time > 0:
        timed(f"pyvrp {ref_time:g}s", lambda: pyvrp_fleet_routes(problem, ref_time, 0))
    best = min(r["energy_wh"] for r in rows if r["feasible"])
    for r in rows:
        r["gap_energy"] = r["energy_wh"] / best - 1
    return rows


def _geodesic_m(route: RouteOut) -> float:
    """A lat/lon route's WGS84 length through its steps."""
    lat = [s.lat for s in route.steps if s.lat is not None]
    lon = [s.lon for s in route.steps if s.lon is not None]
    assert len(lat) == len(lon) == len(route.steps), "a plan of a lat/lon layout has lat/lon"
    return geodesic_length_m(lat, lon)


def geo_rows(seed: int, time_limit: float) -> list[dict]:
    rows = []
    for side_m in (1000.0, 20_000.0):
        body = json.loads(generate_layout(500, 100, seed=seed, side_m=side_m).model_dump_json())
        body.update(hover_points={"count": 100}, time_limit_s=time_limit)
        if side_m > 1000.0:
            body["uav"] = {"battery_wh": 2000.0, "storage_mb": 50.0}
        metres = plan_layout(parse_layout(body))
        for name, origin in PLACES.items():
            t = time.perf_counter()
            plan = plan_layout(parse_layout(placed(body, LocalFrame(*origin))))
            dt = time.perf_counter() - t
            ratios = [r.length_m / _geodesic_m(r) for r in plan.routes]
            rows.append(
                {
                    "layout": f"{side_m / 1000:g} km square",
                    "place": name,
                    "seed": seed,
                    "routes": len(plan.routes),
                    "max_geodesic_gap": float(max(abs(x - 1) for x in ratios)),
                    "energy_vs_metres": plan.summary.total_energy_wh
                    / metres.summary.total_energy_wh
                    - 1,
                    "time_s": dt,
                }
            )
    return rows


def fleet_markdown(rows: list[dict], args: argparse.Namespace) -> str:
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench routing --layouts fleet --instances {args.instances} "
        f"--time-limit {args.time_limit:g} --reference-time {args.reference_time:g}`.",
        "The paper's layout (5 K IoTDs around K centres) flown by fleets "
        "(`uavwpt/solvers/generate.py`): two types K=100, 2 quads (the default UAV) "
        "from the north (500, 950) and 3 VTOL wings from the south-west (50, 50) (50 "
        "Wh, 60 MB, 16 m/s, 30 m altitude, 60 W flight, 120 W hover, 10 W transmit); "
        "battery, 3 depots K=200, quads on 9.4 Wh packs from the south-west, the "
        "south-east (950, 50) and the north; three types K=300, quads from the north, "
        "quads on 12 Wh packs from the south-west and wings from the south-east. P1 "
        "per type; K is what LS-FCM keeps. The heuristic runs until it converges or "
        "--time-limit, then again stopped at half the time it took; PyVRP with one "
        "vehicle type and profile per UAV type (`pyvrp_fleet_routes`). Gap: energy "
        "over the best feasible energy of the instance; feasible: the evaluator and "
        "the independent recount.",
        "",
        "| layout | K | seed | solver | energy Wh | routes (per type) | gap | time s | "
        "stopped by | feasible |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        per_type = ", ".join(f"{v}" for v in r["uavs"].values())
        lines.append(
            f"| {r['layout']} | {r['k']} | {r['seed']} | {r['solver']} | "
            f"{r['energy_wh']:.3f} | {r['routes']} ({per_type}) | "
            f"{100 * r['gap_energy']:.2f}% | {r['time_s']:.2f} | "
            f"{r['stopped_by']} | {r['feasible']} |"
        )
    lines += [
        "",
        "| layout | solver | gap mean | gap max | time mean s | time max s | "
        "converged | feasible |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for layout, solver in dict.fromkeys((r["layout"], r["solver"]) for r in rows):
        g = [r for r in rows if r["layout"] == layout and r["solver"] == solver]
        lines.append(
            f"| {layout} | {solver} | "
            f"{100 * np.mean([r['gap_energy'] for r in g]):.2f}% | "
            f"{100 * max(r['gap_energy'] for r in g):.2f}% | "
            f"{np.mean([r['time_s'] for r in g]):.2f} | "
            f"{max(r['time_s'] for r in g):.2f} | "
            f"{sum(r['stopped_by'] == 'converged' for r in g)}/{len(g)} | "
            f"{sum(r['feasible'] for r in g)}/{len(g)} |"
        )
    return "\n".join([*lines, ""])


def geo_markdown(rows: list[dict], args: argparse.Namespace) -> str:
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench routing --layouts geo --instances {args.instances} "
        f"--time-limit {args.time_limit:g}`.",
        "The paper's generator (500 IoTDs, K=100) in a 1 km and a 20 km square (the "
        "latter with a 2000 Wh battery so that routes span it), placed in lat/lon at "
        "three places and planned from lat/lon. Geodesic gap: the largest |route "
        "length / WGS84 geodesic length of its polyline - 1| over the plan's routes "
        "(the target: at most 0.2%); energy vs metres: the plan's energy over that of "
        "the same layout given in metres.",
        "",
        "| layout | place | seed | routes | max geodesic gap | energy vs metres | time s |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['layout']} | {r['place']} | {r['seed']} | {r['routes']} | "
            f"{100 * r['max_geodesic_gap']:.5f}% | "
            f"{100 * r['energy_vs_metres']:+.4f}% | {r['time_s']:.2f} |"
        )
    return "\n".join([*lines, ""])


def main(args: argparse.Namespace) -> int:
    rows: list[dict] = []
    # a cap in iterations, not seconds: the first call compiles, and a clock cap would stop
    # the warm-up before the ILS kernel is ever called
    solve_heuristic(routing_problem_warm(), time_limit_s=120.0, max_iterations=64)
    for seed in range(1, args.instances + 1):
        if args.layouts == "fleet":
            new = fleet_rows(seed, args.time_limit, args.reference_time)
        else:
            new = geo_rows(seed, args.time_limit)
        rows += new
        for r in new:
            print({k: v for k, v in r.items()}, flush=True)
    text = fleet_markdown(rows, args) if args.layouts == "fleet" else geo_markdown(rows, args)
    publish(text, args.output, rows)
    return 0


def routing_problem_warm() -> Any:
    """A small fleet problem: compiles the fleet kernels outside the timings."""
    return problem_of(generate_fleet_layout(99, k=20))[3]
