"""Digests of plans that iteration caps (not clocks) stop: the routing heuristic on the
routing benches' instances (paper, battery-bound, fleets, zones), savings, nn2opt and
ruin-and-recreate, the re-plan of docs/examples and the sorties' 2-opts. Run it with two
checkouts on PYTHONPATH and compare the digests: equal digests are the same routes and the
same floats, bit for bit.

    PYTHONPATH=. python docs/scripts/plan_digests.py OUTDIR [CASE-PREFIX ...]

One pickle per case in OUTDIR; prints a sha256 prefix per case.
"""

from __future__ import annotations

import hashlib
import json
import pickle
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from uavwpt.bench.airspace import quality_layouts, zone_routing_problem
from uavwpt.bench.fleet_routing import FLEET_LAYOUTS, problem_of
from uavwpt.bench.routing import BATTERY_LAYOUTS, battery_instance, make_instance
from uavwpt.schema.request import parse_layout
from uavwpt.solvers.generate import generate_fleet_layout
from uavwpt.solvers.pipeline import plan_layout
from uavwpt.solvers.routing.construction import savings
from uavwpt.solvers.routing.heuristic import solve_heuristic
from uavwpt.solvers.routing.nn2opt import solve_nn2opt
from uavwpt.solvers.routing.perturb import ruin_recreate_descend

ITER = 600
EX = Path(__file__).resolve().parents[1] / "examples"


def heuristic(problem) -> dict:  # type: ignore[no-untyped-def]
    res = solve_heuristic(problem, time_limit_s=1e5, seed=0, max_iterations=ITER)
    lengths = [
        problem.route_length(r, t)
        for r, t in zip(res.routes, res.route_types or [0] * len(res.routes), strict=True)
    ]
    return {
        "routes": res.routes,
        "types": res.route_types,
        "unrouted": [c for c, _ in res.unrouted],
        "lengths": lengths,
        "iterations": res.iterations,
        "stopped_by": res.stopped_by,
        "history": [h[1] for h in res.history],
    }


def routing_cases() -> dict:
    cases = {}
    for k in (20, 50, 100, 200):
        for s in (1, 2):
            cases[f"paper K={k} seed={s}"] = lambda k=k, s=s: heuristic(make_instance(k, s).multi)
    for n in BATTERY_LAYOUTS:
        cases[f"battery {n} seed=1"] = lambda n=n: heuristic(battery_instance(n, 1).multi)
    for s in (1, 2):
        cases[f"fleet K=100 seed={s}"] = lambda s=s: heuristic(
            problem_of(generate_fleet_layout(s))[3]
        )
    for name, make in FLEET_LAYOUTS[1:]:
        cases[f"fleet layout {name}"] = lambda make=make: heuristic(problem_of(make(1))[3])
    for name, body in quality_layouts(1).items():
        cases[f"zones {name}"] = lambda body=body: heuristic(zone_routing_problem(body)[0])
    return cases


def construction_cases() -> dict:
    def nn(k: int, s: int) -> dict:
        p = make_instance(k, s).multi
        res = solve_nn2opt(p)
        nodes = list(range(1, p.n_hovers + 1))
        sv = savings(p, nodes)
        rr = ruin_recreate_descend(p, sv, 8, 3)
        return {"nn2opt": res.routes, "savings": sv, "ruin": rr}

    return {f"construction K={k}": (lambda k=k: nn(k, 1)) for k in (50, 200)}


def plan_summary(plan) -> dict:  # type: ignore[no-untyped-def]
    d = json.loads(plan.model_dump_json())
    d["summary"].pop("timings_ms", None)  # the clock's, not the plan's
    routes = [
        (
            r.get("uav_type"),
            [s.get("hover_point_id", s.get("id")) for s in r.get("stops", [])],
            r.get("energy_j"),
            r.get("length_m"),
        )
        for r in d["routes"]
    ]
    return {"routes": routes, "summary": d["summary"], "raw_routes": d["routes"]}


def replan_cases() -> dict:
    def replan(layout_file: str) -> dict:
        body = json.loads((EX / layout_file).read_text())
        body["previous_plan"] = json.loads((EX / "replan-plan.json").read_text())
        body["fleet_state"] = json.loads((EX / "replan-state.json").read_text())
        return plan_summary(plan_layout(parse_layout(body)))

    return {f"replan {f}": (lambda f=f: replan(f)) for f in ("replan-layout.json",)}


def sortie_cases() -> dict:
    from uavwpt.solvers.sorties import _held
    from uavwpt.solvers.sorties.state import two_opt

    def kernels() -> dict:
        body = json.loads((EX / "sorties-request.json").read_text())
        problem = problem_of(parse_layout(body))[3]
        costs = SimpleNamespace(dist=problem.dist, types=[SimpleNamespace(depot=0)])
        rng = np.random.default_rng(5)
        nodes = np.arange(1, problem.n_hovers + 1)
        py, nb = [], []
        depot = np.array([problem.types[0].depot], dtype=np.int64)
        for _ in range(60):
            n = int(rng.integers(2, 25))
            route = [int(x) for x in rng.choice(nodes, n, replace=False)]
            py.append(two_opt(costs, route, 0))
            R = np.zeros((1, n), dtype=np.int64)
            R[0] = route
            size = np.array([n], dtype=np.int64)
            _held._two_opt(R, size, np.zeros(1, np.int64), 0, problem.dist, depot)
            nb.append(R[0].tolist())
        return {"state.two_opt": py, "_held._two_opt": nb}

    return {"sorties kernels": kernels}


def main() -> None:
    out = Path(sys.argv[1])
    out.mkdir(parents=True, exist_ok=True)
    want = sys.argv[2:]
    cases = {**construction_cases(), **replan_cases(), **sortie_cases(), **routing_cases()}
    for name, run in cases.items():
        if want and not any(name.startswith(w) for w in want):
            continue
        t = time.perf_counter()
        try:
            got = run()
        except Exception as exc:  # a case the checkout cannot run
            print(f"{name:45s} FAILED {type(exc).__name__}: {exc}"[:160], flush=True)
            continue
        blob = pickle.dumps(got, protocol=4)
        (out / (name.replace(" ", "_").replace("/", "_") + ".pkl")).write_bytes(blob)
        print(
            f"{name:45s} {hashlib.sha256(blob).hexdigest()[:16]} {time.perf_counter() - t:7.1f}s",
            flush=True,
        )


if __name__ == "__main__":
    main()
