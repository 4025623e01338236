"""`uavwpt bench agentic`: the paper's configurations A1..A6 (Experiment 4 set-up: 550 m
square, 150 IoTDs, 30/40/50 hover points), and quality mode at K=100 against PyVRP at the
same and at long time limits and against the fast-mode plan (Experiment 5 style)."""

from __future__ import annotations

import argparse
import statistics
import time
from typing import Any

import numpy as np

from ..solvers.agentic.loop import CONFIGS, AgenticConfig, solve_agentic
from ..solvers.routing.heuristic import solve_heuristic
from ..solvers.routing.reference import pyvrp_routes
from ..solvers.slm.solve import solve_slm
from .machine import machine
from .report import publish
from .routing import BenchInstance, make_instance, score

FJ = 7.5


def exp4_instance(k: int, seed: int) -> BenchInstance:
    """The paper's Experiment 4: 150 IoTDs in a 550 m square."""
    return make_instance(k, seed, n_iotds=150, side_m=550.0)


def _slm_runtime() -> Any:
    from ..registry import DEFAULT_MODELS_DIR, load_registry, load_runtime

    registry = load_registry(DEFAULT_MODELS_DIR)
    return load_runtime(registry.default, DEFAULT_MODELS_DIR) if registry.default else None


def run(inst: BenchInstance, label: str, fn) -> dict:
    t = time.perf_counter()
    routes = fn()
    dt = time.perf_counter() - t
    return {
        "k": inst.k,
        "seed": inst.seed,
        "solver": label,
        "time_s": dt,
        **score(inst, inst.multi, routes, label),
    }


def table(rows: list[dict], title: str) -> list[str]:
    best: dict[tuple[int, int], float] = {}
    for r in rows:
        if r["feasible"]:
            key = (r["k"], r["seed"])
            best[key] = min(best.get(key, np.inf), r["length_m"])
    lines = [
        f"### {title}",
        "",
        "| K | solver | length m | energy Wh | gap mean | gap max | feasible | time s (median) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k in sorted({r["k"] for r in rows}):
        sel = [r for r in rows if r["k"] == k]
        for label in dict.fromkeys(r["solver"] for r in sel):
            g = [r for r in sel if r["solver"] == label]
            gaps = [r["length_m"] / best[(r["k"], r["seed"])] - 1 for r in g if r["feasible"]]
            lines.append(
                f"| {k} | {label} | {np.mean([r['length_m'] for r in g]):.1f} | "
                f"{np.mean([r['energy_wh'] for r in g]):.3f} | "
                f"{100 * np.mean(gaps):.3f}% | {100 * max(gaps):.3f}% | "
                f"{sum(r['feasible'] for r in g)}/{len(g)} | "
                f"{statistics.median(r['time_s'] for r in g):.2f} |"
            )
    return [*lines, ""]


def main(args: argparse.Namespace) -> int:
    ablation: list[dict] = []
    quality: list[dict] = []
    for k in (30, 40, 50):
        for seed in range(1, args.instances + 1):
            inst = exp4_instance(k, seed)
            p = inst.multi
            ablation.append(
                run(
                    inst,
                    "start: heuristic 0.2 s",
                    lambda p=p: solve_heuristic(p, time_limit_s=0.2, seed=0).routes,
                )
            )
            start = solve_heuristic(p, time_limit_s=0.2, seed=0).routes
            for cfg in sorted(CONFIGS):
                ablation.append(
                    run(
                        inst,
                        cfg,
                        lambda c=cfg, p=p, s=start: (
                            solve_agentic(
                                p,
                                FJ,
                                AgenticConfig(config=c, time_limit_s=args.agent_time, seed=0),
                                start=s,
                            ).routes
                        ),
                    )
                )
            for r in ablation[-7:]:
                print(
                    f"exp4 K={k} seed={seed} {r['solver']:24s} {r['length_m']:9.1f} "
                    f"{r['time_s']:6.2f} s feasible={r['feasible']}",
                    flush=True,
                )
    runtime = _slm_runtime()
    for k in (20, 100):
        for seed in range(1, args.instances + 1):
            inst = make_instance(k, seed)
            p = inst.multi
            first = len(quality)
            quality.append(
                run(
                    inst,
                    "fast mode, heuristic 0.3 s",
                    lambda p=p: solve_heuristic(p, time_limit_s=0.3, seed=0).routes,
                )
            )
            if runtime is not None:
                quality.append(
                    run(
                        inst,
                        "fast mode, SLM + polish 0.3 s",
                        lambda p=p: solve_slm(p, runtime, 0.3)[0].routes,
                    )
                )
            start = solve_heuristic(p, time_limit_s=0.3, seed=0).routes
            for cfg, t in (("A5", 10.0), ("A6", 10.0), ("A6", 30.0)):
                tool = "+ local search tool" if cfg == "A6" else "no local search tool"
                label = f"quality {cfg} ({tool}), {t:g} s"
                quality.append(
                    run(
                        inst,
                        label,
                        lambda t=t, c=cfg, p=p, s=start: (
                            solve_agentic(
                                p, FJ, AgenticConfig(config=c, time_limit_s=t - 0.3), start=s
                            ).routes
                        ),
                    )
                )
            for t in (10.0, args.reference_time):
                quality.append(run(inst, f"pyvrp {t:g} s", lambda t=t, p=p: pyvrp_routes(p, t, 0)))
            for r in quality[first:]:
                print(
                    f"K={k} seed={seed} {r['solver']:48s} {r['length_m']:9.1f} "
                    f"{r['time_s']:6.2f} s feasible={r['feasible']}",
                    flush=True,
                )
    lines = [
        f"Machine: {machine()}. Back end: offline (no LLM).",
        f"Command: `uavwpt bench agentic --instances {args.instances} --agent-time "
        f"{args.agent_time:g} --reference-time {args.reference_time:g}`.",
        "Gap: length over the best feasible length of the instance across the rows of its table.",
        "",
    ]
    lines += table(
        ablation,
        f"Configurations A1..A6 (550 m square, 150 IoTDs, "
        f"{args.agent_time:g} s each, from the same 0.2 s start)",
    )
    lines += table(
        quality,
        "Quality mode against fast mode and PyVRP (5K IoTDs, multi-UAV, battery and storage)",
    )
    text = "\n".join(lines)
    publish(text, args.output, ablation + quality)
    return 0
