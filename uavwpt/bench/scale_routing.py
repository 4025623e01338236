"""`uavwpt bench scale`, routing part: city-size layouts planned through the pipeline.

The layout of `scale.py` (the paper's generator, N IoTDs around K centres, the square
grown with sqrt(N)), with K hover points by k-means (scipy) given as explicit points with
their IoTDs, so that every solver routes the same hover points (those the pipeline routes:
`pipeline_problem`). Planned: the heuristic
(`method: heuristic`, a time limit as a cap: it stops when it converges), quality mode
(`method: agentic`, the whole budget), PyVRP on the same routing problem at a short and a
long time limit. Gap: length over the best length of the row's layout.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from scipy.cluster.vq import kmeans2

from ..schema.request import LayoutRequest, parse_layout
from ..solvers.generate import generate_layout
from ..solvers.hover_points import choose_hover_points
from ..solvers.pipeline import allocate_by_type, plan_layout, routing_problem
from ..solvers.prepare import layout_of
from ..solvers.routing.problem import RoutingProblem
from ..solvers.routing.reference import pyvrp_routes


def kmeans_request(n: int, k: int, seed: int) -> LayoutRequest:
    """The layout with K k-means hover points, each with the IoTDs nearest to it."""
    side = 1000.0 * np.sqrt(n / 500)
    body = generate_layout(n, k, seed=seed, side_m=side).model_dump(
        mode="json", include={"depot", "iotds", "uav", "channel"}
    )
    xy = np.array([[d["x"], d["y"]] for d in body["iotds"]])
    centres, labels = kmeans2(xy, k, seed=seed, minit="++")
    points = []
    for j in range(k):
        members = np.flatnonzero(labels == j)
        if members.size:
            points.append(
                {
                    "id": f"h{j}",
                    "x": float(centres[j, 0]),
                    "y": float(centres[j, 1]),
                    "iotd_ids": [body["iotds"][i]["id"] for i in members],
                }
            )
    return parse_layout(body | {"hover_points": {"points": points}, "seed": seed})


def pipeline_problem(req: LayoutRequest) -> tuple[RoutingProblem, int]:
    """The routing problem the pipeline solves for req: the hover points that serve an
    IoTD (a k-means cluster whose hover energy alone is over the battery is left out with
    its IoTDs, as the pipeline does); and how many IoTDs are left out."""
    layout = layout_of(req)
    hp = choose_hover_points(layout)
    allocs = allocate_by_type(layout, hp)
    served = hp.labels >= 0
    nodes = np.flatnonzero(np.bincount(hp.labels[served], minlength=hp.xy.shape[0]) > 0)
    problem = routing_problem(hp, layout, [a.hover_energy_j for a in allocs], nodes)
    return problem, int((~served).sum())


def routing_rows(n: int, k: int, seed: int, args: argparse.Namespace) -> list[dict]:
    req = kmeans_request(n, k, seed)
    problem, left_out = pipeline_problem(req)
    rows: list[dict] = []

    def row(solver: str, length: float, seconds: float, uavs: int, **extra: object) -> None:
        rows.append(
            {
                "n": n,
                "k": k,
                "seed": seed,
                "hover_points": problem.n_hovers,
                "iotds_left_out": left_out,
                "solver": solver,
                "length_m": length,
                "time_s": seconds,
                "uavs": uavs,
                **extra,
            }
        )
        print(rows[-1], flush=True)

    for method, limit in (("heuristic", args.heuristic_time), ("agentic", args.quality_time)):
        t = time.perf_counter()
        plan = plan_layout(req, method=method, time_limit_s=limit)
        name = "heuristic" if method == "heuristic" else "quality (agentic)"
        row(
            f"{name} {limit:g} s",
            plan.summary.total_length_m,
            time.perf_counter() - t,
            len(plan.routes),
            feasible=not plan.summary.violations,
            stopped_by=plan.summary.solver.stopped_by,
            route_ms=plan.summary.timings_ms.get("route"),
        )
    for limit in (args.heuristic_time, args.reference_time):
        t = time.perf_counter()
        routes = pyvrp_routes(problem, limit, 0)
        row(
            f"pyvrp {limit:g} s",
            sum(problem.route_length(r) for r in routes),
            time.perf_counter() - t,
            len(routes),
            feasible=all(problem.route_fits(r) for r in routes),
        )
    best = min([r["length_m"] for r in rows if r["feasible"]] or [np.nan])
    for r in rows:
        r["gap"] = r["length_m"] / best - 1
    return rows


def markdown(rows: list[dict], args: argparse.Namespace) -> list[str]:
    lines = [
        "",
        f"Routing at scale (`--heuristic-time {args.heuristic_time:g} --quality-time "
        f"{args.quality_time:g} --reference-time {args.reference_time:g}`): k-means "
        "hover points with their IoTDs as explicit points; the heuristic and quality "
        "mode through the pipeline (`plan_layout`), PyVRP on the same routing problem "
        "(the hover points that serve an IoTD: a k-means cluster whose hover alone is "
        "over the battery is left out with its IoTDs, column 'left out'). Gap: length "
        "over the best length on that layout.",
        "",
        "| N | K | left out | seed | solver | UAVs | length m | gap | time s | stopped by |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            f"| {r['n']} | {r['hover_points']} | {r['iotds_left_out']} | "
            f"{r['seed']} | {r['solver']} | "
            f"{r['uavs']} | {r['length_m']:.1f} | {100 * r['gap']:.2f}% | "
            f"{r['time_s']:.1f} | {r.get('stopped_by', '')} |"
        )
    solvers = list(dict.fromkeys(r["solver"] for r in rows))
    lines += ["", "| N | solver | mean gap | max gap |", "|---|---|---|---|"]
    for n in sorted({r["n"] for r in rows}):
        for s in solvers:
            g = [r["gap"] for r in rows if r["n"] == n and r["solver"] == s]
            if g:
                lines.append(f"| {n} | {s} | {100 * np.mean(g):.2f}% | {100 * max(g):.2f}% |")
    return lines
