"""`uavwpt bench routing`: P2 solvers against reference solvers on seeded instances.

Instances: the paper's generator with 5K IoTDs around K latent centres in the 1000 m
square, LS-FCM with K hover points, P1 for their energies. Two cases on the same hover
points: multi-UAV under battery and storage (reference PyVRP with a long time limit) and a
single UAV without limits (reference LKH through elkai, PyVRP beside it). Every plan that
is called feasible is recounted independently (recount.py).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from dataclasses import dataclass

import numpy as np

from ..solvers.evaluate import evaluate
from ..solvers.generate import generate_layout
from ..solvers.hover_points import HoverPoints, allocate_for, choose_hover_points
from ..solvers.layout import HoverPointSpec, LayoutArrays, LayoutRequest
from ..solvers.pipeline import build_plan, routing_problem
from ..solvers.plan import Solver
from ..solvers.routing.heuristic import solve_heuristic
from ..solvers.routing.nn2opt import solve_nn2opt
from ..solvers.routing.problem import RoutingProblem
from . import publish
from .recount import recount

SCALE = 1000  # PyVRP works in integers: millimetres and milli-metre-equivalents


@dataclass
class Instance:
    k: int
    seed: int
    req: LayoutRequest
    layout: LayoutArrays
    hp: HoverPoints
    energy_j: np.ndarray
    nodes: np.ndarray
    multi: RoutingProblem
    single: RoutingProblem


def make_instance(k: int, seed: int, n_iotds: int | None = None,
                  side_m: float = 1000.0) -> Instance:
    """The paper's layout (5K IoTDs around K centres unless n_iotds), LS-FCM with K."""
    req = generate_layout(n_iotds or 5 * k, k, seed=seed, side_m=side_m).model_copy(
        update={"hover_points": HoverPointSpec(count=k)})
    layout = LayoutArrays(req)
    hp = choose_hover_points(req, layout)
    alloc = allocate_for(layout, hp.xy, hp.labels, req.params)
    nodes = np.arange(hp.xy.shape[0])
    multi = routing_problem(req, hp, layout, alloc.hover_energy_j, nodes)
    single = RoutingProblem(multi.xy, multi.demand, multi.hover_m, np.inf, np.inf, 1)
    return Instance(k, seed, req, layout, hp, alloc.hover_energy_j, nodes, multi, single)


def pyvrp_routes(problem: RoutingProblem, seconds: float, seed: int) -> list[list[int]]:
    from pyvrp import Model
    from pyvrp.stop import MaxRuntime

    m = Model()
    single = not np.isfinite(problem.cap_data)
    n = problem.n_hovers
    if single:
        m.add_vehicle_type(num_available=1)
    else:
        m.add_vehicle_type(num_available=n, capacity=[int(problem.cap_data * 1e6)],
                           shift_duration=int(problem.cap_len * SCALE))
    locs = [m.add_location(x=float(x), y=float(y)) for x, y in problem.xy]
    m.add_depot(locs[0])
    for i in range(1, n + 1):
        if single:
            m.add_client(locs[i])
        else:
            # ceil the demand and hover time so PyVRP's routes are feasible for us too
            m.add_client(locs[i], delivery=[int(np.ceil(problem.demand[i] * 1e6))],
                         service_duration=int(np.ceil(problem.hover_m[i] * SCALE)))
    d = np.ceil(problem.dist * SCALE).astype(np.int64)
    for i, a in enumerate(locs):
        for j, b in enumerate(locs):
            if i != j:
                m.add_edge(a, b, distance=int(d[i, j]), duration=int(d[i, j]))
    res = m.solve(stop=MaxRuntime(seconds), display=False, seed=seed)
    if not res.is_feasible():
        raise RuntimeError("PyVRP found no feasible solution")
    # activities name clients by their index among clients, added here as nodes 1..K
    return [[int(a.idx) + 1 for a in r if a.is_client()] for r in res.best.routes()]


def elkai_route(problem: RoutingProblem) -> list[list[int]]:
    import elkai

    tour = elkai.DistanceMatrix(problem.dist.tolist()).solve_tsp(runs=10)
    tour = tour[:-1] if tour[-1] == tour[0] else tour
    start = tour.index(0)
    tour = tour[start:] + tour[:start]
    return [[int(v) for v in tour[1:]]]


def score(inst: Instance, problem: RoutingProblem, routes: list[list[int]],
          method: str) -> dict:
    """Evaluate routes (node indices of `problem`) with the evaluator and recount them."""
    hover_routes = [[int(inst.nodes[i - 1]) for i in r] for r in routes]
    req = inst.req
    if problem is inst.single:  # the single-UAV case: no battery or storage limit
        uav = req.uav.model_copy(update={"battery_wh": 1e12, "storage_mb": 1e12})
        req = req.model_copy(update={"uav": uav})
    ev = evaluate(inst.layout, req.params, inst.hp.xy, inst.hp.ids, inst.hp.labels,
                  hover_routes)
    plan = build_plan(inst.layout, inst.hp, inst.hp.labels, hover_routes, ev, {},
                      Solver(method=method, version="bench"), {})
    rc = recount(json.loads(req.model_dump_json()), json.loads(plan.model_dump_json()))
    return {"length_m": ev.total_length_m, "energy_wh": ev.total.total / 3600,
            "uavs": len(routes), "feasible": ev.feasible and rc.feasible,
            "evaluator_feasible": ev.feasible, "recount_feasible": rc.feasible}


def run_case(inst: Instance, case: str, time_limit: float, ref_time: float) -> list[dict]:
    problem = inst.multi if case == "multi" else inst.single
    rows = []

    def timed(name: str, fn) -> None:
        t = time.perf_counter()
        routes = fn()
        dt = time.perf_counter() - t
        rows.append({"k": inst.k, "seed": inst.seed, "case": case, "solver": name,
                     "time_s": dt, **score(inst, problem, routes, name)})

    timed("nn2opt", lambda: solve_nn2opt(problem).routes)
    timed(f"heuristic {time_limit:g}s",
          lambda: solve_heuristic(problem, time_limit_s=time_limit, seed=0).routes)
    timed(f"pyvrp {ref_time:g}s", lambda: pyvrp_routes(problem, ref_time, 0))
    if case == "single":
        timed("lkh (elkai)", lambda: elkai_route(problem))
    best = min(r["length_m"] for r in rows if r["feasible"])
    for r in rows:
        r["gap_length"] = r["length_m"] / best - 1
    return rows


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next(line.split(":", 1)[1].strip() for line in f if "model name" in line)
    except (OSError, StopIteration):
        pass
    return f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}"


def to_markdown(rows: list[dict], args: argparse.Namespace) -> str:
    lines = [f"Machine: {machine()}.",
             f"Command: `uavwpt bench routing --sizes {args.sizes} --instances "
             f"{args.instances} --time-limit {args.time_limit:g} --reference-time "
             f"{args.reference_time:g}`.",
             "Gap: length over the best feasible length found for the instance by any row "
             "(the reference solvers at their long limit are usually that best).", ""]
    for case, title in (("multi", "Multi-UAV, battery and storage"),
                        ("single", "Single UAV, no limits (TSP)")):
        lines += [f"### {title}", "",
                  "| K | solver | length m (mean) | energy Wh (mean) | UAVs | gap mean | gap max "
                  "| time s (mean) | feasible (recounted) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        ks = sorted({r["k"] for r in rows})
        for k in ks:
            sel = [r for r in rows if r["k"] == k and r["case"] == case]
            for name in dict.fromkeys(r["solver"] for r in sel):
                g = [r for r in sel if r["solver"] == name]
                lines.append(
                    f"| {k} | {name} | {np.mean([r['length_m'] for r in g]):.1f} | "
                    f"{np.mean([r['energy_wh'] for r in g]):.3f} | "
                    f"{np.mean([r['uavs'] for r in g]):.1f} | "
                    f"{100 * np.mean([r['gap_length'] for r in g]):.2f}% | "
                    f"{100 * max(r['gap_length'] for r in g):.2f}% | "
                    f"{np.mean([r['time_s'] for r in g]):.3f} | "
                    f"{sum(r['feasible'] for r in g)}/{len(g)} |")
        lines.append("")
    return "\n".join(lines)


def main(args: argparse.Namespace) -> int:
    sizes = [int(s) for s in args.sizes.split(",")]
    rows: list[dict] = []
    warm = make_instance(20, 99)  # compile / load the numba kernels outside the timings
    solve_heuristic(warm.multi, time_limit_s=0.05)
    for k in sizes:
        for seed in range(1, args.instances + 1):
            inst = make_instance(k, seed)
            for case in ("multi", "single"):
                case_rows = run_case(inst, case, args.time_limit, args.reference_time)
                rows += case_rows
                for r in case_rows:
                    print(f"K={k} seed={seed} {case:6s} {r['solver']:16s} "
                          f"{r['length_m']:9.1f} m gap {100 * r['gap_length']:5.2f}% "
                          f"{r['time_s']:.3f} s feasible={r['feasible']}", flush=True)
    text = to_markdown(rows, args)
    publish(text, args.output, rows)
    return 0
