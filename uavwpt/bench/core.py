"""`uavwpt bench core`: LS-FCM, P1 and the whole pipeline on the paper's layout."""

from __future__ import annotations

import argparse
import statistics
import time
from functools import partial

from ..schema.request import HoverPointSpec
from ..solvers.clustering import ls_fcm
from ..solvers.generate import generate_layout
from ..solvers.hover_points import allocate_for, choose_hover_points
from ..solvers.pipeline import plan_layout
from ..solvers.prepare import layout_of
from .machine import machine
from .report import publish


def _median_ms(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append((time.perf_counter() - t) * 1e3)
    return statistics.median(times)


def main(args: argparse.Namespace) -> int:
    rows = []
    for seed in range(1, args.instances + 1):
        req = generate_layout(500, 100, seed=seed)
        fixed = req.model_copy(update={"hover_points": HoverPointSpec(count=100)})
        layout = layout_of(fixed)
        hp = choose_hover_points(layout)
        params = req.params
        rows.append(
            (
                "LS-FCM, 500 IoTDs, K=100",
                seed,
                _median_ms(partial(ls_fcm, layout.xy, 100, params, seed=seed), 5),
            )
        )
        rows.append(
            (
                "hover points (LS-FCM + splits), K=100",
                seed,
                _median_ms(partial(choose_hover_points, layout), 5),
            )
        )
        rows.append(
            (
                f"P1 for {hp.xy.shape[0]} hover points",
                seed,
                _median_ms(partial(allocate_for, layout, hp.xy, hp.labels, params), 20),
            )
        )
        rows.append(
            (
                "hover points, auto K (3 LS-FCM runs + splits)",
                seed,
                _median_ms(partial(choose_hover_points, layout), 3),
            )
        )
        rows.append(
            (
                f"whole plan, K=100, heuristic {args.time_limit:g} s",
                seed,
                _median_ms(partial(plan_layout, fixed, time_limit_s=args.time_limit), 1),
            )
        )
    lines = [
        f"Machine: {machine()}.",
        f"Command: `uavwpt bench core --instances {args.instances} --time-limit "
        f"{args.time_limit:g}` (median of repeats per instance, ms).",
        "",
        "| stage | instance (seed) | median ms |",
        "|---|---|---|",
    ]
    lines += [f"| {name} | {seed} | {ms:.1f} |" for name, seed, ms in rows]
    text = "\n".join(lines) + "\n"
    publish(text, args.output)
    return 0
