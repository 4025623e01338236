"""`uavwpt bench airspace`: what no-fly zones cost, and how good the routes around them are.

- fast plan: the paper's K=100 layouts planned without zones and with 10 zones (discs and
  polygons of 20-60 m, none on the depot), the same request in one process; the added time
  is the median difference of the whole plan, and the legs' own time;
- legs at scale: K=1000 points and a depot in a 10 km square with 50 zones of 20 vertices
  (discs of 50-200 m): the time to grow the zones, build the corner graph and route every
  blocked leg; extremitypathfinder (a visibility-graph A* library) on the same grown zones,
  when it is installed, routing the same blocked legs one query at a time;
- routing quality: K=100 with an airport disc in the middle (depot at the edge) and with a
  river of three long thin zones across the layout (two bridges); the heuristic against
  PyVRP at --reference-time on the same leg matrix, both checked by the independent
  recount (no leg within the margin of a zone, battery and storage).
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time
from collections.abc import Callable
from typing import Any

import numpy as np
import shapely

from ..recount import recount
from ..schema.request import parse_layout
from ..solvers.airspace.legs import Legs, airspace_obstacles
from ..solvers.generate import generate_layout
from ..solvers.pipeline import plan_layout
from ..solvers.routing.heuristic import solve_heuristic
from ..solvers.routing.problem import RoutingProblem
from ..solvers.routing.reference import pyvrp_routes
from .machine import machine
from .report import publish


def disc(cx: float, cy: float, r: float, n: int = 20) -> dict:
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    ring = [[cx + r * math.cos(t), cy + r * math.sin(t)] for t in a]
    return {"type": "Polygon", "coordinates": [[*ring, ring[0]]]}


def box(x0: float, y0: float, x1: float, y1: float) -> dict:
    return {"type": "Polygon", "coordinates": [[[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]]]}


def ten_zones(seed: int, depot: tuple[float, float]) -> list[dict]:
    rng = np.random.default_rng(1000 + seed)
    zones: list[dict] = []
    while len(zones) < 10:
        c = rng.uniform(50, 950, 2)
        r = float(rng.uniform(20, 60))
        if math.dist(c, depot) > r + 40:
            n = 20 if len(zones) % 2 else int(rng.integers(4, 9))
            cx, cy = c
            zones.append({"id": f"z{len(zones)}", "polygon": disc(cx, cy, r, n)})
    return zones


def paper_body(seed: int, k: int = 100) -> dict:
    body = json.loads(generate_layout(5 * k, k, seed=seed).model_dump_json())
    body["hover_points"] = {"count": k}
    return body


def fast_rows(seed: int, repeats: int) -> dict:
    plain = paper_body(seed)
    zoned = plain | {"no_fly_zones": ten_zones(seed, (500.0, 500.0))}
    times: dict[str, list[float]] = {"plain": [], "zones": []}
    legs_ms = []
    t = time.perf_counter()
    plan = plan_layout(parse_layout(zoned), time_limit_s=5.0)  # first: the zones are new
    first_ms = 1e3 * (time.perf_counter() - t)
    for _ in range(repeats):
        for name, body in (("plain", plain), ("zones", zoned)):
            t = time.perf_counter()
            p = plan_layout(parse_layout(body), time_limit_s=5.0)
            times[name].append(time.perf_counter() - t)
            if name == "zones":
                legs_ms.append(p.summary.timings_ms.get("legs", 0.0))
                plan = p
    assert plan is not None
    rc = recount(zoned, json.loads(plan.model_dump_json()))
    return {
        "part": "fast",
        "seed": seed,
        "plain_ms": 1e3 * statistics.median(times["plain"]),
        "zones_ms": 1e3 * statistics.median(times["zones"]),
        "first_ms": first_ms,
        "legs_ms": statistics.median(legs_ms),
        "blocked_legs": plan.airspace.blocked_legs if plan.airspace else 0,
        "unassigned": len(plan.unassigned),
        "feasible_recount": _clear(rc.problems),
    }


def scale_zones(seed: int) -> list[shapely.Polygon]:
    rng = np.random.default_rng(seed)
    out = []
    for c in rng.uniform(0, 10_000, (50, 2)):
        a = np.linspace(0, 2 * np.pi, 20, endpoint=False)
        r = rng.uniform(50, 200)
        out.append(shapely.Polygon(np.c_[c[0] + r * np.cos(a), c[1] + r * np.sin(a)]))
    return out


def scale_row(seed: int) -> dict:
    zones = scale_zones(seed)
    rng = np.random.default_rng(seed + 1)
    t = time.perf_counter()
    ob = airspace_obstacles(zones, 10.0)
    t_ob = time.perf_counter() - t
    assert ob is not None  # scale_zones gives zones
    pts = rng.uniform(0, 10_000, (1400, 2))
    pts = np.vstack([[5000.0, 5000.0], pts[~ob.inside(pts)][:1000]])
    t = time.perf_counter()
    legs = Legs(pts, ob)
    t_legs = time.perf_counter() - t
    row = {
        "part": "scale",
        "seed": seed,
        "points": int(pts.shape[0]),
        "corners": int(ob.corners.shape[0]),
        "grow_graph_s": t_ob,
        "legs_s": t_legs,
        "total_s": t_ob + t_legs,
        "blocked_legs": legs.blocked_legs,
    }
    row.update(_extremity(ob, pts, legs))
    return row


def _extremity(ob: Any, pts: np.ndarray, legs: Legs, sample: int = 300) -> dict:
    """extremitypathfinder on the same grown zones: seconds per blocked leg (a sample), and
    its lengths against ours."""
    try:
        from extremitypathfinder import PolygonEnvironment
    except ImportError:
        return {"epf_s_per_leg": None}
    lo, hi = pts.min(axis=0) - 1000, pts.max(axis=0) + 1000
    boundary = [(lo[0], lo[1]), (hi[0], lo[1]), (hi[0], hi[1]), (lo[0], hi[1])]
    holes = []
    for part in getattr(ob.blocked, "geoms", [ob.blocked]):
        ring = shapely.geometry.polygon.orient(part, -1.0).exterior.coords[:-1]
        holes.append([tuple(map(float, c)) for c in ring])
    env = PolygonEnvironment()
    t = time.perf_counter()
    env.store(boundary, holes, validate=False)
    env.prepare()
    t_prep = time.perf_counter() - t
    ia, ib = np.nonzero(
        np.triu(
            legs.dist > np.hypot(*(pts[:, None] - pts[None]).transpose(2, 0, 1)) * (1 + 1e-12), 1
        )
    )
    pick = np.random.default_rng(0).choice(ia.size, min(sample, ia.size), replace=False)
    ratios, t = [], time.perf_counter()
    for i, j in zip(ia[pick].tolist(), ib[pick].tolist(), strict=True):
        _, length = env.find_shortest_path(tuple(pts[i]), tuple(pts[j]))
        if length is not None and math.isfinite(length):
            ratios.append(legs.dist[i, j] / length)
    per_leg = (time.perf_counter() - t) / max(1, pick.size)
    return {
        "epf_prepare_s": t_prep,
        "epf_s_per_leg": per_leg,
        "epf_all_blocked_s": t_prep + per_leg * ia.size,
        "ours_over_epf_max": max(ratios) if ratios else None,
    }


def quality_layouts(seed: int) -> dict[str, dict]:
    body = paper_body(seed)
    airport = body | {
        "depot": {"x": 0.0, "y": 500.0},
        "no_fly_zones": [{"id": "airport", "polygon": disc(500, 500, 150)}],
    }
    river = body | {
        "no_fly_zones": [
            {"id": "river-w", "polygon": box(-100, 620, 330, 650)},
            {"id": "river-m", "polygon": box(380, 610, 620, 660)},
            {"id": "river-e", "polygon": box(670, 620, 1100, 650)},
        ]
    }
    return {"airport disc": airport, "river": river}


def zone_routing_problem(body: dict) -> tuple[RoutingProblem, int]:
    """The routing problem of a zoned request as the pipeline builds it (hover points kept
    clear of the zones, P1 there, the legs round the zones), over the hover points one UAV
    can serve alone (a moved hover point may not be); and its number of blocked legs."""
    from ..solvers.airspace.hover import keep_clear
    from ..solvers.hover_points import choose_hover_points
    from ..solvers.pipeline import allocate_by_type, plan_legs, routing_problem
    from ..solvers.prepare import prepare

    layout = prepare(parse_layout(body))
    hp = keep_clear(choose_hover_points(layout), layout, layout.params)
    allocs = allocate_by_type(layout, hp)
    served = hp.labels >= 0
    nodes = np.flatnonzero(np.bincount(hp.labels[served], minlength=hp.xy.shape[0]) > 0)
    legs = plan_legs(layout, hp)
    problem = routing_problem(hp, layout, [a.hover_energy_j for a in allocs], nodes, legs)
    return (
        problem.sub(np.flatnonzero(problem.alone_fits()), problem.max_routes),
        legs.blocked_legs if legs else 0,
    )


def quality_rows(seed: int, reference_s: float) -> list[dict]:
    rows = []
    for name, body in quality_layouts(seed).items():
        problem, blocked = zone_routing_problem(body)  # both solvers on the same legs
        t = time.perf_counter()
        ours = solve_heuristic(problem, time_limit_s=10.0, seed=0)
        t_ours = time.perf_counter() - t
        ref = pyvrp_routes(problem, reference_s, 0)
        plan = plan_layout(parse_layout(body), time_limit_s=10.0)
        rc = recount(body, json.loads(plan.model_dump_json()))
        length = sum(problem.route_length(r) for r in ours.routes)
        ref_len = sum(problem.route_length(r) for r in ref)
        rows.append(
            {
                "part": "quality",
                "layout": name,
                "seed": seed,
                "k": problem.n_hovers,
                "blocked_legs": blocked,
                "heuristic_m": length,
                "heuristic_s": t_ours,
                "stopped_by": ours.stopped_by,
                "pyvrp_m": ref_len,
                "gap": length / ref_len - 1,
                "routes": len(ours.routes),
                "pyvrp_routes": len(ref),
                "plan_feasible_recount": _clear(rc.problems),
                "unassigned": len(plan.unassigned),
                "recount_problems": rc.problems[:3],
            }
        )
    return rows


def _clear(problems: list[str]) -> bool:
    """The recount found nothing but the IoTDs the plan says it left out (in zones)."""
    return all("unassigned" in p for p in problems)


def markdown(rows: list[dict], args: argparse.Namespace) -> str:
    fast = [r for r in rows if r["part"] == "fast"]
    scale = [r for r in rows if r["part"] == "scale"]
    quality = [r for r in rows if r["part"] == "quality"]
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench airspace --instances {args.instances} "
        f"--reference-time {args.reference_time:g}`.",
        "",
        "Fast plan, the paper's K=100 layouts without and with 10 zones (median of "
        f"{args.requests} plans each, in one process, all converged; the zones' grown "
        "shapes and corner graph are kept for the next request with the same zones, so "
        "the first plan with them is also given):",
        "",
        "| seed | plain ms | 10 zones ms | added ms | first with these zones ms | "
        "legs ms | blocked legs | unassigned | recount clear |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in fast:
        lines.append(
            f"| {r['seed']} | {r['plain_ms']:.1f} | {r['zones_ms']:.1f} | "
            f"{r['zones_ms'] - r['plain_ms']:+.1f} | {r['first_ms']:.1f} | "
            f"{r['legs_ms']:.1f} | "
            f"{r['blocked_legs']} | {r['unassigned']} | {r['feasible_recount']} |"
        )
    lines += [
        "",
        "Legs at scale: 1000 points and a depot in a 10 km square, 50 zones of 20 "
        "vertices (margin 10 m); extremitypathfinder on the same grown zones (its time "
        "for every blocked leg extrapolated from 300 queries):",
        "",
        "| seed | corners | grow + graph s | legs s | total s | blocked legs | "
        "extremitypathfinder s | ours / its length (max) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in scale:
        epf = (
            "not installed"
            if r.get("epf_s_per_leg") is None
            else f"{r['epf_all_blocked_s']:.0f} ({1e3 * r['epf_s_per_leg']:.2f} ms a leg)"
        )
        ratio = r.get("ours_over_epf_max")
        lines.append(
            f"| {r['seed']} | {r['corners']} | {r['grow_graph_s']:.2f} | "
            f"{r['legs_s']:.2f} | {r['total_s']:.2f} | {r['blocked_legs']} | {epf} | "
            f"{'' if ratio is None else f'{ratio:.6f}'} |"
        )
    lines += [
        "",
        f"Routing on the zone legs, K=100 (the hover points one UAV can serve "
        f"alone; the heuristic to convergence, PyVRP {args.reference_time:g} s on the "
        "same leg matrix; recount clear: the whole plan checked independently, legs "
        "against the zones included, nothing found but the IoTDs it lists as left out "
        "in zones):",
        "",
        "| layout | seed | K | blocked legs | heuristic m | time s | stop | PyVRP m | "
        "gap | routes (PyVRP) | unassigned | recount clear |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in quality:
        lines.append(
            f"| {r['layout']} | {r['seed']} | {r['k']} | {r['blocked_legs']} | "
            f"{r['heuristic_m']:.1f} | {r['heuristic_s']:.2f} | {r['stopped_by']} | "
            f"{r['pyvrp_m']:.1f} | {100 * r['gap']:+.2f}% | {r['routes']} "
            f"({r['pyvrp_routes']}) | {r['unassigned']} | {r['plan_feasible_recount']} |"
        )
    if quality:
        gaps = [r["gap"] for r in quality]
        lines.append(
            f"| mean | | | | | | | | {100 * statistics.mean(gaps):+.2f}% (max "
            f"{100 * max(gaps):+.2f}%) | | | |"
        )
    return "\n".join([*lines, ""])


def main(args: argparse.Namespace) -> int:
    plan_layout(
        parse_layout(paper_body(99, 20) | {"no_fly_zones": ten_zones(99, (500, 500))}),
        time_limit_s=5.0,
    )  # compile or load every kernel outside the timings
    rows: list[dict] = []
    seeds = range(1, args.instances + 1)
    # the fast rows first: minutes of PyVRP at full load leave a 2-core VM slower for a while,
    # which the fast rows' timings would carry (docs/measured.md)
    parts: list[Callable[[int], list[dict]]] = [
        lambda s: [fast_rows(s, args.requests)],
        lambda s: [scale_row(s)],
        lambda s: quality_rows(s, args.reference_time),
    ]
    for part in parts:
        for seed in seeds:
            for r in part(seed):
                print(r, flush=True)
                rows.append(r)
    publish(markdown(rows, args), args.output, rows)
    return 0
