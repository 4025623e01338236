"""`uavwpt bench routing`: P2 solvers against reference solvers on seeded instances.

Instances: the paper's generator with 5K IoTDs around K latent centres in the 1000 m
square, LS-FCM with K hover points, P1 for their energies. Two cases on the same hover
points: multi-UAV under battery and storage (reference PyVRP with a long time limit) and a
single UAV without limits (reference LKH through elkai, PyVRP beside it); VROOM (pyvroom,
exploration levels 0 and 5, 2 threads) beside them in the multi-UAV case. Every plan that
is called feasible is recounted independently (recount.py).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import dataclass

import numpy as np

from ..recount import recount
from ..schema.params import UavParams
from ..schema.plan import Solver
from ..schema.request import HoverPointSpec, LayoutRequest
from ..solvers.assemble import routes_plan
from ..solvers.evaluate import evaluate
from ..solvers.generate import generate_layout, generate_uniform
from ..solvers.hover_points import HoverPoints, allocate_for, choose_hover_points
from ..solvers.layout import Layout
from ..solvers.pipeline import routing_problem
from ..solvers.prepare import layout_of
from ..solvers.routing.heuristic import solve_heuristic
from ..solvers.routing.nn2opt import solve_nn2opt
from ..solvers.routing.problem import RoutingProblem
from ..solvers.routing.reference import elkai_route, pyvrp_routes, vroom_routes
from ..units import j_to_wh, mah_to_wh
from .machine import machine
from .report import publish


@dataclass
class BenchInstance:
    k: int
    seed: int
    req: LayoutRequest
    layout: Layout
    hp: HoverPoints
    energy_j: np.ndarray
    nodes: np.ndarray
    multi: RoutingProblem
    single: RoutingProblem
    name: str = "paper"


def make_instance(
    k: int, seed: int, n_iotds: int | None = None, side_m: float = 1000.0
) -> BenchInstance:
    """The paper's layout (5K IoTDs around K centres unless n_iotds), LS-FCM with K."""
    req = generate_layout(n_iotds or 5 * k, k, seed=seed, side_m=side_m)
    return instance_of(req, k, seed)


SMALL_PACK_WH = mah_to_wh(2550, 3.7)  # the paper's 2550 mAh at one cell's 3.7 V


def battery_instance(name: str, seed: int) -> BenchInstance:
    """Layouts where the battery binds before storage (`--layouts battery`)."""
    small = UavParams(battery_wh=SMALL_PACK_WH)
    if name.startswith("paper K="):  # paper layout, 3.7 V pack
        k = int(name.split("=")[1])
        req = generate_layout(5 * k, k, seed=seed).model_copy(update={"uav": small})
    elif name == "uniform":
        k, req = 40, generate_uniform(200, seed=seed)
    elif name == "remote sensor":
        k, req = 41, generate_uniform(200, seed=seed, remote=[(5500.0, 500.0)])
    elif name == "corner depot":
        k = 100
        req = generate_layout(500, k, seed=seed, depot=(0.0, 0.0)).model_copy(update={"uav": small})
    elif name == "small battery":
        k, req = (
            40,
            generate_uniform(200, seed=seed).model_copy(update={"uav": UavParams(battery_wh=9.0)}),
        )
    else:
        raise ValueError(f"unknown battery-bound layout {name!r}")
    return instance_of(req, k, seed, name)


BATTERY_LAYOUTS = [
    "paper K=50",
    "paper K=100",
    "paper K=200",
    "uniform",
    "remote sensor",
    "corner depot",
    "small battery",
]


def instance_of(req: LayoutRequest, k: int, seed: int, name: str = "paper") -> BenchInstance:
    """LS-FCM with K hover points on a layout, P1 for their energies."""
    req = req.model_copy(update={"hover_points": HoverPointSpec(count=k)})
    layout = layout_of(req)
    hp = choose_hover_points(layout)
    alloc = allocate_for(layout, hp.xy, hp.labels, req.params)
    nodes = np.arange(hp.xy.shape[0])
    multi = routing_problem(hp, layout, alloc.hover_energy_j, nodes)
    single = RoutingProblem(multi.xy, multi.demand, multi.hover_m, np.inf, np.inf, 1)
    return BenchInstance(k, seed, req, layout, hp, alloc.hover_energy_j, nodes, multi, single, name)


def score(
    inst: BenchInstance, problem: RoutingProblem, routes: list[list[int]], method: str
) -> dict:
    """Evaluate routes (node indices of `problem`) with the evaluator and recount them."""
    hover_routes = [[int(inst.nodes[i - 1]) for i in r] for r in routes]
    req = inst.req
    if problem is inst.single:  # the single-UAV case: no battery or storage limit
        uav = req.uav.model_copy(update={"battery_wh": 1e12, "storage_mb": 1e12})
        req = req.model_copy(update={"uav": uav})
    ev = evaluate(inst.layout, req.params, inst.hp.xy, inst.hp.ids, inst.hp.labels, hover_routes)
    plan = routes_plan(
        inst.layout, inst.hp, hover_routes, ev, Solver(method=method, version="bench")
    )
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    return {
        "length_m": ev.total_length_m,
        "energy_wh": j_to_wh(ev.total.total),
        "uavs": len(routes),
        "feasible": ev.feasible and rc.feasible,
        "evaluator_feasible": ev.feasible,
        "recount_feasible": rc.feasible,
    }


def run_case(inst: BenchInstance, case: str, time_limit: float, ref_time: float) -> list[dict]:
    problem = inst.multi if case == "multi" else inst.single
    rows = []

    def timed(name: str, fn) -> None:
        t = time.perf_counter()
        routes = fn()
        dt = time.perf_counter() - t
        rows.append(
            {
                "layout": inst.name,
                "k": inst.k,
                "seed": inst.seed,
                "case": case,
                "solver": name,
                "time_s": dt,
                **score(inst, problem, routes, name),
            }
        )

    timed("nn2opt", lambda: solve_nn2opt(problem).routes)
    timed(
        f"heuristic {time_limit:g}s",
        lambda: solve_heuristic(problem, time_limit_s=time_limit, seed=0).routes,
    )
    timed(f"pyvrp {ref_time:g}s", lambda: pyvrp_routes(problem, ref_time, 0))
    if case == "multi":
        for level in (0, 5):
            timed(f"vroom level {level}", lambda level=level: vroom_routes(problem, level))
    if case == "single":
        timed("lkh (elkai)", lambda: elkai_route(problem))
    best = min(r["length_m"] for r in rows if r["feasible"])
    for r in rows:
        r["gap_length"] = r["length_m"] / best - 1
    return rows


def to_markdown(rows: list[dict], args: argparse.Namespace) -> str:
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench routing --sizes {args.sizes} --instances "
        f"{args.instances} --time-limit {args.time_limit:g} --reference-time "
        f"{args.reference_time:g}`.",
        "Gap: length over the best feasible length found for the instance by any row "
        "(the reference solvers at their long limit are usually that best).",
        "",
    ]
    for case, title in (
        ("multi", "Multi-UAV, battery and storage"),
        ("single", "Single UAV, no limits (TSP)"),
    ):
        lines += [
            f"### {title}",
            "",
            "| K | solver | length m (mean) | energy Wh (mean) | UAVs | gap mean | gap max "
            "| time s (mean) | feasible (recounted) |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        ks = sorted({r["k"] for r in rows})
        for k in ks:
            sel = [r for r in rows if r["k"] == k and r["case"] == case]
            for name in dict.fromkeys(r["solver"] for r in sel):
                g = [r for r in sel if r["solver"] == name]
                lines.append(
                    f"| {k} | {name} | {np.mean([r['length_m'] for r in g]):.1f} | "
                    f"{np.mean([r['energy_wh'] for r in g]):.3f} | {_stats(g)}"
                )
        lines.append("")
    return "\n".join(lines)


def _stats(g: list[dict]) -> str:
    """UAVs, gap mean and max, time and feasible share of a group of rows, as table cells."""
    return (
        f"{np.mean([r['uavs'] for r in g]):.1f} | "
        f"{100 * np.mean([r['gap_length'] for r in g]):.2f}% | "
        f"{100 * max(r['gap_length'] for r in g):.2f}% | "
        f"{np.mean([r['time_s'] for r in g]):.3f} | "
        f"{sum(r['feasible'] for r in g)}/{len(g)} |"
    )


def battery_markdown(rows: list[dict], args: argparse.Namespace) -> str:
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench routing --layouts battery --instances {args.instances} "
        f"--time-limit {args.time_limit:g} --reference-time {args.reference_time:g}`.",
        "Layouts where the battery binds before storage (`battery_instance` in "
        "`uavwpt/bench/routing.py`): the paper's layout with a 2550 mAh pack at 3.7 V "
        "(9.435 Wh), 200 uniform IoTDs with K=40 (default battery; 9 Wh for 'small "
        "battery'), the same plus one sensor 5 km out, and the paper's K=100 layout with "
        "the depot in the corner (0, 0) and the 3.7 V pack. Gap: length over the best "
        "feasible length any row found.",
        "",
        "| layout | K | solver | length m (mean) | UAVs | gap mean | gap max | time s "
        "(mean) | feasible (recounted) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for name in dict.fromkeys(r["layout"] for r in rows):
        sel = [r for r in rows if r["layout"] == name]
        for solver in dict.fromkeys(r["solver"] for r in sel):
            g = [r for r in sel if r["solver"] == solver]
            lines.append(
                f"| {name} | {g[0]['k']} | {solver} | "
                f"{np.mean([r['length_m'] for r in g]):.1f} | {_stats(g)}"
            )
    return "\n".join([*lines, ""])


def main(args: argparse.Namespace) -> int:
    if getattr(args, "layouts", "paper") in ("fleet", "geo"):
        from .fleet_routing import main as fleet_main

        return fleet_main(args)
    rows: list[dict] = []
    warm = make_instance(20, 99)  # compile / load the numba kernels outside the timings
    solve_heuristic(warm.multi, time_limit_s=120.0, max_iterations=64)  # compiles the ILS too
    if getattr(args, "layouts", "paper") == "battery":
        for name in BATTERY_LAYOUTS:
            for seed in range(1, args.instances + 1):
                case_rows = run_case(
                    battery_instance(name, seed), "multi", args.time_limit, args.reference_time
                )
                rows += case_rows
                for r in case_rows:
                    print(
                        f"{name} seed={seed} {r['solver']:16s} {r['length_m']:9.1f} m gap "
                        f"{100 * r['gap_length']:5.2f}% {r['time_s']:.3f} s "
                        f"feasible={r['feasible']}",
                        flush=True,
                    )
        publish(battery_markdown(rows, args), args.output, rows)
        return 0
    sizes = [int(s) for s in args.sizes.split(",")]
    for k in sizes:
        for seed in range(1, args.instances + 1):
            inst = make_instance(k, seed)
            for case in ("multi", "single"):
                case_rows = run_case(inst, case, args.time_limit, args.reference_time)
                rows += case_rows
                for r in case_rows:
                    print(
                        f"K={k} seed={seed} {case:6s} {r['solver']:16s} "
                        f"{r['length_m']:9.1f} m gap {100 * r['gap_length']:5.2f}% "
                        f"{r['time_s']:.3f} s feasible={r['feasible']}",
                        flush=True,
                    )
    text = to_markdown(rows, args)
    publish(text, args.output, rows)
    return 0
