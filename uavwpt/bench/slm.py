"""`uavwpt bench slm`: the registry's SLM against the reference, the heuristic at the same
time, and nearest neighbour + 2-opt, on the routing benchmark's instances (LS-FCM hover
points). Rows: SLM greedy from one start without images (the plain decoder), SLM with
16 starts x 8 D4 images (the ensemble), and fast mode (ensemble + local-search polish)."""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from ..registry import DEFAULT_MODELS_DIR, load_registry, load_runtime
from ..solvers.routing.heuristic import solve_heuristic
from ..solvers.routing.nn2opt import solve_nn2opt
from ..solvers.routing.reference import elkai_route, pyvrp_routes
from ..solvers.routing.stop import MaxRuntime
from ..solvers.slm.solve import solve_slm
from .machine import machine
from .report import publish
from .routing import make_instance, score


def main(args: argparse.Namespace) -> int:
    registry = load_registry(DEFAULT_MODELS_DIR)
    if registry.default is None:
        raise SystemExit("no default model in models/manifest.json")
    runtime = load_runtime(registry.default, DEFAULT_MODELS_DIR)
    name = f"{registry.default.name} v{registry.default.version}"
    cases = [("single", 100), ("multi", 20), ("multi", 100)]
    rows: list[dict] = []
    warm = make_instance(20, 99)
    solve_slm(warm.multi, runtime, time_limit_s=0.05)
    for case, k in cases:
        for seed in range(1, args.instances + 1):
            inst = make_instance(k, seed)
            problem = inst.multi if case == "multi" else inst.single
            alt = inst.req.uav.altitude_m
            found: list[dict] = []

            def timed(
                label: str, fn, inst=inst, problem=problem, found=found, case=case, k=k, seed=seed
            ) -> float:
                t = time.perf_counter()
                routes = fn()
                dt = time.perf_counter() - t
                found.append(
                    {
                        "case": case,
                        "k": k,
                        "seed": seed,
                        "solver": label,
                        "time_ms": dt * 1e3,
                        **score(inst, problem, routes, label),
                    }
                )
                return dt

            timed("nn2opt", lambda p=problem: solve_nn2opt(p).routes)
            timed(
                "slm greedy, 1 start, no images",
                lambda p=problem, alt=alt: (
                    runtime.decode(p, starts=1, augment=1, altitude_m=alt).routes
                ),
            )
            timed(
                "slm 16 starts x 8 images",
                lambda p=problem, alt=alt: (
                    runtime.decode(p, starts=16, augment=8, altitude_m=alt).routes
                ),
            )
            fast = timed(
                f"fast: slm + polish ({args.fast_time:g} s)",
                lambda p=problem, alt=alt: (
                    solve_slm(p, runtime, args.fast_time, altitude_m=alt)[0].routes
                ),
            )
            timed(
                "heuristic, same time",
                lambda p=problem, f=fast: solve_heuristic(p, seed=0, stop=MaxRuntime(f)).routes,
            )
            if case == "multi":
                timed(
                    f"pyvrp {args.reference_time:g}s",
                    lambda p=problem: pyvrp_routes(p, args.reference_time, 0),
                )
            else:
                timed("lkh (elkai)", lambda p=problem: elkai_route(p))
            best = min(r["length_m"] for r in found if r["feasible"])
            for r in found:
                r["gap"] = r["length_m"] / best - 1 if r["feasible"] else float("nan")
                print(
                    f"{case} K={k} seed={seed} {r['solver']:34s} {r['length_m']:9.1f} m "
                    f"gap {100 * r['gap']:6.2f}% {r['time_ms']:8.1f} ms "
                    f"feasible={r['feasible']}",
                    flush=True,
                )
            rows += found
    lines = [
        f"Machine: {machine()}. Model: {name}.",
        f"Command: `uavwpt bench slm --instances {args.instances} --fast-time "
        f"{args.fast_time:g} --reference-time {args.reference_time:g}`.",
        "Gap: length over the best feasible length of the instance (any row). "
        "Feasible: by the evaluator and the independent recount.",
        "",
        "| case | K | solver | length m | energy Wh | gap mean | gap max | feasible | "
        "latency p50 ms |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for case, k in cases:
        sel = [r for r in rows if r["case"] == case and r["k"] == k]
        for label in dict.fromkeys(r["solver"] for r in sel):
            g = [r for r in sel if r["solver"] == label]
            gaps = [r["gap"] for r in g if r["feasible"]]
            lines.append(
                f"| {case} | {k} | {label} | {np.mean([r['length_m'] for r in g]):.1f} | "
                f"{np.mean([r['energy_wh'] for r in g]):.3f} | "
                f"{100 * np.mean(gaps) if gaps else float('nan'):.2f}% | "
                f"{100 * max(gaps) if gaps else float('nan'):.2f}% | "
                f"{sum(r['feasible'] for r in g)}/{len(g)} | "
                f"{statistics.median(r['time_ms'] for r in g):.1f} |"
            )
    text = "\n".join(lines) + "\n"
    publish(text, args.output, rows)
    return 0
