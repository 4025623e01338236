"""`uavwpt bench scale`: the stages before routing on city-size layouts.

Layouts from the paper's generator (`uavwpt generate`, as a file would give them): N=2500
IoTDs around K=500 centres and N=5000 around K=1000, in a square grown with sqrt(N) so
the density stays the paper's. Timed: validation (parse), LS-FCM with the given K,
the auto-K search (no K given), P1 for the chosen hover points, and the routing problem's
build (its K x K distances); the peak of traced Python allocations (numpy included) per
stage says which dense structures grow as N x K. Then routing at that scale against
PyVRP (`scale_routing.py`; `--no-routing` skips it).
"""

from __future__ import annotations

import argparse
import dataclasses
import time
import tracemalloc
from collections.abc import Callable
from typing import Any

import numpy as np

from ..schema.request import HoverPointSpec, parse_layout
from ..solvers.generate import generate_layout
from ..solvers.hover_points import choose_hover_points
from ..solvers.pipeline import allocate_by_type, plan_layout, routing_problem
from ..solvers.prepare import layout_of
from .machine import machine
from .report import publish
from .scale_routing import markdown as routing_markdown
from .scale_routing import routing_rows

SIZES = [(2500, 500), (5000, 1000)]


def timed(fn: Callable[[], Any]) -> tuple[Any, float, float]:
    """(result, seconds, peak traced MB) of fn()."""
    tracemalloc.start()
    t = time.perf_counter()
    out = fn()
    dt = time.perf_counter() - t
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return out, dt, peak / 2**20


def stage_rows(n: int, k: int, seed: int, auto: bool) -> list[dict]:
    side = 1000.0 * np.sqrt(n / 500)
    text = generate_layout(n, k, seed=seed, side_m=side).model_dump_json(exclude_none=True)
    rows = []

    def row(stage: str, dt: float, peak: float, **extra: object) -> None:
        rows.append(
            {"n": n, "k": k, "seed": seed, "stage": stage, "time_s": dt, "peak_mb": peak, **extra}
        )

    req, dt, peak = timed(lambda: parse_layout(text))
    row("parse", dt, peak)
    req = req.model_copy(update={"hover_points": HoverPointSpec(count=k)})
    layout = layout_of(req)
    hp, dt, peak = timed(lambda: choose_hover_points(layout))
    row("LS-FCM (K given)", dt, peak, hover_points=int(hp.xy.shape[0]))
    unsolved = dataclasses.replace(hp, solved=None)  # P1 itself, not the reuse of it
    allocs, dt, peak = timed(lambda: allocate_by_type(layout, unsolved))
    row("P1", dt, peak)
    nodes = np.arange(hp.xy.shape[0])
    _, dt, peak = timed(
        lambda: routing_problem(hp, layout, [a.hover_energy_j for a in allocs], nodes)
    )
    row("routing problem", dt, peak)
    if auto:
        free = req.model_copy(update={"hover_points": None})
        hp_auto, dt, peak = timed(lambda: choose_hover_points(layout_of(free)))
        row("auto-K search", dt, peak, hover_points=int(hp_auto.xy.shape[0]))
    return rows


def main(args: argparse.Namespace) -> int:
    warm = generate_layout(100, 20, seed=99).model_copy(
        update={"hover_points": HoverPointSpec(count=20)}
    )
    plan_layout(warm, time_limit_s=5.0)  # load the numba kernels outside the timings
    rows: list[dict] = []
    routing: list[dict] = []
    for n, k in SIZES:
        for seed in range(1, args.instances + 1):
            new = stage_rows(n, k, seed, auto=not args.no_auto_k)
            rows += new
            for r in new:
                print(r, flush=True)
            if not args.no_routing:
                routing += routing_rows(n, k, seed, args)
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench scale --instances {args.instances}"
        f"{' --no-auto-k' if args.no_auto_k else ''}"
        f"{' --no-routing' if args.no_routing else ''}"
        f" --reference-time {args.reference_time:g}`.",
        "The paper's generator at N IoTDs around K centres in a square of side "
        "1000 m x sqrt(N / 500); peak MB: the largest traced Python allocation (numpy "
        "arrays included) during the stage.",
        "",
        "| N | K | stage | time s (mean) | peak MB (max) | hover points |",
        "|---|---|---|---|---|---|",
    ]
    for n, k in SIZES:
        for stage in dict.fromkeys(r["stage"] for r in rows):
            g = [r for r in rows if r["n"] == n and r["stage"] == stage]
            if not g:
                continue
            hps = {r["hover_points"] for r in g if r.get("hover_points") is not None}
            lines.append(
                f"| {n} | {k} | {stage} | {np.mean([r['time_s'] for r in g]):.3f} | "
                f"{max(r['peak_mb'] for r in g):.1f} | "
                f"{', '.join(str(h) for h in sorted(hps)) or ''} |"
            )
    if routing:
        lines += routing_markdown(routing, args)
    publish("\n".join([*lines, ""]), args.output, rows + routing)
    return 0
